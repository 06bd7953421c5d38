#pragma once
// --checkpoint-every N and --restart FILE for the example programs (docs/checkpoint.md).
//
// With --checkpoint-every N the simulation writes <out>/checkpoint.ickp every N steps, atomically
// and only after the step passed the non-finite watchdog: if a run dies (or the watchdog stops
// it), the file is the last good state. --restart FILE loads such a file into the freshly built
// scene (same options, so the same configuration) and the run goes on from the step it holds,
// bitwise as if it had never stopped. The time series (CSV) and summary of a restarted run
// cover the steps after the restart.
#include <cstdint>
#include <filesystem>
#include <string>

#include "cli.hpp"

namespace icedem::cli {

/// Declares --checkpoint-every and --restart.
inline void add_checkpoint_options(Options& o) {
  o.add("checkpoint-every", "0",
        "write <out>/checkpoint.ickp every N steps (0: never); the last good state survives a "
        "crash");
  o.add("restart", "", "continue from this checkpoint file (written by the same options)");
}

/// Applies both options to a freshly built simulation; returns the step it starts from (0, or
/// the checkpoint's step). A missing or bad restart file is bad input (exit status 2).
template <class Sim>
std::int64_t apply_checkpointing(const Options& o, Sim& sim, const std::filesystem::path& out) {
  const auto every = static_cast<std::int64_t>(o.integer("checkpoint-every", 0, 1000000000000));
  if (every > 0) {
    std::filesystem::create_directories(out);
    sim.options().checkpoint_every = every;
    sim.options().checkpoint_path = (out / "checkpoint.ickp").string();
  }
  const std::string file = o.str("restart");
  if (!file.empty()) {
    try {
      sim.load_checkpoint(file);
    } catch (const icedem::FormatError& e) {
      throw UsageError(std::string("--restart: ") + e.what());
    }
  }
  return sim.steps();
}

}  // namespace icedem::cli
