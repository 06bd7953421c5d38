// The cone_ice example (the main job) on a tiny, short scene: the summary keys the issue lists,
// the load CSV, a restart from a checkpoint continuing bitwise (same state hash as the
// uninterrupted run), and bad input exiting with status 2 and one line naming the option.
#include <cstdlib>

#include "../common/example_run.hpp"

namespace {

using namespace icedem::test;

fs::path work_dir() { return icedem::test::work_dir("examples_cone"); }

Result run(const std::vector<std::string>& args, const std::string& tag) {
  return run_example("cone_ice", args, work_dir(), tag);
}

/// A 0.6 m cone in 0.1 m ice of 0.1 m spheres (one layer, the calibrated h0.1_d0.1 parameters),
/// the edge 2 cm from the cone, 0.5 s (statistics from 0.275 s): ~200 spheres, ~22k steps.
std::vector<std::string> tiny(const fs::path& out) { return tiny_ice_scene(out, "0.5", "2"); }

}  // namespace

TEST_CASE("cone_ice: a tiny scene end to end, and a restart continues bitwise",
          "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  const fs::path a = work_dir() / "straight", b = work_dir() / "restarted";
  fs::remove_all(a);
  fs::remove_all(b);
  auto args = tiny(a);
  args.insert(args.end(), {"--checkpoint-every", "8000"});
  const auto ja = check_summary(
      run(args, "straight"), a,
      {"peak_force_x_n", "mean_force_x_n", "mean_peak_force_x_n", "peak_force_z_n",
       "breaking_frequency_hz", "iso_croasdale_n", "iso_ralston_n", "particles", "bonds",
       "bonds_broken", "steps", "simulated_s", "wall_s", "state_hash", "energy_balance_error",
       "params_file", "event_breaks_tensile", "event_breaks_shear", "events_tensile_dominated"});
  CHECK(std::stod(ja.at("peak_force_x_n")) > 0);  // the ice met the cone
  // the breaks at the events are some of the breaks; an event is dominated by one mode at most
  CHECK(std::stoll(ja.at("event_breaks_tensile")) + std::stoll(ja.at("event_breaks_shear")) <=
        std::stoll(ja.at("bonds_broken")));
  CHECK(std::stoll(ja.at("events_tensile_dominated")) <= std::stoll(ja.at("peak_events")));
  // physics.md 7: the shortest contact (ice-ice or ice-structure) spans >= 10 steps, the
  // default --contact-steps (the step is t_c / 10 to a rounding when the contact chooses it)
  CHECK(std::stod(ja.at("timestep_over_contact_time")) <= 0.1 * (1 + 1e-12));
  // nothing is flung off: the fastest free particle stays below 10 x the drift (the guard's
  // speed), and the energy ledger closes to 1 % of the turnover
  CHECK(std::stod(ja.at("max_speed_over_drift")) <= 10);
  CHECK(std::stod(ja.at("energy_balance_error")) <= 0.01);
  CHECK(std::stod(ja.at("iso_croasdale_n")) > 0);
  CHECK(ja.at("params_file").find("h0.1_d0.1") != std::string::npos);
  REQUIRE(fs::exists(a / "loads.csv"));
  CHECK(count_lines(slurp(a / "loads.csv")) > 100);
  REQUIRE(fs::exists(a / "checkpoint.ickp"));
  // the checkpoint holds the last multiple of 8000 steps; restart from a copy of it
  fs::create_directories(b);
  fs::copy_file(a / "checkpoint.ickp", b / "start.ickp");
  auto rargs = tiny(b);
  rargs.insert(rargs.end(), {"--restart", (b / "start.ickp").string()});
  const auto jb = check_summary(run(rargs, "restarted"), b);
  CHECK(jb.at("state_hash") == ja.at("state_hash"));
  CHECK(jb.at("bonds_broken") == ja.at("bonds_broken"));
  CHECK(jb.at("simulated_s") == ja.at("simulated_s"));
}

