// A distributed bonded run (mpi/bonded_run.hpp) against the serial Simulation, run with
// mpirun -np 2 and -np 4: a bonded block (16 x 16 x 4 simple cubic spheres, d = 0.1 m, 2 880
// parallel bonds) with random velocities and spins, drifting at 20 m/s across the cut faces
// (particles migrate at the rebuilds, every 50 steps), its bonds weak enough that about half
// break in the 400 steps. Every rank also runs the serial Simulation of the same scene
// (by-bond sum order, bonds in id order) as the reference. The distributed state hash must
// equal the serial one bit for bit, on 1 and on 2 threads per rank; the cut faces carry
// hundreds of bonds computed on both sides, and breaks among them. A checkpoint written half
// way on all ranks restarts on rank 0 alone, on the other ranks (3 of 4) and in a serial
// Simulation, and each reaches the same hash.
#include <cstdio>
#include <cstring>
#include <icedem/mpi/bonded_run.hpp>
#include <icedem/packing.hpp>
#include <icedem/simulation.hpp>
#include <string>

#include "../common/scenes.hpp"
#include "collective_check.hpp"

using namespace icedem;
using mpi_check::expect, mpi_check::me, mpi_check::nranks;

namespace {
using Bond = ParallelBond<double, MohrCoulomb<double>>;
using Sim = Simulation<double, NoContact<double>, Bond, NoBroadphase>;

Sim make(ParticleStore<double> p) { return Sim(std::move(p), {}, scenes::block_bond(6e4)); }
}  // namespace

