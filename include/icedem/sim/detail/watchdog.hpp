#pragma once
// The non-finite watchdog: after a stage that wrote loads (or after the integration), a NaN or
// Inf anywhere stops the run with a message naming the step, the stage, the particle and, when
// one is to blame, its bond, and the last good checkpoint.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <sstream>
#include <string>
#include <type_traits>

#include "../../core/error.hpp"
#include "../../core/parallel.hpp"
#include "../../particles/particle_store.hpp"

namespace icedem::detail {

/// 1 if any of a[0, n) is an Inf or a NaN (all exponent bits set), else 0. Integer operations
/// only, so the loop vectorises (a floating-point test would not under -ftrapping-math), and
/// only those SSE2 has for 64-bit lanes (and, add, or; no 64-bit compare): the exponent field
/// plus one unit of it carries into the sign bit exactly when every exponent bit is set.
template <class S>
ICEDEM_INLINE int any_nonfinite(const S* a, std::int64_t n) {
  using U = std::conditional_t<sizeof(S) == 8, std::uint64_t, std::uint32_t>;
  constexpr U exponent = sizeof(S) == 8 ? U(0x7ff0000000000000ull) : U(0x7f800000u);
  constexpr U unit = exponent & ~(exponent << 1);  // the exponent field's lowest bit
  U acc = 0;
  for (std::int64_t i = 0; i < n; ++i) acc |= (std::bit_cast<U>(a[i]) & exponent) + unit;
  return static_cast<int>(acc >> (8 * sizeof(U) - 1));
}
/// Whether every entry of m is finite: blocks of 4096 values, on the team for large stores.
template <class S>
bool all_finite(const Mat3X<S>& m) {
  constexpr std::int64_t block = 4096;
  const S* const a = m.data();
  const std::int64_t n = m.size(), nb = (n + block - 1) / block;
  return parallel_max(n >= 3 * parallel_threshold, 0, nb, 0,
                      [&](std::int64_t q) ICEDEM_LAMBDA_INLINE {
                        const std::int64_t b = q * block;
                        return any_nonfinite(a + b, std::min(block, n - b));
                      }) == 0;
}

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
  if (all_finite(a) && all_finite(b) && (loads || all_finite(p.omega))) return;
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
