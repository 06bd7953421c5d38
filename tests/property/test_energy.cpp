// Energy accounting: an undamped elastic cluster conserves energy with an error that falls as
// dt^2 (velocity Verlet); with every kind of loss on, the ledger's books balance.
#include <catch2/catch.hpp>
#include <icedem/core/random.hpp>
#include <icedem/simulation.hpp>
#include <icedem/water.hpp>

using namespace icedem;

namespace {
ParticleStore<double> gas(int n1, double r, std::uint64_t seed, double speed) {
  ParticleStore<double> ps;
  Rng rng(seed);
  for (int k = 0; k < n1; ++k)
    for (int j = 0; j < n1; ++j)
      for (int i = 0; i < n1; ++i) {
        const auto q = ps.add({0.25 * (i + 1), 0.25 * (j + 1), 0.25 * (k + 1)},
                              r * (1 - 0.2 * rng.uniform()), 920);
        for (int c = 0; c < 3; ++c) ps.v(c, q) = speed * rng.uniform(-1, 1);
        for (int c = 0; c < 3; ++c) ps.omega(c, q) = 5 * rng.uniform(-1, 1);
      }
  return ps;
}
template <class Sim>
void add_walls(Sim& sim, double lo, double hi, const typename Sim::contact_type& law) {
  for (int a = 0; a < 3; ++a) {
    Vec3<double> n = Vec3<double>::Zero();
    n[a] = 1;
    sim.add_structure(geom::Plane<double>{Vec3<double>::Constant(lo), n}, law);
    sim.add_structure(geom::Plane<double>{Vec3<double>::Constant(hi), Vec3<double>(-n)}, law);
  }
}
// maximum relative energy error over a run of duration T with step dt
double max_energy_error(double dt, double T) {
  LinearContact<double>::params cp;
  cp.kn = 1e6;
  cp.ks = 0.5e6;
  // Coulomb friction keeps the tangential force continuous (mu fn -> 0 as a contact opens); the
  // slip it dissipates is booked by the ledger, so total() is the conserved quantity
  cp.friction = 0.3;
  cp.restitution = 1;
  using Sim = Simulation<double, LinearContact<double>, NoBonds, CellList>;
  Sim sim(gas(4, 0.11, 3, 2.0), LinearContact<double>(cp));
  add_walls(sim, 0.0, 1.25, LinearContact<double>(cp));
  sim.options().track_energy = true;
  sim.initialize();
  const double e0 = sim.energy().total();
  double err = 0;
  const auto n = static_cast<long>(std::llround(T / dt));
  for (long k = 0; k < n; ++k) {
    sim.step(dt);
    err = std::max(err, std::abs(sim.energy().total() - e0) / e0);
  }
  return err;
}
}  // namespace

TEST_CASE("undamped elastic cluster: energy error bounded and O(dt^2)", "[property][energy]") {
  // 64 spheres bouncing in a box of elastic walls for 0.3 s (hundreds of collisions)
  const double tc = pi * std::sqrt(0.5 * 920 * 4.0 / 3.0 * pi * std::pow(0.11, 3) / 1e6);
  const double e1 = max_energy_error(tc / 40, 0.3);
  const double e2 = max_energy_error(tc / 80, 0.3);
  INFO("max |dE|/E at t_c/40: " << e1 << ", at t_c/80: " << e2 << ", ratio " << e1 / e2);
  CHECK(e1 < 1e-2);
  // second order: halving dt divides the error by ~4 (3..5.5 allows for the chaotic
  // sequence of collisions shifting slightly between the two runs)
  CHECK(e1 / e2 > 3.0);
  CHECK(e1 / e2 < 5.5);
}

