// The load recorder (analysis/load_recorder.hpp) on a fake simulation: each row is the exact
// mean of the structure's force and moment over its step group, rows go to one CSV per
// structure (read back bitwise with io::read_csv) and to the in-memory series; an empty path
// writes no file. The breaking-cycle analysis of analysis/ice_load.hpp: the options from (h, v),
// analyse_breaking ignores the samples before t_from and takes |y| on request, and
// broken_pieces counts the pieces of two or more spheres beside the largest (the sheet) and
// sizes them as sqrt(mean count / layers) d.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <icedem/analysis/ice_load.hpp>
#include <icedem/analysis/load_recorder.hpp>
#include <icedem/io/csv.hpp>
#include <vector>

using namespace icedem;
namespace fs = std::filesystem;

namespace {

using V = Vec3<double>;

/// What LoadRecorder reads of a structure and a simulation.
struct FakeStructure {
  V force = V::Zero(), moment = V::Zero();
  index_t contacts = 0;
};
struct FakeSim {
  std::vector<FakeStructure> s;
  double t = 0;
  std::vector<int> crack_list;
  [[nodiscard]] const FakeStructure& structure(std::size_t k) const { return s.at(k); }
  [[nodiscard]] double time() const { return t; }
  [[nodiscard]] const std::vector<int>& cracks() const { return crack_list; }
};

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(ICEDEM_TEST_OUTPUT_DIR) / "unit_analysis" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A sawtooth of period P rising from 0 to F, sampled every dt from 0 to T.
void sawtooth(double F, double P, double dt, double T, std::vector<double>& t,
              std::vector<double>& y) {
  for (int k = 0; k * dt <= T; ++k) {
    const double tk = k * dt;
    t.push_back(tk);
    y.push_back(F * (tk / P - std::floor(tk / P)));
  }
}

}  // namespace

TEST_CASE("LoadRecorder: a row is the exact mean over its step group, also in the CSV",
          "[unit][analysis][load]") {
  const fs::path dir = fresh_dir("load_recorder");
  FakeSim sim;
  sim.s.resize(3);
  // record structures 2 and 0 (in that order); the second one without a CSV
  load::LoadRecorder rec({2, 0}, {dir / "s2.csv", fs::path()});
  REQUIRE(rec.size() == 2);
  // group 1: three steps; forces and moments chosen so that the sums are exact, hence the mean
  // (sum / 3, one rounding) is the correctly rounded value of the true mean
  const std::vector<V> f2 = {V(1, -2, 4), V(2, 0, 8), V(4, 1, -1)};
  const std::vector<double> m2 = {0.5, 0.25, 2.0};
  for (int k = 0; k < 3; ++k) {
    sim.s[2].force = f2[static_cast<std::size_t>(k)];
    sim.s[2].moment = V(9, m2[static_cast<std::size_t>(k)], 9);  // only moment_y is kept
    sim.s[0].force = V(k, 0, 0);
    sim.t += 0.001;
    rec.accumulate(sim);
  }
  sim.s[2].contacts = 5;
  sim.crack_list = {1, 2};
  rec.sample(sim);
  const double t1 = sim.t;
  // group 2: one step
  sim.s[2].force = V(-3, 0.5, 0);
  sim.s[2].moment = V(0, -1, 0);
  sim.s[0].force = V(10, 0, 0);
  sim.s[2].contacts = 0;
  sim.t += 0.001;
  rec.accumulate(sim);
  rec.sample(sim);
  rec.sample(sim);  // an empty group: no row
  rec.close();

  REQUIRE(rec.time() == std::vector<double>{t1, sim.t});
  const auto& a = rec.series(0);  // structure 2
  CHECK(a.fx == std::vector<double>{7.0 / 3, -3});
  CHECK(a.fy == std::vector<double>{-1.0 / 3, 0.5});
  CHECK(a.fz == std::vector<double>{11.0 / 3, 0});
  CHECK(rec.series(1).fx == std::vector<double>{1.0, 10.0});  // structure 0: (0 + 1 + 2) / 3
  CHECK_THROWS_AS(rec.series(2), std::out_of_range);

  // the CSV: one file for structure 2 only, header with units, values bitwise (max_digits10)
  CHECK(fs::exists(dir / "s2.csv"));
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 1);
  const auto tab = io::read_csv(dir / "s2.csv");
  CHECK(tab.names == std::vector<std::string>{"time", "force_x", "force_y", "force_z", "moment_y",
                                              "contacts", "bonds_broken"});
  CHECK(tab.units[tab.column("moment_y")] == "N m");
  REQUIRE(tab.rows.size() == 2);
  CHECK(tab.rows[0] == std::vector<double>{t1, 7.0 / 3, -1.0 / 3, 11.0 / 3, 2.75 / 3, 5, 2});
  CHECK(tab.rows[1] == std::vector<double>{sim.t, -3, 0.5, 0, -1, 0, 2});
}

TEST_CASE("breaking_cycle_options: smoothing 0.05 h / v (>= 10 ms), separation 0.5 h / v",
          "[unit][analysis][load]") {
  const auto o = load::breaking_cycle_options(0.5, 0.2);  // h / v = 2.5 s
  CHECK(o.smooth_s == Approx(0.125).epsilon(1e-15));
  CHECK(o.min_separation_s == Approx(1.25).epsilon(1e-15));
  CHECK(o.min_prominence == 0.25);
  const auto fast = load::breaking_cycle_options(0.1, 1.0);  // 0.05 h / v = 5 ms: floored
  CHECK(fast.smooth_s == 0.01);
  CHECK(fast.min_separation_s == Approx(0.05).epsilon(1e-15));
}

