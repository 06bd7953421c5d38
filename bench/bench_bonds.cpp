// Bond benchmarks: the parallel-bond stage of a Simulation step, and the pure update function.
//
// BM_BondStep: a bonded simple cubic block (pack::box, d = 0.1 m, every touching pair bonded)
// stepped by Simulation<double, NoContact, ParallelBond<MohrCoulomb>, NoBroadphase>: no
// contacts, no pair search, so the step is the bond stage plus the integrator and the
// non-finite watchdog. Bonds carry loads (random initial velocities and spins, seeded); the
// strengths are far above them, so nothing breaks. One iteration = one step(1e-5 s).
// Arguments: {side, threads}; side^3 particles, 3 side^2 (side - 1) bonds:
// side 32 -> 95 232 bonds (~1e5), side 70 -> 1 014 300 bonds (~1e6).
// Counters: per_bond_step, per_particle_step (seconds, SI prefix in the console).
// BM_BondStep_ByBond: BM_BondStep with SimulationOptions::bond_sum_order = by_bond (each bond's
// loads into a per-bond buffer, then each particle sums its bonds in bond order: the order a
// domain decomposition keeps, docs/distributed.md) against the colour-ordered scatter.
// BM_BondStep_Mixed: the same with the bond loads and normals kept in float (mixed precision,
// ParallelBond<double, MohrCoulomb<double>, float>), beside BM_BondStep as its baseline.
//
// BM_ParallelBondUpdate: parallel_bond_update in a tight loop over structure-of-arrays inputs
// (positions, velocities, spins, previous loads and normals), writing the new loads back and
// the forces and torques to output arrays; the previous normals differ slightly from the
// current ones, so every call turns the carried vectors. Argument: bonds. Counter: per_bond.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <icedem/simulation.hpp>
#include <utility>
#include <vector>

