// Contact benchmarks: the LinearContact kernel alone, and a dense granular Simulation step.
//
// BM_LinearContactKernel: LinearContact::operator() over arrays of pre-built overlapping pairs
// (overlap, approach speed, normal, tangential velocity, effective mass, tangential history),
// writing the history back and the forces to an output array. Half of the pairs (chosen at
// random) slide at 0.1 m/s and soon slip, the other half stick (v_t = 0), so the slip branch is
// unpredictable as in a real packing. Arguments: {pairs, restitution x 100} (100: no dashpot,
// the plate's law; 50: a dashpot). Counter: per_contact.
//
// BM_GranularStep: a dense, confined granular block without bonds (Simulation<double,
// LinearContact, NoBonds, CellList>): a simple cubic lattice at spacing d = 0.1 m of spheres of
// radius 0.51 d (every lattice neighbour overlaps by ~2 mm), centres jittered by 0.005 d, the
// outer shell fixed; kn 1e8, ks 2.5e7, friction 0.5, restitution 0.5; dt = 1e-5 s. One iteration
// = one step. Arguments: {particles, threads, rebuild every step (skin 0), by_pair}: by_pair = 1
// sums each particle's contacts by pair (SimulationOptions::contact_sum_order = by_pair, the
// order of a distributed run) instead of the colour scatter. Counters: per_particle_step and
// per_contact (time over all active contacts of the timed steps).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <icedem/simulation.hpp>
#include <vector>

namespace {

using icedem::index_t;
using icedem::Vec3;

// Smallest repetition (with --benchmark_repetitions): the least disturbed run on a shared machine.
double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

benchmark::Counter per_item(double count) {
  return benchmark::Counter(
      count, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

icedem::LinearContact<double> law(double restitution) {
  icedem::LinearContact<double>::params cp;
  cp.kn = 1e8;
  cp.ks = 2.5e7;
  cp.friction = 0.5;
  cp.restitution = restitution;
  return icedem::LinearContact<double>(cp);
}

void BM_LinearContactKernel(benchmark::State& state) {
  const auto m = static_cast<Eigen::Index>(state.range(0));
  const auto contact = law(static_cast<double>(state.range(1)) / 100.0);
  icedem::Rng rng(17);
  icedem::ArrayX<double> delta(m), ddot(m), meff(m), fn_out(m);
  icedem::Mat3X<double> n(3, m), vt(3, m), xi(3, m), ft_out(3, m);
  for (Eigen::Index k = 0; k < m; ++k) {
    delta[k] = rng.uniform(1e-6, 2e-3);
    ddot[k] = rng.uniform(-0.1, 0.1);
    meff[k] = 0.24;
    Vec3<double> u(rng.normal(), rng.normal(), rng.normal());
    u.normalize();
    n.col(k) = u;
    Vec3<double> t(rng.normal(), rng.normal(), rng.normal());
    t -= t.dot(u) * u;
    t.normalize();
    const bool slides = rng.uniform() < 0.5;
    vt.col(k) = slides ? Vec3<double>(0.1 * t) : Vec3<double>::Zero();
    xi.col(k) = 1e-6 * t;  // a small stretched spring, below the Coulomb limit
  }
  const double dt = 1e-5, reff = 0.025;
  for (auto _ : state) {
    for (Eigen::Index k = 0; k < m; ++k) {
      Vec3<double> h = xi.col(k);
      const auto cf = contact(delta[k], ddot[k], n.col(k), vt.col(k), meff[k], reff, dt, h);
      xi.col(k) = h;
      fn_out[k] = cf.fn;
      ft_out.col(k) = cf.ft;
    }
    benchmark::DoNotOptimize(fn_out.data());
    benchmark::DoNotOptimize(ft_out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(m));
  state.counters["per_contact"] = per_item(static_cast<double>(m));
}
BENCHMARK(BM_LinearContactKernel)
    ->ArgNames({"pairs", "e100"})
    ->Args({4096, 100})
    ->Args({4096, 50})
    ->Args({1 << 17, 100})
    ->Args({1 << 17, 50})
    ->UseRealTime()
    ->ComputeStatistics("min", min_of)
    ->Unit(benchmark::kMicrosecond);

using GranularSim =
    icedem::Simulation<double, icedem::LinearContact<double>, icedem::NoBonds, icedem::CellList>;

GranularSim granular_block(std::int64_t n, bool rebuild_every_step, bool by_pair) {
  std::int64_t dims[3] = {25, 20, 20};  // 1e4
  if (n == 100000) dims[0] = 50, dims[1] = 50, dims[2] = 40;
  constexpr double d = 0.1;
  icedem::Rng rng(23);
  std::vector<Vec3<double>> pos;
  pos.reserve(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  for (std::int64_t iz = 0; iz < dims[2]; ++iz)
    for (std::int64_t iy = 0; iy < dims[1]; ++iy)
      for (std::int64_t ix = 0; ix < dims[0]; ++ix)
        pos.emplace_back(d * (static_cast<double>(ix) + rng.uniform(-0.005, 0.005)),
                         d * (static_cast<double>(iy) + rng.uniform(-0.005, 0.005)),
                         d * (static_cast<double>(iz) + rng.uniform(-0.005, 0.005)));
  icedem::ParticleStore<double> p;
  p.append(pos, std::vector<double>(pos.size(), 0.51 * d), 920.0);
  index_t k = 0;
  for (std::int64_t iz = 0; iz < dims[2]; ++iz)
    for (std::int64_t iy = 0; iy < dims[1]; ++iy)
      for (std::int64_t ix = 0; ix < dims[0]; ++ix, ++k)
        if (ix == 0 || iy == 0 || iz == 0 || ix == dims[0] - 1 || iy == dims[1] - 1 ||
            iz == dims[2] - 1)
          p.set_fixed(k);
  icedem::SimulationOptions opt;
  if (rebuild_every_step) opt.skin = 0;
  if (by_pair) opt.contact_sum_order = icedem::ContactSumOrder::by_pair;
  return GranularSim(std::move(p), law(0.5), {}, {}, {}, {}, {}, opt);
}

void BM_GranularStep(benchmark::State& state) {
  const std::int64_t n = state.range(0);
  icedem::set_threads(static_cast<int>(state.range(1)));
  GranularSim sim = granular_block(n, state.range(2) != 0, state.range(3) != 0);
  const double dt = 1e-5;
  sim.check_timestep(dt);
  sim.initialize();
  sim.step(dt);
  const auto np = static_cast<double>(sim.particles().size());
  double contacts = 0;
  for (auto _ : state) {
    sim.step(dt);
    contacts += static_cast<double>(sim.active_contacts());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(np));
  state.counters["per_particle_step"] = per_item(np);
  // per_item multiplies by the iterations; contacts already sums over them
  state.counters["per_contact"] =
      benchmark::Counter(contacts, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["contacts_per_particle"] =
      contacts / (np * static_cast<double>(state.iterations()));
}
BENCHMARK(BM_GranularStep)
    ->ArgNames({"n", "threads", "skin0", "by_pair"})
    ->Args({10000, 1, 0, 0})
    ->Args({10000, 2, 0, 0})
    ->Args({10000, 1, 1, 0})
    ->Args({100000, 1, 0, 0})
    ->Args({100000, 2, 0, 0})
    ->Args({10000, 1, 0, 1})
    ->Args({10000, 2, 0, 1})
    ->Args({100000, 1, 0, 1})
    ->Args({100000, 2, 0, 1})
    ->UseRealTime()
    ->ComputeStatistics("min", min_of)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
