// The OpenMP helpers of core/parallel.hpp on 1 and 2 threads, with and without the team: every
// index visited exactly once, and sums of integers (exact in double below 2^53) and maxima equal
// to the serial ones whatever the thread count.
#include <catch2/catch.hpp>
#include <cstdint>
#include <icedem/core/parallel.hpp>
#include <vector>

using namespace icedem;

namespace {
struct Threads {  // restores the thread count a test changed
  int saved = max_threads();
  ~Threads() { set_threads(saved); }
};
}  // namespace

TEST_CASE("parallel_for, parallel_sum, parallel_max, parallel_accumulate on 1 and 2 threads",
          "[unit][core][parallel]") {
  const Threads restore;
  constexpr std::int64_t n = 10007;  // prime: the static schedule leaves unequal chunks
  for (const int threads : {1, 2}) {
    set_threads(threads);
    for (const bool team : {false, true}) {
      INFO("threads " << threads << ", on the team " << team);
      std::vector<int> hits(static_cast<std::size_t>(n), 0);
      parallel_for(team, 0, n, [&](std::int64_t i) { ++hits[static_cast<std::size_t>(i)]; });
      bool once = true;
      for (const int h : hits) once = once && h == 1;
      CHECK(once);

      const double sum =
          parallel_sum(team, 3, n, 0.5, [](std::int64_t i) { return static_cast<double>(i); });
      // 0.5 + sum_{i=3}^{n-1} i, every partial sum an integer (+0.5) below 2^53: exact
      CHECK(sum == 0.5 + static_cast<double>((n - 1) * n / 2 - 3));

      const std::int64_t mx =
          parallel_max(team, 0, n, std::int64_t{-1}, [](std::int64_t i) { return (i * 7919) % n; });
      CHECK(mx == n - 1);
      CHECK(parallel_max(team, 0, 0, -5.0, [](std::int64_t) { return 1.0; }) == -5.0);

      StageSums out;
      out.el = 1.0;
      parallel_accumulate(team, 0, n, out, [](std::int64_t i, StageSums& s) {
        s.el += 1.0, s.dv += 2.0, s.df += static_cast<double>(i % 3), ++s.count;
      });
      CHECK(out.el == 1.0 + static_cast<double>(n));
      CHECK(out.dv == 2.0 * static_cast<double>(n));
      CHECK(out.df == static_cast<double>((n / 3) * 3 + 1));  // 0,1,2 repeating; n % 3 = 2
      CHECK(out.count == n);
    }
  }
}
