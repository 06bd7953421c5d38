// Bonded pairs switch contact off; a broken pair becomes an ordinary contact; the energy
// ledger books the strain energy a bond held when it broke; viscous damping decays at its rate.
#include <catch2/catch.hpp>
#include <icedem/simulation.hpp>

using namespace icedem;

namespace {
constexpr double R = 0.05, rho = 920;
const double KN = pi * 1e9 * R / 2;
using Sim =
    Simulation<double, LinearContact<double>, ParallelBond<double, TensionShear<double>>, CellList>;
Sim pair_sim(bool keep_compression = false) {
  ParticleStore<double> ps;
  ps.add({0, 0, 0}, R, rho);
  ps.add({2 * R, 0, 0}, R, rho);
  ParallelBondParams bp;
  bp.keep_compression_contact = keep_compression;
  Sim sim(std::move(ps), LinearContact<double>({KN, KN / 2.5, 0.3, 1.0}),
          ParallelBond<double, TensionShear<double>>(bp, TensionShear<double>({0.6e6, 0.6e6})));
  sim.bond_touching();
  return sim;
}
}  // namespace

TEST_CASE("a bonded pair has no contact force, once broken, the pair is an ordinary contact",
          "[regression][bond][contact]") {
  auto sim = pair_sim();
  sim.particles().set_fixed(0);
  // compress the bond: only the bond acts (contact off), force = K_n * overlap
  sim.particles().set_driven(1, {-0.01, 0, 0});
  sim.run(100, 1e-6);
  const double overlap = 100 * 1e-6 * 0.01;
  CHECK(sim.active_contacts() == 0);
  CHECK(-sim.bonds().fn[0] == Approx(KN * overlap).epsilon(1e-9));
  // with a parallel compression-only contact the force doubles (contact kn = K_n)
  auto both = pair_sim(true);
  both.particles().set_fixed(0);
  both.particles().set_driven(1, {-0.01, 0, 0});
  both.run(100, 1e-6);
  CHECK(both.active_contacts() == 1);
  CHECK(both.particles().f(0, 1) == Approx(2 * KN * overlap).epsilon(1e-6));
  // pull apart to failure, then push back together: the contact law takes over
  sim.particles().set_driven(1, {0.05, 0, 0});
  while (sim.cracks().size() == 0 && sim.time() < 1) sim.step(1e-6);
  REQUIRE(sim.cracks().size() == 1);
  CHECK(sim.bonds().count_intact() == 0);
  sim.particles().set_driven(1, {-0.05, 0, 0});
  double fmax = 0;
  for (int s = 0; s < 4000; ++s) {
    sim.step(1e-6);
    fmax = std::max(fmax, sim.particles().f(0, 1));  // repulsion pushes sphere 1 along +x
  }
  CHECK(sim.active_contacts() == 1);
  const double gap = 2 * R - (sim.particles().x.col(1) - sim.particles().x.col(0)).norm();
  CHECK(fmax > 0);
  CHECK(sim.particles().f(0, 1) == Approx(KN * gap).epsilon(1e-6));
}

TEST_CASE("energy ledger across a break: driven work = strain energy released + kinetic",
          "[regression][bond][energy]") {
  auto sim = pair_sim();
  sim.particles().set_fixed(0);
  sim.particles().set_driven(1, {0.01, 0, 0});
  sim.options().track_energy = true;
  sim.initialize();
  while (sim.cracks().size() == 0 && sim.time() < 1) sim.step(1e-6);
  sim.run(10, 1e-6);
  const auto e = sim.energy();
  const double held = 0.5 * std::pow(0.6e6 * pi * R * R, 2) / KN;  // F^2 / (2 K) at the break
  INFO("work in " << e.work_in() << ", released " << e.released_by_breaks << ", held at break "
                  << held);
  CHECK(e.released_by_breaks == Approx(held).epsilon(1e-3));  // within one load increment
  CHECK(e.work_in() == Approx(e.released_by_breaks).epsilon(1e-3));
  CHECK(std::abs(e.total()) < 1e-3 * e.work_in());
  // the crack log keeps the bond's own energy F^2 / (2 K); the ledger adds the half step of
  // work the withdrawn load no longer does (velocity Verlet's trapezoid share: -F v dt / 2 for
  // the pull F on the driven sphere moving at v), so that it closes (BondStage::commit_breaks)
  const double crack = sim.cracks().events()[0].energy;
  const double F = std::sqrt(2 * KN * crack);
  CHECK(crack + 0.5 * 1e-6 * (-F * 0.01) == Approx(e.released_by_breaks).epsilon(1e-9));
}

