#pragma once
// Numerical damping policies, applied by the integrator to each free particle's net load.
#include <cmath>
#include <concepts>

#include "../core/error.hpp"
#include "../core/types.hpp"

namespace icedem {

/// No damping (the default).
/// Which part of a step a kick is: the first or second half kick of velocity Verlet, or the
/// full kick of leapfrog.
enum class KickPart { first_half, second_half, full };

struct NoDamping {
  static constexpr bool active = false;
  template <class S>
  void apply(Vec3<S>&, const Vec3<S>&, S) const noexcept {}
  /// v += f h / m; returns the damping work (0).
  template <class S>
  ICEDEM_INLINE double kick(Vec3<S>& v, const Vec3<S>& f, S inv_m, S, S h,
                            KickPart) const noexcept {
    v += f * (inv_m * h);
    return 0;
  }
};

/// Cundall's local non-viscous damping: each component of the net force (and torque) is reduced
/// by alpha |F_k| sign(v_k). Scale-free; alpha ~ 0.7 for quasi-static tests, 0.05 for dynamics.
struct LocalDamping {
  static constexpr bool active = true;
  double alpha = 0.7;
  LocalDamping() = default;
  explicit LocalDamping(double a) : alpha(a) {
    require(std::isfinite(a) && a >= 0 && a < 1, "local damping alpha", a, "in [0, 1)");
  }
  template <class S>
  ICEDEM_INLINE void apply(Vec3<S>& f, const Vec3<S>& v, S /*mass*/) const noexcept {
    // branch-free (velocity signs are unpredictable) and written out: Eigen's abs() * sign()
    // expression cost 70 ns per particle-step against 40 for this (docs/performance.md)
    const S a = static_cast<S>(alpha);
    for (int k = 0; k < 3; ++k) {
      const S sgn = static_cast<S>(static_cast<int>(S(0) < v[k]) - static_cast<int>(v[k] < S(0)));
      f[k] -= a * std::abs(f[k]) * sgn;
    }
  }
  /// Kick with the damped load; returns the damping work over the kick (mean velocity).
  template <class S>
  ICEDEM_INLINE double kick(Vec3<S>& v, const Vec3<S>& f, S inv_m, S, S h,
                            KickPart) const noexcept {
    Vec3<S> fd = f;
    apply(fd, v, S(0));
    const Vec3<S> v0 = v;
    v += fd * (inv_m * h);
    return static_cast<double>((fd - f).dot(S(0.5) * (v0 + v)) * h);
  }
};

/// Global (mass-proportional) viscous damping: F -= c m v with c in 1/s (torque: c I omega).
struct ViscousDamping {
  static constexpr bool active = true;
  double coefficient = 1.0;  ///< [1/s]
  ViscousDamping() = default;
  explicit ViscousDamping(double c) : coefficient(c) {
    require_non_negative("viscous damping coefficient", c);
  }
  template <class S>
  void apply(Vec3<S>& f, const Vec3<S>& v, S mass) const noexcept {
    f -= static_cast<S>(coefficient) * mass * v;
  }
  /// Exponential integrator: the decay exp(-c h) is exact and the load enters by the
  /// trapezoidal rule of the variation-of-constants integral, so velocity Verlet stays second
  /// order (an explicit -c m v in the kicks would be first order). Returns the damping work.
  template <class S>
  ICEDEM_INLINE double kick(Vec3<S>& v, const Vec3<S>& f, S inv_m, S mass, S h,
                            KickPart part) const noexcept {
    const S c = static_cast<S>(coefficient);
    const Vec3<S> dv = f * (inv_m * h);
    auto damp = [&](S t) {
      const S k = std::exp(-c * t);
      const double w = 0.5 * static_cast<double>(mass * (k * k - S(1)) * v.squaredNorm());
      v *= k;
      return w;
    };
    double w = 0;
    switch (part) {
      case KickPart::first_half:
        v += dv;
        w = damp(h);
        break;  // kick, then damp
      case KickPart::second_half:
        w = damp(h);
        v += dv;
        break;  // damp, then kick
      case KickPart::full:
        w = damp(S(0.5) * h);
        v += dv;
        w += damp(S(0.5) * h);
        break;
    }
    return w;
  }
};

/// Damping contract: modify a net force given the velocity and mass (or inertia).
template <class D, class S>
concept DampingPolicy = requires(const D& d, Vec3<S>& f, const Vec3<S>& v, S m) {
  {d.apply(f, v, m)};
  { d.kick(f, v, m, m, m, KickPart::full) } -> std::convertible_to<double>;
  { D::active } -> std::convertible_to<bool>;
};

static_assert(DampingPolicy<NoDamping, double>);
static_assert(DampingPolicy<LocalDamping, double>);
static_assert(DampingPolicy<ViscousDamping, double>);

}  // namespace icedem
