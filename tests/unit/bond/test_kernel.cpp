// Parallel-bond oracles of physics.md 2 from the pure functions, to 1e-9 relative (the break
// criteria of bond/breakage.hpp: test_breakage.cpp).
#include <catch2/catch.hpp>
#include <icedem/bond.hpp>
#include <icedem/core/random.hpp>
#include <vector>

using namespace icedem;

namespace {
constexpr double R = 0.05, Eb = 1e9, kappa = 2.5;
const double knbar = Eb / (2 * R);  // k_n = E_b / (R_A + R_B)
const auto sec = BondSection<double>::of(R);
// Approx with 1e-9 relative; the table's printed digits are checked at their own precision
Approx rel(double v) { return Approx(v).epsilon(1e-9); }
}  // namespace

TEST_CASE("bond section and stiffness of the physics.md oracle", "[unit][bond]") {
  CHECK(sec.area == rel(pi * R * R));
  CHECK(sec.inertia == rel(pi * std::pow(R, 4) / 4));
  CHECK(sec.polar == rel(pi * std::pow(R, 4) / 2));
  // printed table (7 significant digits)
  CHECK(sec.area == Approx(7.853982e-3).epsilon(1e-6));
  CHECK(sec.inertia == Approx(4.908739e-6).epsilon(1e-6));
  CHECK(sec.polar == Approx(9.817477e-6).epsilon(1e-6));
  CHECK(knbar * sec.area == Approx(7.853982e7).epsilon(1e-6));
  CHECK(knbar * sec.area == rel(pi * Eb * R / 2));
}

