#pragma once
// Contact laws between unbonded spheres (and between a sphere and a structure).
//
// Convention: n is the unit normal from body i to body j, delta > 0 the overlap, delta_dot the
// approach speed (d delta / dt = -v_rel . n), v_t the tangential part of the velocity of j
// relative to i at the contact point. The tangential spring xi accumulates v_t dt; the force on
// j is  fn n + ft  (repulsion along +n) and the force on i its opposite. All functions are pure
// apart from the history they are handed.
//
// This file: what a law returns, the contact-law contract, the shared tangential spring and
// dashpot helpers, and the null policy.
#include <cmath>
#include <concepts>

#include "../core/error.hpp"
#include "../core/types.hpp"

namespace icedem {

/// What one contact evaluation produces.
template <class S>
struct ContactForce {
  S fn = 0;                      ///< normal force on j along +n (repulsive > 0) [N]
  Vec3<S> ft = Vec3<S>::Zero();  ///< tangential force on j [N]
  S elastic = 0;                 ///< stored elastic energy after the step [J]
  S dissipated_viscous = 0;      ///< dashpot energy dissipated this step [J]
  S dissipated_friction = 0;     ///< Coulomb slip energy dissipated this step [J]
};

namespace detail {
/// Carries the tangential spring into the current tangent plane, keeping its length.
template <class S>
ICEDEM_INLINE void project_history(Vec3<S>& xi, const Vec3<S>& n) {
  const S l2 = xi.squaredNorm();
  if (l2 == S(0)) return;
  xi -= xi.dot(n) * n;
  const S m2 = xi.squaredNorm();
  if (m2 > S(0)) xi *= std::sqrt(l2 / m2);
}

/// Coulomb-limited tangential spring with optional dashpot; updates xi, fills ft and energies.
/// The slip loss is the work the spring receives over the step by the trapezoidal rule minus
/// the change of its stored energy, which is how the integrator itself accounts work; so the
/// ledger closes to O(dt^2) (the "trial minus clipped energy" shortcut over-counts by
/// k_t du . (xi_trial - xi_new) / 2 each slipping step, an O(dt) drift).
/// A contact that opened within the step has slid only since its onset: the increment is
/// v_t tau (tau = delta / ddot the time since the onset) instead of v_t dt, else the spring
/// starts with an O(dt) error that shows as a first-order energy drift.
template <class S>
ICEDEM_INLINE void tangential(S kt, S ct, S mu, S fn, const Vec3<S>& n, const Vec3<S>& vt, S dt,
                              Vec3<S>& xi, ContactForce<S>& out, S delta, S delta_dot) {
  project_history(xi, n);
  const Vec3<S> xi_old = xi;
  const S since = delta_dot > S(0) ? delta / delta_dot : dt;
  const Vec3<S> du = vt * (since < dt ? since : dt);
  xi += du;
  Vec3<S> ft = -kt * xi - ct * vt;
  const S flim = mu * fn;
  const S ft2 = ft.squaredNorm();
  if (ft2 > flim * flim) {
    // slip: the spring is cut back so that k_t |xi| = mu fn
    const S fmag = std::sqrt(ft2);
    ft *= flim / fmag;
    xi = kt > S(0) ? Vec3<S>(-ft / kt) : Vec3<S>::Zero();
    out.dissipated_friction = S(0.5) * kt * (xi_old + xi).dot(du) -
                              S(0.5) * kt * (xi.squaredNorm() - xi_old.squaredNorm());
  } else {
    out.dissipated_viscous += ct * vt.squaredNorm() * dt;
  }
  out.ft = ft;
  out.elastic += S(0.5) * kt * xi.squaredNorm();
}

/// Weight of the dashpot sample of a contact that began (or ends) within the step. The force
/// at t stands for the interval [t - dt/2, t + dt/2]; a dashpot force jumps at the onset, so the
/// sample right after the onset would otherwise over- or under-count its impulse by up to half a
/// step (an O(dt) error in restitution, 7 % at e = 0.1 and t_c / 50). With tau = delta / |ddot|
/// the time since the onset (or until the separation), the sample covers tau + dt/2 of contact.
template <class S>
ICEDEM_INLINE S dashpot_weight(S delta, S delta_dot, S dt, bool both_ends) {
  if (dt <= S(0) || delta_dot == S(0) || (delta_dot < S(0) && !both_ends)) return S(1);
  const S tau = delta / std::abs(delta_dot);
  return tau < dt ? (tau + S(0.5) * dt) / dt : S(1);
}

/// Damping ratio zeta of a linear spring-dashpot whose force may pull (contact ends at
/// delta = 0): e = exp(-zeta pi / sqrt(1 - zeta^2)).
inline double zeta_from_restitution_attractive(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(pi * pi + l * l);
}

/// Restitution of the linear spring-dashpot whose force is clamped at zero (the contact ends
/// when k delta + c delta_dot = 0), as a function of zeta: the exact damped-oscillator solution.
inline double restitution_clamped(double zeta) {
  if (zeta <= 0.0) return 1.0;
  // Unit oscillator x'' = -x - 2 zeta x', x(0) = 0, x'(0) = 1; the force x + 2 zeta x' first
  // vanishes at t*, and e = -x'(t*). e(zeta) falls monotonically and reaches 0 only as zeta -> oo
  // (e(1) = e^-2): low restitution needs an overdamped dashpot.
  if (std::abs(zeta - 1.0) < 1e-9) return std::exp(-2.0);  // critical: x = t e^-t, t* = 2
  if (zeta > 1.0) {
    const double q = std::sqrt(zeta * zeta - 1.0), s1 = -zeta + q, s2 = -zeta - q;
    const double t = std::log((1.0 + 2.0 * zeta * s2) / (1.0 + 2.0 * zeta * s1)) / (s1 - s2);
    return -(s1 * std::exp(s1 * t) - s2 * std::exp(s2 * t)) / (2.0 * q);
  }
  // underdamped: x = e^{-zeta t} sin(wd t) / wd; the force vanishes when
  // tan(wd t) = -2 zeta wd / (1 - 2 zeta^2) (first root after the peak)
  const double wd = std::sqrt(1.0 - zeta * zeta);
  double t = std::atan2(-2.0 * zeta * wd, 1.0 - 2.0 * zeta * zeta);
  if (t <= 0.0) t += pi;
  t /= wd;
  const double ddot = std::exp(-zeta * t) * (std::cos(wd * t) - zeta / wd * std::sin(wd * t));
  return -ddot;  // separation speed / approach speed
}

/// Inverse of restitution_clamped by bisection (monotone in zeta).
inline double zeta_from_restitution_clamped(double e) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (restitution_clamped(hi) > e && hi < 1e6) hi *= 2.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_clamped(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace detail

/// No particle-particle contact.
template <class S = double>
struct NoContact {
  struct params {};
  ContactForce<S> operator()(S, S, const Vec3<S>&, const Vec3<S>&, S, S, S, Vec3<S>&) const {
    return {};
  }
  [[nodiscard]] S separation_energy(const Vec3<S>&) const { return 0; }
  [[nodiscard]] S max_normal_stiffness(S, S) const { return 0; }
  [[nodiscard]] S max_tangential_stiffness(S, S) const { return 0; }
  [[nodiscard]] S damping_ratio() const { return 0; }
};

template <class C>
inline constexpr bool is_null_contact = false;
template <class S>
inline constexpr bool is_null_contact<NoContact<S>> = true;

/// Contact law contract.
template <class C, class S>
concept ContactLaw = requires(const C& c, S s, const Vec3<S>& v, Vec3<S>& h) {
  { c(s, s, v, v, s, s, s, h) } -> std::same_as<ContactForce<S>>;
  { c.max_normal_stiffness(s, s) } -> std::convertible_to<S>;
  { c.max_tangential_stiffness(s, s) } -> std::convertible_to<S>;
  { c.damping_ratio() } -> std::convertible_to<S>;
  { c.separation_energy(v) } -> std::convertible_to<S>;
};

static_assert(ContactLaw<NoContact<double>, double>);

}  // namespace icedem
