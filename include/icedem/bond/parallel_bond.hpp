#pragma once
// ParallelBond: the Potyondy-Cundall parallel bond with a breakage criterion, as a bond model
// (bond/concept.hpp). Its kernel gathers a chunk's intact bonds into structure-of-arrays batches,
// runs the vectorised update (bond/kernel.hpp), scatters the loads and checks the criterion.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "../core/dispatch.hpp"
#include "../core/error.hpp"
#include "../core/random.hpp"
#include "../core/types.hpp"
#include "../particles/particle_store.hpp"
#include "breakage.hpp"
#include "concept.hpp"
#include "kernel.hpp"
#include "params.hpp"
#include "store.hpp"

namespace icedem {

/// Parallel bond model with a breakage criterion (MohrCoulomb, TensionShear or NeverBreak).
/// State: the type its loads and last normal are kept in between steps (S; or float beside a
/// double S, mixed precision: every update computes in S from the stored values, then rounds
/// the new loads to State; docs/performance.md measures what that costs in accuracy).
template <class S = double, class Breakage = MohrCoulomb<S>, class State = S>
struct ParallelBond {
  static_assert(BreakagePolicy<Breakage, S>,
                "ParallelBond: the breakage criterion needs `BreakCheck<S> check(const "
                "BondStress<S>&, S scale_n, S scale_s) const` and `static constexpr bool "
                "can_break` (bond/breakage.hpp)");
  using breakage_type = Breakage;
  using store_type = BondStore<S, State>;
  using state_scalar = State;
  /// Whether the state is narrower than S (the stored normal is then renormalised on reading).
  static constexpr bool mixed = !std::is_same_v<State, S>;
  static constexpr bool has_bonds = true;
  static constexpr bool can_break = Breakage::can_break;
  /// Bonds per vectorised batch (its buffers fit in L1).
  static constexpr int batch = 64;

  ParallelBondParams p;
  Breakage breakage;
  ParallelBond() = default;
  ParallelBond(const ParallelBondParams& q, const Breakage& b) : p(q), breakage(b) { p.validate(); }

  /// Per-area normal stiffness for a bond between spheres of radii ra, rb [Pa/m].
  [[nodiscard]] S kn_bar(S ra, S rb) const {
    return p.kn_per_area > 0 ? static_cast<S>(p.kn_per_area)
                             : static_cast<S>(p.bond_modulus) / (ra + rb);
  }
  [[nodiscard]] S bond_radius(S ra, S rb) const {
    return static_cast<S>(p.radius_multiplier) * std::min(ra, rb);
  }

  // ------------------------------------------------------------ the bond-model contract
  [[nodiscard]] BondCreationLimits creation() const {
    return {p.bond_gap_tolerance, p.max_bond_overlap};
  }
  [[nodiscard]] bool keep_compression_contact() const { return p.keep_compression_contact; }

  /// Reference state of new bond k: L0 = the current distance, section and stiffnesses from
  /// the radii, no load, the normal of the current configuration.
  void init(store_type& st, const ParticleStore<S>& ps, index_t k) const {
    const index_t i = st.a[static_cast<std::size_t>(k)], j = st.b[static_cast<std::size_t>(k)];
    const Vec3<S> d = ps.x.col(j) - ps.x.col(i);
    const S L = d.norm();
    const S ri = ps.radius[i], rj = ps.radius[j];
    st.L0[k] = L;
    const S kn = kn_bar(ri, rj);
    st.set_section(k, bond_radius(ri, rj), kn, kn / static_cast<S>(p.stiffness_ratio));
    st.fn[k] = 0;
    st.mt[k] = 0;
    st.fs.col(k).setZero();
    st.mb.col(k).setZero();
    st.n_prev.col(k) = (d / L).template cast<State>();
    st.intact[static_cast<std::size_t>(k)] = 1;
  }

