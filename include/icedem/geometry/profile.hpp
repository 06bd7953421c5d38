#pragma once
// Axisymmetric profile bodies (a polyline in (rho, z) revolved about a vertical axis) and the
// factories of the structures ice meets: upward / downward cones, double cones, cylinders.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "../core/error.hpp"
#include "../core/types.hpp"
#include "primitives.hpp"

namespace icedem::geom {

/// Axisymmetric solid (a cone, a cylinder, a double cone): a polyline in the meridian half-plane
/// (rho >= 0, z) revolved about the vertical axis through axis_point = (x, y).
///
/// Orientation (validate() enforces it): the polyline starts on the axis (rho = 0) at the
/// bottom, runs outward and up, and ends on the axis at the top; every interior point lies off
/// the axis (rho > 0). Closed by the axis from the top back to the bottom, it bounds the solid's
/// meridian section counter-clockwise in the (rho, z) plane (rho to the right, z up), so the
/// solid lies to the left of each segment and a segment's outward normal is its direction
/// turned clockwise, (dz, -drho) / |d|. No zero-length segments, no self-intersection, positive
/// enclosed area. The axis itself is not a surface: a point on it between the end points is
/// inside.
///
/// closest(): p maps to (rho, z) = (|p_xy - axis|, p_z); the nearest point of the polyline
/// (segments and vertices) is found in 2D, which is exact for the revolved surface: the mantle,
/// the flat faces, the edges (revolved vertices) and an apex (a vertex on the axis) all come
/// out exactly. The sign is a crossing test of the meridian section. The 2D result maps back
/// along the radial direction u = (p_xy - axis) / rho; on the axis (rho = 0) u = +x, a fixed
/// choice that is still correct: there the nearest point is on the axis or on a whole circle,
/// every point of which is nearest. Normal: a segment's outward normal; at a vertex the
/// direction from the vertex to p (outward: sign-corrected inside), and for p on a vertex the
/// bisector of the adjacent segments' normals (vertical at a vertex on the axis).
template <class S = double>
struct Profile {
  using Vec2 = Eigen::Matrix<S, 2, 1>;  ///< (rho, z) in the meridian half-plane, or (x, y)
  std::vector<Vec2> points;             ///< meridian polyline (rho, z), bottom to top [m]
  Vec2 axis_point = Vec2::Zero();       ///< (x, y) of the vertical axis [m]

  /// Result of the meridian-plane query: signed distance, nearest point and outward normal.
  struct Meridian {
    S distance;
    Vec2 point, normal;
  };

  void validate() const {
    const auto n = points.size();
    require(n >= 3, "profile points (count)", static_cast<double>(n), ">= 3");
    require_finite("profile axis_point x", static_cast<double>(axis_point.x()));
    require_finite("profile axis_point y", static_cast<double>(axis_point.y()));
    for (std::size_t k = 0; k < n; ++k) {
      const std::string at = "profile point " + std::to_string(k);
      require_finite(at + " rho", static_cast<double>(points[k].x()));
      require_finite(at + " z", static_cast<double>(points[k].y()));
      if (k == 0 || k + 1 == n)
        require(points[k].x() == S(0), at + " rho", static_cast<double>(points[k].x()),
                "0 (the polyline starts and ends on the axis)");
      else
        require(points[k].x() > S(0), at + " rho", static_cast<double>(points[k].x()),
                "> 0 (only the end points lie on the axis)");
    }
    require(points.back().y() > points.front().y(), "profile last point z",
            static_cast<double>(points.back().y()),
            "> the first point's z (the polyline runs from the bottom of the axis to the top)");
    for (std::size_t k = 0; k + 1 < n; ++k)
      require((points[k + 1] - points[k]).squaredNorm() > S(0),
              "profile segment " + std::to_string(k) + " length", 0.0, "> 0 (repeated point)");
    // shoelace area of the closed meridian section (the closing axis segment adds nothing)
    double area2 = 0;
    for (std::size_t k = 0; k + 1 < n; ++k)
      area2 += static_cast<double>(points[k].x()) * static_cast<double>(points[k + 1].y()) -
               static_cast<double>(points[k + 1].x()) * static_cast<double>(points[k].y());
    require(
        area2 > 0, "profile meridian area", 0.5 * area2,
        "> 0 (counter-clockwise in (rho, z): bottom on the axis, outward, up, back to the axis)");
    // simple polygon: adjacent segments must not fold back, others must not touch
    for (std::size_t i = 0; i + 1 < n; ++i) {
      if (i + 2 < n) {
        const Vec2 d0 = points[i + 1] - points[i], d1 = points[i + 2] - points[i + 1];
        if (cross2(d0, d1) == S(0) && d0.dot(d1) < S(0))
          throw InputError("profile segments " + std::to_string(i) + " and " +
                           std::to_string(i + 1) + ": the polyline folds back on itself");
      }
      for (std::size_t j = i + 2; j + 1 < n; ++j)
        if (segments_touch(points[i], points[i + 1], points[j], points[j + 1]))
          throw InputError("profile segments " + std::to_string(i) + " and " + std::to_string(j) +
                           " intersect (the meridian polyline must be simple)");
    }
  }

