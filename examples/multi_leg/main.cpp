// multi_leg: level ice drifting against a jacket of 2-4 upward-breaking cones (Di et al. 2017,
// the multi-leg study): legs behind other legs meet broken ice instead of level ice (shadowing).
//
// The scene is cone_ice's (examples/common/ice_scene.hpp): a floating sheet pushed at the drift
// speed by its upstream edge, free lateral edges, ParallelBond + MohrCoulomb, LinearContact,
// Water. The legs are placed by --layout (inline: one behind the other along the drift; side:
// side by side across it; square: 4 legs on a square of side --spacing; triangle: 3 legs on an
// equilateral triangle, one vertex pointing into the drift) and the layout is turned by
// --drift-angle (the drift direction in the structure's frame; the simulation keeps the drift
// along +x and rotates the layout by -angle). The sheet is sized so that every leg meets level
// ice: the edge starts --gap upstream of the most upstream leg, the run lasts until the ice has
// reached the most downstream leg and then --window longer, and the lateral edges stay
// --edge-clearance diameters clear of the outermost legs' waterline.
//
// Each leg's load history is recorded (one CSV per leg) and analysed as cone_ice does; the
// shadow factor of a leg is its mean (and mean-peak) horizontal load over its own settled window
// divided by that of an isolated single cone under the same ice: the same sheet (dimensions,
// particles, parameters, seed) with one cone at the position of the most upstream leg, run in
// process after the multi-leg scene (or read from a previous run's summary.json with
// --isolated-from; --no-isolated skips it).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "common/ice_scene.hpp"

using namespace icedem;
namespace fs = std::filesystem;

namespace {

struct Leg {
  std::string name;
  double x = 0, y = 0;              ///< waterline centre, simulation frame (drift along +x) [m]
  double travel = 0;                ///< distance downstream of the most upstream leg [m]
  double angle_from_drift_deg = 0;  ///< direction centroid -> leg against the drift [deg]
};

/// The legs of a layout in the structure's frame (drift angle 0: drift along +x), centred on
/// their centroid.
std::vector<Leg> layout_legs(const std::string& layout, int n, double s) {
  std::vector<Leg> legs(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    auto& l = legs[static_cast<std::size_t>(k)];
    l.name = "leg" + std::to_string(k + 1);
    const double c = k - 0.5 * (n - 1);
    if (layout == "inline") {
      l.x = c * s;
    } else if (layout == "side") {
      l.y = c * s;
    } else if (layout == "square") {  // 2 x 2, sides along and across the drift at angle 0
      const double sx[4] = {-0.5, -0.5, 0.5, 0.5}, sy[4] = {-0.5, 0.5, -0.5, 0.5};
      l.x = sx[k] * s;
      l.y = sy[k] * s;
    } else {  // triangle: one vertex upstream (-x), the other two downstream at +-60 deg
      const double r = s / std::sqrt(3.0);
      const double a[3] = {pi, pi / 3, -pi / 3};
      l.x = r * std::cos(a[k]);
      l.y = r * std::sin(a[k]);
    }
  }
  return legs;
}

/// Keys of a summary.json (flat).
std::map<std::string, std::string> read_summary(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw cli::UsageError("--isolated-from: cannot open '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const auto nl = text.rfind('\n');
  if (nl != std::string::npos) text = text.substr(nl + 1);  // the last line
  return cli::Json::parse_flat(text, "--isolated-from " + path);
}

double summary_number(const std::map<std::string, std::string>& j, const std::string& key,
                      const std::string& path) {
  const auto it = j.find(key);
  if (it == j.end())
    throw cli::UsageError("--isolated-from " + path + ": no key '" + key +
                          "' (not a multi_leg summary with an isolated run)");
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(it->second, &used);
  } catch (...) {
    used = 0;
  }
  if (used == 0 || used != it->second.size() || !std::isfinite(x))
    throw cli::UsageError("--isolated-from " + path + ": '" + key + "' is not a number");
  return x;
}

/// The isolated cone's statistics (computed, or read back).
struct Isolated {
  bool have = false;
  double mean = 0, mean_peak = 0, max = 0, t_from = 0;
  std::size_t events = 0;
  double wall_s = 0;
  std::string source;
};

}  // namespace

