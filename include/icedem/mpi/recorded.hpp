#pragma once
// A Simulation built whole on every rank, run distributed (distribute), and the recorded time
// loop of scene::run_recorded (scene/level_ice.hpp) for such a run: the structures' loads,
// summed over the ranks in id order after every step, accumulated and sampled on every rank
// alike (a recorder given no file on the ranks that do not write), the fastest free particle
// over all ranks, the energy ledger of the whole run before and after, checkpoints that restart
// on any rank count, and a hook after each step's records (frames of the gathered run).
// Collective: every rank calls them with the same arguments.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "../analysis/load_recorder.hpp"
#include "../domain/decomposition.hpp"
#include "../scene/level_ice.hpp"
#include "bonded_run.hpp"
#include "launch.hpp"

namespace icedem::mpi {

/// What a run built whole needs of a halo: its longest bond with `stretch` of slack (1.05: 5 %
/// beyond its length now), the contact range 2 r_max, and `motion` [m] of travel of both ends
/// between migrations (the skin's share).
template <class Sim>
domain::HaloNeeds halo_needs(const Sim& whole, double stretch, double motion) {
  const auto& p = whole.particles();
  const auto& b = whole.bonds();
  double longest = 0;
  for (std::size_t k = 0; k < b.a.size(); ++k)
    longest = std::max(longest, static_cast<double>((p.x.col(b.b[k]) - p.x.col(b.a[k])).norm()));
  const double rmax = p.size() > 0 ? static_cast<double>(p.radius.maxCoeff()) : 0.0;
  return {stretch * longest, 2 * rmax, motion};
}

/// A Simulation built alike on every rank of comm (the same particles, bonds and bond fields:
/// initialize() it first where the bonds draw a strength scatter), shared out by recursive
/// bisection of its positions and run as a BondedRun: make builds each rank's Simulation (the
/// same policies, parameters and structures as `whole`), a migration every `migrate_every`
/// steps, a re-partition when the imbalance passes `rebalance` (0: never). Collective.
template <class Sim>
std::unique_ptr<BondedRun<Sim>> distribute(const Sim& whole, typename BondedRun<Sim>::Make make,
                                           const domain::HaloNeeds& needs,
                                           std::int64_t migrate_every, double rebalance,
                                           MPI_Comm comm) {
  const auto& p = whole.particles();
  const auto d = domain::Decomposition::rcb(p.x.template cast<double>(), size_of(comm));
  auto share = share_of(p, whole.bonds(), d, rank_of(comm));
  auto run = std::make_unique<BondedRun<Sim>>(std::move(share.particles), std::move(share.bonds),
                                              std::move(make), d, needs.width(), needs,
                                              migrate_every, comm);
  run->set_rebalance(rebalance);
  return run;
}

/// Checkpoints and frames of run_recorded (all optional).
template <class Sim>
struct RecordedHooks {
  std::int64_t checkpoint_every = 0;  ///< steps between checkpoints (0: none)
  std::filesystem::path checkpoint;   ///< their file, written atomically (save_checkpoint)
  /// The caller's part of a checkpoint (rank 0's counts): taken in the step it is written in,
  /// after the step and before its records, as a serial Simulation's checkpoint is.
  std::function<std::string()> payload;
  /// The run was restarted from such a checkpoint (the recorder and the RunResult restored from
  /// its payload): the step it was taken in is recorded first.
  bool resumed = false;
  /// After each step's records (frames of the gathered run; collective).
  std::function<void(BondedRun<Sim>&, std::int64_t)> after_records;
  /// Between steps, after the progress (open boundaries: apply_open_boundaries; collective);
  /// on a resume also after the checkpoint step's records, as scene::run_recorded does.
  std::function<void(BondedRun<Sim>&)> between;
};

/// Steps the run to step `steps` (from its own count), dt a step; rec accumulates every step
/// and samples every `every` (with the run's break count); progress(local Simulation, step)
/// after every step; r gets the wall time, the fastest free particle at the samples (all
/// ranks) and the ledger's books.
template <class Sim, class Progress>
void run_recorded(BondedRun<Sim>& run, std::int64_t steps, double dt, std::int64_t every,
                  load::LoadRecorder& rec, scene::RunResult& r, Progress&& progress,
                  const RecordedHooks<Sim>& hooks = {}) {
  using S = typename Sim::scalar;
  // the fastest free particle over all ranks (max: taken again any time, the same)
  auto vmax_all = [&] {
    const double mine = r.vmax;
    check(MPI_Allreduce(&mine, &r.vmax, 1, MPI_DOUBLE, MPI_MAX, run.comm()), "MPI_Allreduce");
  };
  auto records = [&](std::int64_t st) {
    const Sim& local = run.local();
    rec.accumulate(local);
    if (st % every == 0) {
      rec.sample(local, static_cast<std::size_t>(run.breaks()));
      const auto& q = local.particles();  // owned and ghosts: a ghost is no free particle
      for (index_t i = 0; i < q.size(); ++i)
        if (q.motion[static_cast<std::size_t>(i)] == Motion::free)
          r.vmax = std::max(r.vmax, static_cast<double>(q.v.col(i).norm()));
    }
    if (hooks.after_records) hooks.after_records(run, st);
  };
  if (hooks.resumed) {
    records(run.steps());
    if (hooks.between) hooks.between(run);
  } else {
    r.vmax = 0;
    r.energy_start = run.energy();
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t st = run.steps() + 1; st <= steps; ++st) {
    run.run(1, static_cast<S>(dt));
    if (hooks.checkpoint_every > 0 && st % hooks.checkpoint_every == 0) {
      vmax_all();  // the payload (rank 0's) carries the whole run's
      run.save_checkpoint(hooks.checkpoint, hooks.payload ? hooks.payload() : std::string{});
    }
    records(st);
    progress(run.local(), st);
    if (hooks.between) hooks.between(run);
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rec.close();
  r.close_books(run.energy());
  vmax_all();
}

}  // namespace icedem::mpi
