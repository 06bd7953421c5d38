// Restarts of every program that steps a simulation (cone_ice, multi_leg, uniaxial_compression,
// three_point_bending, benchmark_plate; iso19906 evaluates formulas and quickstart is the
// README's sketch: neither has a state to restart; quickstart is checked to print the same on 1
// and 2 threads):
// - a run restarted from a checkpoint reaches the same state hash as the uninterrupted run, on 1
//   and on 2 threads, and writes the same CSV byte for byte and the same results (the checkpoint
//   carries the program's history);
// - a restart with an option that shapes the state changed is refused naming that option, and
//   leaves the CSVs already in --out as they were;
// - a run killed mid-way and restarted into its own output directory continues the VTK series
//   and its .pvd (frames named by step: nothing overwritten, nothing listed twice);
// - the plot is run without a shell (an output path with $(...) and a quote is a path), and a
//   temporary left by an interrupted write is removed.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "../common/example_run.hpp"

using namespace icedem::test;

namespace {

struct Case {
  std::string program;
  std::vector<std::string> args;     ///< the scene (no --out, --threads, --checkpoint-every)
  std::string every;                 ///< --checkpoint-every
  std::vector<std::string> csvs;     ///< output files that must come out byte for byte the same
  std::vector<std::string> keys;     ///< summary keys that must come out the same
  std::vector<std::string> changed;  ///< an option that shapes the state and another value
};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

std::vector<Case> cases() {
  const fs::path none;
  std::vector<std::string> ice = tiny_ice_scene(none, "0.3", "1");
  ice.resize(ice.size() - 6);  // drop --threads, --quiet, --no-plot, --out (set per run below)
  ice.insert(ice.end(), {"--quiet", "--no-plot", "--sheet-length", "1.2", "--sheet-width", "1.5"});
  return {
      {"cone_ice",
       ice,
       "5000",
       {"loads.csv"},
       {"state_hash", "peak_force_x_n", "mean_force_x_n", "mean_peak_force_x_n",
        "max_particle_speed_m_s", "energy_balance_error", "bonds_broken"},
       {"--ice-speed", "0.7"}},
      // a compliant cone: the checkpoint is written while the mount vibrates (5 Hz, a period
      // of 0.2 s against a 0.3 s run), and its motion, records and ledger restart with it
      {"cone_ice",
       with(ice, {"--structure-frequency", "5", "--structure-mass", "2000"}),
       "5000",
       {"loads.csv", "response.csv"},
       {"state_hash", "response_max_displacement_x_m", "response_dominant_frequency_hz",
        "dynamic_amplification", "energy_balance_error", "energy_dissipated_structure_j"},
       {"--structure-frequency", "6"}},
      {"multi_leg",
       with(ice, {"--spacing", "1.2", "--window", "0.2", "--no-isolated", "--structure-frequency",
                  "5", "--structure-mass", "4000"}),
       "5000",
       {"loads_leg1.csv", "loads_leg2.csv", "response_deck.csv"},
       {"state_hash", "leg1_mean_force_x_n", "response_deck_max_displacement_x_m"},
       {"--structure-mount", "legs"}},
      {"multi_leg",
       with(ice, {"--spacing", "1.2", "--window", "0.2", "--no-isolated"}),
       "5000",
       {"loads_leg1.csv", "loads_leg2.csv"},
       {"state_hash", "leg1_mean_force_x_n", "leg2_mean_force_x_n", "bonds_broken"},
       {"--spacing", "1.3"}},
      {"uniaxial_compression",
       {"--width", "0.1", "--depth", "0.1", "--height", "0.2", "--loading-speed", "0.2",
        "--ramp-time", "0.0005", "--quiet", "--no-plot"},
       "400",
       {"stress_strain.csv"},
       {"state_hash", "compressive_strength_pa", "youngs_modulus_pa", "peak_strain",
        "bonds_broken"},
       {"--width", "0.15"}},
      {"three_point_bending",
       {"--span", "0.4", "--width", "0.1", "--depth", "0.1", "--overhang", "0.05",
        "--loading-speed", "0.05", "--ramp-time", "0.002", "--max-deflection", "0.002", "--quiet",
        "--no-plot"},
       "400",
       {"force_deflection.csv"},
       {"state_hash", "peak_force_n", "elastic_slope_n_m", "bonds_broken"},
       {"--span", "0.5"}},
      {"benchmark_plate",
       {"--nx", "20", "--ny", "20", "--nz", "2", "--steps", "300", "--quiet"},
       "100",
       {},
       {"state_hash", "bonds_broken", "mean_displacement_m", "strip_force_x_n"},
       {"--nx", "21"}},
  };
}

fs::path dir() { return work_dir("restarts"); }

}  // namespace

