#pragma once
// The parallel bond's mechanics as pure functions (physics.md 1): section, loads, peripheral
// stresses, strain energy, the incremental force-moment update of one bond and its vectorised
// batch form.
#include <algorithm>
#include <cmath>

#include "../core/types.hpp"
#include "breakage.hpp"

#if defined(_OPENMP) || defined(ICEDEM_OPENMP_SIMD)
#define ICEDEM_SIMD _Pragma("omp simd")
#else
#define ICEDEM_SIMD
#endif

namespace icedem {

/// Cross-section of a bond of radius rbar: A = pi R^2, I = pi R^4 / 4, J = pi R^4 / 2.
template <class S>
struct BondSection {
  S rbar, area, inertia, polar;
  static BondSection of(S rbar) {
    const S a = S(pi) * rbar * rbar;
    return {rbar, a, a * rbar * rbar / S(4), a * rbar * rbar / S(2)};
  }
};

/// Loads carried by a bond. Sign convention (physics.md 1): fn > 0 in tension; on sphere B act
/// the force -fn n + fs and the moment mt n + mb; on A the opposites.
template <class S>
struct BondLoads {
  S fn = 0;
  Vec3<S> fs = Vec3<S>::Zero();
  S mt = 0;
  Vec3<S> mb = Vec3<S>::Zero();
};

/// Peripheral stresses of a bond (seed eqs. 7-8 with the physics of physics.md 1).
template <class S>
ICEDEM_INLINE BondStress<S> bond_stress(const BondSection<S>& sec, const BondLoads<S>& l, S beta,
                                        bool tensile_uses_abs_normal = false) {
  BondStress<S> st;
  // reciprocals once (divisions are the slow operations of the bond kernel)
  const S ia = S(1) / sec.area, ri = sec.rbar / sec.inertia, rj = sec.rbar / sec.polar;
  st.sigma_normal = (tensile_uses_abs_normal ? std::abs(l.fn) : l.fn) * ia;
  st.sigma_bending = beta * std::sqrt(dot3(l.mb, l.mb)) * ri;
  st.tau_shear = std::sqrt(dot3(l.fs, l.fs)) * ia;
  st.tau_twist = beta * std::abs(l.mt) * rj;
  st.compression = -l.fn * ia;
  return st;
}

/// Elastic strain energy of a bond in its four modes [J].
template <class S>
inline S bond_energy(const BondSection<S>& sec, S knbar, S ksbar, const BondLoads<S>& l) {
  return l.fn * l.fn / (S(2) * knbar * sec.area) + l.fs.squaredNorm() / (S(2) * ksbar * sec.area) +
         l.mt * l.mt / (S(2) * ksbar * sec.polar) +
         l.mb.squaredNorm() / (S(2) * knbar * sec.inertia);
}

namespace detail {
/// Rotates v by the rotation that takes unit a to unit b (exact, no trig).
template <class S>
ICEDEM_INLINE Vec3<S> rotate_a_to_b(const Vec3<S>& v, const Vec3<S>& a, const Vec3<S>& b) {
  const Vec3<S> k = cross3(a, b);
  const S c = dot3(a, b);
  if (c < S(-0.999999)) return -v;  // a 180 degree flip in one step cannot happen physically
  return v * c + cross3(k, v) + k * (dot3(k, v) * (S(1) / (S(1) + c)));
}
/// Rotates v about unit n by the Cayley rotation of angle ~ phi (tan(phi'/2) = phi/2): exactly
/// orthogonal, no trig; phi' - phi = -phi^3/12, 1e-13 rad per step at phi = 1e-4.
template <class S>
ICEDEM_INLINE Vec3<S> rotate_about(const Vec3<S>& v, const Vec3<S>& n, S phi) {
  const S t = S(0.5) * phi, d = S(1) / (S(1) + t * t);
  const S c = (S(1) - t * t) * d, s = S(2) * t * d;
  return v * c + cross3(n, v) * s + n * (dot3(n, v) * (S(1) - c));
}
}  // namespace detail

/// Kinematic inputs of one bond update.
template <class S>
struct BondKinematics {
  Vec3<S> xa, xb, va, vb, wa, wb;
  S ra, rb;
};

/// Result of one bond update: the new loads and the forces and torques on both spheres.
template <class S>
struct BondUpdate {
  BondLoads<S> loads;
  Vec3<S> n, force_b, torque_a, torque_b, contact_point;
};

/// The parallel-bond update (physics.md 1): normal force in total form from L0; shear force,
/// twist and bending moments incremental, last step's vectors carried from n_prev into the
/// current frame (exact turn n_prev -> n, then about n by (w_mean . n) dt).
/// knA = k_n A, ksA = k_s A, ksJ = k_s J, knI = k_n I.
template <class S>
ICEDEM_INLINE BondUpdate<S> parallel_bond_update(const BondKinematics<S>& k,
                                                 const BondLoads<S>& prev, const Vec3<S>& n_prev,
                                                 S L0, S knA, S ksA, S ksJ, S knI, S dt) {
  BondUpdate<S> u;
  const Vec3<S> d = k.xb - k.xa;
  const S L = std::sqrt(dot3(d, d));
  const Vec3<S> n = d * (S(1) / L);
  u.n = n;
  // carry the shear force and bending moment into the current frame
  const S spin = S(0.5) * dot3(Vec3<S>(k.wa + k.wb), n) * dt;
  Vec3<S> fs = detail::rotate_about<S>(detail::rotate_a_to_b<S>(prev.fs, n_prev, n), n, spin);
  Vec3<S> mb = detail::rotate_about<S>(detail::rotate_a_to_b<S>(prev.mb, n_prev, n), n, spin);
  fs -= dot3(fs, n) * n;  // remove round-off off the plane
  mb -= dot3(mb, n) * n;
  // contact point midway in the gap, as arms from both centres
  const Vec3<S> ca = (k.ra + S(0.5) * (L - k.ra - k.rb)) * n;
  const Vec3<S> cb = ca - d;
  u.contact_point = k.xa + ca;
  const Vec3<S> vc = (k.vb + cross3(k.wb, cb)) - (k.va + cross3(k.wa, ca));
  const Vec3<S> dus = (vc - dot3(vc, n) * n) * dt;
  const Vec3<S> dth = (k.wb - k.wa) * dt;
  const S dtt = dot3(dth, n);
  const Vec3<S> dtb = dth - dtt * n;
  u.loads.fn = knA * (L - L0);
  u.loads.fs = fs - ksA * dus;
  u.loads.mt = prev.mt - ksJ * dtt;
  u.loads.mb = mb - knI * dtb;
  u.force_b = -u.loads.fn * n + u.loads.fs;
  const Vec3<S> m = u.loads.mt * n + u.loads.mb;
  u.torque_b = m + cross3(cb, u.force_b);
  u.torque_a = -m - cross3(ca, u.force_b);
  return u;
}

/// A batch of up to N bond updates in structure-of-arrays form: what parallel_bond_update does
/// for one bond, laid out so that the compiler vectorises across bonds. The caller gathers the
/// inputs, calls parallel_bond_update_batch and reads the outputs; fs, mb, mt and the normal are
/// updated in place (previous in, new out).
template <class S, int N = 64>
struct BondBatch {
  static constexpr int capacity = N;
  // inputs
  alignas(64) S dx[N], dy[N], dz[N];  ///< x_b - x_a
  alignas(64) S vax[N], vay[N], vaz[N], vbx[N], vby[N], vbz[N];
  alignas(64) S wax[N], way[N], waz[N], wbx[N], wby[N], wbz[N];
  alignas(64) S ra[N], rb[N], L0[N], rbar[N], knbar[N], ksbar[N];
  // in: previous loads and normal; out: the new ones
  alignas(64) S fsx[N], fsy[N], fsz[N], mbx[N], mby[N], mbz[N], mt[N];
  alignas(64) S nx[N], ny[N], nz[N];
  // outputs: normal force, force on b, torques on a and b, peripheral stresses
  alignas(64) S fn[N];
  alignas(64) S Fx[N], Fy[N], Fz[N], tax[N], tay[N], taz[N], tbx[N], tby[N], tbz[N];
  alignas(64) S sig_n[N], sig_b[N], tau_s[N], tau_t[N], comp[N];
  // scratch: the bond length, the squared norms of the shear force and bending moment, and of
  // the previous normal (when it is renormalised)
  alignas(64) S len[N], fs2[N], mb2[N], np2[N];
};

namespace detail {
/// In-place square root of count values with Eigen's packet math: std::sqrt in a loop keeps a
/// branch for errno (negative input) that stops GCC from vectorising the loop.
template <class S>
ICEDEM_INLINE void sqrt_in_place(S* v, int count) {
  Eigen::Map<Eigen::Array<S, Eigen::Dynamic, 1>> a(v, count);
  a = a.sqrt();
}
}  // namespace detail

/// parallel_bond_update and bond_stress for `count` bonds of a batch, operation for operation
/// the same arithmetic as the one-bond functions (bitwise the same results when the compiler
/// contracts neither into fused multiply-adds; tests/unit/test_bond.cpp), without branches: the
/// 180-degree guard of the frame turn is a select. renormalise_prev: first scale the previous
/// normals to unit length (a normal stored in a narrower type is off by up to its rounding, and
/// the exact frame turn would scale the carried vectors by that every step).
template <class S, int N>
ICEDEM_INLINE void parallel_bond_update_batch(BondBatch<S, N>& B, int count, S dt, S beta,
                                              bool tensile_uses_abs_normal,
                                              bool renormalise_prev = false) {
  const S cpi = S(pi);
  if (renormalise_prev) {
    ICEDEM_SIMD
    for (int j = 0; j < count; ++j)
      B.np2[j] = B.nx[j] * B.nx[j] + B.ny[j] * B.ny[j] + B.nz[j] * B.nz[j];
    detail::sqrt_in_place(B.np2, count);
    ICEDEM_SIMD
    for (int j = 0; j < count; ++j) {
      const S ip = S(1) / B.np2[j];
      B.nx[j] *= ip, B.ny[j] *= ip, B.nz[j] *= ip;
    }
  }
  ICEDEM_SIMD
  for (int j = 0; j < count; ++j)
    B.len[j] = B.dx[j] * B.dx[j] + B.dy[j] * B.dy[j] + B.dz[j] * B.dz[j];
  detail::sqrt_in_place(B.len, count);
  ICEDEM_SIMD
  for (int j = 0; j < count; ++j) {
    const S dx = B.dx[j], dy = B.dy[j], dz = B.dz[j];
    const S L = B.len[j];
    const S il = S(1) / L;
    const S nx = dx * il, ny = dy * il, nz = dz * il;
    const S wax = B.wax[j], way = B.way[j], waz = B.waz[j];
    const S wbx = B.wbx[j], wby = B.wby[j], wbz = B.wbz[j];
    const S spin = S(0.5) * ((wax + wbx) * nx + (way + wby) * ny + (waz + wbz) * nz) * dt;
    // turn n_prev -> n (rotate_a_to_b)
    const S px = B.nx[j], py = B.ny[j], pz = B.nz[j];
    const S kx = py * nz - pz * ny, ky = pz * nx - px * nz, kz = px * ny - py * nx;
    const S c = px * nx + py * ny + pz * nz;
    // the 180-degree guard (c < -0.999999: -v) as arithmetic, since GCC does not if-convert a
    // floating-point comparison under the default -ftrapping-math: keep is exactly 1 or 0,
    // keep = 0 turns the result into -v, and the divisor then stays near 1
    const S keep = S(0.5) + S(0.5) * std::copysign(S(1), c + S(0.999999));
    const S q1c = S(1) / ((S(1) + c) + (S(1) - keep));
    // about n by spin (rotate_about, Cayley)
    const S t = S(0.5) * spin, dd = S(1) / (S(1) + t * t);
    const S cs = (S(1) - t * t) * dd, sn = S(2) * t * dd, omc = S(1) - cs;
    auto carry = [&](S vx, S vy, S vz, S& ox, S& oy, S& oz) ICEDEM_LAMBDA_INLINE {
      const S kv = (kx * vx + ky * vy + kz * vz) * q1c;
      S rx = vx * c + (ky * vz - kz * vy) + kx * kv;
      S ry = vy * c + (kz * vx - kx * vz) + ky * kv;
      S rz = vz * c + (kx * vy - ky * vx) + kz * kv;
      rx = keep * rx - (S(1) - keep) * vx;
      ry = keep * ry - (S(1) - keep) * vy;
      rz = keep * rz - (S(1) - keep) * vz;
      const S nv = (nx * rx + ny * ry + nz * rz) * omc;
      S qx = rx * cs + (ny * rz - nz * ry) * sn + nx * nv;
      S qy = ry * cs + (nz * rx - nx * rz) * sn + ny * nv;
      S qz = rz * cs + (nx * ry - ny * rx) * sn + nz * nv;
      const S off = qx * nx + qy * ny + qz * nz;  // remove round-off off the plane
      ox = qx - off * nx;
      oy = qy - off * ny;
      oz = qz - off * nz;
    };
    S fsx, fsy, fsz, mbx, mby, mbz;
    carry(B.fsx[j], B.fsy[j], B.fsz[j], fsx, fsy, fsz);
    carry(B.mbx[j], B.mby[j], B.mbz[j], mbx, mby, mbz);
    // contact point midway in the gap
    const S ra = B.ra[j], rb = B.rb[j];
    const S sa = ra + S(0.5) * (L - ra - rb);
    const S cax = sa * nx, cay = sa * ny, caz = sa * nz;
    const S cbx = cax - dx, cby = cay - dy, cbz = caz - dz;
    const S vcx = (B.vbx[j] + (wby * cbz - wbz * cby)) - (B.vax[j] + (way * caz - waz * cay));
    const S vcy = (B.vby[j] + (wbz * cbx - wbx * cbz)) - (B.vay[j] + (waz * cax - wax * caz));
    const S vcz = (B.vbz[j] + (wbx * cby - wby * cbx)) - (B.vaz[j] + (wax * cay - way * cax));
    const S vn = vcx * nx + vcy * ny + vcz * nz;
    const S dusx = (vcx - vn * nx) * dt, dusy = (vcy - vn * ny) * dt, dusz = (vcz - vn * nz) * dt;
    const S dthx = (wbx - wax) * dt, dthy = (wby - way) * dt, dthz = (wbz - waz) * dt;
    const S dtt = dthx * nx + dthy * ny + dthz * nz;
    const S dtbx = dthx - dtt * nx, dtby = dthy - dtt * ny, dtbz = dthz - dtt * nz;
    // section (BondSection::of) and stiffnesses
    const S rbar = B.rbar[j];
    const S area = cpi * rbar * rbar;
    const S inertia = area * rbar * rbar / S(4), polar = area * rbar * rbar / S(2);
    const S kn = B.knbar[j], ks = B.ksbar[j];
    const S knA = kn * area, ksA = ks * area, ksJ = ks * polar, knI = kn * inertia;
    const S fn = knA * (L - B.L0[j]);
    fsx = fsx - ksA * dusx, fsy = fsy - ksA * dusy, fsz = fsz - ksA * dusz;
    const S mt = B.mt[j] - ksJ * dtt;
    mbx = mbx - knI * dtbx, mby = mby - knI * dtby, mbz = mbz - knI * dtbz;
    const S Fx = -fn * nx + fsx, Fy = -fn * ny + fsy, Fz = -fn * nz + fsz;
    const S mx = mt * nx + mbx, my = mt * ny + mby, mz = mt * nz + mbz;
    B.tbx[j] = mx + (cby * Fz - cbz * Fy);
    B.tby[j] = my + (cbz * Fx - cbx * Fz);
    B.tbz[j] = mz + (cbx * Fy - cby * Fx);
    B.tax[j] = -mx - (cay * Fz - caz * Fy);
    B.tay[j] = -my - (caz * Fx - cax * Fz);
    B.taz[j] = -mz - (cax * Fy - cay * Fx);
    B.Fx[j] = Fx, B.Fy[j] = Fy, B.Fz[j] = Fz;
    B.fn[j] = fn, B.mt[j] = mt;
    B.fsx[j] = fsx, B.fsy[j] = fsy, B.fsz[j] = fsz;
    B.mbx[j] = mbx, B.mby[j] = mby, B.mbz[j] = mbz;
    B.nx[j] = nx, B.ny[j] = ny, B.nz[j] = nz;
    B.mb2[j] = mbx * mbx + mby * mby + mbz * mbz;
    B.fs2[j] = fsx * fsx + fsy * fsy + fsz * fsz;
  }
  detail::sqrt_in_place(B.mb2, count);
  detail::sqrt_in_place(B.fs2, count);
  // bond_stress (rbar / polar = (rbar / inertia) / 2 exactly: polar = 2 inertia, and halving
  // is exact in binary floating point)
  ICEDEM_SIMD
  for (int j = 0; j < count; ++j) {
    const S rbar = B.rbar[j], fn = B.fn[j];
    const S area = cpi * rbar * rbar;
    const S inertia = area * rbar * rbar / S(4);
    const S ia = S(1) / area, ri = rbar / inertia, rj = S(0.5) * ri;
    B.sig_n[j] = (tensile_uses_abs_normal ? std::abs(fn) : fn) * ia;
    B.sig_b[j] = beta * B.mb2[j] * ri;
    B.tau_s[j] = B.fs2[j] * ia;
    B.tau_t[j] = beta * std::abs(B.mt[j]) * rj;
    B.comp[j] = -fn * ia;
  }
}

}  // namespace icedem
