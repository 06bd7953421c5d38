#pragma once
// Multi-leg structures (jackets of 2-4 cones, Di et al. 2017's multi-leg study): the legs of a
// layout in the simulation frame (drift along +x), which leg meets the ice first, how far the
// others stand downstream, and IceFloe's sheltering rule to set beside the DEM's shadow factors.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/types.hpp"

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

}  // namespace icedem::scene
