// The time-step picker (sim/timestep_pick.hpp): requested 0 gives the fraction of the guard's
// critical step, a requested step at or below the limit is taken as it is, one above it is
// refused with an InputError naming both numbers and the limiting mode; a scene with nothing to
// limit the step is refused; bad inputs name their field; TimestepChoice::fraction is dt /
// dt_crit. A fake scene fixes the limit exactly; a real bonded pair and an empty scene check the
// picker against Simulation::timestep_limit.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/bond/parallel_bond.hpp>
#include <icedem/sim/simulation.hpp>
#include <icedem/sim/timestep_pick.hpp>
#include <limits>

using namespace icedem;

namespace {

/// A scene whose guard reports a fixed limit.
struct FakeSim {
  TimestepLimit lim;
  int calls = 0;
  TimestepLimit timestep_limit() {
    ++calls;
    return lim;
  }
};

FakeSim fake(double dt_crit, const char* mode) {
  FakeSim s;
  s.lim.dt_crit = dt_crit;
  s.lim.mode = mode;
  s.lim.particle = 7;
  return s;
}

}  // namespace

TEST_CASE("pick_timestep: requested 0 takes the fraction of the critical step",
          "[unit][sim][timestep]") {
  auto s = fake(1e-4, "bond axial");
  const auto c = pick_timestep(s, 0, 0.25);
  CHECK(s.calls == 1);
  CHECK(c.dt == 0.25 * 1e-4);  // one product: the same rounding
  CHECK(c.limit.dt_crit == 1e-4);
  CHECK(c.limit.mode == "bond axial");
  CHECK(c.limit.particle == 7);
  CHECK(c.fraction() == Approx(0.25).epsilon(1e-15));
  CHECK(pick_timestep(s, 0, 1.0).dt == 1e-4);  // fraction 1 is allowed
}

TEST_CASE("pick_timestep: a requested step at or below the limit is taken as it is",
          "[unit][sim][timestep]") {
  auto s = fake(2e-5, "contact");
  const auto c = pick_timestep(s, 5e-6, 0.1);  // the fraction is not used
  CHECK(c.dt == 5e-6);
  CHECK(c.fraction() == Approx(0.25).epsilon(1e-15));
  CHECK(pick_timestep(s, 2e-5, 0.1).dt == 2e-5);  // exactly at the limit
}

TEST_CASE("pick_timestep: above the limit, an InputError naming both steps and the mode",
          "[unit][sim][timestep]") {
  auto s = fake(0.001, "bond bending");
  CHECK_THROWS_AS(pick_timestep(s, 0.002, 0.1), InputError);
  CHECK_THROWS_WITH(pick_timestep(s, 0.002, 0.1),
                    Catch::Contains("time step = 0.002 s") && Catch::Contains("0.001 s") &&
                        Catch::Contains("limiting mode: bond bending"));
  // just above (one ulp): refused too
  CHECK_THROWS_AS(pick_timestep(s, std::nextafter(0.001, 1.0), 0.1), InputError);
}

TEST_CASE("pick_timestep: no stiffness, and bad inputs, are refused", "[unit][sim][timestep]") {
  auto none = fake(std::numeric_limits<double>::infinity(), "none");
  CHECK_THROWS_WITH(pick_timestep(none, 0, 0.2), Catch::Contains("no stiffness"));
  CHECK_THROWS_WITH(pick_timestep(none, 1e-5, 0.2), Catch::Contains("no stiffness"));
  auto s = fake(1e-4, "bond axial");
  CHECK_THROWS_WITH(pick_timestep(s, -1e-6, 0.2), Catch::Contains("time step"));
  CHECK_THROWS_AS(pick_timestep(s, std::nan(""), 0.2), InputError);
  CHECK_THROWS_WITH(pick_timestep(s, 0, 0.0), Catch::Contains("time step fraction"));
  CHECK_THROWS_WITH(pick_timestep(s, 0, 1.5), Catch::Contains("time step fraction"));
  CHECK_THROWS_AS(pick_timestep(s, 0, std::nan("")), InputError);
  CHECK(s.calls == 0);  // the inputs are checked before the guard runs
}

TEST_CASE("pick_timestep on real scenes: a bonded pair and an empty scene",
          "[unit][sim][timestep]") {
  using Bond = ParallelBond<double, MohrCoulomb<double>>;
  ParticleStore<double> ps;
  ps.add({0, 0, 0}, 0.05, 920);
  ps.add({0.1, 0, 0}, 0.05, 920);
  Simulation<double, NoContact<double>, Bond, NoBroadphase> sim(std::move(ps));
  REQUIRE(sim.bond_touching() == 1);
  const auto lim = sim.timestep_limit();
  REQUIRE(std::isfinite(lim.dt_crit));
  const auto c = pick_timestep(sim, 0, 0.2);
  CHECK(c.dt == 0.2 * lim.dt_crit);
  CHECK(c.limit.mode == lim.mode);
  CHECK_THROWS_WITH(pick_timestep(sim, 2 * lim.dt_crit, 0.2), Catch::Contains(lim.mode));
  // spheres with no bonds, no contact law and no structure: nothing limits the step
  ParticleStore<double> qs;
  qs.add({0, 0, 0}, 0.05, 920);
  Simulation<double, NoContact<double>, NoBonds, NoBroadphase> empty(std::move(qs));
  CHECK_THROWS_AS(pick_timestep(empty, 0, 0.2), InputError);
}
