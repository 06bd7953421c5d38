#pragma once
// --checkpoint-every N and --restart FILE for the example programs (docs/checkpoint.md).
//
// With --checkpoint-every N the simulation writes <out>/checkpoint.ickp every N steps, atomically
// and only after the step passed the non-finite watchdog: if a run dies (or the watchdog stops
// it), the file is the last good state. --restart FILE loads such a file into the freshly built
// scene and the run goes on from the step it holds, bitwise as if it had never stopped.
//
// The checkpoint carries the run's configuration (every option that shapes the state, as
// "--name = value" lines, and what the program derived from them): a restart with another
// configuration is refused naming the first option that differs. It also carries the program's
// own history (a Payload: the CSV rows written so far, the series its results come from), so a
// restarted run's CSV and summary cover the whole run.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cli.hpp"

namespace icedem::cli {

/// Declares --checkpoint-every and --restart.
inline void add_checkpoint_options(Options& o) {
  o.add("checkpoint-every", "0",
        "write <out>/checkpoint.ickp every N steps (0: never); the last good state survives a "
        "crash",
        within(0, 1e12));
  o.add("restart", "",
        "continue from this checkpoint file (written by the same options; --duration, the "
        "output cadence and --threads may change)");
}

/// Named byte strings, the program's part of a checkpoint: [u32 key length, key, u64 length,
/// bytes] repeated.
class Payload {
 public:
  void put(const std::string& key, const std::string& bytes) { items_[key] = bytes; }
  void put(const std::string& key, const std::vector<double>& v) {
    std::string b(v.size() * sizeof(double), '\0');
    if (!v.empty()) std::memcpy(b.data(), v.data(), b.size());
    items_[key] = std::move(b);
  }
  [[nodiscard]] std::string str() const {
    std::string s;
    for (const auto& [k, v] : items_) {
      const auto kl = static_cast<std::uint32_t>(k.size());
      const auto vl = static_cast<std::uint64_t>(v.size());
      s.append(reinterpret_cast<const char*>(&kl), sizeof kl);
      s += k;
      s.append(reinterpret_cast<const char*>(&vl), sizeof vl);
      s += v;
    }
    return s;
  }
  /// Parses what str() wrote; a damaged payload is bad input (--restart).
  static Payload parse(const std::string& s) {
    Payload p;
    std::size_t i = 0;
    auto bad = [] { throw UsageError("--restart: the checkpoint's program payload is damaged"); };
    while (i < s.size()) {
      std::uint32_t kl = 0;
      std::uint64_t vl = 0;
      if (s.size() - i < sizeof kl) bad();
      std::memcpy(&kl, s.data() + i, sizeof kl);
      i += sizeof kl;
      if (s.size() - i < kl) bad();
      const std::string k = s.substr(i, kl);
      i += kl;
      if (s.size() - i < sizeof vl) bad();
      std::memcpy(&vl, s.data() + i, sizeof vl);
      i += sizeof vl;
      if (s.size() - i < vl) bad();
      p.items_[k] = s.substr(i, static_cast<std::size_t>(vl));
      i += static_cast<std::size_t>(vl);
    }
    return p;
  }
  [[nodiscard]] bool has(const std::string& key) const { return items_.count(key) > 0; }
  [[nodiscard]] const std::string& get(const std::string& key) const {
    const auto it = items_.find(key);
    if (it == items_.end())
      throw UsageError("--restart: the checkpoint's program payload has no '" + key +
                       "' (written by another program)");
    return it->second;
  }
  [[nodiscard]] std::vector<double> doubles(const std::string& key) const {
    const std::string& b = get(key);
    if (b.size() % sizeof(double)) throw UsageError("--restart: payload '" + key + "' is damaged");
    std::vector<double> v(b.size() / sizeof(double));
    if (!v.empty()) std::memcpy(v.data(), b.data(), b.size());
    return v;
  }

 private:
  std::map<std::string, std::string> items_;
};

/// Applies both options to a freshly built simulation: the configuration it must be restarted
/// with, the payload every checkpoint carries (payload() returns it), the periodic checkpoint,
/// and a restart. Returns the step the run starts from (0, or the checkpoint's). A missing,
/// damaged or mismatched restart file is bad input (exit status 2).
template <class Sim>
std::int64_t apply_checkpointing(const Options& o, Sim& sim, const std::filesystem::path& out,
                                 std::string configuration,
                                 std::function<std::string()> payload = {}) {
  const auto every = static_cast<std::int64_t>(o.integer("checkpoint-every", 0, 1000000000000));
  sim.options().configuration = std::move(configuration);
  sim.options().checkpoint_payload = std::move(payload);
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
