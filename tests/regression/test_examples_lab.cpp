// The laboratory-test examples (uniaxial_compression, three_point_bending) run end to end on tiny
// specimens: exit status 0, the summary JSON as the last stdout line with the documented keys,
// the same object in summary.json, the CSV (with units), VTK frames and the PNG where asked;
// bad input exits with status 2 and one line on stderr naming the option.
//
// The binaries are looked up in ICEDEM_BIN_DIR (a compile definition: the directory holding the
// example executables). Without it the cases only warn.
#include <cmath>
#include <numbers>

#include "../common/example_run.hpp"

namespace {

using namespace icedem::test;

fs::path work_dir() { return icedem::test::work_dir("examples_lab"); }

/// Runs an example with the given arguments; stdout and stderr are captured in files.
Result run(const std::string& name, const std::vector<std::string>& args, const std::string& tag) {
  return run_example(name, args, work_dir(), tag);
}

double number(const std::map<std::string, std::string>& j, const std::string& k) {
  INFO("summary key " << k);
  REQUIRE(j.count(k) == 1);
  return std::stod(j.at(k));
}

bool matplotlib_available() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

}  // namespace

TEST_CASE("uniaxial_compression runs a tiny specimen end to end", "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  REQUIRE(fs::exists(binary("uniaxial_compression")));
  const fs::path out = work_dir() / "uniaxial_compression";
  fs::remove_all(out);
  const bool plot = matplotlib_available();
  std::vector<std::string> args = {
      "--width",         "0.1", "--depth",     "0.1",    "--height",    "0.2",
      "--loading-speed", "0.2", "--ramp-time", "0.0005", "--vtk-every", "500",
      "--threads",       "1",   "--quiet",     "--out",  out.string()};
  if (!plot) args.push_back("--no-plot");
  const Result r = run("uniaxial_compression", args, "uc_ok");
  CHECK(r.err.empty());  // --quiet
  const auto j =
      check_summary(r, out,
                    {"compressive_strength_pa", "youngs_modulus_pa", "peak_strain", "bonds_broken",
                     "bonds_broken_tensile", "bonds_broken_shear", "particles", "bonds", "steps",
                     "wall_s", "particle_diameter_m", "bond_tensile_strength_pa",
                     "loading_speed_m_s", "timestep_s", "contact_kn_n_m"});
  CHECK(number(j, "compressive_strength_pa") > 0);
  CHECK(number(j, "youngs_modulus_pa") > 0);
  CHECK(number(j, "peak_strain") > 0);
  CHECK(number(j, "particles") > 1);
  CHECK(number(j, "bonds") > 0);
  CHECK(number(j, "bonds_broken") ==
        number(j, "bonds_broken_tensile") + number(j, "bonds_broken_shear"));
  CHECK(number(j, "bonds_broken") > 0);  // the tiny prism fails before --max-strain
  // CSV with units in the header
  REQUIRE(fs::exists(out / "stress_strain.csv"));
  const std::string csv = slurp(out / "stress_strain.csv");
  CHECK(csv.rfind("time [s],platen_displacement [m],strain [-]", 0) == 0);
  CHECK(csv.find("stress [Pa]") != std::string::npos);
  CHECK(count_lines(csv) > 10);
  // VTK frames and their collections
  CHECK(fs::exists(out / "particles.pvd"));
  CHECK(fs::exists(out / "bonds.pvd"));
  CHECK(slurp(out / "particles.pvd").find(".vtp") != std::string::npos);
  CHECK(fs::exists(out / "vtk" / "particles_000000000.vtp"));
  CHECK(fs::exists(out / "vtk" / "bonds_000000000.vtp"));
  if (plot) CHECK(fs::exists(out / "stress_strain.png"));
}