  /// Draws the strength scatter once the bond list is final (not again after a restart).
  /// Draws the strength scales of the bonds that have none yet: bond k's pair is the seed's
  /// draws 2k and 2k + 1, so the bonds present keep theirs when more are added (an inflow) and
  /// a list that lost bonds (an outflow) gives the new ones the draws after its count.
  void prepare(store_type& st) const {
    const index_t m = st.size();
    const auto& sc = p.scatter;
    if (sc.kind == StrengthScatter::Kind::none || st.scale_n.size() >= m) return;
    const index_t k0 =
        st.scale_n.size() == st.scale_s.size() ? static_cast<index_t>(st.scale_n.size()) : 0;
    Rng rng(sc.seed);
    for (index_t k = 0; k < k0; ++k) (void)sc.draw(rng), (void)sc.draw(rng);
    st.scale_n.conservativeResize(m);
    st.scale_s.conservativeResize(m);
    for (index_t k = k0; k < m; ++k) {
      st.scale_n[k] = static_cast<S>(sc.draw(rng));
      st.scale_s[k] = static_cast<S>(sc.draw(rng));
    }
  }

  /// Bonds [k0, k1) in order, in batches: gather, the vectorised update, then the scatter and
  /// the breakage check bond by bond. Returns the number of bonds marked to break. Runs the
  /// AVX2 clone where the CPU has AVX2 (core/dispatch.hpp; the same results bit for bit).
  index_t update(store_type& st, ParticleStore<S>& ps, index_t k0, index_t k1, S dt,
                 std::uint8_t* const pend) const {
    return update_loads(st, ps, k0, k1, dt, pend, nullptr);
  }
  /// update() with bond k's loads written to loads[9k, 9k + 9) (force on b, torque on a, torque
  /// on b) instead of added to the particles, when `loads` is not null: the bond stage then sums
  /// them per particle in bond order (sim/detail/bond_stage.hpp).
  index_t update_loads(store_type& st, ParticleStore<S>& ps, index_t k0, index_t k1, S dt,
                       std::uint8_t* const pend, S* const loads) const {
#if ICEDEM_X86_DISPATCH
    if (cpu::simd_level() == cpu::SimdLevel::avx2)
      return update_avx2(st, ps, k0, k1, dt, pend, loads);
#endif
    return update_chunk(st, ps, k0, k1, dt, pend, loads);
  }
#if ICEDEM_X86_DISPATCH
  ICEDEM_TARGET_AVX2 index_t update_avx2(store_type& st, ParticleStore<S>& ps, index_t k0,
                                         index_t k1, S dt, std::uint8_t* const pend,
                                         S* const loads) const {
    return update_chunk(st, ps, k0, k1, dt, pend, loads);
  }
#endif
  /// update_loads() for the build's own target (what each clone inlines).
  ICEDEM_INLINE index_t update_chunk(store_type& st, ParticleStore<S>& ps, index_t k0, index_t k1,
                                     S dt, std::uint8_t* const pend, S* const LB) const {
    const S beta = static_cast<S>(p.moment_factor);
    const bool absn = p.tensile_uses_abs_normal;
    const bool scaled = st.scale_n.size() == st.size() && st.size() > 0;
    // raw pointers in locals: a store through a byte pointer (the pending flags) may alias
    // anything, which would make the compiler reload every member's data pointer per bond
    const index_t* const A = st.a.data();
    const index_t* const Bp = st.b.data();
    const std::uint8_t* const intact = st.intact.data();
    const S* const X = ps.x.data();
    const S* const V = ps.v.data();
    const S* const W = ps.omega.data();
    const S* const R = ps.radius.data();
    S* const F = ps.f.data();
    S* const T = ps.torque.data();
    State* const FN = st.fn.data();
    State* const MT = st.mt.data();
    State* const FS = st.fs.data();
    State* const MB = st.mb.data();
    State* const NP = st.n_prev.data();
    const S* const L0 = st.L0.data();
    // the section: per bond, or one for all (a monodisperse packing: three streams less)
    const bool own = st.per_bond_section();
    const S* const RB = st.rbar.data();
    const S* const KN = st.knbar.data();
    const S* const KS = st.ksbar.data();
    const S r_all = st.shared[0], kn_all = st.shared[1], ks_all = st.shared[2];
    std::fill(pend + k0, pend + k1, std::uint8_t{0});
    BondBatch<S, batch> B;
    if (!own)  // the kernel only reads them
      for (int j = 0; j < batch; ++j) B.rbar[j] = r_all, B.knbar[j] = kn_all, B.ksbar[j] = ks_all;
    index_t idx[batch];
    index_t broken = 0;
    for (index_t k = k0; k < k1;) {
      int nb = 0;
      const index_t kb = k;
      // particles: gathered bond by bond (intact bonds only)
      for (; k < k1 && nb < batch; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        if (!intact[ku]) continue;
        const auto a = 3 * static_cast<std::size_t>(A[ku]),
                   b = 3 * static_cast<std::size_t>(Bp[ku]);
        B.dx[nb] = X[b] - X[a], B.dy[nb] = X[b + 1] - X[a + 1], B.dz[nb] = X[b + 2] - X[a + 2];
        B.vax[nb] = V[a], B.vay[nb] = V[a + 1], B.vaz[nb] = V[a + 2];
        B.vbx[nb] = V[b], B.vby[nb] = V[b + 1], B.vbz[nb] = V[b + 2];
        B.wax[nb] = W[a], B.way[nb] = W[a + 1], B.waz[nb] = W[a + 2];
        B.wbx[nb] = W[b], B.wby[nb] = W[b + 1], B.wbz[nb] = W[b + 2];
        B.ra[nb] = R[a / 3], B.rb[nb] = R[b / 3];
        idx[nb++] = k;
      }
      // bond state: a straight copy when the batch's bonds are consecutive (none broken)
      const bool run = nb == k - kb;
      if (run) {
        const auto o = static_cast<std::size_t>(kb), o3 = 3 * o;
        if (own) {
          ICEDEM_SIMD
          for (int j = 0; j < nb; ++j) {
            const auto ju = static_cast<std::size_t>(j);
            B.rbar[j] = RB[o + ju], B.knbar[j] = KN[o + ju], B.ksbar[j] = KS[o + ju];
          }
        }
        ICEDEM_SIMD
        for (int j = 0; j < nb; ++j) {
          const auto ju = static_cast<std::size_t>(j), j3 = 3 * ju;
          B.L0[j] = L0[o + ju], B.mt[j] = S(MT[o + ju]);
          B.fsx[j] = S(FS[o3 + j3]), B.fsy[j] = S(FS[o3 + j3 + 1]), B.fsz[j] = S(FS[o3 + j3 + 2]);
          B.mbx[j] = S(MB[o3 + j3]), B.mby[j] = S(MB[o3 + j3 + 1]), B.mbz[j] = S(MB[o3 + j3 + 2]);
          B.nx[j] = S(NP[o3 + j3]), B.ny[j] = S(NP[o3 + j3 + 1]), B.nz[j] = S(NP[o3 + j3 + 2]);
        }
      } else {
        for (int j = 0; j < nb; ++j) {
          const auto ku = static_cast<std::size_t>(idx[j]), k3 = 3 * ku;
          B.L0[j] = L0[ku], B.mt[j] = S(MT[ku]);
          if (own) B.rbar[j] = RB[ku], B.knbar[j] = KN[ku], B.ksbar[j] = KS[ku];
          B.fsx[j] = S(FS[k3]), B.fsy[j] = S(FS[k3 + 1]), B.fsz[j] = S(FS[k3 + 2]);
          B.mbx[j] = S(MB[k3]), B.mby[j] = S(MB[k3 + 1]), B.mbz[j] = S(MB[k3 + 2]);
          B.nx[j] = S(NP[k3]), B.ny[j] = S(NP[k3 + 1]), B.nz[j] = S(NP[k3 + 2]);
        }
      }
      parallel_bond_update_batch(B, nb, dt, beta, absn, mixed);
      // bond state back, the same way
      if (run) {
        const auto o = static_cast<std::size_t>(kb), o3 = 3 * o;
        ICEDEM_SIMD
        for (int j = 0; j < nb; ++j) {
          const auto ju = static_cast<std::size_t>(j), j3 = 3 * ju;
          FN[o + ju] = State(B.fn[j]), MT[o + ju] = State(B.mt[j]);
          FS[o3 + j3] = State(B.fsx[j]), FS[o3 + j3 + 1] = State(B.fsy[j]);
          FS[o3 + j3 + 2] = State(B.fsz[j]);
          MB[o3 + j3] = State(B.mbx[j]), MB[o3 + j3 + 1] = State(B.mby[j]);
          MB[o3 + j3 + 2] = State(B.mbz[j]);
          NP[o3 + j3] = State(B.nx[j]), NP[o3 + j3 + 1] = State(B.ny[j]);
          NP[o3 + j3 + 2] = State(B.nz[j]);
        }
      } else {
        for (int j = 0; j < nb; ++j) {
          const auto ku = static_cast<std::size_t>(idx[j]), k3 = 3 * ku;
          FN[ku] = State(B.fn[j]), MT[ku] = State(B.mt[j]);
          FS[k3] = State(B.fsx[j]), FS[k3 + 1] = State(B.fsy[j]), FS[k3 + 2] = State(B.fsz[j]);
          MB[k3] = State(B.mbx[j]), MB[k3 + 1] = State(B.mby[j]), MB[k3 + 2] = State(B.mbz[j]);
          NP[k3] = State(B.nx[j]), NP[k3 + 1] = State(B.ny[j]), NP[k3 + 2] = State(B.nz[j]);
        }
      }
      // loads onto the particles, and the criterion, bond by bond
      for (int j = 0; j < nb; ++j) {
        const auto ku = static_cast<std::size_t>(idx[j]);
        if (LB) {
          S* const o = LB + 9 * ku;
          o[0] = B.Fx[j], o[1] = B.Fy[j], o[2] = B.Fz[j];
          o[3] = B.tax[j], o[4] = B.tay[j], o[5] = B.taz[j];
          o[6] = B.tbx[j], o[7] = B.tby[j], o[8] = B.tbz[j];
        } else {
          const auto a = 3 * static_cast<std::size_t>(A[ku]),
                     b = 3 * static_cast<std::size_t>(Bp[ku]);
          F[a] -= B.Fx[j], F[a + 1] -= B.Fy[j], F[a + 2] -= B.Fz[j];
          F[b] += B.Fx[j], F[b + 1] += B.Fy[j], F[b + 2] += B.Fz[j];
          T[a] += B.tax[j], T[a + 1] += B.tay[j], T[a + 2] += B.taz[j];
          T[b] += B.tbx[j], T[b + 1] += B.tby[j], T[b + 2] += B.tbz[j];
        }
        if constexpr (can_break) {
          BondStress<S> s;
          s.sigma_normal = B.sig_n[j];
          s.sigma_bending = B.sig_b[j];
          s.tau_shear = B.tau_s[j];
          s.tau_twist = B.tau_t[j];
          s.compression = B.comp[j];
          const auto chk = scaled ? breakage.check(s, st.scale_n[static_cast<Eigen::Index>(ku)],
                                                   st.scale_s[static_cast<Eigen::Index>(ku)])
                                  : breakage.check(s);
          if (chk.broken()) {
            pend[ku] = static_cast<std::uint8_t>(chk.mode);
            ++broken;
          }
        }
      }
    }
    return broken;
  }