// The vectorised batch kernel against the one-bond functions. Both are written to perform the
// same IEEE operations in the same order, so without fused multiply-add contraction (the
// default x86-64 target has no FMA) they agree bit for bit; a build that contracts (for example
// -march=native) may differ in the last bits of each operation, hence the 1e-12 relative bound
// there (a few dozen roundings of 1.1e-16 each, with margin). A batch of 61 bonds leaves a
// scalar remainder after the vector body, which must agree too.
TEST_CASE("bond batch kernel = parallel_bond_update + bond_stress, bond by bond", "[unit][bond]") {
  Rng rng(42);
  auto u = [&](double a, double b) { return a + (b - a) * rng.uniform(); };
  auto rv = [&](double s) { return Vec3<double>(u(-s, s), u(-s, s), u(-s, s)); };
  constexpr int n = 61;
  BondBatch<double, 64> B;
  std::vector<BondKinematics<double>> kin(n);
  std::vector<BondLoads<double>> prev(n);
  std::vector<Vec3<double>> np(n);
  std::vector<double> L0(n), rbar(n), kn(n), ks(n);
  for (int j = 0; j < n; ++j) {
    auto& k = kin[static_cast<std::size_t>(j)];
    k.xa = rv(1.0);
    k.xb = k.xa + Vec3<double>(0.1, 0, 0) + rv(0.01);
    k.va = rv(1), k.vb = rv(1), k.wa = rv(10), k.wb = rv(10);
    k.ra = u(0.04, 0.06), k.rb = u(0.04, 0.06);
    const Vec3<double> n0 = (k.xb - k.xa).normalized();
    // previous normal tilted by ~1e-3 rad; one bond flipped to exercise the 180-degree guard
    np[static_cast<std::size_t>(j)] = j == 7 ? Vec3<double>(-n0) : (n0 + rv(1e-3)).normalized();
    auto& p = prev[static_cast<std::size_t>(j)];
    p.fn = u(-1e3, 1e3), p.fs = rv(1e3), p.mt = u(-10, 10), p.mb = rv(10);
    p.fs -= p.fs.dot(n0) * n0, p.mb -= p.mb.dot(n0) * n0;
    L0[static_cast<std::size_t>(j)] = u(0.095, 0.105);
    rbar[static_cast<std::size_t>(j)] = std::min(k.ra, k.rb);
    kn[static_cast<std::size_t>(j)] = u(5e9, 2e10), ks[static_cast<std::size_t>(j)] = u(2e9, 8e9);
    const Vec3<double> d = k.xb - k.xa;
    B.dx[j] = d[0], B.dy[j] = d[1], B.dz[j] = d[2];
    B.vax[j] = k.va[0], B.vay[j] = k.va[1], B.vaz[j] = k.va[2];
    B.vbx[j] = k.vb[0], B.vby[j] = k.vb[1], B.vbz[j] = k.vb[2];
    B.wax[j] = k.wa[0], B.way[j] = k.wa[1], B.waz[j] = k.wa[2];
    B.wbx[j] = k.wb[0], B.wby[j] = k.wb[1], B.wbz[j] = k.wb[2];
    B.ra[j] = k.ra, B.rb[j] = k.rb, B.L0[j] = L0[static_cast<std::size_t>(j)];
    B.rbar[j] = rbar[static_cast<std::size_t>(j)];
    B.knbar[j] = kn[static_cast<std::size_t>(j)], B.ksbar[j] = ks[static_cast<std::size_t>(j)];
    B.fsx[j] = p.fs[0], B.fsy[j] = p.fs[1], B.fsz[j] = p.fs[2];
    B.mbx[j] = p.mb[0], B.mby[j] = p.mb[1], B.mbz[j] = p.mb[2], B.mt[j] = p.mt;
    const auto& q = np[static_cast<std::size_t>(j)];
    B.nx[j] = q[0], B.ny[j] = q[1], B.nz[j] = q[2];
  }
  const double dt = 1e-5, beta = 0.8;
  for (const bool absn : {false, true}) {
    BondBatch<double, 64> W = B;
    parallel_bond_update_batch(W, n, dt, beta, absn);
    for (int j = 0; j < n; ++j) {
      const auto s = static_cast<std::size_t>(j);
      const auto sc = BondSection<double>::of(rbar[s]);
      const auto r =
          parallel_bond_update<double>(kin[s], prev[s], np[s], L0[s], kn[s] * sc.area,
                                       ks[s] * sc.area, ks[s] * sc.polar, kn[s] * sc.inertia, dt);
      const auto st = bond_stress(sc, r.loads, beta, absn);
#if defined(__FMA__)
      constexpr double tol = 1e-12;
#else
      constexpr double tol = 0;  // bitwise
#endif
      const auto same = [&](double a, double b) {
        return a == b || std::abs(a - b) <= tol * std::max(std::abs(a), std::abs(b));
      };
      INFO("bond " << j << (absn ? " (|F_n|)" : ""));
      CHECK(same(W.fn[j], r.loads.fn));
      CHECK(same(W.mt[j], r.loads.mt));
      const double* fs[3] = {W.fsx, W.fsy, W.fsz};
      const double* mb[3] = {W.mbx, W.mby, W.mbz};
      const double* nn[3] = {W.nx, W.ny, W.nz};
      const double* F[3] = {W.Fx, W.Fy, W.Fz};
      const double* ta[3] = {W.tax, W.tay, W.taz};
      const double* tb[3] = {W.tbx, W.tby, W.tbz};
      for (int c = 0; c < 3; ++c) {
        CHECK(same(fs[c][j], r.loads.fs[c]));
        CHECK(same(mb[c][j], r.loads.mb[c]));
        CHECK(same(nn[c][j], r.n[c]));
        CHECK(same(F[c][j], r.force_b[c]));
        CHECK(same(ta[c][j], r.torque_a[c]));
        CHECK(same(tb[c][j], r.torque_b[c]));
      }
      CHECK(same(W.sig_n[j], st.sigma_normal));
      CHECK(same(W.sig_b[j], st.sigma_bending));
      CHECK(same(W.tau_s[j], st.tau_shear));
      CHECK(same(W.tau_t[j], st.tau_twist));
      CHECK(same(W.comp[j], st.compression));
    }
  }
}
