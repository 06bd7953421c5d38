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

TEST_CASE("event failure modes: the breaks about each peak, outside the crushing zone",
          "[unit][ice_load]") {
  auto crack = [](double t, double x, double y, BreakMode m) {
    CrackEvent e{};
    e.time = t, e.position = Vec3<double>(x, y, 0.0), e.mode = m;
    return e;
  };
  const std::vector<load::Peak> peaks{{1.0, 10e3}, {2.0, 20e3}};
  // axis at (0.5, 0), r_min 1 m, window 10 ms
  const std::vector<CrackEvent> cracks{
      crack(0.990, 2.0, 0.0, BreakMode::tensile),   // at the window's left edge: in (event 1)
      crack(0.995, 0.5, 0.9, BreakMode::shear),     // 0.9 m from the axis: crushing zone, out
      crack(1.000, 0.5, -1.0, BreakMode::shear),    // exactly r_min: in (event 1)
      crack(1.011, 3.0, 0.0, BreakMode::tensile),   // 11 ms after: out
      crack(1.5, 3.0, 0.0, BreakMode::tensile),     // between the events: out
      crack(1.995, -1.0, 0.0, BreakMode::tensile),  // event 2
      crack(2.0, -1.0, 0.0, BreakMode::none),       // no mode (never logged so): out
      crack(2.010, 0.5, 4.0, BreakMode::shear),     // right edge: in (event 2)
  };
  const auto m = load::event_failure_modes(cracks, peaks, 0.010, 0.5, 0.0, 1.0);
  REQUIRE(m.size() == 2);
  CHECK(m[0].tensile == 1);
  CHECK(m[0].shear == 1);
  CHECK(m[1].tensile == 1);
  CHECK(m[1].shear == 1);
  CHECK(load::event_failure_modes(cracks, {}, 0.01, 0, 0, 1).empty());
  // bad input names the value
  CHECK_THROWS_WITH(load::event_failure_modes(cracks, peaks, -1.0, 0, 0, 1),
                    Catch::Contains("event window [s] = -1"));
  CHECK_THROWS_WITH(load::event_failure_modes(cracks, peaks, 0.01, 0, 0, std::nan("")),
                    Catch::Contains("event r_min [m] = nan"));
  CHECK_THROWS_AS(load::event_failure_modes(cracks, {{2.0, 1}, {1.0, 1}}, 0.01, 0, 0, 1),
                  InputError);
}

TEST_CASE("event failure modes: the binary search agrees with a brute-force twin",
          "[unit][ice_load]") {
  Rng rng(11);
  std::vector<load::Peak> peaks;
  for (double t = 0.3; t < 10; t += rng.uniform(0.05, 0.6)) peaks.push_back({t, 1.0});
  std::vector<CrackEvent> cracks;
  double t = 0;
  for (int k = 0; k < 5000; ++k) {
    t += rng.uniform(0.0, 0.004);
    CrackEvent e{};
    e.time = t;
    e.position = Vec3<double>(rng.uniform(-3, 3), rng.uniform(-3, 3), 0);
    e.mode = rng.uniform(0, 1) < 0.4 ? BreakMode::tensile : BreakMode::shear;
    cracks.push_back(e);
  }
  // a window wider than the closest peaks' half spacing, so that some breaks count twice
  for (double w : {0.0, 0.0125, 0.04}) {
    const auto m = load::event_failure_modes(cracks, peaks, w, 0.2, -0.1, 0.8);
    for (std::size_t p = 0; p < peaks.size(); ++p) {
      std::size_t nt = 0, ns = 0;
      for (const auto& c : cracks) {
        if (std::hypot(c.position.x() - 0.2, c.position.y() + 0.1) < 0.8) continue;
        if (std::abs(c.time - peaks[p].time) > w) continue;
        ++(c.mode == BreakMode::tensile ? nt : ns);
      }
      CHECK(m[p].tensile == nt);
      CHECK(m[p].shear == ns);
    }
  }
}
