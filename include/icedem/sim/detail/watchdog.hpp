#pragma once
// The non-finite watchdog: after a stage that wrote loads (or after the integration), a NaN or
// Inf anywhere stops the run with a message naming the step, the stage, the particle and, when
// one is to blame, its bond, and the last good checkpoint.
#include <cstdint>
#include <sstream>
#include <string>

#include "../../core/error.hpp"
#include "../../particles/particle_store.hpp"

namespace icedem::detail {

/// Where the run stands, for the message.
struct WatchdogContext {
  std::int64_t step = 0;
  double time = 0;
  std::int64_t last_checkpoint_step = -1;
  const std::string* checkpoint_path = nullptr;
};

/// Throws SimulationError if a load (loads = true: f, torque) or the state (x, v, omega) is
/// not finite. bad_bond(i) names a bond of particle i with non-finite loads, or -1.
template <class S, class BadBond>
void watchdog(const ParticleStore<S>& p, const char* stage, bool loads, const WatchdogContext& c,
              BadBond&& bad_bond) {
  const Mat3X<S>& a = loads ? p.f : p.x;
  const Mat3X<S>& b = loads ? p.torque : p.v;
  if (a.allFinite() && b.allFinite() && (loads || p.omega.allFinite())) return;
  auto bad = [&](index_t i) {
    return !a.col(i).allFinite() || !b.col(i).allFinite() ||
           (!loads && !p.omega.col(i).allFinite());
  };
  auto bad_state = [&](index_t i) {
    return !p.x.col(i).allFinite() || !p.v.col(i).allFinite() || !p.omega.col(i).allFinite();
  };
  // a non-finite load spreads to the partners of its source within the stage: name the
  // particle whose own state is non-finite when there is one
  index_t first = -1;
  for (index_t i = 0; i < p.size() && first < 0; ++i)
    if (bad(i) && (!loads || bad_state(i))) first = i;
  for (index_t i = first < 0 ? 0 : first; i < p.size(); ++i) {
    if (!bad(i)) continue;
    std::ostringstream os;
    os << "non-finite " << (loads ? "load" : "state") << " at step " << c.step + (loads ? 1 : 0)
       << " (t = " << c.time << " s) in stage '" << stage << "': particle id "
       << p.id[static_cast<std::size_t>(i)] << " (index " << i << ")";
    const index_t k = bad_bond(i);
    if (k >= 0) os << ", bond " << k;
    if (c.last_checkpoint_step >= 0 && c.checkpoint_path)
      os << "; last good checkpoint: " << *c.checkpoint_path << " (step " << c.last_checkpoint_step
         << ")";
    throw SimulationError(os.str());
  }
}

}  // namespace icedem::detail