TEST_CASE("three_point_bending runs a tiny beam end to end", "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  REQUIRE(fs::exists(binary("three_point_bending")));
  const fs::path out = work_dir() / "three_point_bending";
  fs::remove_all(out);
  const Result r = run(
      "three_point_bending",
      {"--span", "0.4", "--width", "0.1", "--depth", "0.1", "--overhang", "0.05", "--loading-speed",
       "0.05", "--ramp-time", "0.002", "--threads", "1", "--no-plot", "--out", out.string()},
      "tpb_ok");
  CHECK(!r.err.empty());  // progress lines (not --quiet)
  const auto j = check_summary(
      r, out,
      {"peak_force_n", "flexural_strength_pa", "effective_modulus_pa",
       "effective_modulus_euler_bernoulli_pa", "first_crack_position_m", "bonds_broken",
       "bonds_broken_tensile", "bonds_broken_shear", "particles", "bonds", "steps", "wall_s",
       "span_m", "width_m", "depth_m", "poisson_ratio_assumed", "timestep_s"});
  const double F = number(j, "peak_force_n"), L = number(j, "span_m"), b = number(j, "width_m"),
               h = number(j, "depth_m");
  CHECK(F > 0);
  CHECK(number(j, "flexural_strength_pa") == Approx(3 * F * L / (2 * b * h * h)).epsilon(1e-8));
  CHECK(number(j, "effective_modulus_pa") > number(j, "effective_modulus_euler_bernoulli_pa"));
  CHECK(number(j, "bonds_broken") > 0);
  CHECK(j.at("first_crack_position_m").front() == '[');
  CHECK(std::abs(number(j, "first_crack_distance_from_midspan_m")) < 0.25 * L);
  REQUIRE(fs::exists(out / "force_deflection.csv"));
  const std::string csv = slurp(out / "force_deflection.csv");
  CHECK(csv.rfind("time [s],load_displacement [m],deflection [m],force [N]", 0) == 0);
  CHECK(!fs::exists(out / "force_deflection.png"));  // --no-plot
}

TEST_CASE("lab examples refuse bad input with status 2 and one line", "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  struct Bad {
    const char* program;
    std::vector<std::string> args;
    const char* names;  // text the line must contain
  };
  const std::vector<Bad> cases = {
      {"uniaxial_compression", {"--particle-diameter=-0.05"}, "--particle-diameter"},
      {"uniaxial_compression", {"--width", "0.01"}, "--width"},
      {"uniaxial_compression", {"--no-such-option", "1"}, "--no-such-option"},
      {"uniaxial_compression", {"--bond-tensile-strength", "0"}, "--bond-tensile-strength"},
      {"uniaxial_compression", {"--loading-speed", "nan"}, "--loading-speed"},
      {"uniaxial_compression", {"--timestep", "1"}, "--timestep"},
      {"three_point_bending", {"--depth", "0.01"}, "--depth"},
      {"three_point_bending", {"--bond-shear-strength=0"}, "--bond-shear-strength"},
      {"three_point_bending", {"--density", "NaN"}, "--density"},
      {"three_point_bending", {"--span", "-1"}, "--span"},
      {"three_point_bending", {"--packing", "cubic-ish"}, "--packing"},
  };
  int k = 0;
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    const fs::path out = work_dir() / ("bad_" + std::to_string(k));
    args.insert(args.end(), {"--out", out.string(), "--no-plot"});
    const Result r = run(c.program, args, "bad_" + std::to_string(k++));
    INFO(c.program << " " << c.args.front() << ": stderr '" << r.err << "'");
    CHECK(r.rc == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find(c.names) != std::string::npos);
    CHECK(r.err.rfind(std::string(c.program) + ": ", 0) == 0);
    CHECK(r.out.empty());
    CHECK(!fs::exists(out / "summary.json"));
  }
  // three_point_bending's --scalar
  for (const char* bad : {"half", "DOUBLE"}) {
    const fs::path out = work_dir() / ("bad_tpb_scalar_" + std::to_string(k));
    const Result r =
        run("three_point_bending", {"--scalar", bad, "--no-plot", "--out", out.string()},
            "bad_" + std::to_string(k++));
    INFO("three_point_bending --scalar '" << bad << "': stderr '" << r.err << "'");
    CHECK(r.rc == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find("--scalar") != std::string::npos);
    CHECK(!fs::exists(out / "summary.json"));
  }
  // benchmark_plate's --scalar (no --no-plot option there)
  for (const char* bad : {"half", "Float", ""}) {
    const fs::path out = work_dir() / ("bad_scalar_" + std::to_string(k));
    const Result r =
        run("benchmark_plate", {"--scalar", bad, "--steps", "1", "--out", out.string()},
            "bad_" + std::to_string(k++));
    INFO("benchmark_plate --scalar '" << bad << "': stderr '" << r.err << "'");
    CHECK(r.rc == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find("--scalar") != std::string::npos);
    CHECK(r.out.empty());
    CHECK(!fs::exists(out / "summary.json"));
  }
  // --help is not an error
  const Result h = run("three_point_bending", {"--help"}, "help");
  CHECK(h.rc == 0);
  CHECK(h.out.find("--loading-speed") != std::string::npos);
}