// [heavy]: 50 s under the sanitizers; the inflow and its restart run there in
// tests/unit/scene/test_inflow.cpp
TEST_CASE("cone_ice --inflow: ice enters upstream and leaves downstream, and restarts bitwise",
          "[regression][examples][heavy]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  const fs::path a = work_dir() / "inflow", b = work_dir() / "inflow_restarted";
  fs::remove_all(a);
  fs::remove_all(b);
  // the tiny scene on a sheet 0.8 m long and 1.2 m wide (8 x 12 spheres) for 2.5 s: the sheet
  // travels 2 m, 2.5 sheet lengths; ice leaves 0.6 m past the cone's axis or 0.2 m off the
  // sheet's lane
  auto args = tiny_ice_scene(a, "2.5", "2");
  const std::vector<std::string> open = {
      "--inflow", "--sheet-length",     "0.8",  "--sheet-width", "1.2", "--outflow-distance",
      "0.6",      "--checkpoint-every", "40000"};
  args.insert(args.end(), open.begin(), open.end());
  const auto ja = check_summary(
      run(args, "inflow"), a,
      {"inflow", "outflow_x_m", "particles", "energy_carried_in_j", "energy_balance_error",
       "state_hash", "characteristic_length_m", "outflow_y_m"});
  CHECK(ja.at("inflow") == "true");
  CHECK(std::stod(ja.at("outflow_x_m")) == Approx(0.6));
  CHECK(std::stod(ja.at("outflow_y_m")) == Approx(0.8));
  // the sheet's size is its own: fewer spheres at the end than the closed sheet this record
  // needs (v T + 1.5 D = 2.9 m: 29 x 12 = 348; 241 here), yet ice has entered (the sheet had
  // 96). The count is not constant: broken ice rafts in front of this small cone and stays
  // there (nothing clears it in still water), as it does on the closed sheet.
  const long n = std::stol(ja.at("particles"));
  INFO("particles at the end: " << n);
  CHECK(n < 29 * 12);
  CHECK(n > 96);
  // the ice that entered and left is booked; the ledger closes to 1 % of the turnover; nothing
  // is flung off; the contact is resolved (the closed scene's checks hold here too)
  CHECK(std::stod(ja.at("energy_carried_in_j")) != 0);
  CHECK(std::stod(ja.at("energy_balance_error")) <= 0.01);
  CHECK(std::stod(ja.at("max_speed_over_drift")) <= 10);
  CHECK(std::stod(ja.at("timestep_over_contact_time")) <= 0.1 * (1 + 1e-12));
  CHECK(std::stod(ja.at("peak_force_x_n")) > 0);
  REQUIRE(fs::exists(a / "checkpoint.ickp"));
  fs::create_directories(b);
  fs::copy_file(a / "checkpoint.ickp", b / "start.ickp");
  auto rargs = tiny_ice_scene(b, "2.5", "2");
  rargs.insert(rargs.end(), open.begin(), open.end() - 2);
  rargs.insert(rargs.end(), {"--restart", (b / "start.ickp").string()});
  const auto jb = check_summary(run(rargs, "inflow_restarted"), b);
  CHECK(jb.at("state_hash") == ja.at("state_hash"));
  CHECK(jb.at("particles") == ja.at("particles"));
  CHECK(jb.at("energy_carried_in_j") == ja.at("energy_carried_in_j"));
}