  /// Nearest point of the polyline to q = (rho, z), signed distance (> 0 outside) and normal.
  [[nodiscard]] Meridian closest_meridian(const Vec2& q) const {
    const std::size_t n = points.size();
    S best = std::numeric_limits<S>::infinity();
    std::size_t seg = 0;
    S tbest = 0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const Vec2 a = points[k], e = points[k + 1] - a;
      const S t = std::clamp((q - a).dot(e) / e.squaredNorm(), S(0), S(1));
      const S d2 = (q - (a + t * e)).squaredNorm();
      if (d2 < best) best = d2, seg = k, tbest = t;
    }
    const S s = inside(q) ? S(-1) : S(1);
    const S d = std::sqrt(best);
    Meridian out;
    out.distance = s * d;
    if (tbest > S(0) && tbest < S(1)) {  // segment interior: its outward normal
      out.point = points[seg] + tbest * (points[seg + 1] - points[seg]);
      out.normal = segment_normal(seg);
      return out;
    }
    const std::size_t v = tbest <= S(0) ? seg : seg + 1;  // a vertex
    out.point = points[v];
    if (d > S(0)) {
      out.normal = (s / d) * (q - points[v]);
      return out;
    }
    // q on the vertex: bisector of the adjacent normals (mirror image across the axis at an end)
    Vec2 b;
    if (v == 0) {
      b = Vec2(0, segment_normal(0).y());
    } else if (v + 1 == n) {
      b = Vec2(0, segment_normal(n - 2).y());
    } else {
      b = segment_normal(v - 1) + segment_normal(v);
      if (b.squaredNorm() == S(0)) b = segment_normal(v - 1);
    }
    out.normal = b.normalized();
    return out;
  }

  SurfacePoint<S> closest(const Vec3<S>& p) const {
    const S dx = p.x() - axis_point.x(), dy = p.y() - axis_point.y();
    const S rho = std::hypot(dx, dy);
    S ux = 1, uy = 0;  // on the axis: a fixed radial direction (any one is correct)
    if (rho > S(0)) ux = dx / rho, uy = dy / rho;
    const Meridian m = closest_meridian(Vec2(rho, p.z()));
    return {
        m.distance,
        Vec3<S>(axis_point.x() + m.point.x() * ux, axis_point.y() + m.point.x() * uy, m.point.y()),
        Vec3<S>(m.normal.x() * ux, m.normal.x() * uy, m.normal.y())};
  }

  /// Whether q = (rho >= 0, z) is inside the meridian section (crossing test along +rho; the
  /// closing axis segment is never crossed by that ray, so the axis counts as inside).
  [[nodiscard]] bool inside(const Vec2& q) const {
    bool in = false;
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
      const Vec2 a = points[k], b = points[k + 1];
      if ((a.y() > q.y()) != (b.y() > q.y())) {
        const S r = a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
        if (r > q.x()) in = !in;
      }
    }
    return in;
  }

  /// Outward unit normal of segment k in (rho, z).
  [[nodiscard]] Vec2 segment_normal(std::size_t k) const {
    const Vec2 e = points[k + 1] - points[k];
    return Vec2(e.y(), -e.x()) / e.norm();
  }

  [[nodiscard]] Vec3<S> bbox_lo() const {
    const auto [r, z0, z1] = extent();
    return {axis_point.x() - r, axis_point.y() - r, z0};
  }
  [[nodiscard]] Vec3<S> bbox_hi() const {
    const auto [r, z0, z1] = extent();
    return {axis_point.x() + r, axis_point.y() + r, z1};
  }

 private:
  struct Extent {
    S rho_max, z_min, z_max;
  };
  [[nodiscard]] Extent extent() const {
    Extent e{0, std::numeric_limits<S>::infinity(), -std::numeric_limits<S>::infinity()};
    for (const auto& q : points) {
      e.rho_max = std::max(e.rho_max, q.x());
      e.z_min = std::min(e.z_min, q.y());
      e.z_max = std::max(e.z_max, q.y());
    }
    return e;
  }
  static S cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
  static int orient(const Vec2& a, const Vec2& b, const Vec2& c) {
    const S o = cross2(b - a, c - a);
    return (o > S(0)) - (o < S(0));
  }
  static bool on_box(const Vec2& a, const Vec2& b, const Vec2& c) {  // c within a-b's box
    return c.x() >= std::min(a.x(), b.x()) && c.x() <= std::max(a.x(), b.x()) &&
           c.y() >= std::min(a.y(), b.y()) && c.y() <= std::max(a.y(), b.y());
  }
  static bool segments_touch(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
              o4 = orient(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) return true;
    return (o1 == 0 && on_box(a, b, c)) || (o2 == 0 && on_box(a, b, d)) ||
           (o3 == 0 && on_box(c, d, a)) || (o4 == 0 && on_box(c, d, b));
  }
};