TEST_CASE("three_point_bending --scalar float = double where a step moves well past an ulp",
          "[regression][examples]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  // The tiny beam (|x| <= 0.25 m: float ulp 1.5e-8 m) loaded at 0.05 m/s with dt ~2.7e-6 s: the
  // roller moves 1.4e-7 m per step, ~9 ulp, so the increments x += v dt survive the rounding and
  // float must reproduce double (measured: slope +0.8 %, peak +2.8 %). Bounds: the slope within
  // 3 % (the elastic branch is smooth; 3 % is ~1/3 of an ulp per step of systematic rounding), the
  // peak within 6 % (set by which of 4-8 bonds breaks first: one bond of the first crack row is
  // ~6 % of the cross-section's tensile bonds). At the calibration speed (0.01 m/s, 27 nm per
  // step, below half an ulp at the default beam's ends) float is wrong by tens of per cent:
  // docs/performance.md.
  std::map<std::string, std::map<std::string, std::string>> j;
  for (const char* sc : {"double", "float"}) {
    const fs::path out = work_dir() / (std::string("tpb_scalar_") + sc);
    fs::remove_all(out);
    const Result r =
        run("three_point_bending",
            {"--scalar",    sc,          "--span",     "0.4",  "--width",         "0.1",
             "--depth",     "0.1",       "--overhang", "0.05", "--loading-speed", "0.05",
             "--ramp-time", "0.002",     "--threads",  "1",    "--no-plot",       "--quiet",
             "--out",       out.string()},
            std::string("tpb_scalar_") + sc);
    j[sc] = check_summary(r, out, {"scalar", "peak_force_n", "elastic_slope_n_m"});
    CHECK(j[sc].at("scalar") == sc);
  }
  CHECK(number(j["float"], "elastic_slope_n_m") ==
        Approx(number(j["double"], "elastic_slope_n_m")).epsilon(0.03));
  CHECK(number(j["float"], "peak_force_n") ==
        Approx(number(j["double"], "peak_force_n")).epsilon(0.06));
}

TEST_CASE("three_point_bending --scalar mixed = double within 1 % at the calibration speed",
          "[regression][examples][heavy]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  // The default beam at the calibration speed (0.01 m/s), where the float build is wrong by tens
  // of per cent (the roller's steps fall below half an ulp of the positions): mixed precision
  // keeps positions in double and only the bonds' loads in float, whose rounding (2^-24 of the
  // load per step, a random walk to ~1e-5 over the test's ~4e4 steps) is far below the 1 % the
  // performance issue allows for the flexural strength and the slope. Measured: sigma_f +0.06 %,
  // slope +0.03 % (and within 0.12 % / 0.02 % on five seeds of the fcc calibration beam:
  // docs/performance.md); a bond that broke in another order would show as ~1-3 %.
  std::map<std::string, std::map<std::string, std::string>> j;
  for (const char* sc : {"double", "mixed"}) {
    const fs::path out = work_dir() / (std::string("tpb_mixed_") + sc);
    fs::remove_all(out);
    const Result r =
        run("three_point_bending",
            {"--scalar", sc, "--threads", "1", "--no-plot", "--quiet", "--out", out.string()},
            std::string("tpb_mixed_") + sc);
    j[sc] = check_summary(r, out, {"scalar", "flexural_strength_pa", "elastic_slope_n_m"});
    CHECK(j[sc].at("scalar") == sc);
  }
  CHECK(number(j["mixed"], "elastic_slope_n_m") ==
        Approx(number(j["double"], "elastic_slope_n_m")).epsilon(0.01));
  CHECK(number(j["mixed"], "flexural_strength_pa") ==
        Approx(number(j["double"], "flexural_strength_pa")).epsilon(0.01));
}

