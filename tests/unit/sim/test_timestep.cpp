// Time-step guard: the bound, the refusal above it, the message naming the limiting mode.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <icedem/simulation.hpp>

using namespace icedem;

namespace {
using Bond = ParallelBond<double, NeverBreak<double>>;
using BondSim = Simulation<double, LinearContact<double>, Bond, CellList>;

BondSim chain(int n, double stiffness_ratio, double radius_multiplier = 1.0) {
  ParticleStore<double> ps;
  for (int i = 0; i < n; ++i) ps.add({0.1 * i, 0, 0}, 0.05, 920);
  ParallelBondParams bp;
  bp.bond_modulus = 1e9;
  bp.stiffness_ratio = stiffness_ratio;
  bp.radius_multiplier = radius_multiplier;
  // a soft contact law so that the bonds set the limit
  BondSim sim(std::move(ps), LinearContact<double>({1e3, 4e2, 0.3, 1.0}), Bond(bp, {}));
  sim.bond_touching();
  return sim;
}
}  // namespace

TEST_CASE("guard: axial mode of a long bonded chain is sqrt(m / K) (physics.md 4)",
          "[unit][timestep]") {
  // With negligible shear and bending (kappa huge, thin bond) the axial mode dominates; the
  // Gershgorin row bound for a uniform chain is exact: omega_max^2 = 4 K / m.
  auto sim = chain(20, 1e6, 0.1);
  sim.options().contact_coordination = 1;
  const auto lim = sim.timestep_limit();
  const double m = sim.particles().mass[0];
  const double K = pi * 1e9 * 0.05 / 2 * 0.01;  // k_n A with R = 0.1 r: pi E_b R / 2 * lambda^2
  INFO(lim.mode << " " << lim.dt_crit);
  CHECK(lim.mode == "bond axial");
  CHECK(lim.dt_crit == Approx(std::sqrt(m / K)).epsilon(1e-6));
}

namespace {
// omega_max^2 of M^-1/2 K M^-1/2 assembled from the link blocks, by a dense eigen-solve
double exact_omega2(const BondSim& sim) {
  const auto& p = sim.particles();
  const auto& b = sim.bonds();
  const int n = p.size();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (int k = 0; k < b.size(); ++k) {
    const int i = b.a[static_cast<std::size_t>(k)], j = b.b[static_cast<std::size_t>(k)];
    const BondSection<double> sec = BondSection<double>::of(b.rbar_of(k));
    LinkStiffness l{b.knbar_of(k) * sec.area, b.ksbar_of(k) * sec.area, b.ksbar_of(k) * sec.polar,
                    b.knbar_of(k) * sec.inertia};
    const Vec3<double> d = p.x.col(j) - p.x.col(i);
    const double L = d.norm();
    const Vec3<double> nn = d / L;
    const Mat12 Kl = link_stiffness(nn, 0.5 * L * nn, -0.5 * L * nn, l);
    const int idx[2] = {i, j};
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        K.block<6, 6>(6 * idx[r], 6 * idx[c]) += Kl.block<6, 6>(6 * r, 6 * c);
  }
  Eigen::VectorXd s(6 * n);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) s[6 * i + c] = 1 / std::sqrt(p.mass[i]);
    for (int c = 3; c < 6; ++c) s[6 * i + c] = 1 / std::sqrt(p.inertia(i));
  }
  const Eigen::MatrixXd A = s.asDiagonal() * K * s.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().maxCoeff();
}
}  // namespace