// The published physics, guarded: the converged scene of docs/cone.md (the fcc sheet of its own
// calibration, d = 0.1 m, 8.25 m = 3 L_c wide, open boundaries, t_c / 10, strength scatter
// 10 %) cut at 1.5 s. With --inflow the sheet does not depend on --duration, so this run is the
// first 1.5 s of a converged run step for step (checked: seed 1's loads.csv equals the first
// 1497 rows of the 5 s study run's). Its mean and maximum F_x over [0.625 s, 1.5 s] are one more
// draw of what the ten converged runs give over that window (docs/cone/dt/fcc_d0.1, seeds 1-5 at
// t_c / 10 and t_c / 20, which agree within their intervals): mean 1888 N (sd 100 N), maximum
// 26 424 N (sd 1924 N). The bounds are the 99 % prediction intervals for one new run,
// m +- t_{0.995, 9} s sqrt(1 + 1/10) (examples/cone_ice/window_bounds.py, its table
// docs/cone/reference/window_1.5s.csv). A change that only perturbs the trajectory (another
// draw) fails it with ~1 % probability; a change of the physics that moves the window's load
// by more than ~3.4 of its seed-to-seed deviations (18 % of the mean, 25 % of the maximum)
// fails it. Seed 6 is not among the ten (out of sample). One thread (~95 s): it runs beside the
// short tests on the other core (label heavy, COST).
TEST_CASE("cone_ice: the converged scene's first 1.5 s inside the converged study's bounds",
          "[regression][examples][heavy]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  const fs::path a = work_dir() / "reduced";
  fs::remove_all(a);
  const auto j = check_summary(
      run({"--packing", "fcc", "--particle-diameter", "0.1", "--inflow", "--sheet-width", "8.25",
           "--duration", "1.5", "--strength-cov", "0.1", "--seed", "6", "--threads", "1",
           "--no-plot", "--quiet", "--out", a.string()},
          "reduced"),
      a, {"mean_force_x_n", "peak_force_x_n", "statistics_from_s", "params_file"});
  const double mean = std::stod(j.at("mean_force_x_n")), peak = std::stod(j.at("peak_force_x_n"));
  INFO("mean F_x " << mean << " N, max F_x " << peak << " N, ledger error "
                   << j.at("energy_balance_error") << ", fastest " << j.at("max_speed_over_drift")
                   << " v");
  CHECK(j.at("params_file").find("/fcc_h0.2_d0.1/params.json") != std::string::npos);
  // the window the bounds were taken over: 2 h of travel after the first contact
  CHECK(std::stod(j.at("statistics_from_s")) == Approx(0.625).epsilon(1e-9));
  CHECK(mean >= 1547.8);
  CHECK(mean <= 2228.6);
  CHECK(peak >= 19864.1);
  CHECK(peak <= 32983.3);
  // the scene's numerics: the ledger closes to 1 % of the turnover (what is left is the
  // integrator's error of 10-step contacts: 0.7 % at t_c / 10, 0.1 % at t_c / 20 on a 3 m
  // sheet), nothing is flung off (< 10 v), the shortest contact spans >= 10 steps
  CHECK(std::stod(j.at("energy_balance_error")) <= 0.01);
  CHECK(std::stod(j.at("max_speed_over_drift")) <= 10);
  CHECK(std::stod(j.at("timestep_over_contact_time")) <= 0.1 * (1 + 1e-12));
}

TEST_CASE("cone_ice --seeds: one run per seed, the ensemble's loads with 95 % intervals",
          "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  const fs::path out = work_dir() / "seeds";
  fs::remove_all(out);
  auto args = tiny_ice_scene(out, "0.4", "2");
  args.insert(args.end(), {"--seeds", "2", "--seed", "5", "--strength-cov", "0.1"});
  const auto j = check_summary(run(args, "seeds"), out,
                               {"seeds", "mean_force_x_n", "mean_force_x_ci95_n",
                                "mean_peak_force_x_n", "peak_events", "peak_force_x_n"});
  CHECK(j.at("seeds") == "2");
  // the two runs, each a whole run with its own summary; the strength scatter makes them differ
  std::vector<double> means;
  for (const char* k : {"seed_5", "seed_6"}) {
    INFO(k);
    REQUIRE(fs::exists(out / k / "summary.json"));
    REQUIRE(fs::exists(out / k / "loads.csv"));
    const auto js = icedem::cli::Json::parse_flat(last_line(slurp(out / k / "summary.json")), k);
    means.push_back(std::stod(js.at("mean_force_x_n")));
  }
  CHECK(means[0] != means[1]);
  // the ensemble's mean load and its interval from the two seeds: (a + b) / 2 and
  // t_{0.975, 1} |a - b| / 2 (the JSON's 10 significant digits; the difference of two printed
  // values a few per cent apart keeps 8)
  CHECK(std::stod(j.at("mean_force_x_n")) == Approx(0.5 * (means[0] + means[1])).epsilon(1e-9));
  CHECK(std::stod(j.at("mean_force_x_ci95_n")) ==
        Approx(12.7062 * 0.5 * std::abs(means[0] - means[1])).epsilon(1e-6));
}

