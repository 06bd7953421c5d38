// What a distributed run builds on (mpi/bonded_run.hpp), serially: a Simulation re-assembled
// from another's particles and bonds with initialize_with_loads() continues bit for bit as the
// original does, and the before-loads hook sees the drifted positions once per step.
#include <catch2/catch.hpp>
#include <icedem/packing.hpp>
#include <icedem/simulation.hpp>

#include "../../common/scenes.hpp"

using namespace icedem;

namespace {
using Bond = ParallelBond<double, MohrCoulomb<double>>;
using Sim = Simulation<double, NoContact<double>, Bond, NoBroadphase>;

Sim block() {
  Sim sim(scenes::moving_block({0.6, 0.6, 0.3}, 8), {},
          scenes::block_bond(6e4));  // weak: some bonds break in the run
  sim.bond_touching();
  return sim;
}
}  // namespace

TEST_CASE("initialize_with_loads: a re-assembled simulation continues bit for bit", "[unit][sim]") {
  auto a = block();
  a.run(150, 1e-5);
  // b: a new Simulation of a's particles (their loads included) and a's bonds
  Sim b(a.particles(), {}, a.bond_model());
  b.bonds() = a.bonds();
  b.invalidate();
  b.initialize_with_loads();
  // c: the same with initialize(), which recomputes the loads with a bond update at dt = 0:
  // that need not reproduce the last step's loads to the bit, and here it does not, which is
  // why a distributed run re-assembles with initialize_with_loads
  Sim c(a.particles(), {}, a.bond_model());
  c.bonds() = a.bonds();
  c.invalidate();
  c.initialize();
  a.run(150, 1e-5);
  b.run(150, 1e-5);
  c.run(150, 1e-5);
  CHECK(a.bonds().count_intact() < a.bonds().size());  // breaks happened in the compared part
  CHECK(a.state_hash() == b.state_hash());
  CHECK(a.state_hash() != c.state_hash());
}

TEST_CASE("set_before_loads: called once per step, after the drift, before the loads",
          "[unit][sim]") {
  ParticleStore<double> p;
  p.add({0, 0, 0}, 0.05, 920);
  p.v(0, 0) = 2.0;
  Simulation<double, NoContact<double>, NoBonds, NoBroadphase> sim(std::move(p));
  int calls = 0;
  double seen = 0;
  sim.set_before_loads([&](ParticleStore<double>& q) {
    ++calls;
    seen = q.x(0, 0);
  });
  sim.run(10, 1e-3);
  CHECK(calls == 10);
  CHECK(seen == sim.particles().x(0, 0));  // no loads: the drift is the whole motion
  CHECK(seen == Approx(0.02).epsilon(1e-12));
  Simulation<double, NoContact<double>, NoBonds, NoBroadphase, NoBodyForce<double>, NoDamping,
             Leapfrog>
      lf(ParticleStore<double>{});
  CHECK_THROWS_WITH(lf.set_before_loads([](ParticleStore<double>&) {}),
                    Catch::Contains("velocity Verlet") && Catch::Contains("leapfrog"));
}
