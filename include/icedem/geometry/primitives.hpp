#pragma once
// Rigid analytic shapes for structures: closest point on the solid and the outward normal.
// Each query is a pure function of a point, so a unit test can call it directly.
#include <algorithm>
#include <cmath>
#include <limits>

#include "../core/error.hpp"
#include "../core/types.hpp"

namespace icedem::geom {

/// Result of a closest-point query: signed distance (> 0 outside the solid), the closest surface
/// point and the unit outward normal there (pointing from the solid toward the query point).
template <class S>
struct SurfacePoint {
  S distance;
  Vec3<S> point;
  Vec3<S> normal;
};

/// Half-space {x : (x - point) . normal <= 0}; the sphere lives on the normal's side.
template <class S = double>
struct Plane {
  Vec3<S> point = Vec3<S>::Zero();
  Vec3<S> normal = Vec3<S>::UnitZ();
  void validate() const {
    require(normal.allFinite() && normal.norm() > S(0), "plane normal |n|",
            static_cast<double>(normal.norm()), "finite and > 0");
    require(point.allFinite(), "plane point", 0.0 / 0.0, "finite");
  }
  SurfacePoint<S> closest(const Vec3<S>& p) const {
    const Vec3<S> nn = normal.normalized();
    const S d = (p - point).dot(nn);
    return {d, p - d * nn, nn};
  }
  [[nodiscard]] Vec3<S> bbox_lo() const {
    return Vec3<S>::Constant(-std::numeric_limits<S>::infinity());
  }
  [[nodiscard]] Vec3<S> bbox_hi() const {
    return Vec3<S>::Constant(std::numeric_limits<S>::infinity());
  }
};

/// Axis-aligned solid box (a platen) [lo, hi].
template <class S = double>
struct Box {
  Vec3<S> lo = Vec3<S>::Zero();
  Vec3<S> hi = Vec3<S>::Ones();
  void validate() const {
    for (int k = 0; k < 3; ++k) {
      require_finite("box lo", static_cast<double>(lo[k]));
      require_finite("box hi", static_cast<double>(hi[k]));
      require(hi[k] > lo[k], "box extent", static_cast<double>(hi[k] - lo[k]), "> 0 on every axis");
    }
  }
  SurfacePoint<S> closest(const Vec3<S>& p) const {
    const Vec3<S> q = p.cwiseMax(lo).cwiseMin(hi);
    const Vec3<S> dv = p - q;
    const S d2 = dv.squaredNorm();
    if (d2 > S(0)) {
      const S d = std::sqrt(d2);
      return {d, q, dv / d};
    }
    // inside: nearest face
    S best = std::numeric_limits<S>::infinity();
    int axis = 0, side = 0;
    for (int k = 0; k < 3; ++k) {
      if (p[k] - lo[k] < best) best = p[k] - lo[k], axis = k, side = -1;
      if (hi[k] - p[k] < best) best = hi[k] - p[k], axis = k, side = 1;
    }
    Vec3<S> n = Vec3<S>::Zero();
    n[axis] = S(side);
    Vec3<S> pt = p;
    pt[axis] = side > 0 ? hi[axis] : lo[axis];
    return {-best, pt, n};
  }
  [[nodiscard]] Vec3<S> bbox_lo() const { return lo; }
  [[nodiscard]] Vec3<S> bbox_hi() const { return hi; }
};

/// Solid circular cylinder (a roller): centre, unit axis, radius, half length (may be infinite).
template <class S = double>
struct Cylinder {
  Vec3<S> center = Vec3<S>::Zero();
  Vec3<S> axis = Vec3<S>::UnitY();
  S radius = 0.05;
  S half_length = std::numeric_limits<S>::infinity();
  void validate() const {
    require(axis.allFinite() && axis.norm() > S(0), "cylinder axis |a|",
            static_cast<double>(axis.norm()), "finite and > 0");
    require_positive("cylinder radius", static_cast<double>(radius));
    require(half_length > S(0) && !std::isnan(half_length), "cylinder half_length",
            static_cast<double>(half_length), "> 0");
  }
  SurfacePoint<S> closest(const Vec3<S>& p) const {
    const Vec3<S> a = axis.normalized();
    const Vec3<S> rel = p - center;
    const S t = rel.dot(a);
    Vec3<S> rho = rel - t * a;
    S r = rho.norm();
    Vec3<S> u;
    if (r > S(0)) {
      u = rho / r;
    } else {  // on the axis: any perpendicular direction; pick a fixed one (deterministic)
      u = (std::abs(a.x()) < S(0.9) ? Vec3<S>::UnitX() : Vec3<S>::UnitY()).cross(a).normalized();
    }
    const S tc = std::clamp(t, -half_length, half_length);
    const S rc = std::min(r, radius);
    if (std::abs(t) > half_length || r > radius) {
      const Vec3<S> q = center + tc * a + rc * u;
      const Vec3<S> dv = p - q;
      const S d = dv.norm();
      return {d, q, d > S(0) ? Vec3<S>(dv / d) : u};
    }
    // inside: nearest of the mantle and the two caps
    const S d_side = radius - r, d_cap = half_length - std::abs(t);
    if (d_side <= d_cap) return {-d_side, center + t * a + radius * u, u};
    const Vec3<S> n = t >= S(0) ? a : Vec3<S>(-a);
    return {-d_cap, center + (t >= S(0) ? half_length : -half_length) * a + rho, n};
  }
  [[nodiscard]] Vec3<S> bbox_lo() const {
    const Vec3<S> a = axis.normalized();
    if (!std::isfinite(half_length)) return Vec3<S>::Constant(-std::numeric_limits<S>::infinity());
    return center - (half_length * a).cwiseAbs() - Vec3<S>::Constant(radius);
  }
  [[nodiscard]] Vec3<S> bbox_hi() const {
    const Vec3<S> a = axis.normalized();
    if (!std::isfinite(half_length)) return Vec3<S>::Constant(std::numeric_limits<S>::infinity());
    return center + (half_length * a).cwiseAbs() + Vec3<S>::Constant(radius);
  }
};

}  // namespace icedem::geom