TEST_CASE("cone_ice refuses bad input with status 2 and one line", "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  struct Bad {
    std::vector<std::string> args;
    const char* names;
  };
  const std::vector<Bad> cases = {
      {{"--cone-angle", "0"}, "--cone-angle"},
      {{"--cone-angle", "90"}, "--cone-angle"},
      {{"--cone-angle", "-30"}, "--cone-angle"},
      {{"--neck-diameter", "1.2"}, "--neck-diameter"},
      {{"--neck-diameter", "1.0"}, "--neck-diameter"},
      {{"--ice-thickness", "0.05"}, "--ice-thickness"},
      {{"--ice-speed", "0"}, "--ice-speed"},
      {{"--ice-speed", "-0.5"}, "--ice-speed"},
      {{"--ice-speed", "nan"}, "--ice-speed"},
      {{"--duration", "0"}, "--duration"},
      {{"--waterline-diameter", "inf"}, "--waterline-diameter"},
      {{"--params", "/nonexistent/params.json"}, "--params"},
      {{"--restart", "/nonexistent/ck.ickp"}, "--restart"},
      {{"--no-such-option", "1"}, "--no-such-option"},
  };
  int k = 0;
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    const fs::path out = work_dir() / ("bad_" + std::to_string(k));
    fs::remove_all(out);
    args.insert(args.end(), {"--out", out.string(), "--no-plot", "--duration", "0.01"});
    if (c.args.front() == "--duration") args.resize(args.size() - 2);
    const Result r = run(args, "bad_" + std::to_string(k++));
    INFO(c.args.front() << " " << c.args.back() << ": stderr '" << r.err << "'");
    CHECK(r.rc == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find(c.names) != std::string::npos);
    CHECK(r.err.rfind("cone_ice: ", 0) == 0);
    CHECK(r.out.empty());
    CHECK(!fs::exists(out / "summary.json"));
  }
  // an ICEDEM_SIMD value the build does not know: refused before anything is written
  const char* was = std::getenv("ICEDEM_SIMD");
  const std::string saved = was ? was : "";
  ::setenv("ICEDEM_SIMD", "avx512", 1);
  const fs::path out = work_dir() / "bad_simd";
  fs::remove_all(out);
  const Result r = run({"--out", out.string(), "--no-plot", "--duration", "0.01"}, "bad_simd");
  if (was)
    ::setenv("ICEDEM_SIMD", saved.c_str(), 1);
  else
    ::unsetenv("ICEDEM_SIMD");
  INFO("stderr '" << r.err << "'");
  CHECK(r.rc == 2);
  CHECK(count_lines(r.err) == 1);
  CHECK(r.err.rfind("cone_ice: ICEDEM_SIMD = 'avx512'", 0) == 0);
  CHECK(!fs::exists(out));
}

TEST_CASE("cone_ice: the calibration of the sheet's own lattice is the default",
          "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  // 0.2 m ice of 0.1 m spheres, 1 ms run: the summary names the file the bond parameters came
  // from. sc: docs/calibration/cone/h0.2_d0.1 (hcp compression block, sc beam); fcc:
  // fcc_h0.2_d0.1 (both specimens fcc, the sheet's lattice); hcp: none, the note says so and
  // the option defaults are used.
  auto args = [](const fs::path& out, const char* packing) {
    return std::vector<std::string>{"--packing", packing, "--duration", "0.001", "--threads", "1",
                                    "--no-plot", "--out", out.string()};
  };
  for (const char* p : {"sc", "fcc", "hcp"}) {
    const fs::path out = work_dir() / (std::string("lattice_") + p);
    fs::remove_all(out);
    const auto r = run(args(out, p), std::string("lattice_") + p);
    const auto j = check_summary(r, out, {"params_file"});
    INFO("packing " << p << ": params_file " << j.at("params_file"));
    const std::string f = j.at("params_file");
    if (std::string(p) == "sc") {
      CHECK(f.find("/h0.2_d0.1/params.json") != std::string::npos);
    } else if (std::string(p) == "fcc") {
      CHECK(f.find("/fcc_h0.2_d0.1/params.json") != std::string::npos);
    } else {
      CHECK(f.empty());
      CHECK(r.err.find("no calibrated bond parameters for packing hcp") != std::string::npos);
    }
  }
}