int main(int argc, char** argv) {
  return cli::guarded_main("multi_leg", [&]() -> int {
    cli::Options o("multi_leg",
                   "level ice against 2-4 cones (a jacket): per-leg loads and shadow factors "
                   "against an isolated cone under the same ice");
    scene::add_ice_options(o, "out/multi_leg");
    // one sphere through the default 0.2 m ice (cone_ice: two). The ice needs (gap + 3 D) / v
    // = 3.9 s to reach the second leg of the default jacket, so cone_ice's d = 0.1 m would take
    // ~12 min for the two scenes; d = 0.2 m takes ~1 min (docs/multi_leg.md: the isolated cone's
    // mean peak load is of the same order as cone_ice's at d = 0.1 m, within the run-to-run
    // scatter). --particle-diameter 0.1 restores cone_ice's resolution.
    o.add("particle-diameter", "0.2",
          "particle diameter d [m] (h / d spheres through the thickness; cone_ice: 0.1)");
    o.add("legs", "2", "number of legs, 2-4 (square: 4, triangle: 3; given by the layout)");
    o.add("layout", "inline", "inline (along the drift), side (across it), square, triangle");
    o.add("spacing", "0", "centre-to-centre leg spacing [m], >= D; 0: 3 D");
    o.add("drift-angle", "0",
          "drift direction in the structure's frame [deg], in [-180, 180] (the layout turns by "
          "-angle)");
    o.add("duration", "0",
          "simulated time [s]; 0: until the ice reaches the most downstream leg, + --window");
    o.add("window", "3", "with --duration 0: time the last leg spends in the ice [s], > 0");
    o.add("sheet-length", "0", "sheet length along the drift [m]; 0: v * duration + 1.5 D");
    o.add("sheet-width", "0",
          "sheet width across the drift [m]; 0: the legs' lateral extent + D + 2 clearance");
    o.add("edge-clearance", "1",
          "with --sheet-width 0: clearance of the lateral edges from the outermost legs' "
          "waterline, in D, >= 0.5");
    o.add("isolated-from", "",
          "summary.json of a previous multi_leg run on the same sheet: its isolated-cone "
          "statistics (instead of running it here)");
    o.add("current", "0",
          "water current along the drift [m/s] (0: still water, as cone_ice; v: the water "
          "carries the broken ice at the drift speed)");
    o.flag("no-isolated", "skip the isolated reference cone (no shadow factors)");
    if (!o.parse(argc, argv)) return 0;
    auto sc = scene::read_ice_scene(o);
    const double D = sc.cone.D;
    sc.wp.current = Vec3<double>(o.num("current"), 0, 0);

    // ---------------------------------------------------------------- layout
    const std::string layout = o.str("layout");
    if (layout != "inline" && layout != "side" && layout != "square" && layout != "triangle")
      throw cli::UsageError("--layout = " + layout + ": must be inline, side, square or triangle");
    int n = static_cast<int>(o.integer("legs", 2, 4));
    if (layout == "square" || layout == "triangle") {
      const int need = layout == "square" ? 4 : 3;
      if (o.given("legs") && n != need)
        throw cli::UsageError("--legs = " + o.str("legs") + ": --layout " + layout + " has " +
                              std::to_string(need) + " legs");
      n = need;
    }
    double spacing = o.non_negative("spacing");
    if (spacing == 0) spacing = 3 * D;
    if (spacing < D)
      throw cli::UsageError("--spacing = " + o.str("spacing") +
                            ": the cones overlap (must be >= --waterline-diameter = " +
                            o.str("waterline-diameter") + ")");
    const double theta_deg = o.in_range("drift-angle", -180, 180);
    const double window = o.positive("window");
    const double clearance = o.num("edge-clearance");
    if (!(clearance >= 0.5))
      throw cli::UsageError("--edge-clearance = " + o.str("edge-clearance") + ": must be >= 0.5");
    const std::string iso_from = o.str("isolated-from");
    const bool no_isolated = o.flag_value("no-isolated");
    if (no_isolated && !iso_from.empty())
      throw cli::UsageError("--isolated-from = " + iso_from + ": conflicts with --no-isolated");

    // turn the layout by -theta: the drift stays along +x
    auto legs = layout_legs(layout, n, spacing);
    {
      const double a = -theta_deg * pi / 180.0, ca = std::cos(a), sa = std::sin(a);
      for (auto& l : legs) {
        const double x = ca * l.x - sa * l.y, y = sa * l.x + ca * l.y;
        l.x = std::abs(x) < 1e-12 ? 0.0 : x;
        l.y = std::abs(y) < 1e-12 ? 0.0 : y;
        l.angle_from_drift_deg =
            (std::hypot(l.x, l.y) > 1e-9 * spacing) ? std::atan2(l.y, l.x) * 180.0 / pi : 0.0;
      }
    }
    // the most upstream leg (ties: the first)
    std::size_t up = 0;
    for (std::size_t k = 1; k < legs.size(); ++k)
      if (legs[k].x < legs[up].x - 1e-9 * spacing) up = k;
    double xmax = legs[0].x, ymin = legs[0].y, ymax = legs[0].y;
    for (auto& l : legs) {
      l.travel = l.x - legs[up].x;
      xmax = std::max(xmax, l.x);
      ymin = std::min(ymin, l.y);
      ymax = std::max(ymax, l.y);
    }
    const double travel_max = xmax - legs[up].x;

    // ---------------------------------------------------------------- the sheet
    double T = sc.duration;
    if (T == 0) T = (sc.gap + travel_max) / sc.v + 2 * sc.h / sc.v + window;
    double Ls = sc.sheet_length, W = sc.sheet_width;
    if (Ls == 0) Ls = sc.v * T + 1.5 * D;
    if (W == 0) W = (ymax - ymin) + D + 2 * clearance * D;
    if (W < (ymax - ymin) + D)
      throw cli::UsageError("--sheet-width = " + o.str("sheet-width") +
                            ": narrower than the legs' lateral extent + D = " +
                            cli::Json::num((ymax - ymin) + D) + " m");
    const double y_centre = 0.5 * (ymin + ymax);
    const double x_front = legs[up].x - sc.r_contact() - sc.gap;

    // the isolated run: what it depends on, to check a summary read back with --isolated-from
    std::ostringstream key;
    key.precision(12);
    key << "sheet " << Ls << "x" << W << " y_off " << (legs[up].y - y_centre) << " T " << T;
    for (const char* k : {"cone-angle",
                          "waterline-diameter",
                          "neck-diameter",
                          "cone-depth",
                          "leg-height",
                          "ice-thickness",
                          "ice-speed",
                          "gap",
                          "structure-friction",
                          "water-density",
                          "drag-coefficient",
                          "current",
                          "damping",
                          "sample-every",
                          "timestep-fraction",
                          "particle-diameter",
                          "packing",
                          "jitter",
                          "radius-scatter",
                          "density",
                          "bond-modulus",
                          "stiffness-ratio",
                          "bond-radius",
                          "bond-tensile-strength",
                          "bond-shear-strength",
                          "bond-friction",
                          "strength-cov",
                          "friction",
                          "restitution",
                          "timestep",
                          "seed"})
      key << " " << k << "=" << o.str(k);
    const std::string iso_key = scene::hex64([&] {
      std::uint64_t hsh = 1469598103934665603ull;
      for (char c : key.str()) hsh = (hsh ^ static_cast<unsigned char>(c)) * 1099511628211ull;
      return hsh;
    }());
    Isolated iso;
    if (!iso_from.empty()) {
      const auto j = read_summary(iso_from);
      const auto it = j.find("isolated_key");
      if (it == j.end() || it->second != iso_key)
        throw cli::UsageError("--isolated-from = " + iso_from +
                              ": its isolated run used another sheet or other parameters "
                              "(isolated_key differs)");
      iso.have = true;
      iso.mean = summary_number(j, "isolated_mean_force_x_n", iso_from);
      iso.mean_peak = summary_number(j, "isolated_mean_peak_force_x_n", iso_from);
      iso.max = summary_number(j, "isolated_peak_force_x_n", iso_from);
      iso.t_from = summary_number(j, "isolated_statistics_from_s", iso_from);
      iso.events = static_cast<std::size_t>(summary_number(j, "isolated_peak_events", iso_from));
      iso.source = iso_from;
    }

    if (!sc.quiet) std::cerr << sc.note;
    if (!sc.quiet)
      std::cerr << "multi_leg: " << n << " legs, " << layout << ", spacing " << spacing
                << " m, drift angle " << theta_deg << " deg; sheet " << Ls << " x " << W << " m, "
                << T << " s\n";

    return scene::with_damping(sc, [&](auto damping_policy) -> int {
      // ---------------------------------------------------------------- the jacket
      index_t driven = 0;
      auto sim = scene::make_sim(sc, scene::make_sheet(sc, x_front, y_centre, Ls, W, &driven),
                                 damping_policy);
      std::vector<std::size_t> ids;
      std::vector<fs::path> csvs;
      for (const auto& l : legs) {
        ids.push_back(
            sim->add_structure(sc.cone.at(l.x, l.y), LinearContact<double>(sc.ice_steel), l.name));
        csvs.push_back(sc.out / ("loads_" + l.name + ".csv"));
        if (sc.vtk_every > 0)
          scene::write_cone_vtp(sc.out / (l.name + ".vtp"), sc.cone.at(0, 0), l.x, l.y);
      }
      const auto plan = scene::plan_steps(sc, *sim, T);
      if (!sc.quiet)
        std::cerr << "multi_leg: " << sim->particles().size() << " particles, "
                  << sim->bonds().size() << " bonds, dt = " << plan.dt << " s (" << plan.mode
                  << " limit " << plan.dt_crit << " s), " << plan.steps << " steps\n";
      scene::LoadRecorder rec(ids, csvs);
      const auto run = scene::run_ice(sc, *sim, plan, rec, "jacket", true, ids[up]);
      const std::uint64_t hash = sim->state_hash();

      // ---------------------------------------------------------------- the isolated cone
      if (!no_isolated && !iso.have) {
        auto isim =
            scene::make_sim(sc, scene::make_sheet(sc, x_front, y_centre, Ls, W), damping_policy);
        const std::size_t c = isim->add_structure(sc.cone.at(legs[up].x, legs[up].y),
                                                  LinearContact<double>(sc.ice_steel), "isolated");
        const auto iplan = scene::plan_steps(sc, *isim, T);
        scene::LoadRecorder irec({c}, {sc.out / "loads_isolated.csv"});
        const auto irun = scene::run_ice(sc, *isim, iplan, irec, "isolated", false, c);
        iso.t_from = scene::settled_time(sc);
        const auto st = scene::analyse_loads(sc, irec.time(), irec.series(0).fx, iso.t_from);
        iso.have = true;
        iso.mean = st.mean;
        iso.mean_peak = st.mean_peak;
        iso.max = st.max;
        iso.events = st.peaks.size();
        iso.wall_s = irun.wall_s;
        iso.source = "computed";
      }

      // ---------------------------------------------------------------- analysis
      cli::Json j;
      std::string legs_json = "[";
      const auto& t = rec.time();
      std::vector<double> total(t.size(), 0.0);
      double t_all = 0, sum_mean = 0, sum_mean_peak = 0;
      std::vector<double> leg_mean;
      for (std::size_t k = 0; k < legs.size(); ++k) {
        const auto& l = legs[k];
        const auto& s = rec.series(k);
        for (std::size_t q = 0; q < t.size(); ++q) total[q] += s.fx[q];
        const double t_from = scene::settled_time(sc, l.travel);
        t_all = std::max(t_all, t_from);
        const auto sx = scene::analyse_loads(sc, t, s.fx, t_from);
        sum_mean += sx.mean;
        leg_mean.push_back(sx.mean);
        sum_mean_peak += sx.mean_peak;
        const std::string p = l.name + "_";
        j.set(p + "x_m", l.x);
        j.set(p + "y_m", l.y);
        j.set(p + "downstream_m", l.travel);
        j.set(p + "angle_from_drift_deg", l.angle_from_drift_deg);
        j.set(p + "mean_force_x_n", sx.mean);
        j.set(p + "mean_peak_force_x_n", sx.mean_peak);
        j.set(p + "peak_force_x_n", sx.max);
        j.set(p + "peak_events", sx.peaks.size());
        j.set(p + "statistics_from_s", t_from);
        const double sf = iso.have && iso.mean > 0 ? sx.mean / iso.mean : NAN;
        const double sfp = iso.have && iso.mean_peak > 0 ? sx.mean_peak / iso.mean_peak : NAN;
        j.set(p + "shadow_factor", sf);
        j.set(p + "shadow_factor_peak", sfp);
        // IceFloe's sheltering rule (3 or 4 legs): downstream of the centroid within +-60 deg
        // (3 legs) or +-67.5 deg (4 legs) of the drift: factor 0
        double icefloe = NAN;
        if (n >= 3) {
          const double lim = n == 3 ? 60.0 : 67.5;
          icefloe = (std::hypot(l.x, l.y) > 1e-9 && std::abs(l.angle_from_drift_deg) <= lim + 1e-9)
                        ? 0.0
                        : 1.0;
        }
        j.set(p + "icefloe_factor", icefloe);
        if (k) legs_json += ", ";
        legs_json += "{\"name\": " + cli::Json::quote(l.name) +
                     ", \"x_m\": " + cli::Json::num(l.x) + ", \"y_m\": " + cli::Json::num(l.y) +
                     ", \"mean_force_x_n\": " + cli::Json::num(sx.mean) +
                     ", \"mean_peak_force_x_n\": " + cli::Json::num(sx.mean_peak) +
                     ", \"shadow_factor\": " + cli::Json::num(sf) +
                     ", \"shadow_factor_peak\": " + cli::Json::num(sfp) + "}";
      }
      legs_json += "]";
      // the total load: the sum of the legs' histories, once every leg is in the ice
      const auto stot = scene::analyse_loads(sc, t, total, t_all);
      j.set("legs", n);
      j.set("layout", layout);
      j.set("spacing_m", spacing);
      j.set("spacing_over_d", spacing / D);
      j.set("drift_angle_deg", theta_deg);
      j.set("upstream_leg", legs[up].name);
      j.set("total_mean_force_x_n", stot.mean);
      j.set("total_mean_peak_force_x_n", stot.mean_peak);
      j.set("total_peak_force_x_n", stot.max);
      j.set("total_statistics_from_s", t_all);
      j.set("sum_leg_mean_force_x_n", sum_mean);
      j.set("sum_leg_mean_peak_force_x_n", sum_mean_peak);
      const double niso = static_cast<double>(n);
      j.set("isolated", iso.have ? iso.source : std::string("none"));
      j.set("isolated_key", iso_key);
      j.set("isolated_mean_force_x_n", iso.have ? iso.mean : NAN);
      j.set("isolated_mean_peak_force_x_n", iso.have ? iso.mean_peak : NAN);
      j.set("isolated_peak_force_x_n", iso.have ? iso.max : NAN);
      j.set("isolated_peak_events", iso.events);
      j.set("isolated_statistics_from_s", iso.have ? iso.t_from : NAN);
      j.set("isolated_wall_s", iso.wall_s);
      j.set("sum_isolated_mean_force_x_n", iso.have ? niso * iso.mean : NAN);
      // the group factor: the jacket's mean load over the algebraic sum of isolated legs
      j.set("total_over_isolated_sum",
            iso.have && iso.mean > 0 ? stot.mean / (niso * iso.mean) : NAN);
      j.set("sum_mean_peak_over_isolated_sum",
            iso.have && iso.mean_peak > 0 ? sum_mean_peak / (niso * iso.mean_peak) : NAN);
      j.set("total_mean_peak_over_isolated_sum",
            iso.have && iso.mean_peak > 0 ? stot.mean_peak / (niso * iso.mean_peak) : NAN);
      j.set("jamming_prone_spacing", spacing < 4 * D);  // IceFloe's flag: spacing < 4 D
      j.set_raw("leg_table", legs_json);
      j.set("state_hash", scene::hex64(hash));
      j.set("max_particle_speed_m_s", run.vmax);
      j.set("energy_balance_error", run.energy_balance_error);
      j.set("particles", static_cast<long long>(sim->particles().size()));
      j.set("driven_particles", static_cast<long long>(driven));
      j.set("bonds", static_cast<long long>(sim->bonds().size()));
      j.set("bonds_broken", static_cast<long long>(sim->cracks().size()));
      j.set("steps", static_cast<long long>(plan.steps));
      j.set("timestep_s", plan.dt);
      j.set("duration_s", T);
      j.set("simulated_s", sim->time());
      j.set("sheet_length_m", Ls);
      j.set("sheet_width_m", W);
      j.set("wall_s", run.wall_s);
      j.set("ns_per_particle_step",
            run.wall_s * 1e9 /
                (static_cast<double>(plan.steps) * static_cast<double>(sim->particles().size())));
      j.set("cone_angle_deg", sc.cone.alpha_deg);
      j.set("waterline_diameter_m", D);
      j.set("neck_diameter_m", sc.cone.DT);
      j.set("ice_thickness_m", sc.h);
      j.set("ice_speed_m_s", sc.v);
      j.set("particle_diameter_m", sc.d);
      j.set("threads", max_threads());
      j.set("damping", sc.damping);
      j.set("current_m_s", sc.wp.current.x());
      if (!sc.no_plot) {
        std::vector<std::string> args = {(sc.out / "multi_leg.png").string(),
                                         cli::Json::num(iso.have ? iso.mean_peak : NAN)};
        for (const auto& c : csvs) args.push_back(c.string());
        if (iso.source == "computed") args.push_back((sc.out / "loads_isolated.csv").string());
        cli::plot(fs::path(ICEDEM_EXAMPLE_DIR) / "plot.py", args, sc.quiet);
      }
      if (!sc.quiet) {
        std::cerr << "multi_leg: ";
        for (std::size_t k = 0; k < legs.size(); ++k)
          std::cerr << legs[k].name << " mean F_x " << leg_mean[k] / 1e3 << " kN, shadow factor "
                    << (iso.have && iso.mean > 0 ? leg_mean[k] / iso.mean : NAN) << "; ";
        std::cerr << "total mean " << stot.mean / 1e3 << " kN vs " << niso << " x isolated "
                  << (iso.have ? iso.mean / 1e3 : NAN) << " kN\n";
      }
      cli::finish(j, sc.out);
      return 0;
    });
  });
}
