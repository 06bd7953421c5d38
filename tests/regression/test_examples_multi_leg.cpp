// The multi_leg example on a tiny, short scene: per-leg CSVs and summary keys, the same state
// hash (and loads) on 1 and 2 threads, the isolated cone read back with --isolated-from (and
// refused for another sheet), and bad input exiting with status 2 and one line.
//
// The binary is looked up in ICEDEM_BIN_DIR (see test_examples_lab.cpp). Without it the cases
// only warn.
#include <algorithm>

#include "../common/example_run.hpp"

namespace {

using namespace icedem::test;

fs::path work_dir() { return icedem::test::work_dir("examples_multi_leg"); }
fs::path binary() { return icedem::test::binary("multi_leg"); }

Result run(const std::vector<std::string>& args, const std::string& tag) {
  return run_example("multi_leg", args, work_dir(), tag);
}

std::map<std::string, std::string> summary(const Result& r, const fs::path& out) {
  return check_summary(r, out);
}

/// A tiny jacket: D = 0.6 m cones, 0.1 m ice of 0.1 m spheres, the edge 2 cm from the first
/// cone, 0.3 s (the ice reaches the first cone after 25 ms): ~200 spheres, ~13k steps.
std::vector<std::string> tiny(const fs::path& out, const std::string& threads) {
  auto args = tiny_ice_scene(out, "0.3", threads);
  args.insert(args.end(), {"--spacing", "0.9"});
  return args;
}

}  // namespace

TEST_CASE("multi_leg: the same state hash on 1 and 2 threads", "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  REQUIRE(fs::exists(binary()));
  std::map<std::string, std::string> j[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = work_dir() / ("threads_" + std::to_string(k + 1));
    fs::remove_all(out);
    auto args = tiny(out, std::to_string(k + 1));
    args.push_back("--no-isolated");
    j[k] = summary(run(args, "threads_" + std::to_string(k + 1)), out);
    for (const char* key :
         {"state_hash", "leg1_mean_force_x_n", "leg1_mean_peak_force_x_n", "leg2_mean_force_x_n",
          "leg2_mean_peak_force_x_n", "leg1_shadow_factor", "leg2_shadow_factor",
          "total_mean_force_x_n", "total_mean_peak_force_x_n", "particles", "steps"}) {
      INFO("key " << key);
      CHECK(j[k].count(key) == 1);
    }
    CHECK(fs::exists(out / "loads_leg1.csv"));
    CHECK(fs::exists(out / "loads_leg2.csv"));
    CHECK(count_lines(slurp(out / "loads_leg1.csv")) > 100);
    CHECK(j[k]["isolated"] == "none");
    CHECK(j[k]["leg1_shadow_factor"] == "null");
  }
  CHECK(j[0]["threads"] == "1");
  CHECK(j[1]["threads"] == "2");
  CHECK(j[0]["state_hash"].size() == 16);
  CHECK(j[0]["state_hash"] == j[1]["state_hash"]);
  CHECK(j[0]["leg1_peak_force_x_n"] == j[1]["leg1_peak_force_x_n"]);
  CHECK(j[0]["bonds_broken"] == j[1]["bonds_broken"]);
  CHECK(std::stod(j[0]["leg1_peak_force_x_n"]) > 0);  // the ice met the first cone
}

TEST_CASE("multi_leg: isolated cone in process and read back", "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  const fs::path a = work_dir() / "iso_a", b = work_dir() / "iso_b", c = work_dir() / "iso_c";
  for (const auto& p : {a, b, c}) fs::remove_all(p);
  const auto ja = summary(run(tiny(a, "2"), "iso_a"), a);
  CHECK(ja.at("isolated") == "computed");
  CHECK(fs::exists(a / "loads_isolated.csv"));
  CHECK(std::stod(ja.at("isolated_peak_force_x_n")) > 0);
  // the upstream leg meets the same ice as the isolated cone until the ice reaches the second
  auto args = tiny(b, "1");
  args.insert(args.end(), {"--isolated-from", (a / "summary.json").string()});
  const auto jb = summary(run(args, "iso_b"), b);
  CHECK(jb.at("isolated_mean_force_x_n") == ja.at("isolated_mean_force_x_n"));
  // (read back with 10 significant digits)
  CHECK(std::stod(jb.at("leg1_shadow_factor")) ==
        Approx(std::stod(ja.at("leg1_shadow_factor"))).epsilon(1e-8));
  CHECK(jb.at("state_hash") == ja.at("state_hash"));
  CHECK(!fs::exists(b / "loads_isolated.csv"));
  // another sheet (seed) must not reuse it
  args = tiny(c, "1");
  args.insert(args.end(), {"--seed", "2", "--isolated-from", (a / "summary.json").string()});
  const Result rc = run(args, "iso_c");
  CHECK(rc.rc == 2);
  CHECK(count_lines(rc.err) == 1);
  CHECK(rc.err.find("--isolated-from") != std::string::npos);
}

