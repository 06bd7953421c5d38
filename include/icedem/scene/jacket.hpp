#pragma once
// Multi-leg structures (jackets of 2-4 cones, Di et al. 2017's multi-leg study): the legs of a
// layout in the simulation frame (drift along +x), which leg meets the ice first, how far the
// others stand downstream, the sheet that lets every leg meet level ice, each leg's load and
// shadow factor against an isolated cone, and IceFloe's sheltering rule to set beside them.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../analysis/ice_load.hpp"
#include "../analysis/load_recorder.hpp"
#include "../core/error.hpp"
#include "../core/types.hpp"
#include "level_ice.hpp"

namespace icedem::scene {

struct Leg {
  std::string name;
  double x = 0, y = 0;              ///< waterline centre, simulation frame (drift along +x) [m]
  double travel = 0;                ///< distance downstream of the most upstream leg [m]
  double angle_from_drift_deg = 0;  ///< direction centroid -> leg against the drift [deg]
};

enum class Layout { inline_, side, square, triangle };

inline Layout parse_layout(const std::string& s) {
  if (s == "inline") return Layout::inline_;
  if (s == "side") return Layout::side;
  if (s == "square") return Layout::square;
  if (s == "triangle") return Layout::triangle;
  throw InputError("layout '" + s + "': must be inline, side, square or triangle");
}
/// Legs a layout has (0: any of 2-4, inline and side).
inline int layout_legs(Layout l) {
  return l == Layout::square ? 4 : (l == Layout::triangle ? 3 : 0);
}

/// The most upstream leg (ties: the first).
inline std::size_t upstream_leg_index(const std::vector<Leg>& legs, double spacing) {
  std::size_t up = 0;
  for (std::size_t k = 1; k < legs.size(); ++k)
    if (legs[k].x < legs[up].x - 1e-9 * spacing) up = k;
  return up;
}

/// The legs of a layout, centred on their centroid: inline (one behind the other along the
/// drift), side (side by side across it), square (2 x 2 of side `spacing`), triangle (3 legs on
/// an equilateral triangle of side `spacing`, one vertex into the drift); the layout is turned
/// by -drift_angle_deg (the drift direction in the structure's frame) so the drift stays along
/// +x. The travel of each leg is measured from the most upstream one (ties: the first).
inline std::vector<Leg> jacket_legs(Layout layout, int n, double spacing, double drift_angle_deg) {
  require_positive("jacket spacing", spacing);
  require_finite("jacket drift angle", drift_angle_deg);
  const int need = layout_legs(layout);
  if (need > 0)
    require(n == need, "jacket legs", n, "= " + std::to_string(need) + " for this layout");
  else
    require(n >= 2 && n <= 4, "jacket legs", n, "in [2, 4]");
  std::vector<Leg> legs(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    auto& l = legs[static_cast<std::size_t>(k)];
    l.name = "leg" + std::to_string(k + 1);
    const double c = k - 0.5 * (n - 1);
    if (layout == Layout::inline_) {
      l.x = c * spacing;
    } else if (layout == Layout::side) {
      l.y = c * spacing;
    } else if (layout == Layout::square) {  // sides along and across the drift at angle 0
      const double sx[4] = {-0.5, -0.5, 0.5, 0.5}, sy[4] = {-0.5, 0.5, -0.5, 0.5};
      l.x = sx[k] * spacing;
      l.y = sy[k] * spacing;
    } else {  // triangle: one vertex upstream (-x), the other two downstream at +-60 deg
      const double r = spacing / std::sqrt(3.0);
      const double a[3] = {pi, pi / 3, -pi / 3};
      l.x = r * std::cos(a[k]);
      l.y = r * std::sin(a[k]);
    }
  }
  const double a = -drift_angle_deg * pi / 180.0, ca = std::cos(a), sa = std::sin(a);
  for (auto& l : legs) {
    const double x = ca * l.x - sa * l.y, y = sa * l.x + ca * l.y;
    l.x = std::abs(x) < 1e-12 ? 0.0 : x;
    l.y = std::abs(y) < 1e-12 ? 0.0 : y;
    l.angle_from_drift_deg =
        (std::hypot(l.x, l.y) > 1e-9 * spacing) ? std::atan2(l.y, l.x) * 180.0 / pi : 0.0;
  }
  const std::size_t up = upstream_leg_index(legs, spacing);
  for (auto& l : legs) l.travel = l.x - legs[up].x;
  return legs;
}

/// IceFloe's sheltering rule (3 or 4 legs): a leg downstream of the centroid within +-60 deg
/// (3 legs) or +-67.5 deg (4 legs) of the drift carries nothing (0), any other leg the load of
/// an isolated one (1); NaN for 2 legs (the rule is not defined for them).
inline double icefloe_factor(const Leg& l, int legs) {
  if (legs < 3) return std::nan("");
  const double lim = legs == 3 ? 60.0 : 67.5;
  return (std::hypot(l.x, l.y) > 1e-9 && std::abs(l.angle_from_drift_deg) <= lim + 1e-9) ? 0.0
                                                                                         : 1.0;
}

/// The sheet of a jacket scene: long enough for every leg to meet level ice.
struct JacketSheet {
  double duration = 0;                                      ///< [s]
  double length = 0, width = 0, y_centre = 0, x_front = 0;  ///< [m]
  double lateral_extent = 0;  ///< of the legs' waterlines, D included [m]
};
/// duration 0: until the ice reaches the most downstream leg (gap / v + its travel / v, plus the
/// first impact's 2 h / v) and then `window` longer; length 0: v duration + 1.5 D; width 0: the
/// legs' lateral extent + D + 2 clearance D. The edge starts `gap` upstream of the most
/// upstream leg's (legs[up]) contact radius. open_length > 0: an open sheet (level ice enters
/// upstream as it advances, scene/inflow.hpp), whose size does not follow the duration: length 0
/// gives open_length, width 0 at least the legs' spread across the drift plus open_length (the
/// single cone's open sheet is 2 L_c by the larger of 2.5 D and 2 L_c).
inline JacketSheet jacket_sheet(const std::vector<Leg>& legs, std::size_t up, const LevelIce& ice,
                                const ConeGeometry& cone, double gap, double window,
                                double clearance, double duration = 0, double length = 0,
                                double width = 0, double open_length = 0) {
  double travel_max = 0, ymin = legs[0].y, ymax = legs[0].y;
  for (const auto& l : legs) {
    travel_max = std::max(travel_max, l.travel);
    ymin = std::min(ymin, l.y);
    ymax = std::max(ymax, l.y);
  }
  JacketSheet s;
  s.duration = duration > 0 ? duration : (gap + travel_max) / ice.v + 2 * ice.h / ice.v + window;
  s.length = length > 0        ? length
             : open_length > 0 ? open_length
                               : ice.v * s.duration + 1.5 * cone.D;
  s.lateral_extent = (ymax - ymin) + cone.D;
  s.width = width > 0 ? width : s.lateral_extent + 2 * clearance * cone.D;
  if (width <= 0 && open_length > 0) s.width = std::max(s.width, (ymax - ymin) + open_length);
  s.y_centre = 0.5 * (ymin + ymax);
  s.x_front = legs[up].x - ice.contact_radius(cone) - gap;
  return s;
}

/// One leg's horizontal load over its own settled window, beside the isolated cone's.
struct LegLoads {
  load::LoadStats x;
  double t_from = 0;
  double shadow = std::nan("");       ///< mean over the isolated cone's mean
  double shadow_peak = std::nan("");  ///< mean peak over the isolated cone's mean peak
  double icefloe = std::nan("");      ///< IceFloe's factor for the leg
};
struct JacketLoads {
  std::vector<LegLoads> legs;
  load::LoadStats total;  ///< the sum of the legs' histories, once every leg is in the ice
  double t_all = 0, sum_mean = 0, sum_mean_peak = 0;
};
/// Each leg k of rec (the recorder's structure k) analysed as a single cone is (breaking
/// cycles, settled from gap + its travel), its shadow factors against an isolated cone's mean
/// and mean peak (NaN unless both are > 0), and the total.
inline JacketLoads jacket_loads(const LevelIce& ice, double gap, const std::vector<Leg>& legs,
                                const load::LoadRecorder& rec, double iso_mean,
                                double iso_mean_peak) {
  JacketLoads r;
  const auto& t = rec.time();
  std::vector<double> total(t.size(), 0.0);
  auto ratio = [](double a, double b) { return b > 0 ? a / b : std::nan(""); };
  for (std::size_t k = 0; k < legs.size(); ++k) {
    const auto& s = rec.series(k);
    for (std::size_t q = 0; q < t.size(); ++q) total[q] += s.fx[q];
    LegLoads l;
    l.t_from = settled_time(ice, gap, legs[k].travel);
    r.t_all = std::max(r.t_all, l.t_from);
    l.x = load::analyse_breaking(t, s.fx, l.t_from, ice.h, ice.v);
    r.sum_mean += l.x.mean, r.sum_mean_peak += l.x.mean_peak;
    l.shadow = ratio(l.x.mean, iso_mean);
    l.shadow_peak = ratio(l.x.mean_peak, iso_mean_peak);
    l.icefloe = icefloe_factor(legs[k], static_cast<int>(legs.size()));
    r.legs.push_back(l);
  }
  r.total = load::analyse_breaking(t, total, r.t_all, ice.h, ice.v);
  return r;
}

}  // namespace icedem::scene