  /// The failing mode, its dominant term and ratio, and the strain energy of bond k now.
  [[nodiscard]] BondBreak on_break(const store_type& st, const ParticleStore<S>&, index_t k) const {
    const BondSection<S> sec = BondSection<S>::of(st.rbar_of(k));
    const auto s =
        bond_stress(sec, st.loads(k), static_cast<S>(p.moment_factor), p.tensile_uses_abs_normal);
    const bool scaled = st.scale_n.size() == st.size();
    const S sn = scaled ? st.scale_n[k] : S(1), ss = scaled ? st.scale_s[k] : S(1);
    auto chk = breakage.check(s, sn, ss);
    if constexpr (mixed) {
      // the update found the bond broken from its loads in S; rounded to State they may sit a
      // rounding below its strength: name the mode nearest to failing (strengths lowered to
      // just under the largest ratio), and keep that ratio
      if (!chk.broken() && chk.ratio > S(0)) {
        const S r = chk.ratio, f = r * S(1 - 1e-6);
        chk = breakage.check(s, sn * f, ss * f);
        chk.ratio = r;
      }
    }
    return {chk.mode, chk.term, static_cast<double>(chk.ratio), energy(st, k)};
  }
  /// Takes bond k's forces and torques of this step back off its two particles: the loads the
  /// update added (the same arms, from the positions it saw), so that a bond found broken is
  /// broken in the step it is found (its over-strength load does not act for one more step).
  /// Returns their power at the particles' velocities now [W] (for the energy ledger: see
  /// BondStage::commit_breaks).
  double withdraw(const store_type& st, ParticleStore<S>& ps, index_t k) const {
    const auto ku = static_cast<std::size_t>(k);
    const index_t a = st.a[ku], b = st.b[ku];
    const Vec3<S> d = ps.x.col(b) - ps.x.col(a);
    const S L = d.norm();
    const Vec3<S> n = d / L;
    const Vec3<S> ca = (ps.radius[a] + S(0.5) * (L - ps.radius[a] - ps.radius[b])) * n;
    const Vec3<S> cb = ca - d;
    const Vec3<S> fb = -S(st.fn[k]) * n + Vec3<S>(st.fs.col(k).template cast<S>());
    const Vec3<S> m = S(st.mt[k]) * n + Vec3<S>(st.mb.col(k).template cast<S>());
    ps.f.col(a) += fb;  // the update added -fb to a, +fb to b
    ps.f.col(b) -= fb;
    const Vec3<S> ta = -m - ca.cross(fb), tb = m + cb.cross(fb);
    ps.torque.col(a) -= ta;  // it added ta to a, tb to b
    ps.torque.col(b) -= tb;
    return static_cast<double>(-fb.dot(ps.v.col(a)) + fb.dot(ps.v.col(b)) +
                               ta.dot(ps.omega.col(a)) + tb.dot(ps.omega.col(b)));
  }
  void release(store_type& st, index_t k) const {
    st.fn[k] = 0;
    st.mt[k] = 0;
    st.fs.col(k).setZero();
    st.mb.col(k).setZero();
  }
  [[nodiscard]] double energy(const store_type& st, index_t k) const {
    const BondSection<S> sec = BondSection<S>::of(st.rbar_of(k));
    return static_cast<double>(bond_energy(sec, st.knbar_of(k), st.ksbar_of(k), st.loads(k)));
  }
  /// k_n A, k_s A, k_s J, k_n I of bond k.
  [[nodiscard]] LinkStiffness stiffness(const store_type& st, index_t k) const {
    const BondSection<S> sec = BondSection<S>::of(st.rbar_of(k));
    const double kn = static_cast<double>(st.knbar_of(k)), ks = static_cast<double>(st.ksbar_of(k));
    return {kn * static_cast<double>(sec.area), ks * static_cast<double>(sec.area),
            ks * static_cast<double>(sec.polar), kn * static_cast<double>(sec.inertia)};
  }
  [[nodiscard]] bool finite(const store_type& st, index_t k) const {
    return std::isfinite(st.fn[k]) && st.fs.col(k).allFinite() && st.mb.col(k).allFinite();
  }
};

/// The axial stiffness of an intact bond between two spheres of radius R, K_n = k_n A =
/// pi E_b lambda^2 R / 2 (from the bond modulus), and K_n / kappa: the contact stiffnesses that
/// keep a pair as stiff in compression after its bond broke as before (physics.md 3).
struct MatchedStiffness {
  double kn, ks;
};
inline MatchedStiffness bond_matched_contact(const ParallelBondParams& bp, double R) {
  const double kn = pi * bp.bond_modulus * R / 2 * bp.radius_multiplier * bp.radius_multiplier;
  return {kn, kn / bp.stiffness_ratio};
}

static_assert(BondModel<ParallelBond<double>, double>);
static_assert(BondModel<ParallelBond<float, TensionShear<float>>, float>);
static_assert(BondModel<ParallelBond<double, MohrCoulomb<double>, float>, double>);

}  // namespace icedem
