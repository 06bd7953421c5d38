// Runtime dispatch (core/dispatch.hpp) and the watchdog's vectorised finite scan: the AVX2 clone
// of the bond update gives the same bits as the baseline, on one bond chunk and over a whole
// breaking run on 1 and 2 threads; the scan finds every Inf and NaN wherever it sits.
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdlib>
#include <icedem/core/dispatch.hpp>
#include <icedem/core/parallel.hpp>
#include <icedem/scene/plate.hpp>
#include <icedem/sim/detail/watchdog.hpp>
#include <limits>
#include <string>

using namespace icedem;

namespace {
struct Restore {  // the dispatch level and thread count a test changed
  cpu::SimdLevel level = cpu::simd_level();
  int threads = max_threads();
  ~Restore() {
    cpu::set_simd_level(level);
    set_threads(threads);
  }
};

// A small benchmark plate (shared/reference/benchmark_plate.md) indented far enough that bonds
// break: 24 x 12 x 2 spheres, 500 steps.
struct Run {
  std::uint64_t hash;
  index_t broken;
};
Run indent(cpu::SimdLevel level, int threads) {
  cpu::set_simd_level(level);
  set_threads(threads);
  plate::Spec s;
  s.nx = 24, s.ny = 12, s.nz = 2;
  auto sim = plate::make(s);
  const index_t intact0 = sim.bonds().count_intact();
  sim.run(500, s.dt);
  return {sim.state_hash(), intact0 - sim.bonds().count_intact()};
}
}  // namespace

TEST_CASE("dispatch: the AVX2 bond update gives the baseline's state hash bit for bit",
          "[unit][core][dispatch]") {
  const Restore restore;
  const Run base1 = indent(cpu::SimdLevel::baseline, 1);
  // the run must exercise breakage (the scatter and the criterion), not only elastic updates
  CHECK(base1.broken >= 10);
  const Run base2 = indent(cpu::SimdLevel::baseline, 2);
  CHECK(base2.hash == base1.hash);
  if (cpu::supported() != cpu::SimdLevel::avx2) {
    WARN("this CPU (or build) has no AVX2 clone: only the baseline was run");
    return;
  }
  for (const int threads : {1, 2}) {
    INFO("threads " << threads);
    const Run wide = indent(cpu::SimdLevel::avx2, threads);
    CHECK(wide.broken == base1.broken);
    CHECK(wide.hash == base1.hash);
  }
}

TEST_CASE("dispatch: ICEDEM_SIMD levels and set_simd_level stay within what the CPU has",
          "[unit][core][dispatch]") {
  const Restore restore;
  CHECK(cpu::set_simd_level(cpu::SimdLevel::baseline) == cpu::SimdLevel::baseline);
  CHECK(cpu::simd_level() == cpu::SimdLevel::baseline);
  CHECK(cpu::set_simd_level(cpu::SimdLevel::avx2) == cpu::supported());
  CHECK(std::string(cpu::name(cpu::SimdLevel::baseline)) == "sse2");
  CHECK(std::string(cpu::name(cpu::SimdLevel::avx2)) == "avx2");
}

TEST_CASE("dispatch: an ICEDEM_SIMD value the build does not know is refused, not ignored",
          "[unit][core][dispatch]") {
  const char* was = std::getenv("ICEDEM_SIMD");
  const std::string saved = was ? was : "";
  for (const char* ok : {"sse2", "baseline", "avx2", ""}) {
    ::setenv("ICEDEM_SIMD", ok, 1);
    CHECK_NOTHROW(cpu::check_environment());
  }
  ::setenv("ICEDEM_SIMD", "avx512", 1);
  CHECK_THROWS_WITH(cpu::check_environment(),
                    Catch::Matchers::Contains("ICEDEM_SIMD = 'avx512': must be sse2"));
  // and a simulation refuses to start under it
  plate::Spec sp;
  sp.nx = 4, sp.ny = 4, sp.nz = 2;
  CHECK_THROWS_AS(plate::make(sp), InputError);
  if (was)
    ::setenv("ICEDEM_SIMD", saved.c_str(), 1);
  else
    ::unsetenv("ICEDEM_SIMD");
  CHECK_NOTHROW(cpu::check_environment());
}

TEMPLATE_TEST_CASE("watchdog scan: all_finite finds one Inf or NaN anywhere, passes extremes",
                   "[unit][core][watchdog]", double, float) {
  using S = TestType;
  const Restore restore;
  for (const int threads : {1, 2}) {
    set_threads(threads);
    // 3 x 7001 = 21 003 values: six blocks of 4096 and a short one, on the team
    Mat3X<S> m = Mat3X<S>::Constant(3, 7001, S(1.5));
    m(0, 0) = std::numeric_limits<S>::max();
    m(1, 0) = -std::numeric_limits<S>::max();
    m(2, 0) = std::numeric_limits<S>::denorm_min();
    m(0, 1) = S(-0.0);
    m(1, 1) = std::numeric_limits<S>::min();
    CHECK(detail::all_finite(m));
    const S bad[] = {std::numeric_limits<S>::infinity(), -std::numeric_limits<S>::infinity(),
                     std::numeric_limits<S>::quiet_NaN(), -std::numeric_limits<S>::quiet_NaN(),
                     std::numeric_limits<S>::signaling_NaN()};
    for (const Eigen::Index at : {Eigen::Index{0}, Eigen::Index{4095}, Eigen::Index{4096},
                                  Eigen::Index{12345}, m.size() - 1})
      for (const S v : bad) {
        Mat3X<S> w = m;
        w.data()[at] = v;
        INFO("threads " << threads << ", value " << v << " at " << at);
        CHECK_FALSE(detail::all_finite(w));
      }
    // a short store (serial path)
    Mat3X<S> small = Mat3X<S>::Zero(3, 4);
    CHECK(detail::all_finite(small));
    small(2, 3) = std::numeric_limits<S>::quiet_NaN();
    CHECK_FALSE(detail::all_finite(small));
    CHECK(detail::all_finite(Mat3X<S>(3, 0)));
  }
}
