#pragma once
// The ice programs under mpirun (cone_ice, multi_leg; docs/distributed.md): the scene's
// Simulation, built whole on every rank, run distributed on MPI_COMM_WORLD with its recorder,
// frames and checkpoints, then gathered on rank 0 for the report. Needs icedem::mpi
// (ICEDEM_EXAMPLE_MPI).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <icedem/mpi/open_boundaries.hpp>
#include <icedem/mpi/recorded.hpp>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/checkpointing.hpp"
#include "common/ice_options.hpp"
#include "common/ranks.hpp"

namespace icedem::cli {

/// The part of a distributed program on this rank: MPI starts (after every rank has parsed its
/// options: bad input exits 2 before), every rank has prepared <out> (stale temporary files
/// cleared) before any rank writes into it, and a failure on one rank stops every rank with
/// that rank's message (MPI_Abort: 2 for bad input, 1 otherwise) instead of leaving the others
/// waiting in a collective. Returns body()'s status.
template <class Body>
int run_ranks(const char* program, Body&& body) {
  mpi::Session session;
  mpi::check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
  try {
    return body();
  } catch (const std::exception& e) {
    const bool input =
        dynamic_cast<const UsageError*>(&e) || dynamic_cast<const icedem::InputError*>(&e);
    std::cerr << program << ": rank " << world_rank() << ": " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, input ? 2 : 1);
  }
  return 1;
}

/// How one distributed run of an ice program is recorded.
struct DistributedRecord {
  std::string label;          ///< progress lines ("cone", "jacket", "isolated")
  std::size_t structure = 0;  ///< whose F_x the progress lines show
  bool checkpoints = false;   ///< this run takes --checkpoint-every and --restart
  bool frames = false;        ///< this run writes --vtk-every frames into sc.out
  /// The compliant mounts' recorders (sampled with the loads; a checkpoint carries each under
  /// its key).
  std::vector<std::pair<std::string, load::ResponseRecorder*>> responses;
};

/// Runs sim (built whole on every rank, its bond fields drawn: initialize() it first) on every
/// rank of MPI_COMM_WORLD, shared out by recursive bisection: make builds each rank's
/// Simulation (the same policies and structures, and options().configuration for the
/// checkpoints). The structures' loads go into rec on every rank alike (rank 0's writes);
/// checkpoints (<out>/checkpoint.ickp) hold the records so far and restart on any rank count;
/// frames are written by rank 0 from the gathered run. Afterwards rank 0's sim is the whole run
/// gathered (what the report reads) and true is returned; the other ranks get false. start:
/// the step the run started from (a restart's). boundaries: --inflow's sheet inflow and
/// outflow (none: a closed sheet). Collective.
template <class Sim>
bool run_distributed(const Options& o, const IceScene& sc, std::unique_ptr<Sim>& sim,
                     typename mpi::BondedRun<Sim>::Make make, const StepPlan& plan,
                     load::LoadRecorder& rec, scene::RunResult& r, std::int64_t& start,
                     const DistributedRecord& how,
                     const std::optional<std::pair<scene::SheetInflow, scene::SheetOutflow>>&
                         boundaries = std::nullopt) {
  const MPI_Comm comm = MPI_COMM_WORLD;
  const int me = mpi::rank_of(comm), np = mpi::size_of(comm);
  // the halo: the longest bond (5 % of stretch beyond its length now) or the contact range, and
  // 0.4 r_max of motion (both spheres) between migrations every 25 steps: pieces up to 16 m/s
  // at dt = 2.5e-5 s; a faster run is refused by name
  const std::int64_t migrate_every = 25;
  const auto needs =
      mpi::halo_needs(*sim, 1.05, 0.4 * static_cast<double>(sim->particles().radius.maxCoeff()));
  const std::string file = how.checkpoints ? o.str("restart") : std::string();
  std::unique_ptr<mpi::BondedRun<Sim>> run;
  if (!file.empty()) {
    try {
      run = mpi::BondedRun<Sim>::from_checkpoint(file, make, std::nullopt, needs.width(), needs,
                                                 migrate_every, comm);
      restore_records(run->restored_payload(), rec, r);
      for (const auto& [key, resp] : how.responses)
        restore_response(run->restored_payload(), *resp, key);
    } catch (const icedem::FormatError& e) {
      throw UsageError(std::string("--restart: ") + e.what());
    }
    run->set_rebalance(1.1);
  } else {
    run = mpi::distribute(*sim, make, needs, migrate_every, 1.1, comm);  // the sheet drifts
  }
  start = run->steps();
  mpi::RecordedHooks<Sim> hooks;
  hooks.resumed = start > 0;
  const auto every = how.checkpoints ? o.integer("checkpoint-every", 0, 1000000000000) : 0;
  if (every > 0) {
    if (me == 0) std::filesystem::create_directories(sc.out);
    hooks.checkpoint_every = every;
    hooks.checkpoint = sc.out / "checkpoint.ickp";
    hooks.payload = [&rec, &r, &how] {
      Payload p;
      p.put("recorder", rec.state());
      p.put("run", r.state());
      for (const auto& [key, resp] : how.responses) p.put(key, resp->state());
      return p.str();
    };
  }
  std::optional<io::FrameSeries<Sim>> frames;
  const bool framed = how.frames && sc.vtk_every > 0;
  if (framed) {
    // rank 0 writes the frames of the gathered run (a restart continues the collections)
    auto now = start > 0 ? run->gather_whole() : nullptr;
    if (me == 0) frames.emplace(sc.out, sc.vtk_every, start > 0 ? *now : *sim, start > 0);
  }
  hooks.after_records = [&](mpi::BondedRun<Sim>& rn, std::int64_t st) {
    // the mounts are the same on every rank: each records, rank 0's writes
    if (st % plan.every == 0)
      for (const auto& resp : how.responses) resp.second->sample(rn.local());
    if (!framed || st % sc.vtk_every != 0) return;
    auto whole = rn.gather_whole();
    if (whole) frames->maybe(*whole);
  };
  if (boundaries)
    hooks.between = [&boundaries](mpi::BondedRun<Sim>& rn) {
      mpi::apply_open_boundaries(rn, boundaries->first, boundaries->second);
    };
  if (!sc.quiet && me == 0)
    info() << how.label << ": " << np << " ranks"
           << (start > 0 ? ", restarted at step " + std::to_string(start) : std::string()) << "\n";
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t report = std::max<std::int64_t>(1, plan.steps / 20);
  mpi::run_recorded(
      *run, plan.steps, plan.dt.dt, plan.every, rec, r,
      [&](const Sim& local, std::int64_t st) {
        if (sc.quiet || me != 0 || st % report != 0) return;
        std::cerr << "  " << how.label << ": t = " << local.time()
                  << " s, F_x = " << local.structure(how.structure).force.x() << " N, "
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
                  << " s wall, " << np << " ranks\n";
      },
      hooks);
  if (!sc.quiet && me == 0)
    info() << how.label << ": " << run->repartitions() << " re-partitions, imbalance "
           << run->imbalance() << " at the last migration\n";
  auto whole = run->gather_whole();
  if (me != 0) return false;
  sim = std::move(whole);
  return true;
}

}  // namespace icedem::cli
