#pragma once
// Runtime dispatch of the hot loops to a wider vector unit where the CPU has one (function
// multiversioning by hand): one binary built for the default x86-64 target (SSE2) runs its
// vectorised bond batch with AVX2 where the processor has it (docs/performance.md: 0.83 of the
// plate's step on one thread). An AVX-512 clone measured no faster than AVX2 on this project's
// machines (AMD EPYC, 256-bit units) and is not compiled.
//
// Bitwise: the clone computes the same IEEE operations in the same order. It is compiled with
// floating-point contraction off, so no product-sum becomes a fused multiply-add; division and
// square root are correctly rounded at every width. A run gives the same state hash on either
// path (tests/unit/core/test_dispatch.cpp checks it on a breaking bonded scene).
//
// ICEDEM_SIMD=sse2 (or baseline) in the environment keeps a process on the baseline (read
// once), avx2 or an empty value leaves it on what the CPU has, and cpu::set_simd_level() sets the
// level from a program or a benchmark: both for side-by-side timing. Any other value is refused
// (cpu::check_environment(), called by the Simulation constructor and the programs: an
// InputError naming it) rather than ignored.
// Builds that already target AVX2 or wider (-march=native), other compilers and other
// architectures compile no clones (ICEDEM_X86_DISPATCH is 0) and always run the one version.
#include <cstdlib>
#include <cstring>
#include <string>

#include "error.hpp"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX2__) && \
    !defined(ICEDEM_NO_DISPATCH) && !defined(__SANITIZE_ADDRESS__)
#define ICEDEM_X86_DISPATCH 1
#else
#define ICEDEM_X86_DISPATCH 0
#endif

#if ICEDEM_X86_DISPATCH
#define ICEDEM_TARGET_AVX2 __attribute__((target("avx2"), optimize("fp-contract=off")))
#endif

namespace icedem::cpu {

/// Vector levels a clone exists for, widest last.
enum class SimdLevel : int { baseline = 0, avx2 = 1 };

[[nodiscard]] inline const char* name(SimdLevel l) noexcept {
  switch (l) {
    case SimdLevel::avx2:
      return "avx2";
    default:
      return "sse2";
  }
}

namespace detail {
/// The widest level this CPU runs (baseline without dispatch).
[[nodiscard]] inline SimdLevel detect() noexcept {
#if ICEDEM_X86_DISPATCH
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return SimdLevel::avx2;
#endif
  return SimdLevel::baseline;
}
/// Whether v is a value of ICEDEM_SIMD this build knows.
[[nodiscard]] inline bool known_setting(const char* v) noexcept {
  for (const char* k : {"", "sse2", "baseline", "avx2"})
    if (std::strcmp(v, k) == 0) return true;
  return false;
}
/// The CPU's level, or the baseline when ICEDEM_SIMD says sse2 (avx2 or empty: no cap).
[[nodiscard]] inline SimdLevel initial() noexcept {
  SimdLevel l = detect();
  if (const char* e = std::getenv("ICEDEM_SIMD")) {
    SimdLevel cap = l;
    if (std::strcmp(e, "sse2") == 0 || std::strcmp(e, "baseline") == 0) cap = SimdLevel::baseline;
    if (static_cast<int>(cap) < static_cast<int>(l)) l = cap;
  }
  return l;
}
inline SimdLevel& current() noexcept {
  static SimdLevel l = initial();
  return l;
}
}  // namespace detail

/// Throws InputError when ICEDEM_SIMD holds a value this build does not know (it would
/// otherwise be ignored silently).
inline void check_environment() {
  const char* e = std::getenv("ICEDEM_SIMD");
  if (e && !detail::known_setting(e))
    throw InputError("ICEDEM_SIMD = '" + std::string(e) +
                     "': must be sse2 (or baseline: the SSE2 code), avx2 or empty (the widest unit "
                     "the CPU has)");
}

/// The widest level this CPU supports.
[[nodiscard]] inline SimdLevel supported() noexcept {
  static const SimdLevel l = detail::detect();
  return l;
}
/// The level the dispatched loops use now.
[[nodiscard]] inline SimdLevel simd_level() noexcept { return detail::current(); }
/// Caps the dispatched loops at l (not above what the CPU supports); returns the level set.
/// Not thread-safe against a running step: call it between runs.
inline SimdLevel set_simd_level(SimdLevel l) noexcept {
  if (static_cast<int>(l) > static_cast<int>(supported())) l = supported();
  detail::current() = l;
  return l;
}

}  // namespace icedem::cpu
