// Ice-load analysis on synthetic records with known answers.
#include <catch2/catch.hpp>
#include <icedem/core/random.hpp>
#include <icedem/ice_load.hpp>

using namespace icedem;

TEST_CASE("IEC-type load train: peaks, mean peak, period and spectrum recovered",
          "[unit][ice_load]") {
  // F(t) = Fmax (0.75 + 0.25 sin 2 pi f t) is the IEC 61400-3 form; use a sawtooth-like train of
  // breaking pulses instead (load builds up linearly, drops at failure) with noise, f = 1.25 Hz
  const double f = 1.25, Fmax = 40e3, dt = 1e-3, T = 8.0;
  std::vector<double> t, y;
  Rng rng(5);
  for (double s = 0; s < T; s += dt) {
    const double phase = std::fmod(s * f, 1.0);
    t.push_back(s);
    y.push_back(Fmax * phase + 500.0 * rng.uniform(-1, 1));
  }
  load::PeakOptions o;
  o.smooth_s = 0.02;
  o.min_prominence = 0.3;
  o.min_separation_s = 0.2;
  const auto st = load::analyse(t, y, o, 0.1, 10.0);
  // 10 complete ramps in 8 s; the last ramp (t in [7.2, 8)) does not reach its peak before the end
  REQUIRE(st.peaks.size() == 9);
  // each peak is at the end of a ramp: Fmax minus at most one sample's rise, plus noise (500 N)
  for (const auto& p : st.peaks) CHECK(p.value == Approx(Fmax).margin(600.0));
  CHECK(st.mean_peak == Approx(Fmax).margin(600.0));
  CHECK(st.mean_period == Approx(1.0 / f).epsilon(0.01));
  CHECK(st.frequency_peaks == Approx(f).epsilon(0.01));
  // the DFT grid is 1 / (4 T) = 0.03 Hz
  CHECK(st.frequency_spectrum == Approx(f).margin(0.04));
  CHECK(st.mean == Approx(Fmax / 2).epsilon(0.02));
}

TEST_CASE("piece sizes from the intact bond network", "[unit][ice_load]") {
  // 6 particles: 0-1-2 chain, 3-4 pair, 5 alone; the broken bond 2-3 separates the pieces
  const std::vector<index_t> a{0, 1, 2, 3}, b{1, 2, 3, 4};
  const std::vector<std::uint8_t> intact{1, 1, 0, 1};
  const auto sizes = load::piece_sizes(6, a, b, intact);
  REQUIRE(sizes == std::vector<index_t>{3, 2, 1});
}

TEST_CASE("peak detection rejects bad options and mismatched series", "[unit][ice_load]") {
  REQUIRE_THROWS_AS(load::find_peaks({0, 1}, {1}, {}), InputError);
  load::PeakOptions o;
  o.min_prominence = 2;
  REQUIRE_THROWS_AS(load::find_peaks({0, 1, 2}, {0, 1, 0}, o), InputError);
}
