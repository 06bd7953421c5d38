// Determinism: the same scene gives a bitwise identical state for 1 and 2 threads and on
// repeated runs (the colour-ordered scatter fixes each particle's summation order).
#include <catch2/catch.hpp>
#include <icedem/packing.hpp>
#include <icedem/simulation.hpp>

using namespace icedem;

namespace {
using G = BodyForces<double, Gravity<double>>;
using Sim = Simulation<double, LinearContact<double>, NoBonds, CellList, G, LocalDamping>;

std::uint64_t collapse_hash(int threads, int steps) {
  set_threads(threads);
  pack::BoxSpec b;
  b.size = {1.1, 1.1, 1.05};  // 22 x 22 x 21 = 10 164 spheres of d = 0.05
  b.diameter = 0.05;
  b.jitter = 0.1;
  b.radius_scatter = 0.2;
  b.seed = 42;
  const auto pk = pack::box<double>(b);
  ParticleStore<double> ps;
  ps.append(pk.positions, pk.radii, 920.0);
  LinearContact<double>::params cp;
  cp.kn = 2e5;
  cp.ks = 1e5;
  cp.friction = 0.4;
  cp.restitution = 0.3;
  Sim sim(std::move(ps), LinearContact<double>(cp), {}, {}, G(Gravity<double>{}),
          LocalDamping(0.1));
  sim.add_structure(geom::Plane<double>{{0, 0, -0.02}, {0, 0, 1}}, LinearContact<double>(cp),
                    "floor");
  sim.add_structure(geom::Cylinder<double>{{0.55, 0.55, 0.0}, {1, 0, 0}, 0.2, 0.3},
                    LinearContact<double>(cp), "log");
  sim.options().track_energy = true;
  sim.run(steps, 8e-5);                   // 0.8 of the guard's limit
  REQUIRE(sim.active_contacts() > 1000);  // the collapse has really happened
  return sim.state_hash();
}
}  // namespace

// [heavy]: 33 s under the sanitizers; the threaded paths run there in test_restarts.cpp (every
// program on 1 and 2 threads) and test_parallel.cpp
TEST_CASE("granular collapse of 10 000 spheres: same hash for 1 and 2 threads and on repeat",
          "[property][determinism][heavy]") {
  const int steps = 300;
  const auto h1 = collapse_hash(1, steps);
  const auto h2 = collapse_hash(2, steps);
  const auto h2b = collapse_hash(2, steps);
  set_threads(0 + max_threads());
  CHECK(h1 == h2);
  CHECK(h2 == h2b);
}