namespace {

using icedem::index_t;

// Smallest repetition (with --benchmark_repetitions): the least disturbed run on a shared machine.
double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

benchmark::Counter per_item(double count) {
  return benchmark::Counter(
      count, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

template <class State = double>
using BondSimOf =
    icedem::Simulation<double, icedem::NoContact<double>,
                       icedem::ParallelBond<double, icedem::MohrCoulomb<double>, State>,
                       icedem::NoBroadphase>;

template <class State = double>
BondSimOf<State> bonded_block(std::int64_t side) {
  constexpr double d = 0.1, r = 0.05;
  icedem::pack::BoxSpec spec;
  spec.size = {static_cast<double>(side) * d, static_cast<double>(side) * d,
               static_cast<double>(side) * d};
  spec.diameter = d;
  const auto pk = icedem::pack::box<double>(spec);
  icedem::ParticleStore<double> p;
  p.append(pk.positions, pk.radii, 920.0);
  icedem::Rng rng(11);
  for (index_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      p.v(k, i) = rng.uniform(-0.01, 0.01);
      p.omega(k, i) = rng.uniform(-0.1, 0.1);
    }
  const double area = icedem::pi * r * r;
  icedem::ParallelBondParams bp;
  bp.kn_per_area = 1e8 / area;  // K_n = 1e8 N/m, as the benchmark plate
  bp.stiffness_ratio = 4;
  icedem::MohrCoulomb<double>::params mp;
  mp.tensile_strength = 1e12;
  mp.shear_strength = 1e12;
  BondSimOf<State> sim(std::move(p), {}, {bp, icedem::MohrCoulomb<double>(mp)});
  sim.bond_touching();
  return sim;
}

template <class State>
void bond_step(benchmark::State& state,
               icedem::BondSumOrder order = icedem::BondSumOrder::colours) {
  const std::int64_t side = state.range(0);
  icedem::set_threads(static_cast<int>(state.range(1)));
  auto sim = bonded_block<State>(side);
  sim.options().bond_sum_order = order;
  const double dt = 1e-5;
  sim.check_timestep(dt);
  sim.initialize();
  const auto bonds = static_cast<double>(sim.bonds().size());
  const auto n = static_cast<double>(sim.particles().size());
  for (auto _ : state) sim.step(dt);
  if (sim.bonds().count_intact() != sim.bonds().size()) state.SkipWithError("bonds broke");
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(bonds));
  state.counters["per_bond_step"] = per_item(bonds);
  state.counters["per_particle_step"] = per_item(n);
  state.counters["bonds"] = bonds;
  state.counters["bond_bytes"] = static_cast<double>(sim.bonds().bytes()) / bonds;
}
void BM_BondStep(benchmark::State& state) { bond_step<double>(state); }
void BM_BondStep_ByBond(benchmark::State& state) {
  bond_step<double>(state, icedem::BondSumOrder::by_bond);
}
void BM_BondStep_Mixed(benchmark::State& state) { bond_step<float>(state); }
// 10^5 bonds, then 10^6 (10 iterations), on 1 and 2 threads
void small_block(benchmark::internal::Benchmark* b) {
  b->ArgNames({"side", "threads"})->Args({32, 1})->Args({32, 2});
  b->UseRealTime()->ComputeStatistics("min", min_of)->Unit(benchmark::kMillisecond);
}
void large_block(benchmark::internal::Benchmark* b) {
  b->ArgNames({"side", "threads"})->Args({70, 1})->Args({70, 2})->Iterations(10);
  b->UseRealTime()->ComputeStatistics("min", min_of)->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_BondStep)->Apply(small_block);
BENCHMARK(BM_BondStep_ByBond)->Apply(small_block);
BENCHMARK(BM_BondStep_Mixed)->Apply(small_block);
BENCHMARK(BM_BondStep)->Apply(large_block);
BENCHMARK(BM_BondStep_ByBond)->Apply(large_block);
BENCHMARK(BM_BondStep_Mixed)->Apply(large_block);

void BM_ParallelBondUpdate(benchmark::State& state) {
  const auto m = static_cast<Eigen::Index>(state.range(0));
  using M3 = icedem::Mat3X<double>;
  using A = icedem::ArrayX<double>;
  icedem::Rng rng(3);
  auto fill = [&](M3& v, double lo, double hi) {
    v.resize(3, m);
    for (Eigen::Index k = 0; k < m; ++k)
      for (int c = 0; c < 3; ++c) v(c, k) = rng.uniform(lo, hi);
  };
  M3 xa, xb, va, vb, wa, wb, fs, mb, n_prev, n_out, force_b, torque_a, torque_b;
  fill(xa, 0.0, 10.0);
  xb.resize(3, m);
  n_prev.resize(3, m);
  for (Eigen::Index k = 0; k < m; ++k) {  // a unit direction, length 0.1 m, previous normal tilted
    icedem::Vec3<double> u(rng.normal(), rng.normal(), rng.normal());
    u.normalize();
    xb.col(k) = xa.col(k) + 0.1 * u;
    icedem::Vec3<double> t(rng.normal(), rng.normal(), rng.normal());
    n_prev.col(k) = (u + 1e-4 * t).normalized();
  }
  fill(va, -0.01, 0.01);
  fill(vb, -0.01, 0.01);
  fill(wa, -0.1, 0.1);
  fill(wb, -0.1, 0.1);
  fill(fs, -10.0, 10.0);
  fill(mb, -0.1, 0.1);
  n_out.resize(3, m);
  force_b.resize(3, m);
  torque_a.resize(3, m);
  torque_b.resize(3, m);
  A fn(m), mt(m), L0(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    fn[k] = rng.uniform(-10.0, 10.0);
    mt[k] = rng.uniform(-0.1, 0.1);
    L0[k] = 0.1 * (1.0 + rng.uniform(-1e-6, 1e-6));
  }
  const double r = 0.05, area = icedem::pi * r * r, kn = 1e8 / area, ks = kn / 4;
  const auto sec = icedem::BondSection<double>::of(r);
  const double knA = kn * sec.area, ksA = ks * sec.area, ksJ = ks * sec.polar,
               knI = kn * sec.inertia;
  const double dt = 1e-5;
  for (auto _ : state) {
    for (Eigen::Index k = 0; k < m; ++k) {
      const icedem::BondKinematics<double> kin{xa.col(k), xb.col(k), va.col(k), vb.col(k),
                                               wa.col(k), wb.col(k), r,         r};
      const icedem::BondLoads<double> prev{fn[k], fs.col(k), mt[k], mb.col(k)};
      const auto u = icedem::parallel_bond_update<double>(kin, prev, n_prev.col(k), L0[k], knA, ksA,
                                                          ksJ, knI, dt);
      fn[k] = u.loads.fn;
      fs.col(k) = u.loads.fs;
      mt[k] = u.loads.mt;
      mb.col(k) = u.loads.mb;
      n_out.col(k) = u.n;
      force_b.col(k) = u.force_b;
      torque_a.col(k) = u.torque_a;
      torque_b.col(k) = u.torque_b;
    }
    benchmark::DoNotOptimize(force_b.data());
    benchmark::DoNotOptimize(torque_b.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(m));
  state.counters["per_bond"] = per_item(static_cast<double>(m));
}
BENCHMARK(BM_ParallelBondUpdate)
    ->ArgName("bonds")
    ->Arg(4096)
    ->Arg(1 << 17)
    ->UseRealTime()
    ->ComputeStatistics("min", min_of)
    ->Unit(benchmark::kMicrosecond);

// BM_ParallelBondUpdateBatch: the vectorised kernel alone (parallel_bond_update_batch, which
// also computes the peripheral stresses) on one batch of 64 bonds held in L1, the same inputs as
// above, compiled for the build's target (SSE2 on x86-64); the baseline is BM_ParallelBondUpdate
// (one bond at a time, no stresses). BM_ParallelBondUpdateBatch_AVX2: the same kernel compiled
// as the AVX2 clone the bond stage runs on a CPU that has it (core/dispatch.hpp), so that
// BM_BondStep minus it is what the gather, the scatter and the breakage check cost.
using Batch64 = icedem::BondBatch<double, 64>;
void batch_default(Batch64& B) { icedem::parallel_bond_update_batch(B, 64, 1e-5, 1.0, false); }
#if ICEDEM_X86_DISPATCH
ICEDEM_TARGET_AVX2 void batch_avx2(Batch64& B) {
  icedem::parallel_bond_update_batch(B, 64, 1e-5, 1.0, false);
}
#endif
template <void (*Kernel)(Batch64&)>
void batch_kernel(benchmark::State& state) {
  constexpr int n = 64;
  icedem::BondBatch<double, n> B;
  icedem::Rng rng(3);
  for (int j = 0; j < n; ++j) {
    icedem::Vec3<double> u(rng.normal(), rng.normal(), rng.normal());
    u.normalize();
    icedem::Vec3<double> t(rng.normal(), rng.normal(), rng.normal());
    const icedem::Vec3<double> np = (u + 1e-4 * t).normalized();
    B.dx[j] = 0.1 * u[0], B.dy[j] = 0.1 * u[1], B.dz[j] = 0.1 * u[2];
    B.nx[j] = np[0], B.ny[j] = np[1], B.nz[j] = np[2];
    B.vax[j] = rng.uniform(-0.01, 0.01), B.vay[j] = rng.uniform(-0.01, 0.01);
    B.vaz[j] = rng.uniform(-0.01, 0.01), B.vbx[j] = rng.uniform(-0.01, 0.01);
    B.vby[j] = rng.uniform(-0.01, 0.01), B.vbz[j] = rng.uniform(-0.01, 0.01);
    B.wax[j] = rng.uniform(-0.1, 0.1), B.way[j] = rng.uniform(-0.1, 0.1);
    B.waz[j] = rng.uniform(-0.1, 0.1), B.wbx[j] = rng.uniform(-0.1, 0.1);
    B.wby[j] = rng.uniform(-0.1, 0.1), B.wbz[j] = rng.uniform(-0.1, 0.1);
    B.ra[j] = B.rb[j] = B.rbar[j] = 0.05;
    B.L0[j] = 0.1 * (1.0 + rng.uniform(-1e-6, 1e-6));
    B.knbar[j] = 1e8 / (icedem::pi * 0.05 * 0.05), B.ksbar[j] = B.knbar[j] / 4;
    B.fsx[j] = rng.uniform(-10.0, 10.0), B.fsy[j] = rng.uniform(-10.0, 10.0);
    B.fsz[j] = rng.uniform(-10.0, 10.0), B.mbx[j] = rng.uniform(-0.1, 0.1);
    B.mby[j] = rng.uniform(-0.1, 0.1), B.mbz[j] = rng.uniform(-0.1, 0.1);
    B.mt[j] = rng.uniform(-0.1, 0.1);
  }
  const icedem::BondBatch<double, n> start = B;
  for (auto _ : state) {
    // the loads and normals are updated in place; restart from the same inputs every 64 calls
    // so that they stay bounded (the copy is part of the timed loop: ~3 % of it)
    for (int rep = 0; rep < 64; ++rep) {
      Kernel(B);
      benchmark::DoNotOptimize(B.tbz);
    }
    B = start;
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 64 * n);
  state.counters["per_bond"] = per_item(64.0 * n);
}
void BM_ParallelBondUpdateBatch(benchmark::State& state) { batch_kernel<batch_default>(state); }
BENCHMARK(BM_ParallelBondUpdateBatch)->UseRealTime()->ComputeStatistics("min", min_of);
#if ICEDEM_X86_DISPATCH
void BM_ParallelBondUpdateBatch_AVX2(benchmark::State& state) {
  if (icedem::cpu::simd_level() != icedem::cpu::SimdLevel::avx2) {
    state.SkipWithError("this CPU has no AVX2");
    return;
  }
  batch_kernel<batch_avx2>(state);
}
BENCHMARK(BM_ParallelBondUpdateBatch_AVX2)->UseRealTime()->ComputeStatistics("min", min_of);
#endif

}  // namespace

BENCHMARK_MAIN();
