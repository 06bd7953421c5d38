// Simulation::add_particles and remove_particles (sim/simulation.hpp): particles that enter and
// leave between steps (the inflow and outflow boundaries of a drifting sheet).
#include <catch2/catch.hpp>
#include <cmath>

#include "../../common/scenes.hpp"

using namespace icedem;
using Catch::Matchers::Contains;

namespace {

using Sim = scenes::ImpactSim<double>;

/// The impact block (bonded, scattered strengths, frictional contacts, the plate at x = 0),
/// shaken sideways (v_y = shake sin k for sphere k), optionally with isolated spheres far from it
/// interleaved in its particle order: one after
/// every third block sphere, 0.3 m apart at x ~ 5 m (no contact, no bond, no structure near).
Sim block(bool with_strays, bool energy = false, double speed = 20, double shake = 0.02) {
  scenes::ImpactSpec sp;
  sp.speed = speed;
  pack::BoxSpec b;
  b.origin = {sp.gap, 0, 0};
  b.size = {sp.n * sp.d, sp.n * sp.d, sp.n * sp.d};
  b.diameter = sp.d;
  const auto pk = pack::box<double>(b);
  ParticleStore<double> ps;
  int stray = 0;
  for (std::size_t k = 0; k < pk.positions.size(); ++k) {
    const index_t i = ps.add(pk.positions[k], pk.radii[k], 920);
    ps.v.col(i) = Vec3<double>(-sp.speed, shake * std::sin(static_cast<double>(k)), 0);
    if (with_strays && k % 3 == 2) {
      const index_t j = ps.add(Vec3<double>(5 + 0.3 * stray, 0.1 * stray, 0), 0.025, 920);
      ps.v.col(j) = Vec3<double>(0.1, 0, 0);
      ++stray;
    }
  }
  ParallelBondParams bp;
  bp.scatter.kind = StrengthScatter::Kind::normal;
  bp.scatter.spread = sp.scatter_cov;
  bp.scatter.seed = 3;
  MohrCoulomb<double>::params mc{sp.strength, sp.strength, 0.3};
  LinearContact<double>::params cp{1e7, 4e6, 0.3, 0.5};
  SimulationOptions so;
  so.track_energy = energy;
  Sim sim(std::move(ps), LinearContact<double>(cp),
          ParallelBond<double, MohrCoulomb<double>>(bp, MohrCoulomb<double>(mc)), {}, {}, {}, {},
          so);
  sim.bond_touching();
  sim.add_structure(geom::Plane<double>{Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0)},
                    LinearContact<double>(cp), "plate");
  return sim;
}

bool is_stray(const Sim& s, index_t i) { return s.particles().x(0, i) > 2.0; }

/// Half the block's critical step (as the checkpoint tests step it).
const double dt = [] {
  auto s = block(false);
  return 0.5 * s.timestep_limit().dt_crit;
}();

}  // namespace

TEST_CASE("remove_particles: spheres that never touched the rest leave no trace (bitwise)",
          "[unit][simulation][open_boundaries]") {
  auto a = block(true), b = block(false);
  REQUIRE(a.particles().size() == b.particles().size() + 21);
  REQUIRE(a.bonds().size() == b.bonds().size());
  a.run(500, dt);  // into the plate: bonds break, spheres on the plate
  b.run(500, dt);
  REQUIRE(b.cracks().size() > 5);
  REQUIRE(b.structure(0).contacts > 0);
  CHECK(a.remove_particles([&](index_t i) { return is_stray(a, i); }) == 21);
  b.invalidate();  // the twin re-initialises at the same step, as a removal does
  b.initialize();
  CHECK(a.state_hash() == b.state_hash());
  a.run(2000, dt);
  b.run(2000, dt);
  CHECK(a.particles().size() == b.particles().size());
  CHECK(a.cracks().size() == b.cracks().size());
  CHECK(a.state_hash() == b.state_hash());
  // the ids of those that stayed are theirs
  CHECK(a.particles().id[0] == 0);
  CHECK(a.particles().id[2] == 2);
  CHECK(a.particles().id[3] == 4);  // the first stray (id 3) left
}