namespace detail {
/// Profile from (rho, z) points, dropping consecutive repeats (a zero-length leg or lid).
template <class S>
Profile<S> profile_from(std::vector<typename Profile<S>::Vec2> pts, S x, S y) {
  Profile<S> p;
  p.axis_point = typename Profile<S>::Vec2(x, y);
  for (const auto& q : pts)
    if (p.points.empty() || q != p.points.back()) p.points.push_back(q);
  p.validate();
  return p;
}
/// Field names in the messages of a cone factory: the factory, the neck diameter, the cone's
/// extent beyond the waterline and the leg's length (the downward cone mirrors them).
struct ConeFields {
  const char *factory, *neck, *extent, *leg;
};
/// Meridian points of an upward-breaking cone (see upward_cone), bottom to top.
template <class S>
std::vector<typename Profile<S>::Vec2> upward_cone_points(const ConeFields& nm, S D_waterline,
                                                          S angle_deg, S D_top, S depth_below,
                                                          S leg_height, S x, S y) {
  using V = typename Profile<S>::Vec2;
  const std::string f(nm.factory);
  require_positive(f + " D_waterline", static_cast<double>(D_waterline));
  require(std::isfinite(static_cast<double>(angle_deg)) && angle_deg > S(0) && angle_deg < S(90),
          f + " angle_deg", static_cast<double>(angle_deg),
          "in (0, 90) degrees from the horizontal");
  require(std::isfinite(static_cast<double>(D_top)) && D_top >= S(0) && D_top < D_waterline,
          f + " " + nm.neck, static_cast<double>(D_top),
          "in [0, D_waterline) (the neck is narrower than the waterline)");
  require_non_negative(f + " " + nm.extent, static_cast<double>(depth_below));
  require_non_negative(f + " " + nm.leg, static_cast<double>(leg_height));
  require(!(D_top == S(0) && leg_height > S(0)), f + " " + nm.leg, static_cast<double>(leg_height),
          std::string("0 when ") + nm.neck + " = 0 (a leg of zero diameter)");
  require_finite(f + " x", static_cast<double>(x));
  require_finite(f + " y", static_cast<double>(y));
  const S ta = std::tan(angle_deg * S(pi / 180));
  const S Rw = D_waterline / 2, Rt = D_top / 2;
  const S zn = (Rw - Rt) * ta, zb = -depth_below, Rb = Rw + depth_below / ta, zt = zn + leg_height;
  return {V(0, zb), V(Rb, zb), V(Rt, zn), V(Rt, zt), V(0, zt)};
}
template <class S>
std::vector<typename Profile<S>::Vec2> mirrored(std::vector<typename Profile<S>::Vec2> pts) {
  std::reverse(pts.begin(), pts.end());
  for (auto& q : pts) q.y() = -q.y();
  return pts;
}
}  // namespace detail

/// Upward-breaking cone, waterline at z = 0 (all lengths in metres, the angle in degrees from
/// the horizontal): the radius D_waterline / 2 at z = 0 grows downward with slope angle_deg,
/// the cone runs from z = -depth_below (closed there by a horizontal base) up to the neck of
/// diameter D_top at z = (D_waterline - D_top) / 2 tan(angle); above the neck a vertical leg of
/// diameter D_top rises leg_height (its length above the neck), closed by a horizontal lid.
/// D_top = 0 (with leg_height = 0) gives a pointed apex. Axis at (x, y).
template <class S = double>
[[nodiscard]] Profile<S> upward_cone(std::type_identity_t<S> D_waterline,
                                     std::type_identity_t<S> angle_deg,
                                     std::type_identity_t<S> D_top,
                                     std::type_identity_t<S> depth_below,
                                     std::type_identity_t<S> leg_height,
                                     std::type_identity_t<S> x = 0, std::type_identity_t<S> y = 0) {
  return detail::profile_from<S>(
      detail::upward_cone_points<S>({"upward_cone", "D_top", "depth_below", "leg_height"},
                                    D_waterline, angle_deg, D_top, depth_below, leg_height, x, y),
      x, y);
}