TEST_CASE("every program restarts bitwise on 1 and 2 threads, and refuses another scene",
          "[regression][examples][restart]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  for (const auto& c : cases()) {
    INFO(c.program);
    const fs::path a = dir() / (c.program + "_straight");
    fs::remove_all(a);
    const auto ra = run_example(
        c.program,
        with(c.args, {"--threads", "1", "--checkpoint-every", c.every, "--out", a.string()}), dir(),
        c.program + "_straight");
    const auto ja = check_summary(ra, a, c.keys);
    REQUIRE(fs::exists(a / "checkpoint.ickp"));
    for (const std::string threads : {"1", "2"}) {
      INFO("restart on " << threads << " threads");
      const fs::path b = dir() / (c.program + "_restart_" + threads);
      fs::remove_all(b);
      fs::create_directories(b);
      fs::copy_file(a / "checkpoint.ickp", b / "start.ickp");
      const auto rb = run_example(c.program,
                                  with(c.args, {"--threads", threads, "--restart",
                                                (b / "start.ickp").string(), "--out", b.string()}),
                                  dir(), c.program + "_restart_" + threads);
      const auto jb = check_summary(rb, b, c.keys);
      CHECK(std::stoll(jb.at("restart_step")) > 0);
      for (const auto& k : c.keys) {
        INFO("key " << k);
        CHECK(jb.at(k) == ja.at(k));
      }
      for (const auto& f : c.csvs) {
        INFO("file " << f);
        CHECK(slurp(b / f) == slurp(a / f));
      }
    }
    // another scene: refused, naming the option
    const fs::path m = dir() / (c.program + "_mismatch");
    fs::remove_all(m);
    auto args = c.args;
    bool replaced = false;
    for (std::size_t k = 0; k + 1 < args.size(); ++k)
      if (args[k] == c.changed[0]) args[k + 1] = c.changed[1], replaced = true;
    if (!replaced) args.insert(args.end(), c.changed.begin(), c.changed.end());
    // the records the user has in --out: a refused restart must leave them as they are (the
    // writers built before the refusal once replaced each with a bare header as they unwound)
    fs::create_directories(m);
    for (const auto& f : c.csvs) fs::copy_file(a / f, m / f);
    const auto rm = run_example(
        c.program, with(args, {"--restart", (a / "checkpoint.ickp").string(), "--out", m.string()}),
        dir(), c.program + "_mismatch");
    INFO("stderr: " << rm.err);
    CHECK(rm.rc == 2);
    CHECK(count_lines(rm.err) == 1);
    CHECK(rm.err.find("configuration '" + c.changed[0] + "'") != std::string::npos);
    CHECK(!fs::exists(m / "summary.json"));
    for (const auto& f : c.csvs) {
      INFO("file " << f << " after the refused restart");
      CHECK(slurp(m / f) == slurp(a / f));
    }
  }
}

