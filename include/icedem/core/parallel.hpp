#pragma once
// Thin OpenMP helpers. Without OpenMP everything runs serially and gives the same results.
#include <algorithm>
#include <cstdint>
#if defined(_OPENMP)
#include <omp.h>
#endif

namespace icedem {

/// Number of threads icedem loops use (OpenMP's setting; 1 without OpenMP).
inline int max_threads() noexcept {
#if defined(_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

/// Sets the number of threads for subsequent icedem loops (no-op without OpenMP).
inline void set_threads(int n) noexcept {
#if defined(_OPENMP)
  if (n > 0) omp_set_num_threads(n);
#else
  (void)n;
#endif
}

/// Loops shorter than this run serially: thread start-up would cost more than the work.
inline constexpr std::int64_t parallel_threshold = 2048;

/// Sums of the contact stages (elastic energy, viscous and friction dissipation, count).
struct StageSums {
  double el = 0, dv = 0, df = 0;
  std::int64_t count = 0;
};

// The per-step loops below never enter a parallel region to run serially: libgomp allocates a
// fresh team for every region that runs serialised (an `if` clause that is false, or a team of
// one), which was an allocation per region per step (docs/performance.md). A loop runs on the
// team when `parallel` is true and there is more than one thread.

/// for (i = b; i < e; ++i) f(i), on the team when `parallel`.
template <class F>
inline void parallel_for(bool parallel, std::int64_t b, std::int64_t e, F&& f) {
#if defined(_OPENMP)
  if (parallel && omp_get_max_threads() > 1) {
#pragma omp parallel for schedule(static)
    for (std::int64_t i = b; i < e; ++i) f(i);
    return;
  }
#endif
  (void)parallel;
  for (std::int64_t i = b; i < e; ++i) f(i);
}

/// init + sum of f(i) over [b, e), on the team when `parallel` (a reduction: the order of the
/// partial sums depends on the thread count, as with any OpenMP reduction).
template <class T, class F>
inline T parallel_sum(bool parallel, std::int64_t b, std::int64_t e, T init, F&& f) {
  T acc = init;
#if defined(_OPENMP)
  if (parallel && omp_get_max_threads() > 1) {
#pragma omp parallel for schedule(static) reduction(+ : acc)
    for (std::int64_t i = b; i < e; ++i) acc += f(i);
    return acc;
  }
#endif
  (void)parallel;
  for (std::int64_t i = b; i < e; ++i) acc += f(i);
  return acc;
}

/// max(init, f(i) over [b, e)), on the team when `parallel` (exact for any thread count).
template <class T, class F>
inline T parallel_max(bool parallel, std::int64_t b, std::int64_t e, T init, F&& f) {
  T acc = init;
#if defined(_OPENMP)
  if (parallel && omp_get_max_threads() > 1) {
#pragma omp parallel for schedule(static) reduction(max : acc)
    for (std::int64_t i = b; i < e; ++i) acc = std::max(acc, f(i));
    return acc;
  }
#endif
  (void)parallel;
  for (std::int64_t i = b; i < e; ++i) acc = std::max(acc, f(i));
  return acc;
}

/// f(i, sums) for i in [b, e), each thread accumulating into its own StageSums, added into
/// `out`; on the team when `parallel`.
template <class F>
inline void parallel_accumulate(bool parallel, std::int64_t b, std::int64_t e, StageSums& out,
                                F&& f) {
#if defined(_OPENMP)
  if (parallel && omp_get_max_threads() > 1) {
    double el = 0, dv = 0, df = 0;
    std::int64_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : el, dv, df, count)
    for (std::int64_t i = b; i < e; ++i) {
      StageSums s;
      f(i, s);
      el += s.el, dv += s.dv, df += s.df, count += s.count;
    }
    out.el += el, out.dv += dv, out.df += df, out.count += count;
    return;
  }
#endif
  (void)parallel;
  for (std::int64_t i = b; i < e; ++i) f(i, out);
}

}  // namespace icedem

#if defined(_OPENMP)
#define ICEDEM_PRAGMA(x) _Pragma(#x)
#define ICEDEM_OMP_FOR(n) ICEDEM_PRAGMA(omp parallel for schedule(static) if ((n) >= icedem::parallel_threshold))
#else
#define ICEDEM_OMP_FOR(n)
#endif