/// Downward-breaking cone: the mirror image of upward_cone in the waterline z = 0. The radius
/// D_waterline / 2 at z = 0 grows upward with slope angle_deg up to z = height_above (closed by
/// a horizontal lid); the neck of diameter D_bottom is at z = -(D_waterline - D_bottom) / 2
/// tan(angle), with a vertical leg of diameter D_bottom reaching leg_depth below it (closed by
/// a horizontal base). Ice meeting it is bent down.
template <class S = double>
[[nodiscard]] Profile<S> downward_cone(std::type_identity_t<S> D_waterline,
                                       std::type_identity_t<S> angle_deg,
                                       std::type_identity_t<S> D_bottom,
                                       std::type_identity_t<S> height_above,
                                       std::type_identity_t<S> leg_depth,
                                       std::type_identity_t<S> x = 0,
                                       std::type_identity_t<S> y = 0) {
  return detail::profile_from<S>(
      detail::mirrored<S>(detail::upward_cone_points<S>(
          {"downward_cone", "D_bottom", "height_above", "leg_depth"}, D_waterline, angle_deg,
          D_bottom, height_above, leg_depth, x, y)),
      x, y);
}

/// Double cone (diamond): the widest edge, of diameter D_edge, at z = edge_z; above it an
/// upward-breaking cone narrows upward with slope angle_deg to the neck D_neck, below it a
/// downward-breaking cone narrows downward to the same neck; vertical legs of diameter D_neck
/// continue leg_height above the upper neck and leg_depth below the lower one, closed by flat
/// faces. Ice at a waterline above the edge rides up, below the edge it is bent down.
template <class S = double>
[[nodiscard]] Profile<S> double_cone(std::type_identity_t<S> D_edge,
                                     std::type_identity_t<S> angle_deg,
                                     std::type_identity_t<S> D_neck,
                                     std::type_identity_t<S> leg_height,
                                     std::type_identity_t<S> leg_depth,
                                     std::type_identity_t<S> edge_z = 0,
                                     std::type_identity_t<S> x = 0, std::type_identity_t<S> y = 0) {
  using V = typename Profile<S>::Vec2;
  require_positive("double_cone D_edge", static_cast<double>(D_edge));
  require(std::isfinite(static_cast<double>(angle_deg)) && angle_deg > S(0) && angle_deg < S(90),
          "double_cone angle_deg", static_cast<double>(angle_deg),
          "in (0, 90) degrees from the horizontal");
  require(std::isfinite(static_cast<double>(D_neck)) && D_neck >= S(0) && D_neck < D_edge,
          "double_cone D_neck", static_cast<double>(D_neck),
          "in [0, D_edge) (the necks are narrower than the edge)");
  require_non_negative("double_cone leg_height", static_cast<double>(leg_height));
  require_non_negative("double_cone leg_depth", static_cast<double>(leg_depth));
  require(!(D_neck == S(0) && (leg_height > S(0) || leg_depth > S(0))), "double_cone D_neck", 0.0,
          "> 0 when a leg is asked for (a leg of zero diameter)");
  require_finite("double_cone edge_z", static_cast<double>(edge_z));
  require_finite("double_cone x", static_cast<double>(x));
  require_finite("double_cone y", static_cast<double>(y));
  const S ta = std::tan(angle_deg * S(pi / 180));
  const S Re = D_edge / 2, Rn = D_neck / 2, hc = (Re - Rn) * ta;
  return detail::profile_from<S>({V(0, edge_z - hc - leg_depth), V(Rn, edge_z - hc - leg_depth),
                                  V(Rn, edge_z - hc), V(Re, edge_z), V(Rn, edge_z + hc),
                                  V(Rn, edge_z + hc + leg_height), V(0, edge_z + hc + leg_height)},
                                 x, y);
}

/// Vertical solid cylinder of diameter D from z_bottom to z_top, axis at (x, y).
template <class S = double>
[[nodiscard]] Profile<S> cylinder(std::type_identity_t<S> D, std::type_identity_t<S> z_bottom,
                                  std::type_identity_t<S> z_top, std::type_identity_t<S> x = 0,
                                  std::type_identity_t<S> y = 0) {
  using V = typename Profile<S>::Vec2;
  require_positive("cylinder D", static_cast<double>(D));
  require_finite("cylinder z_bottom", static_cast<double>(z_bottom));
  require(std::isfinite(static_cast<double>(z_top)) && z_top > z_bottom, "cylinder z_top",
          static_cast<double>(z_top), "finite and > z_bottom");
  require_finite("cylinder x", static_cast<double>(x));
  require_finite("cylinder y", static_cast<double>(y));
  return detail::profile_from<S>({V(0, z_bottom), V(D / 2, z_bottom), V(D / 2, z_top), V(0, z_top)},
                                 x, y);
}

}  // namespace icedem::geom
