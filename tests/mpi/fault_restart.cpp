// A distributed run with bonds breaking into contacts, killed mid-way, restarts on another rank
// count and reaches the hash of a run that was never interrupted (issue 18, must-show 5).
// Driven by tests/mpi/fault_restart.cmake in two calls:
//
//   mpirun -np 4 fault_restart fail FILE     the plate of tests/mpi/test_contact_run.cpp (the
//                                            benchmark plate, 24 x 16 spheres, indenter at 5
//                                            m/s, 1 200 steps, a checkpoint to FILE every
//                                            300); rank 1 kills itself with SIGKILL at step 750
//   mpirun -np 3 fault_restart resume FILE   restarts from FILE (step 600) and runs to 1 200;
//                                            the hash must equal the serial run's
#include <csignal>
#include <cstdio>
#include <cstring>
#include <icedem/mpi/bonded_run.hpp>
#include <icedem/scene/plate.hpp>
#include <icedem/simulation.hpp>
#include <string>

#include "collective_check.hpp"
#include "plate_scene.hpp"

using namespace icedem;
using mpi_check::expect, mpi_check::me, mpi_check::nranks;

namespace {
using Sim = mpi_scenes::PlateSim;
auto spec = mpi_scenes::plate_spec;
auto make = mpi_scenes::make_plate;
}  // namespace

int main(int argc, char** argv) {
  mpi_check::start(argc, argv);
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool fail = argc == 3 && std::strcmp(argv[1], "fail") == 0;
  const bool resume = argc == 3 && std::strcmp(argv[1], "resume") == 0;
  if (!fail && !resume) {
    if (me == 0) std::fprintf(stderr, "usage: fault_restart fail|resume FILE\n");
    MPI_Finalize();
    return 2;
  }
  const std::string path = argv[2];
  const int steps = 1200, every = 300, kill_at = 750;
  const double dt = spec().dt;
  try {
    const auto p = scene::plate::particles(spec());
    auto setup = make(p);
    setup.bond_touching();
    const domain::HaloNeeds needs{0.101, 0.1, 0.01};
    const auto d = domain::Decomposition::rcb(p.x, nranks);
    if (fail) {
      mpi::BondedRun<Sim> run(mpi_check::round_robin(p), mpi::own_bonds(setup.bonds(), p, d, me),
                              make, d, needs.width(), needs, 50, comm);
      for (int k = 1; k <= steps; ++k) {
        run.run(1, dt);
        if (k == kill_at && me == 1) std::raise(SIGKILL);  // the fault: one rank dies mid-way
        if (k % every == 0) run.save_checkpoint(path);
      }
      expect(false, "the run was not killed");
    } else {
      // the uninterrupted reference: the serial Simulation, by-bond and by-pair order, bonds in
      // id order (test_contact_run.cpp shows it is the distributed run's bits)
      auto ref = make(p);
      ref.bonds() = mpi::own_bonds(setup.bonds(), p, domain::Decomposition{}, 0).store;
      ref.invalidate();
      ref.options().bond_sum_order = BondSumOrder::by_bond;
      ref.options().contact_sum_order = ContactSumOrder::by_pair;
      ref.run(steps, dt);
      expect(ref.bonds().count_intact() < ref.bonds().size() - 20, "the plate broke too little");
      auto run =
          mpi::BondedRun<Sim>::from_checkpoint(path, make, d, needs.width(), needs, 50, comm);
      expect(run->steps() == 600, "restarted at step " + std::to_string(run->steps()) +
                                      ", want 600 (the last checkpoint before the kill)");
      run->run(steps - run->steps(), dt);
      const auto h = run->state_hash();
      char buf[128];
      std::snprintf(buf, sizeof buf,
                    "resumed on %d ranks from step 600: %016llx, uninterrupted %016llx", nranks,
                    static_cast<unsigned long long>(h),
                    static_cast<unsigned long long>(ref.state_hash()));
      expect(h == ref.state_hash(), buf);
      if (me == 0) std::printf("%s\n", buf);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: exception: %s\n", me, e.what());
    MPI_Abort(comm, 3);
  }
  return mpi_check::finish();
}
