// Whole-step benchmarks on the standard bonded plate (shared/reference/benchmark_plate.md,
// built by the library's scene/plate.hpp, the same scene examples/benchmark_plate runs).
//
// One benchmark iteration = one Simulation::step(1e-5 s). Set-up (lattice, bonding, time-step
// guard, colouring, first broadphase and loads) is outside the clock. Iteration counts are
// fixed, so every variant of one size covers the same steps of the same trajectory (the plate
// is indented as the iterations run; a few bonds break and those breaks trigger rebuilds).
//
// Arguments: {nz, threads}: nz = 1 is the small plate (100 x 100 x 1 = 10 000 particles),
// nz = 10 the large one (100 000). Counters: per_particle_step (seconds, SI prefix in the
// console), bonds, broken (bonds broken during the timed steps), contacts (active at the end).
//
// BM_Plate_SSE2 runs BM_Plate on the baseline bond update instead of the AVX2 clone.
// Null-policy comparison: BM_Plate<NoDamping> and BM_Plate<LocalDamping(0)> follow the same
// trajectory bit for bit (alpha = 0 changes no force), so their difference is the cost of the
// active damping code path; the same for NoBodyForce against Gravity with g = 0.
// BM_Integrator isolates the integrator's two passes (where damping is applied).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <icedem/core/dispatch.hpp>
#include <icedem/scene/plate.hpp>
#include <vector>

namespace {

using icedem::plate::Spec;

// Smallest repetition (with --benchmark_repetitions): the least disturbed run on a shared machine.
double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

benchmark::Counter per_item(double count) {
  return benchmark::Counter(
      count, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

Spec plate_spec(std::int64_t nz) {
  Spec s;
  s.nx = 100;
  s.ny = 100;
  s.nz = static_cast<long>(nz);
  return s;
}

// One plate of the given policies, stepped once per iteration.
template <class Damping, class Body>
void run_plate(benchmark::State& state, Damping damping, Body body) {
  const Spec spec = plate_spec(state.range(0));
  icedem::set_threads(static_cast<int>(state.range(1)));
  auto sim = icedem::plate::make(spec, damping, body);
  sim.check_timestep(spec.dt);
  sim.initialize();
  const auto n = static_cast<double>(sim.particles().size());
  const auto bonds = sim.bonds().size();
  const auto intact0 = sim.bonds().count_intact();
  const auto rebuilds0 = sim.rebuilds();
  for (auto _ : state) sim.step(spec.dt);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["per_particle_step"] = per_item(n);
  state.counters["bonds"] = static_cast<double>(bonds);
  state.counters["broken"] = static_cast<double>(intact0 - sim.bonds().count_intact());
  state.counters["contacts"] = static_cast<double>(sim.active_contacts());
  state.counters["rebuilds"] = static_cast<double>(sim.rebuilds() - rebuilds0);
}

void BM_Plate(benchmark::State& state) {
  run_plate(state, icedem::LocalDamping(0.05), icedem::NoBodyForce<double>{});
}
// The same plate on the baseline (SSE2) bond update, beside BM_Plate's dispatched one (the AVX2
// clone where the CPU has it, core/dispatch.hpp): the same trajectory bit for bit.
void BM_Plate_SSE2(benchmark::State& state) {
  const icedem::cpu::SimdLevel saved = icedem::cpu::simd_level();
  icedem::cpu::set_simd_level(icedem::cpu::SimdLevel::baseline);
  run_plate(state, icedem::LocalDamping(0.05), icedem::NoBodyForce<double>{});
  icedem::cpu::set_simd_level(saved);
}
void BM_Plate_NoDamping(benchmark::State& state) {
  run_plate(state, icedem::NoDamping{}, icedem::NoBodyForce<double>{});
}
void BM_Plate_LocalDamping0(benchmark::State& state) {
  run_plate(state, icedem::LocalDamping(0.0), icedem::NoBodyForce<double>{});
}
void BM_Plate_NoDamping_Gravity0(benchmark::State& state) {
  icedem::Gravity<double> g;
  g.g.setZero();
  run_plate(state, icedem::NoDamping{}, g);
}

void plate_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"nz", "threads"})
      ->UseRealTime()
      ->ComputeStatistics("min", min_of)
      ->Unit(benchmark::kMillisecond);
}
#define ICEDEM_PLATE_BENCH(fn)                                                   \
  BENCHMARK(fn)->Apply(plate_args)->Args({1, 1})->Args({1, 2})->Iterations(300); \
  BENCHMARK(fn)->Apply(plate_args)->Args({10, 1})->Args({10, 2})->Iterations(40)
ICEDEM_PLATE_BENCH(BM_Plate);
ICEDEM_PLATE_BENCH(BM_Plate_SSE2);
ICEDEM_PLATE_BENCH(BM_Plate_NoDamping);
ICEDEM_PLATE_BENCH(BM_Plate_LocalDamping0);
ICEDEM_PLATE_BENCH(BM_Plate_NoDamping_Gravity0);
#undef ICEDEM_PLATE_BENCH

// The integrator's two passes alone (before_forces + after_forces) over the small plate's
// particles with fixed loads: where the damping policy acts.
template <class Damping>
void run_integrator(benchmark::State& state, Damping damping) {
  const Spec spec = plate_spec(state.range(0));
  icedem::set_threads(static_cast<int>(state.range(1)));
  auto p = icedem::plate::particles(spec);
  icedem::Rng rng(5);
  for (Eigen::Index i = 0; i < p.f.cols(); ++i)
    for (int k = 0; k < 3; ++k) {
      p.f(k, i) = rng.uniform(-1.0, 1.0);
      p.torque(k, i) = rng.uniform(-1.0, 1.0) * 1e-3;
    }
  const icedem::VelocityVerlet vv;
  // tiny step: the state barely moves over millions of iterations
  const double dt = 1e-12;
  double work = 0;
  for (auto _ : state) {
    work += vv.before_forces(p, dt, damping).damping_work;
    work += vv.after_forces(p, dt, damping).damping_work;
    benchmark::ClobberMemory();
  }
  benchmark::DoNotOptimize(work);
  state.SetItemsProcessed(state.iterations() * p.size());
  state.counters["per_particle_step"] = per_item(static_cast<double>(p.size()));
}
void BM_Integrator_NoDamping(benchmark::State& state) {
  run_integrator(state, icedem::NoDamping{});
}
void BM_Integrator_LocalDamping(benchmark::State& state) {
  run_integrator(state, icedem::LocalDamping(0.05));
}
BENCHMARK(BM_Integrator_NoDamping)
    ->ArgNames({"nz", "threads"})
    ->Args({10, 1})
    ->Args({10, 2})
    ->UseRealTime()
    ->ComputeStatistics("min", min_of)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Integrator_LocalDamping)
    ->ArgNames({"nz", "threads"})
    ->Args({10, 1})
    ->Args({10, 2})
    ->UseRealTime()
    ->ComputeStatistics("min", min_of)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