int main(int argc, char** argv) {
  mpi_check::start(argc, argv);
  const MPI_Comm comm = MPI_COMM_WORLD;
  try {
    const auto p = scenes::moving_block({1.6, 1.6, 0.4}, 5, 0.05, 1.0, 20.0);
    auto setup = make(p);
    setup.bond_touching();
    const auto all = setup.bonds();
    const auto whole = mpi::own_bonds(all, p, domain::Decomposition{}, 0);
    const double dt = 1e-5;
    const int steps = 400;

    // the serial reference: the same scene, bonds in id order, summed by bond
    auto ref = make(p);
    ref.bonds() = whole.store;
    ref.invalidate();
    ref.options().bond_sum_order = BondSumOrder::by_bond;
    set_threads(1);
    ref.run(steps, dt);
    const auto h_ref = ref.state_hash();
    const index_t intact = ref.bonds().count_intact();
    expect(intact > all.size() / 4 && intact < 3 * all.size() / 4,
           std::to_string(intact) + " of " + std::to_string(all.size()) +
               " bonds intact: want between a quarter and three quarters");

    const auto d = domain::Decomposition::rcb(p.x, nranks);
    const domain::HaloNeeds needs{0.101, 0.1, 0.01};
    for (const int threads : {1, 2}) {
      set_threads(threads);
      mpi::BondedRun<Sim> run(mpi_check::round_robin(p), mpi::own_bonds(all, p, d, me), make, d,
                              needs.width(), needs, 50, comm);
      run.run(steps, dt);
      const auto h = run.state_hash();
      char buf[96];
      std::snprintf(buf, sizeof buf, "%d ranks x %d threads: hash %016llx, serial %016llx", nranks,
                    threads, static_cast<unsigned long long>(h),
                    static_cast<unsigned long long>(h_ref));
      expect(h == h_ref, buf);
      int g = run.ghosts(), ghosts = 0;
      MPI_Allreduce(&g, &ghosts, 1, MPI_INT, MPI_SUM, comm);
      expect(nranks == 1 || ghosts > 100, "ghosts: " + std::to_string(ghosts));
      long long moved = run.rebuild_traffic().items_sent, all_moved = 0;
      MPI_Allreduce(&moved, &all_moved, 1, MPI_LONG_LONG, MPI_SUM, comm);
      if (me == 0)
        std::printf(
            "%s; %d ghosts, %lld items moved at the rebuilds, %lld refresh bytes on rank 0\n", buf,
            ghosts, all_moved, static_cast<long long>(run.refresh_traffic().bytes_sent));
    }
    // load balance: the block drifts 8 cm across the first cut in the run, so the fixed
    // decomposition's shares drift apart; with a threshold of 1.02 the run re-partitions at
    // migrations and stays balanced, and the result is the same bits
    {
      set_threads(1);
      mpi::BondedRun<Sim> run(mpi_check::round_robin(p), mpi::own_bonds(all, p, d, me), make, d,
                              needs.width(), needs, 50, comm);
      run.set_rebalance(1.02);
      run.run(steps, dt);
      const auto h = run.state_hash();
      expect(h == h_ref, "re-partitioned run: hash differs from the serial one");
      expect(nranks == 1 || run.repartitions() > 0, "no re-partition happened");
      expect(run.imbalance() <= 1.02,
             "imbalance " + std::to_string(run.imbalance()) + " after re-partitions at 1.02");
      mpi::BondedRun<Sim> fixed(mpi_check::round_robin(p), mpi::own_bonds(all, p, d, me), make, d,
                                needs.width(), needs, 50, comm);
      fixed.run(steps, dt);
      if (me == 0)
        std::printf(
            "re-partitioned at 1.02: %lld times, imbalance %.4f at the last migration "
            "(fixed decomposition: %.4f), hash %s\n",
            static_cast<long long>(run.repartitions()), run.imbalance(), fixed.imbalance(),
            h == h_ref ? "the serial one" : "DIFFERS");
      bool refused = false;
      try {
        run.set_rebalance(0.5);
      } catch (const InputError& e) {
        refused = std::strstr(e.what(), "rebalance threshold = 0.5") != nullptr;
      }
      expect(refused, "a threshold of 0.5 was not refused by name");
    }
    // a checkpoint written on all ranks restarts on 1 rank and on the others (3 of 4, 1 of 2)
    // and continues bit for bit: the hash after 200 + 200 steps is the serial one
    set_threads(1);
    {
      const std::string path =
          std::string(ICEDEM_TEST_OUTPUT_DIR) + "/bonded_run_np" + std::to_string(nranks) + ".ickp";
      mpi::BondedRun<Sim> run(mpi_check::round_robin(p), mpi::own_bonds(all, p, d, me), make, d,
                              needs.width(), needs, 50, comm);
      run.run(steps / 2, dt);
      run.save_checkpoint(path);
      run.run(steps - steps / 2, dt);
      const auto h_whole = run.state_hash();
      expect(h_whole == h_ref, "the run that wrote the checkpoint, continued");
      if (me == 0) {  // a serial Simulation loads it and continues the same way
        auto serial = make(ParticleStore<double>{});
        serial.load_checkpoint(path);
        serial.options().bond_sum_order = BondSumOrder::by_bond;
        serial.run(steps - steps / 2, dt);
        expect(serial.state_hash() == h_ref, "a serial Simulation restarted from the checkpoint");
      }
      if (nranks > 1) {
        MPI_Comm part;
        MPI_Comm_split(comm, me == 0 ? 0 : 1, me, &part);
        const int np_part = mpi::size_of(part);
        auto again = mpi::BondedRun<Sim>::from_checkpoint(
            path, make, domain::Decomposition::rcb(p.x, np_part), needs.width(), needs, 50, part);
        expect(again->steps() == steps / 2, "restarted at step " + std::to_string(again->steps()));
        again->run(steps - steps / 2, dt);
        const auto h = again->state_hash();
        char buf[96];
        std::snprintf(buf, sizeof buf, "restart of a %d-rank checkpoint on %d ranks: %016llx",
                      nranks, np_part, static_cast<unsigned long long>(h));
        expect(h == h_ref, buf);
        if (me <= 1) std::printf("%s\n", buf);
        MPI_Comm_free(&part);
      }
    }
    // a halo thinner than the bonds (the caller understated the longest bond): every rank
    // refuses, with the message of the rank that found the missing far end, and none hangs
    if (nranks > 1) {
      int refused = 0;
      try {
        const domain::HaloNeeds wrong{0.01, 0.005, 0.0};
        mpi::BondedRun<Sim> thin(mpi_check::round_robin(p), mpi::own_bonds(all, p, d, me), make, d,
                                 0.02, wrong, 50, comm);
      } catch (const SimulationError& e) {
        refused = std::strstr(e.what(), "is neither owned nor a ghost here; the halo (0.02 m)") !=
                  nullptr;
      }
      expect(refused == 1, "a halo thinner than the bonds was not refused on this rank");
    }
    set_threads(max_threads());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: exception: %s\n", me, e.what());
    MPI_Abort(comm, 3);
  }
  return mpi_check::finish();
}
