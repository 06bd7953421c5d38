#pragma once
// The recorded time loop of scene::run_recorded (scene/level_ice.hpp) for a distributed run:
// the structures' loads, summed over the ranks in id order after every step, accumulated and
// sampled on every rank alike (a recorder given no file on the ranks that do not write), the
// fastest free particle over all ranks, the energy ledger of the whole run before and after.
// Collective: every rank calls it with the same arguments.
#include <chrono>
#include <cstdint>

#include "../analysis/load_recorder.hpp"
#include "../scene/level_ice.hpp"
#include "bonded_run.hpp"

namespace icedem::mpi {

/// Steps the run to step `steps` (from its own count), dt a step; rec accumulates every step
/// and samples every `every` (with the run's break count); progress(local Simulation, step)
/// after every step; r gets the wall time, the fastest free particle at the samples (all
/// ranks) and the ledger's books.
template <class Sim, class Progress>
void run_recorded(BondedRun<Sim>& run, std::int64_t steps, double dt, std::int64_t every,
                  load::LoadRecorder& rec, scene::RunResult& r, Progress&& progress) {
  using S = typename Sim::scalar;
  r.vmax = 0;
  r.energy_start = run.energy();
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t st = run.steps() + 1; st <= steps; ++st) {
    run.run(1, static_cast<S>(dt));
    const Sim& local = run.local();
    rec.accumulate(local);
    if (st % every == 0) {
      rec.sample(local, static_cast<std::size_t>(run.breaks()));
      const auto& q = local.particles();  // owned and ghosts: a ghost is no free particle
      for (index_t i = 0; i < q.size(); ++i)
        if (q.motion[static_cast<std::size_t>(i)] == Motion::free)
          r.vmax = std::max(r.vmax, static_cast<double>(q.v.col(i).norm()));
    }
    progress(local, st);
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rec.close();
  r.close_books(run.energy());
  const double vmax = r.vmax;
  check(MPI_Allreduce(&vmax, &r.vmax, 1, MPI_DOUBLE, MPI_MAX, run.comm()), "MPI_Allreduce");
}

}  // namespace icedem::mpi
