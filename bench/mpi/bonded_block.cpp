// Strong scaling of the distributed bonded step (mpi::BondedRun; docs/distributed.md): a
// bonded simple cubic block of side^3 spheres (d = 0.1 m, every touching pair bonded, random
// velocities and spins so the bonds carry loads, strengths far above them), stepped N steps
// of 1e-5 s without a migration, then one migration and re-assembly (BondedRun::rebuild),
// each timed apart (MPI_Wtime between barriers), on however many ranks mpirun gives and the
// threads OMP_NUM_THREADS gives each. Prints, from rank 0: the steps' wall time, ns per
// particle-step and per bond-step, the rebuild's wall time, the particles and ghosts per rank
// (the imbalance: max / mean owned), the halo refresh's bytes and messages per step and the
// rebuild's bytes, summed over the ranks, and the state hash; on one rank also the plain
// Simulation of the same scene for the same steps (colour and by-bond order).
//
//   mpirun -np P bench_mpi_bonded_block SIDE STEPS
#include <cstdio>
#include <cstdlib>
#include <icedem/mpi/bonded_run.hpp>
#include <icedem/packing.hpp>
#include <icedem/simulation.hpp>
#include <string>

using namespace icedem;

namespace {
using Bond = ParallelBond<double, MohrCoulomb<double>>;
using Sim = Simulation<double, NoContact<double>, Bond, NoBroadphase>;

Sim make(ParticleStore<double> p) {
  ParallelBondParams bp;
  bp.kn_per_area = 1e8 / (pi * 0.05 * 0.05);  // K_n = 1e8 N/m, as the benchmark plate
  bp.stiffness_ratio = 4;
  MohrCoulomb<double>::params mp;
  mp.tensile_strength = 1e12;
  mp.shear_strength = 1e12;
  return Sim(std::move(p), {}, {bp, MohrCoulomb<double>(mp)});
}

long parse(const char* s, const char* what, long lo) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (!end || *end || v < lo) {
    std::fprintf(stderr, "bench_mpi_bonded_block: %s = '%s': must be an integer >= %ld\n", what, s,
                 lo);
    std::exit(2);
  }
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const MPI_Comm comm = MPI_COMM_WORLD;
  const int me = mpi::rank_of(comm), np = mpi::size_of(comm);
  if (argc != 3) {
    if (me == 0) std::fprintf(stderr, "usage: bench_mpi_bonded_block SIDE STEPS\n");
    MPI_Finalize();
    return 2;
  }
  const long side = parse(argv[1], "SIDE", 2), steps = parse(argv[2], "STEPS", 1);
  // the scene, built the same way on every rank; each keeps a share (migrate sorts it out)
  pack::BoxSpec spec;
  spec.size = {0.1 * static_cast<double>(side), 0.1 * static_cast<double>(side),
               0.1 * static_cast<double>(side)};
  spec.diameter = 0.1;
  const auto pk = pack::box<double>(spec);
  ParticleStore<double> p;
  p.append(pk.positions, pk.radii, 920.0);
  Rng rng(11);
  for (index_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      p.v(k, i) = rng.uniform(-0.01, 0.01);
      p.omega(k, i) = rng.uniform(-0.1, 0.1);
    }
  auto setup = make(p);
  setup.bond_touching();
  const auto d = domain::Decomposition::rcb(p.x, np);
  std::vector<index_t> share;
  for (index_t i = 0; i < p.size(); ++i)
    if (d.owner(p.x.col(i)) == me) share.push_back(i);
  ParticleStore<double> mine;
  {
    std::vector<std::byte> m;
    field::pack(p, share, m);
    const std::byte* in = m.data();
    field::unpack_append(mine, 0, share.size(), in, m.data() + m.size());
  }
  const auto bonds = static_cast<double>(setup.bonds().size());
  const auto n = static_cast<double>(p.size());
  const domain::HaloNeeds needs{0.101, 0.1, 0.01};
  mpi::BondedRun<Sim> run(std::move(mine), mpi::own_bonds(setup.bonds(), p, d, me), make, d,
                          needs.width(), needs, steps + 1, comm);
  const auto r0 = run.rebuild_traffic();
  MPI_Barrier(comm);
  const double t0 = MPI_Wtime();
  run.run(steps, 1e-5);
  MPI_Barrier(comm);
  const double t1 = MPI_Wtime();
  run.rebuild();
  MPI_Barrier(comm);
  const double wall = t1 - t0, rebuild_wall = MPI_Wtime() - t1;
  const auto& rt = run.refresh_traffic();
  const auto& bt = run.rebuild_traffic();
  long long loc[6] = {rt.bytes_sent, rt.messages_sent, bt.bytes_sent - r0.bytes_sent,
                      run.owned(),   run.ghosts(),     run.owned()};
  long long sum[6], mx[6];
  MPI_Reduce(loc, sum, 6, MPI_LONG_LONG, MPI_SUM, 0, comm);
  MPI_Reduce(loc, mx, 6, MPI_LONG_LONG, MPI_MAX, 0, comm);
  const auto h = run.state_hash();
  if (me == 0) {
    std::printf(
        "ranks %d, threads %d, %.0f particles, %.0f bonds, %ld steps: %.3f s, %.1f ns per "
        "particle-step, %.2f ns per bond-step; a rebuild %.3f s (%.0f B); owned per rank max "
        "%lld (imbalance %.3f), ghosts %lld in all (%.2f %% of the particles); refresh %.0f B "
        "and %.1f messages per step; hash %016llx\n",
        np, max_threads(), n, bonds, steps, wall, 1e9 * wall / (n * static_cast<double>(steps)),
        1e9 * wall / (bonds * static_cast<double>(steps)), rebuild_wall,
        static_cast<double>(sum[2]), mx[5], static_cast<double>(mx[5]) / (n / np), sum[4],
        100.0 * static_cast<double>(sum[4]) / n,
        static_cast<double>(sum[0]) / static_cast<double>(steps),
        static_cast<double>(sum[1]) / static_cast<double>(steps),
        static_cast<unsigned long long>(h));
  }
  // on one rank, the plain Simulation beside it (the library's threaded run on the same cores):
  // the default colour-ordered bond sum and the by-bond one
  if (np == 1)
    for (const auto order : {BondSumOrder::colours, BondSumOrder::by_bond}) {
      auto plain = make(p);
      plain.bonds() = setup.bonds();
      plain.invalidate();
      plain.options().bond_sum_order = order;
      plain.check_timestep(1e-5);  // the guard's one-time scan (~2 s at 10^6) outside the clock
      plain.initialize();
      const double s0 = MPI_Wtime();
      plain.run(steps, 1e-5);
      const double sw = MPI_Wtime() - s0;
      std::printf(
          "plain Simulation, %s, threads %d: %.3f s, %.1f ns per particle-step, %.2f ns "
          "per bond-step\n",
          order == BondSumOrder::colours ? "colours" : "by_bond", max_threads(), sw,
          1e9 * sw / (n * static_cast<double>(steps)),
          1e9 * sw / (bonds * static_cast<double>(steps)));
    }
  MPI_Finalize();
  return 0;
}
