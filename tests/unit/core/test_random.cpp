// The portable generator of core/random.hpp. SplitMix64's published outputs for seed 0 (Vigna's
// reference implementation) pin the bit stream, so every platform draws the same sequence; the
// maps to [0, 1), [a, b) and the normal are then checked by their moments.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/core/random.hpp>

using namespace icedem;

TEST_CASE("Rng is SplitMix64: the reference outputs for seed 0, and a restorable state",
          "[unit][core][random]") {
  Rng r(0);
  CHECK(r.next() == 0xE220A8397B1DCDAFull);
  CHECK(r.next() == 0x6E789E6AA1B965F4ull);
  CHECK(r.next() == 0x06C45D188009454Full);
  // the one-word state is all there is: restoring it replays the stream
  const std::uint64_t s = r.state();
  const std::uint64_t x = r.next();
  r.set_state(s);
  CHECK(r.next() == x);
}

TEST_CASE("Rng maps: uniform on 0 to 1 and on a to b, normal with mean 0 and variance 1",
          "[unit][core][random]") {
  Rng r(7);
  constexpr int n = 100000;
  double su = 0, sn = 0, sn2 = 0;
  bool in_range = true, ab_in_range = true;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    in_range = in_range && u >= 0.0 && u < 1.0;
    su += u;
    const double v = r.uniform(-2.0, 3.0);
    ab_in_range = ab_in_range && v >= -2.0 && v < 3.0;
    const double z = r.normal();
    sn += z, sn2 += z * z;
  }
  CHECK(in_range);
  CHECK(ab_in_range);
  // standard errors over 1e5 draws: uniform mean 0.289 / 316 = 9.1e-4, normal mean 3.2e-3,
  // normal variance sqrt(2 / n) = 4.5e-3; bounds at 4 standard errors
  CHECK(su / n == Approx(0.5).margin(4 * 9.1e-4));
  CHECK(sn / n == Approx(0.0).margin(4 * 3.2e-3));
  CHECK(sn2 / n == Approx(1.0).margin(4 * 4.5e-3));
}