TEST_CASE("analyse_breaking ignores the samples before t_from and takes |y| on request",
          "[unit][analysis][load]") {
  // h / v = 1 s: smoothing 50 ms, events at least 0.5 s apart. A sawtooth of period 2 s rising
  // to F from t_from = 3 s to the end at 9 s: drops at 4, 6 and 8 s, three breaking events; a
  // spike of 100 F at 1 s lies before t_from
  const double F = 1000, P = 2, dt = 1e-3, t_from = 3.0;
  std::vector<double> t, y;
  sawtooth(F, P, dt, 9.0, t, y);
  y[1000] = 100 * F;
  const auto st = load::analyse_breaking(t, y, t_from, 0.5, 0.5);
  // the raw maximum of the kept part: the sample just before a drop, F (1 - dt / P)
  double ymax = 0, sum = 0, n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_from) ymax = std::max(ymax, y[k]), sum += y[k], ++n;
  CHECK(st.max == ymax);
  CHECK(st.max == Approx(F * (1 - dt / P)).epsilon(1e-9));
  // the mean of a sawtooth over whole periods is F / 2 (the kept 6 s are three periods; the
  // sampled mean is low by F dt / (2 P) = 2.5e-4 F)
  CHECK(st.mean == Approx(sum / n).epsilon(1e-12));
  CHECK(st.mean == Approx(F / 2).epsilon(1e-3));
  // and its standard deviation F / sqrt(12) (to the same sampling order)
  CHECK(st.stddev == Approx(F / std::sqrt(12.0)).epsilon(1e-3));
  REQUIRE(st.peaks.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    // each event is the raw maximum before a drop: at 4, 6, 8 s less one sample
    CHECK(st.peaks[k].time == Approx(4.0 + 2.0 * static_cast<double>(k) - dt).margin(1e-9));
    CHECK(st.peaks[k].value == Approx(F * (1 - dt / P)).epsilon(1e-9));
  }
  CHECK(st.mean_period == Approx(P).epsilon(1e-9));
  CHECK(st.frequency_peaks == Approx(1 / P).epsilon(1e-9));
  // the DFT grid is 1 / (4 T) = 1 / 24 Hz on T = 6 s: the sawtooth's fundamental to one bin
  CHECK(st.frequency_spectrum == Approx(1 / P).margin(1.0 / 24));
  // the same load pointing down: abs_value gives the same statistics
  std::vector<double> neg(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) neg[k] = -y[k];
  const auto sa = load::analyse_breaking(t, neg, t_from, 0.5, 0.5, true);
  CHECK(sa.max == st.max);
  CHECK(sa.mean == st.mean);
  CHECK(sa.peaks.size() == 3);
  // without it the maximum of -y over the kept part is minus its smallest value
  const auto sn = load::analyse_breaking(t, neg, t_from, 0.5, 0.5, false);
  double ymin = F;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_from) ymin = std::min(ymin, y[k]);
  CHECK(sn.max == -ymin);
  // fewer than 3 samples after t_from: empty statistics
  const auto none = load::analyse_breaking(t, y, 8.9995, 0.5, 0.5);
  CHECK(none.max == 0);
  CHECK(none.peaks.empty());
  CHECK(none.mean == 0);
}

TEST_CASE("broken_pieces: pieces of >= 2 spheres beside the sheet, size sqrt(mean / layers) d",
          "[unit][analysis][load]") {
  // 11 particles: the sheet 0-1-2-3-4 (5), a piece 5-6-7 (3), a piece 8-9 (2), 10 alone;
  // bonds 4-5, 7-8, 9-10 broken
  const std::vector<index_t> a{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, b{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const std::vector<std::uint8_t> intact{1, 1, 1, 1, 0, 1, 1, 0, 1, 0};
  REQUIRE(load::piece_sizes(11, a, b, intact) == std::vector<index_t>{5, 3, 2, 1});
  const double d = 0.1;
  const auto p = load::broken_pieces(11, a, b, intact, 2.0, d);
  CHECK(p.count == 2);  // 3 and 2; the sheet and the single sphere are not counted
  // mean count (3 + 2) / 2 = 2.5 spheres over 2 layers: plan area 1.25 d^2
  CHECK(p.mean_size_m == Approx(std::sqrt(1.25) * d).epsilon(1e-15));
  // fewer than one layer counts as one
  CHECK(load::broken_pieces(11, a, b, intact, 0.5, d).mean_size_m ==
        Approx(std::sqrt(2.5) * d).epsilon(1e-15));
  // nothing broken: one piece, the sheet, and no broken pieces
  const std::vector<std::uint8_t> all(10, 1);
  const auto q = load::broken_pieces(11, a, b, all, 1.0, d);
  CHECK(q.count == 0);
  CHECK(q.mean_size_m == 0);
  // everything broken: single spheres only, none counted
  const std::vector<std::uint8_t> none(10, 0);
  CHECK(load::broken_pieces(11, a, b, none, 1.0, d).count == 0);
}
