// A bond breaks in the step its failure is found (issue 15: the over-strength load used to act
// for one more step). Two spheres, one fixed, the other pulled away by its initial velocity with
// no other load: in the step the bond fails, the bond's force and torque come off the particles
// before the last kick, so the free sphere leaves with the velocity of its half kick and no load.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/bond/parallel_bond.hpp>
#include <icedem/broadphase/cell_list.hpp>
#include <icedem/contact/linear.hpp>
#include <icedem/sim/simulation.hpp>

using namespace icedem;

namespace {
using Sim = Simulation<double, LinearContact<double>, ParallelBond<double, MohrCoulomb<double>>,
                       CellList, NoBodyForce<double>, NoDamping, VelocityVerlet>;
}

TEST_CASE("a bond that fails is broken in the step it fails: its load does not act",
          "[unit][sim][breakage]") {
  for (const bool spin : {false, true}) {
    ParticleStore<double> ps;
    ps.add({0, 0, 0}, 0.05, 920);
    ps.add({0.1, 0, 0}, 0.05, 920);
    ps.set_fixed(0);
    ps.v.col(1) = Vec3<double>(0.5, spin ? 0.2 : 0.0, 0);  // pulled off (and sheared)
    if (spin) ps.omega.col(1) = Vec3<double>(0, 0, 3.0);
    ParallelBondParams bp;
    bp.bond_modulus = 1e8;
    MohrCoulomb<double>::params mc;
    mc.tensile_strength = 1e5;
    mc.shear_strength = 1e5;
    Sim sim(std::move(ps), LinearContact<double>(),
            ParallelBond<double, MohrCoulomb<double>>(bp, MohrCoulomb<double>(mc)), CellList{},
            NoBodyForce<double>{}, NoDamping{}, VelocityVerlet{});
    sim.bond_touching();
    REQUIRE(sim.bonds().size() == 1);
    const double dt = 0.2 * sim.timestep_limit().dt_crit;
    double peak = 0;
    int n = 0;
    while (sim.cracks().size() == 0 && n < 100000) {
      const Vec3<double> v_before = sim.particles().v.col(1), f_before = sim.particles().f.col(1);
      sim.step(dt);
      ++n;
      const auto& p = sim.particles();
      if (sim.cracks().size() == 0) {
        peak = std::max(peak, p.f.col(1).norm());
        continue;
      }
      // the step it broke: no load left on the sphere (the bond's own numbers subtracted:
      // round-off of the force, 1e-12 of the peak; torques carry the 0.05 m arm)
      INFO((spin ? "sheared and spinning" : "pulled")
           << ": broke in step " << n << ", peak " << peak << " N");
      CHECK(p.f.col(1).norm() < 1e-12 * peak);
      CHECK(p.torque.col(1).norm() < 1e-12 * peak * 0.05);
      // so the last half kick added nothing: v is v_before plus the half kick of the previous
      // step's load alone (two roundings of O(1) numbers: 1e-15 absolute)
      const Vec3<double> want = v_before + (0.5 * dt * p.inv_mass[1]) * f_before;
      CHECK((Vec3<double>(p.v.col(1)) - want).norm() < 1e-14);
    }
    REQUIRE(sim.cracks().size() == 1);
    REQUIRE(peak > 0);
    // after the break nothing acts: the velocity stays what it was
    const Vec3<double> v = sim.particles().v.col(1);
    for (int k = 0; k < 10; ++k) sim.step(dt);
    CHECK((Vec3<double>(sim.particles().v.col(1)) - v).norm() == 0);
  }
}