TEST_CASE("three_point_bending with unbreakable bonds: mid-span stiffness = beam theory",
          "[regression][examples][elastic]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  // A beam of span 1 m, 0.2 x 0.2 m, simple cubic, d = 0.05 m (4 spheres through the depth),
  // bonds that cannot break, loaded at 0.02 m/s (quasi-static: local damping, the ramp) to
  // 1.5 mm of mid-span deflection; the slope is fitted over 20-50 % of the final load.
  const fs::path out = work_dir() / "three_point_bending_elastic";
  fs::remove_all(out);
  const Result r = run("three_point_bending",
                       {"--unbreakable", "--span", "1.0", "--width", "0.2", "--depth", "0.2",
                        "--loading-speed", "0.02", "--max-deflection", "0.0015", "--threads", "1",
                        "--quiet", "--no-plot", "--out", out.string()},
                       "tpb_elastic");
  const auto j = check_summary(r, out, {"elastic_slope_n_m", "elastic_slope_fit_r2"});
  CHECK(number(j, "bonds_broken") == 0);
  CHECK(number(j, "elastic_slope_fit_r2") > 0.999);
  const double L = number(j, "span_m"), b = number(j, "width_m"), h = number(j, "depth_m");
  const double Eb = number(j, "bond_modulus_pa"), kappa = number(j, "stiffness_ratio");
  // The simple-cubic lattice as a continuum (cell 2R, one bond per face, bond axial and shear
  // stiffness K_n = k_n A, K_s = K_n / kappa with k_n = E_b / 2R, A = pi R^2):
  //   Young's modulus along a lattice axis  E = K_n / (2R) = pi / 4 E_b  (the bar test of the
  //   bond issue measures it to 1e-6);
  //   shear modulus  G = K_s / (4R) = E / (2 kappa): in pure shear gamma the spheres do not
  //   turn (symmetry), each bond slides by gamma R and carries K_s gamma R on a face of 4R^2.
  // Timoshenko beam, central load: delta / F = L^3 / (48 E I) + L / (4 kappa_s G A), kappa_s = 5/6.
  const double E = std::numbers::pi / 4 * Eb, G = E / (2 * kappa);
  const double I = b * h * h * h / 12, A = b * h, kappa_s = 5.0 / 6.0;
  const double k_beam = 1 / (L * L * L / (48 * E * I) + L / (4 * kappa_s * G * A));
  const double k = number(j, "elastic_slope_n_m");
  INFO("measured k = " << k << " N/m, Timoshenko with the lattice's E and G: " << k_beam
                       << " N/m (Euler-Bernoulli alone: " << 48 * E * I / (L * L * L) << ")");
  // 5 % (the bound; measured +2.4 %): continuum beam theory for a 4-layer lattice leaves
  // out the bonds' own bending stiffness (k_n I per bond, ~1/n^2 of the section's) and uses the
  // isotropic kappa_s = 5/6 for an anisotropic section; the shear term is 19 % of the compliance
  // here, so dropping it (Euler-Bernoulli) misses by more than the tolerance.
  CHECK(k == Approx(k_beam).epsilon(0.05));
  CHECK(std::abs(k / (48 * E * I / (L * L * L)) - 1) > 0.05);
}