TEST_CASE("cone_ice killed mid-way and restarted into its own directory continues its frames",
          "[regression][examples][restart]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  const auto scene = cases().front().args;
  const fs::path u = dir() / "frames_uninterrupted", k = dir() / "frames_killed";
  fs::remove_all(u);
  fs::remove_all(k);
  const std::vector<std::string> frames = {"--vtk-every", "2000", "--threads", "2"};
  const auto ru =
      run_example("cone_ice", with(with(scene, frames), {"--out", u.string()}), dir(), "fu");
  const auto ju = check_summary(ru, u, {"state_hash"});
  // the "killed" run: the same scene stopped at 0.15 s (the sheet is given, so --duration may
  // change), its last checkpoint at step 10000, then restarted in the same directory to 0.3 s
  auto short_run = with(scene, frames);
  for (std::size_t i = 0; i + 1 < short_run.size(); ++i)
    if (short_run[i] == "--duration") short_run[i + 1] = "0.15";
  const auto rk =
      run_example("cone_ice", with(short_run, {"--checkpoint-every", "5000", "--out", k.string()}),
                  dir(), "fk");
  check_summary(rk, k);
  fs::copy_file(k / "checkpoint.ickp", k / "start.ickp", fs::copy_options::overwrite_existing);
  const auto rr = run_example(
      "cone_ice",
      with(with(scene, frames), {"--restart", (k / "start.ickp").string(), "--out", k.string()}),
      dir(), "fr");
  const auto jr = check_summary(rr, k, {"state_hash"});
  CHECK(jr.at("state_hash") == ju.at("state_hash"));
  CHECK(slurp(k / "loads.csv") == slurp(u / "loads.csv"));
  CHECK(slurp(k / "particles.pvd") == slurp(u / "particles.pvd"));
  CHECK(slurp(k / "bonds.pvd") == slurp(u / "bonds.pvd"));
  for (const auto& e : fs::directory_iterator(u / "vtk")) {
    INFO(e.path().filename());
    CHECK(fs::exists(k / "vtk" / e.path().filename()));
  }
}

TEST_CASE("the plot runs without a shell, interrupted writes leave no temporaries",
          "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0) {
    WARN("no matplotlib: the plot is not checked");
    return;
  }
  // a directory whose name a shell would run and a quote that would end a quoted word
  const fs::path base = dir() / "shell";
  fs::remove_all(base);
  fs::create_directories(base);
  const fs::path out = base / "r$(touch injected)\"q";
  fs::create_directories(out);
  std::ofstream(out / "summary.json.tmp123456") << "left by a killed write";
  const auto r = run_example("three_point_bending",
                             {"--span", "0.4", "--width", "0.1", "--depth", "0.1", "--overhang",
                              "0.05", "--loading-speed", "0.05", "--ramp-time", "0.002",
                              "--max-deflection", "0.001", "--quiet", "--out", out.string()},
                             base, "shell");
  check_summary(r, out);
  CHECK(fs::exists(out / "force_deflection.png"));
  CHECK(!fs::exists(base / "injected"));
  CHECK(!fs::exists(fs::current_path() / "injected"));
  CHECK(!fs::exists(out / "summary.json.tmp123456"));
}

// [heavy]: ~50 s under the sanitizers (two runs of the README's sketch); its library paths run in
// the cheaper example tests there
TEST_CASE("quickstart, which has no state to restart, prints the same on 1 and 2 threads",
          "[regression][examples][restart][heavy]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  // (quickstart takes no options: the thread count is OpenMP's environment variable; its line
  // prints the time of the first break, where it broke and the press force, 6 digits each)
  std::vector<std::string> lines;
  for (const char* threads : {"1", "2"}) {
    const fs::path o = dir() / (std::string("quickstart_") + threads + ".stdout");
    const int rc = exit_status(std::string("OMP_NUM_THREADS=") + threads + " " +
                               command_line({binary("quickstart").string()}) + " > " +
                               quote(o.string()) + " 2>&1 < /dev/null");
    CHECK(rc == 0);
    lines.push_back(slurp(o));
  }
  CHECK(lines[0].rfind("first crack after ", 0) == 0);
  CHECK(lines[0] == lines[1]);
}