TEST_CASE("energy ledger across a break in compression: the contact the pair forms keeps its share",
          "[regression][bond][energy]") {
  // Sphere 1 is driven into sphere 0 and across it: the bond is compressed and sheared until it
  // breaks in shear with the spheres still overlapping, and the pair's contact acts at once
  // with 1/2 K_n delta^2 stored. That energy never left the books (the bond held it a step
  // earlier), so the break releases the bond's energy less it; booking the whole bond energy
  // as released created it a second time (here ~9 % of the work in).
  auto sim = pair_sim();
  sim.particles().set_fixed(0);
  sim.particles().set_driven(1, {-0.002, 0.01, 0});
  sim.options().track_energy = true;
  sim.initialize();
  while (sim.cracks().size() == 0 && sim.time() < 1) sim.step(1e-6);
  REQUIRE(sim.cracks().size() == 1);
  const auto& c = sim.cracks().events()[0];
  REQUIRE(c.mode == BreakMode::shear);
  const double delta = 2 * R - (sim.particles().x.col(1) - sim.particles().x.col(0)).norm();
  REQUIRE(delta > 0);
  const double born = 0.5 * KN * delta * delta;  // the contact's normal spring at the break
  REQUIRE(born > 0.05 * c.energy);               // a share the books would notice
  const auto e1 = sim.energy();
  // the crack log keeps the bond's own energy; the ledger books it less the contact's, and the
  // half step of the withdrawn load (as above: its power at the driven sphere's speed, O(dt))
  INFO("crack energy " << c.energy << " J, contact born with " << born << " J, released "
                       << e1.released_by_breaks << " J");
  CHECK(e1.released_by_breaks == Approx(c.energy - born).epsilon(2e-3));
  sim.run(200, 1e-6);  // the contact acts, with friction: the sphere slides on across
  CHECK(sim.active_contacts() == 1);
  const auto e = sim.energy();
  INFO("work in " << e.work_in() << " J, total " << e.total() << " J");
  // the trapezoidal boundary work and the integrator agree to O(dt^2) per step: 1e-3 of the
  // work in is ~50 x the drift of the closed unbroken pair and ~1/90 of the error the double
  // count made
  CHECK(std::abs(e.total()) < 1e-3 * e.work_in());
}

TEST_CASE(
    "viscous damping decays a free sphere's speed as exp(-c t), local damping removes a fraction",
    "[regression][damping]") {
  ParticleStore<double> ps;
  ps.add({0, 0, 0}, R, rho);
  ps.v(0, 0) = 1.0;
  Simulation<double, NoContact<double>, NoBonds, NoBroadphase, NoBodyForce<double>, ViscousDamping>
      sim(ps, {}, {}, {}, {}, ViscousDamping(2.0));
  sim.options().track_energy = true;
  sim.run(100000, 1e-5);  // 1 s
  // exponential integrator: the decay is exact for a free sphere (round-off only)
  CHECK(sim.particles().v(0, 0) == Approx(std::exp(-2.0)).epsilon(1e-9));
  const auto e = sim.energy();
  CHECK(e.kinetic() + e.dissipated_damping == Approx(0.5 * sim.particles().mass[0]).epsilon(1e-6));
  Vec3<double> f(1.0, -2.0, 0.5);
  LocalDamping(0.7).apply(f, Vec3<double>(1, 1, -1), 1.0);
  CHECK(f.isApprox(Vec3<double>(0.3, -3.4, 0.85)));
  REQUIRE_THROWS_AS(LocalDamping(1.5), InputError);
  REQUIRE_THROWS_AS(ViscousDamping(-1), InputError);
}

TEST_CASE("bad bonds are refused with the pair named", "[regression][bond][input]") {
  ParticleStore<double> ps;
  ps.add({0, 0, 0}, R, rho);
  ps.add({2 * R, 0, 0}, R, rho);
  ps.add({1.0, 0, 0}, R, rho);  // far away
  Sim sim(std::move(ps), LinearContact<double>({KN, KN / 2.5, 0.3, 1.0}),
          ParallelBond<double, TensionShear<double>>({}, TensionShear<double>({0.6e6, 0.6e6})));
  REQUIRE(sim.add_bond(1, 0) == 0);  // stored lower index first
  CHECK(sim.bonds().a[0] == 0);
  REQUIRE_THROWS_WITH(sim.add_bond(0, 1), Catch::Contains("duplicate bond"));
  REQUIRE_THROWS_WITH(sim.add_bond(1, 1), Catch::Contains("self bond"));
  REQUIRE_THROWS_WITH(sim.add_bond(0, 7), Catch::Contains("out of range"));
  REQUIRE_THROWS_WITH(sim.add_bond(1, 2), Catch::Contains("do not touch"));
  CHECK(sim.bonds().size() == 1);  // the refused bonds left nothing behind
  REQUIRE_THROWS_WITH(sim.add_bonds({{0, 1}, {1, 2}}), Catch::Contains("duplicate bond"));
  CHECK(sim.bonds().size() == 1);
}