TEST_CASE("guard: physics.md 4 numbers and the bound against the exact highest chain mode",
          "[unit][timestep]") {
  auto sim = chain(30, 2.5);
  sim.options().contact_coordination = 1;
  const double m = sim.particles().mass[0];
  CHECK(m == Approx(0.48171).epsilon(1e-4));
  const double Kn = pi * 1e9 * 0.05 / 2;
  CHECK(std::sqrt(m / Kn) == Approx(7.83e-5).epsilon(1e-3));
  CHECK(std::sqrt(0.4 * m * 0.05 * 0.05 / (Kn * 0.05 * 0.05 / 4)) == Approx(9.9e-5).epsilon(1e-2));
  for (double kappa : {1.0, 2.5, 4.0}) {
    auto c = chain(30, kappa);
    c.options().contact_coordination = 1;
    c.options().check_timestep = true;
    const auto lim = c.timestep_limit();
    const double exact = 2.0 / std::sqrt(exact_omega2(c));
    INFO("kappa " << kappa << ": guard " << lim.dt_crit << " (" << lim.mode << "), exact "
                  << exact);
    // Gershgorin bounds the spectrum from above: the guard is never optimistic ...
    CHECK(lim.dt_crit <= exact * (1 + 1e-12));
    // ... and for a chain it is tight (measured 0-12 %; the bound counts coupling terms that
    // partly cancel in the true highest mode)
    CHECK(lim.dt_crit >= 0.85 * exact);
  }
}

TEST_CASE("guard refuses a step above the limit and names the mode", "[unit][timestep]") {
  auto sim = chain(10, 2.5);
  const auto lim = sim.timestep_limit();
  REQUIRE_NOTHROW(sim.step(0.9 * lim.dt_crit));
  try {
    sim.step(1.1 * lim.dt_crit);
    FAIL("no exception");
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    INFO(msg);
    CHECK_THAT(msg, Catch::Contains("exceeds the stable limit"));
    CHECK_THAT(msg, Catch::Contains("limiting mode: " + lim.mode));
    CHECK_THAT(msg, Catch::Contains("check_timestep = false"));
  }
  // safety factor
  sim.options().timestep_safety = 0.5;
  REQUIRE_THROWS_WITH(sim.step(0.6 * lim.dt_crit), Catch::Contains("x safety 0.5"));
  // explicit opt-out
  sim.options().check_timestep = false;
  REQUIRE_NOTHROW(sim.step(1.1 * lim.dt_crit));
}

TEST_CASE("guard: contact mode for an unbonded gas, structure mode for a stiff wall",
          "[unit][timestep]") {
  ParticleStore<double> ps;
  ps.add({0, 0, 0.05}, 0.05, 920);
  ps.add({0.3, 0, 0.05}, 0.05, 920);
  Simulation<double, LinearContact<double>, NoBonds, CellList> sim(
      std::move(ps), LinearContact<double>({1e6, 4e5, 0.3, 1.0}));
  auto lim = sim.timestep_limit();
  CHECK(lim.mode == "contact normal");
  // a head-on pair alone (coordination 1): omega^2 = 2 k / m* ... Gershgorin gives 2 k / m per
  // sphere = k / m*, so dt = 2 sqrt(m* / k) = 2 / pi of the contact duration
  sim.options().contact_coordination = 1;
  const double m = sim.particles().mass[0];
  lim = sim.timestep_limit();
  CHECK(lim.dt_crit <= 2 * std::sqrt(0.5 * m / 1e6) * 1.0000001);
  sim.add_structure(geom::Plane<double>{}, LinearContact<double>({1e9, 4e8, 0.3, 1.0}), "floor");
  lim = sim.timestep_limit();
  CHECK_THAT(lim.mode, Catch::Contains("structure contact (floor)"));
  REQUIRE_THROWS_WITH(sim.step(1e-3), Catch::Contains("structure contact (floor)"));
  REQUIRE_THROWS_AS(sim.step(-1e-6), InputError);
  REQUIRE_THROWS_AS(sim.step(std::numeric_limits<double>::quiet_NaN()), InputError);
}

TEST_CASE("guard: dashpots lower the limit by sqrt(1 + zeta^2) - zeta", "[unit][timestep]") {
  CHECK(critical_step(4.0, 0.0) == Approx(1.0));
  CHECK(critical_step(4.0, 0.5) == Approx(std::sqrt(1.25) - 0.5));
  CHECK(std::isinf(critical_step(0.0)));
}
