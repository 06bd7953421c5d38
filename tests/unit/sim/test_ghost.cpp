// Motion::ghost (a distributed run's copy of another rank's particle, mpi/bonded_run.hpp): its
// loads are computed, it is not integrated, and the energy ledger books none of its own terms
// and half of a bond or contact it shares with an owned particle.
#include <catch2/catch.hpp>
#include <icedem/simulation.hpp>

#include "../../common/scenes.hpp"

using namespace icedem;

namespace {
using Bond = ParallelBond<double, MohrCoulomb<double>>;
using Sim = Simulation<double, LinearContact<double>, Bond, CellList>;

/// Three spheres on the x axis: 0 and 1 bonded at their touching distance, 2 overlapping 1 by
/// 1 mm (a contact, no bond); 0 moves at -0.1 m/s, 1 and 2 at 0.2 and 0.3 m/s; ghost: which one is
/// a ghost (-1: none).
Sim trio(int ghost) {
  const double r = 0.05;
  ParticleStore<double> p;
  p.append(std::vector<Vec3<double>>{Vec3<double>(0, 0, 0), Vec3<double>(2 * r, 0, 0),
                                     Vec3<double>(4 * r - 1e-3, 0, 0)},
           std::vector<double>{r, r, r}, 920.0);
  p.v.col(0) << -0.1, 0, 0;
  p.v.col(1) << 0.2, 0, 0;
  p.v.col(2) << 0.3, 0, 0;
  if (ghost >= 0) p.set_ghost(ghost);
  SimulationOptions o;
  o.track_energy = true;
  o.check_timestep = false;
  Sim sim(std::move(p), scenes::elastic_linear(1e8), scenes::block_bond(1e12), {}, {}, {}, {}, o);
  sim.add_bonds({{0, 1}});
  sim.initialize();
  return sim;
}
}  // namespace

TEST_CASE("a ghost: loads computed, not integrated, none of its own energy booked, half shared",
          "[sim][mpi]") {
  const double dt = 1e-6;
  auto plain = trio(-1);
  auto g = trio(1);
  const Vec3<double> x1 = g.particles().x.col(1), v1 = g.particles().v.col(1);
  plain.step(dt);
  g.step(dt);
  const auto& p = g.particles();
  // not integrated: position and velocity as they were (its owner's state overwrites it)
  CHECK(p.x.col(1) == x1);
  CHECK(p.v.col(1) == v1);
  // loads computed: the bond and the contact pull and push it (Newton's third law with 0 and 2)
  CHECK(p.f.col(1).norm() > 0);
  CHECK((p.f.col(0) + p.f.col(1) + p.f.col(2)).norm() <= 1e-12 * p.f.col(1).norm());
  // its mass kept (a contact's effective mass reads it)
  CHECK(p.inv_mass[1] == Approx(1 / p.mass[1]).epsilon(1e-15));
  // the ledger: the ghost's kinetic energy is not booked; the bond and the contact it shares
  // count half (bond energy from the model on the same state; the contact's elastic energy
  // 1/2 kn delta^2 at the step's overlap)
  const auto e = g.energy();
  const double m = p.mass[0];
  CHECK(e.kinetic_translational ==
        Approx(0.5 * m * (p.v.col(0).squaredNorm() + p.v.col(2).squaredNorm())).epsilon(1e-14));
  const double be = g.bond_model().energy(g.bonds(), 0);
  REQUIRE(be > 0);
  CHECK(e.bond_elastic == Approx(0.5 * be).epsilon(1e-14));
  const double delta = 2 * 0.05 - (p.x.col(2) - p.x.col(1)).norm();
  REQUIRE(delta > 0);
  CHECK(e.contact_elastic == Approx(0.5 * 0.5 * 1e8 * delta * delta).epsilon(1e-9));
  // without a ghost the same terms count whole
  const auto ep = plain.energy();
  CHECK(ep.contact_elastic > 1.9 * e.contact_elastic);
  CHECK(ep.bond_elastic > 1.9 * e.bond_elastic);
}