TEST_CASE("remove_particles: the ledger books what the removed spheres and bonds carry out",
          "[unit][simulation][open_boundaries][energy]") {
  auto sim = block(false, true, 0.0, 0.1);
  sim.run(150, dt);  // at rest but shaken: the sideways velocities strain the bonds
  REQUIRE(sim.active_contacts() == 0);
  REQUIRE(sim.cracks().size() == 0);
  const auto& p = sim.particles();
  const double xmid = 0.5 * (p.x.row(0).minCoeff() + p.x.row(0).maxCoeff());
  std::vector<char> drop(static_cast<std::size_t>(p.size()));
  double out = 0;
  for (index_t i = 0; i < p.size(); ++i) {
    drop[static_cast<std::size_t>(i)] = p.x(0, i) > xmid;
    if (drop[static_cast<std::size_t>(i)])
      out += 0.5 * p.mass[i] * p.v.col(i).squaredNorm() +
             0.5 * p.inertia(i) * p.omega.col(i).squaredNorm();
  }
  double bond_out = 0;
  index_t cut = 0;
  for (index_t k = 0; k < sim.bonds().size(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (drop[static_cast<std::size_t>(sim.bonds().a[ku])] ||
        drop[static_cast<std::size_t>(sim.bonds().b[ku])]) {
      bond_out += sim.bond_model().energy(sim.bonds(), k);
      ++cut;
    }
  }
  REQUIRE(bond_out > 1e-3 * out);  // the bonds hold a share worth checking
  const auto e0 = sim.energy();
  const index_t n0 = sim.particles().size(), m0 = sim.bonds().size();
  REQUIRE(sim.remove_particles([&](index_t i) { return drop[static_cast<std::size_t>(i)]; }) == 32);
  const auto e1 = sim.energy();
  CHECK(sim.particles().size() == n0 - 32);
  CHECK(sim.bonds().size() == m0 - cut);
  // carried_in is minus the kinetic and bond energy that left (no contact, no potential here),
  // to the rounding of the sums (1e-12 of the energies)
  CHECK(e1.carried_in == Approx(-(out + bond_out)).epsilon(1e-10));
  CHECK(std::abs(e1.total() - e0.total()) < 1e-10 * e0.stored());
  // the half that stayed vibrates on; its books keep closing as well as those of a twin that
  // removed nothing: velocity Verlet's energy error at dt = dt_crit / 2 swings by a few % of
  // this vibration's energy, the same with and without the removal
  auto twin = block(false, true, 0.0, 0.1);
  twin.run(150, dt);
  const double t0 = twin.energy().total();
  double swing = 0, err = 0;
  for (int k = 0; k < 10; ++k) {
    sim.run(150, dt);
    twin.run(150, dt);
    err = std::max(err, std::abs(sim.energy().total() - e0.total()));
    swing = std::max(swing, std::abs(twin.energy().total() - t0));
  }
  INFO("ledger error after the removal " << err << " J, the twin's " << swing << " J, of "
                                         << e0.stored() << " J");
  CHECK(err < 2 * swing);
}

TEST_CASE("add_particles: new spheres and their bonds join between steps",
          "[unit][simulation][open_boundaries]") {
  auto sim = block(false, true);
  sim.run(100, dt);  // in flight
  const auto& p = sim.particles();
  const index_t n0 = p.size(), m0 = sim.bonds().size();
  const icedem::id_t next = p.next_id();
  // four spheres behind the block's +x face, each touching one face sphere, moving with it,
  // 1.5 d apart (no contact among them: the ledger sees their kinetic energy alone)
  const double xmax = p.x.row(0).maxCoeff();
  ParticleStore<double> more;
  std::vector<std::pair<index_t, index_t>> pairs;
  double ke = 0;
  for (index_t i = 0; i < n0 && more.size() < 4; ++i) {
    if (p.x(0, i) < xmax - 0.5 * p.radius[i]) continue;  // the +x face (shaken: not flat)
    bool near = false;
    for (index_t j = 0; j < more.size(); ++j)
      near = near || (more.x.col(j) - p.x.col(i)).norm() < 2.0 * p.radius[i] + 0.75 * 0.05;
    if (near) continue;
    const index_t j =
        more.add(Vec3<double>(p.x.col(i)) + Vec3<double>(2 * p.radius[i], 0, 0), p.radius[i], 920);
    more.v.col(j) = p.v.col(i);
    more.omega.col(j) = p.omega.col(i);
    pairs.emplace_back(i, n0 + j);
    ke += 0.5 * more.mass[j] * more.v.col(j).squaredNorm() +
          0.5 * more.inertia(j) * more.omega.col(j).squaredNorm();
  }
  REQUIRE(more.size() == 4);
  const auto e0 = sim.energy();
  CHECK(sim.add_particles(more, pairs) == n0);
  CHECK(p.size() == n0 + 4);
  CHECK(sim.bonds().size() == m0 + 4);
  CHECK(p.id[static_cast<std::size_t>(n0)] == next);  // fresh ids
  CHECK(p.next_id() == next + 4);
  // the bonds start at their length: the spheres bring their kinetic energy only
  CHECK(sim.energy().carried_in == Approx(ke).epsilon(1e-10));
  CHECK(std::abs(sim.energy().total() - e0.total()) < 1e-10 * e0.stored());
  sim.run(100, dt);
  CHECK(sim.bonds().count_intact() == m0 + 4);

  SECTION("a refused bond adds nothing") {
    const auto h = sim.state_hash();
    const index_t n1 = p.size(), m1 = sim.bonds().size();
    ParticleStore<double> far;
    far.add(Vec3<double>(9, 9, 9), 0.025, 920);
    std::string msg;
    try {
      sim.add_particles(far, {{0, n1}});
    } catch (const InputError& e) {
      msg = e.what();
    }
    CHECK_THAT(msg, Contains("do not touch"));
    CHECK(p.size() == n1);
    CHECK(sim.bonds().size() == m1);
    CHECK(sim.state_hash() == h);
    CHECK_THROWS_WITH(sim.add_particles(far, {{0, n1 + 1}}), Contains("out of range"));
    ParticleStore<double> bad = far;
    bad.x(0, 0) = std::nan("");
    CHECK_THROWS_WITH(sim.add_particles(bad), Contains("position"));
    CHECK(p.size() == n1);
    sim.run(10, dt);  // and steps on
  }
}

TEST_CASE(
    "open boundaries: a sphere on a structure stays, and a checkpoint after changes "
    "restarts bitwise",
    "[unit][simulation][open_boundaries][checkpoint]") {
  auto sim = block(true);
  sim.run(480, dt);  // on the plate
  const auto& p = sim.particles();
  REQUIRE(sim.structure(0).contacts > 0);
  const auto h = sim.state_hash();
  CHECK_THROWS_WITH(sim.remove_particles([&](index_t i) { return p.x(0, i) < 0.03; }),
                    Contains("touches structure 'plate'"));
  CHECK(sim.state_hash() == h);  // refused: nothing changed
  // the strays leave, two spheres join, the block's far half leaves later
  sim.remove_particles([&](index_t i) { return is_stray(sim, i); });
  ParticleStore<double> more;
  more.add(Vec3<double>(1, 1, 1), 0.025, 920);
  more.add(Vec3<double>(1.05, 1, 1), 0.025, 920);
  sim.add_particles(more, {{p.size(), p.size() + 1}});
  sim.run(500, dt);
  sim.remove_particles([&](index_t i) { return p.x(0, i) > 0.15 && p.x(0, i) < 0.5; });
  sim.run(500, dt);
  const std::string bytes = sim.checkpoint_bytes();
  auto other = block(false);
  other.restore_checkpoint(bytes, "open.ickp");
  CHECK(other.state_hash() == sim.state_hash());
  sim.run(1000, dt);
  other.run(1000, dt);
  CHECK(other.particles().size() == sim.particles().size());
  CHECK(other.state_hash() == sim.state_hash());
}