TEST_CASE("the energy ledger balances with damping, friction, gravity and a moving wall",
          "[property][energy]") {
  LinearContact<double>::params cp;
  cp.kn = 1e6;
  cp.ks = 0.5e6;
  cp.friction = 0.3;
  cp.restitution = 0.5;
  cp.tangential_damping = 0.2;
  using G = BodyForces<double, Gravity<double>>;
  using Sim = Simulation<double, LinearContact<double>, NoBonds, CellList, G, LocalDamping>;
  Sim sim(gas(4, 0.11, 5, 2.0), LinearContact<double>(cp), {}, {}, G(Gravity<double>{}),
          LocalDamping(0.05));
  add_walls(sim, 0.0, 1.25, LinearContact<double>(cp));
  // a driven piston: the ceiling moves down at 0.5 m/s
  sim.structure(5).velocity << 0, 0, -0.5;
  // and one velocity-driven sphere
  sim.particles().set_driven(0, Vec3<double>(0.3, 0, 0));
  sim.options().track_energy = true;
  sim.initialize();
  const auto e0 = sim.energy();
  const double tc = pi * std::sqrt(0.5 * 920 * 4.0 / 3.0 * pi * std::pow(0.11, 3) / 1e6);
  const double dt = tc / 50;
  for (int k = 0; k < 4000; ++k) sim.step(dt);
  const auto e = sim.energy();
  INFO("dissipated: damping " << e.dissipated_damping << ", dashpots " << e.dissipated_viscous
                              << ", friction " << e.dissipated_friction << "; work in "
                              << e.work_in() << "; stored " << e.stored() << " (start "
                              << e0.stored() << ")");
  REQUIRE(e.dissipated_damping > 0);
  REQUIRE(e.dissipated_viscous > 0);
  REQUIRE(e.dissipated_friction > 0);
  REQUIRE(std::abs(e.work_structures) > 0);
  REQUIRE(std::abs(e.work_driven) > 0);
  // 1 % of the energy turned over (dissipated + |work in|)
  const double turnover = e.dissipated() + std::abs(e.work_in());
  CHECK(std::abs(e.total() - e0.total()) < 0.01 * turnover);
}

TEST_CASE("the ledger balances for a bonded chain towed through water by a driven sphere",
          "[property][energy]") {
  // Ten bonded spheres float at their equilibrium height; the first is driven along x at
  // 0.5 m/s and tows the rest against the water's drag. The driver's work goes into kinetic and
  // elastic energy and into the water (drag, on the driven sphere as well as on the towed ones:
  // leaving the driven sphere's drag out of the books once overstated the work in by its share).
  using Bond = ParallelBond<double, NeverBreak<double>>;
  using Sim = Simulation<double, NoContact<double>, Bond, NoBroadphase, Water<double>>;
  const double r = 0.05, rho = 900;
  const double z = sphere_floating_height(r, rho, 1025.0);
  ParticleStore<double> ps;
  for (int i = 0; i < 10; ++i) ps.add({2 * r * i, 0, z}, r, rho);
  ps.set_driven(0, Vec3<double>(0.5, 0, 0));
  ParallelBondParams bp;
  bp.bond_modulus = 1e8;
  Sim sim(std::move(ps), {}, Bond(bp, NeverBreak<double>{}), {}, make_water<double>({}));
  sim.bond_touching();
  sim.options().track_energy = true;
  sim.initialize();
  const auto e0 = sim.energy();
  const double dt = 0.2 * sim.timestep_limit().dt_crit;
  const auto n = static_cast<long>(std::ceil(1.0 / dt));
  for (long k = 0; k < n; ++k) sim.step(dt);
  const auto e = sim.energy();
  INFO("work driven " << e.work_driven << " J, drag " << e.work_body << " J, kinetic "
                      << e.kinetic() << " J, bond " << e.bond_elastic << " J, potential change "
                      << e.potential - e0.potential << " J");
  REQUIRE(e.work_driven > 0);
  REQUIRE(e.work_body < 0);
  // the chain has nearly reached the tow speed: most of the driver's work went into the water
  REQUIRE(-e.work_body > 0.5 * e.work_driven);
  // trapezoidal boundary work and the integrator agree to O(dt^2): with dt = 0.2 dt_crit the
  // books close to far better than 1e-3 of the energy turned over (gross flows in and out;
  // the drag alone is about 3 % of it per driven sphere in a chain of ten)
  const double turnover = e.work_driven + std::abs(e.work_body);
  CHECK(std::abs(e.total() - e0.total()) < 1e-3 * turnover);
}