TEST_CASE("multi_leg --inflow: ice enters upstream and leaves past the legs",
          "[regression][examples][heavy]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  const fs::path out = work_dir() / "inflow";
  fs::remove_all(out);
  // the tiny cones side by side (legs at y = -0.45 and 0.45 m, x = 0: both meet level ice) on an
  // open sheet 0.8 m long and 2 m wide (8 x 20 spheres) for 1.6 s: the sheet travels 1.3 m,
  // 1.6 sheet lengths; ice leaves 0.6 m past the legs' axis or 0.2 m off the sheet's lane; the
  // isolated cone runs on the same open sheet
  auto args = tiny(out, "2");
  args[static_cast<std::size_t>(std::find(args.begin(), args.end(), "--duration") - args.begin() +
                                1)] = "1.6";
  args.insert(args.end(), {"--layout", "side", "--inflow", "--sheet-length", "0.8", "--sheet-width",
                           "2", "--outflow-distance", "0.6"});
  const auto j =
      check_summary(run(args, "inflow"), out,
                    {"inflow", "outflow_x_m", "outflow_y_m", "particles", "energy_carried_in_j",
                     "energy_balance_error", "leg1_peak_force_x_n", "leg2_peak_force_x_n",
                     "isolated_peak_force_x_n", "sheet_length_m"});
  CHECK(j.at("inflow") == "true");
  CHECK(std::stod(j.at("outflow_x_m")) == Approx(0.6));
  CHECK(std::stod(j.at("outflow_y_m")) == Approx(1.0 + 0.2));
  CHECK(std::stod(j.at("sheet_length_m")) == Approx(0.8));  // its own, not v T + 1.5 D
  // ice has entered (the sheet had 160 spheres) and the count stays below what the closed sheet
  // this record needs would hold (v T + 1.5 D = 2.2 m: 22 x 20 = 440)
  const long n = std::stol(j.at("particles"));
  INFO("particles at the end: " << n);
  CHECK(n > 160);
  CHECK(n < 22 * 20);
  // the turnover is booked, the ledger closes to 1 %, both legs and the isolated cone met ice
  CHECK(std::stod(j.at("energy_carried_in_j")) != 0);
  CHECK(std::stod(j.at("energy_balance_error")) <= 0.01);
  CHECK(std::stod(j.at("max_speed_over_drift")) <= 10);
  CHECK(std::stod(j.at("leg1_peak_force_x_n")) > 0);
  CHECK(std::stod(j.at("leg2_peak_force_x_n")) > 0);
  CHECK(j.at("isolated") == "computed");
  CHECK(std::stod(j.at("isolated_peak_force_x_n")) > 0);
}

TEST_CASE("multi_leg refuses bad input with status 2 and one line", "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  struct Bad {
    std::vector<std::string> args;
    const char* names;
  };
  const std::vector<Bad> cases = {
      {{"--legs", "1"}, "--legs"},
      {{"--legs", "5"}, "--legs"},
      {{"--legs", "two"}, "--legs"},
      {{"--layout", "zigzag"}, "--layout"},
      {{"--layout", "square", "--legs", "3"}, "--legs"},
      {{"--layout", "triangle", "--legs", "4"}, "--legs"},
      {{"--spacing", "0.5"}, "--spacing"},  // < D = 1 m: the cones overlap
      {{"--spacing", "nan"}, "--spacing"},
      {{"--drift-angle", "NaN"}, "--drift-angle"},
      {{"--drift-angle", "270"}, "--drift-angle"},
      {{"--window", "0"}, "--window"},
      {{"--edge-clearance", "0.1"}, "--edge-clearance"},
      {{"--sheet-width", "1.5", "--layout", "side"}, "--sheet-width"},
      {{"--isolated-from", "/nonexistent/summary.json"}, "--isolated-from"},
      {{"--no-isolated", "--isolated-from", "x.json"}, "--isolated-from"},
      {{"--no-such-option", "1"}, "--no-such-option"},
  };
  int k = 0;
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    const fs::path out = work_dir() / ("bad_" + std::to_string(k));
    fs::remove_all(out);
    args.insert(args.end(), {"--out", out.string(), "--no-plot"});
    const Result r = run(args, "bad_" + std::to_string(k++));
    INFO(c.args.front() << ": stderr '" << r.err << "'");
    CHECK(r.rc == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find(c.names) != std::string::npos);
    CHECK(r.err.rfind("multi_leg: ", 0) == 0);
    CHECK(r.out.empty());
    CHECK(!fs::exists(out / "summary.json"));
  }
}
