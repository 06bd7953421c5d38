#pragma once
// The command line of multi_leg beyond the level-ice scene: the jacket's layout (read into the
// library's scene::jacket_legs and scene::jacket_sheet) and the isolated reference cone (run
// in process, read back from an earlier run's summary, or skipped).
#include <cmath>
#include <icedem/analysis/statistics.hpp>
#include <icedem/io/checkpoint.hpp>
#include <icedem/scene/jacket.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.hpp"
#include "common/ice_options.hpp"

namespace icedem::cli {

inline void add_jacket_options(Options& o) {
  o.add("legs", "2", "number of legs (square: 4, triangle: 3; given by the layout)", within(2, 4));
  o.add("layout", "inline", "inline (along the drift), side (across it), square, triangle");
  o.add("spacing", "0", "centre-to-centre leg spacing [m], >= D; 0: 3 D", within(0, 1e3));
  o.add("drift-angle", "0",
        "drift direction in the structure's frame [deg] (the layout turns by -angle)",
        within(-180, 180));
  o.add("duration", "0",
        "simulated time [s]; 0: until the ice reaches the most downstream leg, + --window",
        within(0, 1e5));
  o.add("window", "3", "with --duration 0: time the last leg spends in the ice [s]",
        positive_up_to(1e5));
  o.add("sheet-length", "0",
        "sheet length along the drift [m]; 0: v * duration + 1.5 D (with --inflow: 2 L_c)",
        within(0, 1e4));
  o.add("sheet-width", "0",
        "sheet width across the drift [m]; 0: the legs' lateral extent + D + 2 clearance (with "
        "--inflow: at least their spread across the drift + 2 L_c)",
        within(0, 1e4));
  o.add("edge-clearance", "1",
        "with --sheet-width 0: clearance of the lateral edges from the outermost legs' "
        "waterline, in D",
        within(0.5, 100));
  o.add("isolated-from", "",
        "summary.json of a previous multi_leg run on the same sheet: its isolated-cone "
        "statistics (instead of running it here)");
  o.add("current", "0",
        "water current along the drift [m/s] (0: still water, as cone_ice; v: the water "
        "carries the broken ice at the drift speed)",
        within(-20, 20));
  o.flag("no-isolated", "skip the isolated reference cone (no shadow factors)");
}

/// The isolated cone's statistics (computed, or read back).
struct Isolated {
  bool have = false;
  double mean = NAN, mean_peak = NAN, max = NAN, t_from = NAN, wall_s = 0;
  std::size_t events = 0;
  std::string source = "none";
};

/// The jacket and its sheet, checked.
struct Jacket {
  std::string layout_name;
  int n = 2;
  double spacing = 0, drift_angle_deg = 0;
  std::vector<scene::Leg> legs;
  std::size_t up = 0;  ///< the most upstream leg
  scene::JacketSheet sheet;
  double outflow_x = 0, outflow_y = 0;  ///< --inflow: where the ice leaves (x, |y - y_centre|)
  std::string iso_from, iso_key;  ///< --isolated-from, and the key of this sheet's isolated run
  bool no_isolated = false;
};

inline Jacket read_jacket(const Options& o, const IceScene& sc) {
  Jacket j;
  const double D = sc.cone.D;
  j.layout_name = o.str("layout");
  scene::Layout layout;
  try {
    layout = scene::parse_layout(j.layout_name);
  } catch (const InputError&) {
    throw UsageError("--layout = " + j.layout_name + ": must be inline, side, square or triangle");
  }
  j.n = static_cast<int>(o.integer("legs", 2, 4));
  if (const int need = scene::layout_legs(layout); need > 0) {
    if (o.given("legs") && j.n != need)
      throw UsageError("--legs = " + o.str("legs") + ": --layout " + j.layout_name + " has " +
                       std::to_string(need) + " legs");
    j.n = need;
  }
  j.spacing = o.non_negative("spacing");
  if (j.spacing == 0) j.spacing = 3 * D;
  if (j.spacing < D)
    throw UsageError("--spacing = " + o.str("spacing") +
                     ": the cones overlap (must be >= --waterline-diameter = " +
                     o.str("waterline-diameter") + ")");
  j.drift_angle_deg = o.in_range("drift-angle", -180, 180);
  const double window = o.positive("window"), clearance = o.num("edge-clearance");
  j.iso_from = o.str("isolated-from");
  j.no_isolated = o.flag_value("no-isolated");
  if (j.no_isolated && !j.iso_from.empty())
    throw UsageError("--isolated-from = " + j.iso_from + ": conflicts with --no-isolated");
  j.legs = scene::jacket_legs(layout, j.n, j.spacing, j.drift_angle_deg);
  j.up = scene::upstream_leg_index(j.legs, j.spacing);
  j.sheet = scene::jacket_sheet(j.legs, j.up, sc, sc.cone, sc.gap, window, clearance, sc.duration,
                                sc.sheet_length, sc.sheet_width,
                                sc.inflow ? 2 * sc.characteristic_length() : 0.0);
  // --inflow: ice leaves downstream of the most downstream leg (as cone_ice's does past its
  // cone) and off the sheet's lane
  double x_last = j.legs[0].x;
  for (const auto& l : j.legs) x_last = std::max(x_last, l.x);
  j.outflow_x = x_last + sc.outflow_x();
  j.outflow_y = sc.outflow_y(j.sheet.width);
  if (j.sheet.width < j.sheet.lateral_extent)
    throw UsageError("--sheet-width = " + o.str("sheet-width") +
                     ": narrower than the legs' lateral extent + D = " +
                     Json::num(j.sheet.lateral_extent) + " m");
  // the isolated run depends on the sheet, where its cone stands in it, the run length and
  // every option that shapes the ice (not on the layout of the other legs)
  std::ostringstream key;
  key.precision(12);
  key << "sheet " << j.sheet.length << "x" << j.sheet.width << " y_off "
      << (j.legs[j.up].y - j.sheet.y_centre) << " T " << j.sheet.duration << "\n"
      << configuration(o, {"legs", "layout", "spacing", "drift-angle", "duration", "window",
                           "sheet-length", "sheet-width", "edge-clearance", "isolated-from",
                           "no-isolated", "flexural-strength", "ice-modulus"});
  j.iso_key = hex64(io::ckpt::fnv1a(key.str().data(), key.str().size()));
  return j;
}

/// The isolated cone's statistics read back from the summary --isolated-from names (refused
/// when its isolated run used another sheet or other parameters).
inline Isolated read_isolated(const Jacket& jk) {
  const auto j = read_summary(jk.iso_from, "--isolated-from");
  const std::string src = "--isolated-from " + jk.iso_from;
  if (summary_string(j, "isolated_key", src) != jk.iso_key)
    throw UsageError("--isolated-from = " + jk.iso_from +
                     ": its isolated run used another sheet or other parameters (isolated_key "
                     "differs)");
  Isolated iso;
  iso.have = true;
  iso.mean = summary_number(j, "isolated_mean_force_x_n", src);
  iso.mean_peak = summary_number(j, "isolated_mean_peak_force_x_n", src);
  iso.max = summary_number(j, "isolated_peak_force_x_n", src);
  iso.t_from = summary_number(j, "isolated_statistics_from_s", src);
  iso.events = static_cast<std::size_t>(summary_number(j, "isolated_peak_events", src));
  iso.source = jk.iso_from;
  return iso;
}

/// Each leg's keys (leg<k>_...: place, loads, shadow factors, IceFloe's) and the leg table.
inline void put_legs(Json& j, const std::vector<scene::Leg>& legs,
                     const scene::JacketLoads& loads) {
  std::string table = "[";
  for (std::size_t k = 0; k < legs.size(); ++k) {
    const auto& l = legs[k];
    const auto& lk = loads.legs[k];
    const std::string p = l.name + "_";
    j.set(p + "x_m", l.x);
    j.set(p + "y_m", l.y);
    j.set(p + "downstream_m", l.travel);
    j.set(p + "angle_from_drift_deg", l.angle_from_drift_deg);
    j.set(p + "mean_force_x_n", lk.x.mean);
    j.set(p + "mean_peak_force_x_n", lk.x.mean_peak);
    {  // the 95 % interval of the mean peak over the leg's events (analysis/statistics.hpp)
      std::vector<double> pk;
      for (const auto& e : lk.x.peaks) pk.push_back(e.value);
      j.set_or_na(p + "mean_peak_force_x_ci95_n", load::mean_ci95(pk).half_width);
    }
    j.set(p + "peak_force_x_n", lk.x.max);
    j.set(p + "peak_events", lk.x.peaks.size());
    j.set(p + "statistics_from_s", lk.t_from);
    // (not applicable: without an isolated run; IceFloe's rule for 2 legs)
    j.set_or_na(p + "shadow_factor", lk.shadow);
    j.set_or_na(p + "shadow_factor_peak", lk.shadow_peak);
    j.set_or_na(p + "icefloe_factor", lk.icefloe);
    table += std::string(k ? ", " : "") + "{\"name\": " + Json::quote(l.name) +
             ", \"x_m\": " + Json::num(l.x) + ", \"y_m\": " + Json::num(l.y) +
             ", \"mean_force_x_n\": " + Json::num(lk.x.mean) +
             ", \"mean_peak_force_x_n\": " + Json::num(lk.x.mean_peak) +
             ", \"shadow_factor\": " + Json::num(lk.shadow) +
             ", \"shadow_factor_peak\": " + Json::num(lk.shadow_peak) + "}";
  }
  j.set_raw("leg_table", table + "]");
}

}  // namespace icedem::cli
