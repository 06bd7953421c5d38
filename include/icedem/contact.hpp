#pragma once
// Contact laws between unbonded spheres (and between a sphere and a structure).
//
// Convention: n is the unit normal from body i to body j, delta > 0 the overlap, delta_dot the
// approach speed (d delta / dt = -v_rel . n), v_t the tangential part of the velocity of j
// relative to i at the contact point. The tangential spring xi accumulates v_t dt; the force on
// j is  fn n + ft  (repulsion along +n) and the force on i its opposite. All functions are pure
// apart from the history they are handed.
#include <cmath>
#include <concepts>

#include "core/error.hpp"
#include "core/types.hpp"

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

/// Linear spring-dashpot with Coulomb friction (PFC-like). The damping ratio is chosen so that a
/// head-on impact has exactly the requested restitution for the law as built: with
/// allow_attraction = false (default) the normal force is clamped at zero and the contact ends
/// when it vanishes; with true the dashpot may pull and the contact ends at delta = 0.
template <class S = double>
struct LinearContact {
  struct params {
    S kn = 1e8;                ///< normal stiffness [N/m]
    S ks = 4e7;                ///< tangential stiffness [N/m]
    S friction = S(0.3);       ///< Coulomb coefficient [-]
    S restitution = 1;         ///< normal coefficient of restitution in (0, 1]
    S tangential_damping = 0;  ///< tangential damping ratio [-] (0: none)
    bool allow_attraction = false;
  };
  params p;
  S zeta = 0;  ///< normal damping ratio derived from restitution

  LinearContact() : LinearContact(params{}) {}
  explicit LinearContact(const params& q) : p(q) {
    require_positive("contact kn", static_cast<double>(p.kn));
    require_non_negative("contact ks", static_cast<double>(p.ks));
    require_non_negative("contact friction", static_cast<double>(p.friction));
    require(std::isfinite(static_cast<double>(p.restitution)) && p.restitution > 0 &&
                p.restitution <= 1,
            "contact restitution", static_cast<double>(p.restitution), "in (0, 1]");
    require_non_negative("contact tangential_damping", static_cast<double>(p.tangential_damping));
    zeta = static_cast<S>(
        p.allow_attraction
            ? detail::zeta_from_restitution_attractive(static_cast<double>(p.restitution))
            : detail::zeta_from_restitution_clamped(static_cast<double>(p.restitution)));
  }

  /// Evaluates the contact; xi is the pair's tangential history.
  ICEDEM_INLINE ContactForce<S> operator()(S delta, S delta_dot, const Vec3<S>& n,
                                           const Vec3<S>& vt, S m_eff, S /*r_eff*/, S dt,
                                           Vec3<S>& xi) const {
    ContactForce<S> out;
    const S cn = S(2) * zeta * std::sqrt(m_eff * p.kn) *
                 detail::dashpot_weight(delta, delta_dot, dt, p.allow_attraction);
    S fn = p.kn * delta + cn * delta_dot;
    if (!p.allow_attraction && fn < S(0)) fn = S(0);
    out.fn = fn;
    out.elastic = S(0.5) * p.kn * delta * delta;
    // the dashpot's share: with clamping the dashpot force is fn - kn delta
    const S fd = fn - p.kn * delta;
    out.dissipated_viscous = fd * delta_dot * dt;
    const S ct = S(2) * p.tangential_damping * std::sqrt(m_eff * p.ks);
    detail::tangential(p.ks, ct, p.friction, fn > S(0) ? fn : S(0), n, vt, dt, xi, out, delta,
                       delta_dot);
    return out;
  }
  /// Elastic energy a tangential spring still holds when its contact opens; it is lost (slip at
  /// vanishing normal force) and the ledger books it as friction.
  [[nodiscard]] S separation_energy(const Vec3<S>& xi) const {
    return S(0.5) * p.ks * xi.squaredNorm();
  }
  /// Largest normal stiffness this law can present [N/m] (for the time-step guard).
  [[nodiscard]] S max_normal_stiffness(S /*m_eff*/, S /*r_eff*/) const { return p.kn; }
  [[nodiscard]] S max_tangential_stiffness(S, S) const { return p.ks; }
  [[nodiscard]] S damping_ratio() const { return zeta; }
};

/// Hertz-Mindlin (no-slip Mindlin tangential stiffness) with Coulomb friction and the
/// Tsuji-type dashpot whose ratio is set from a restitution coefficient.
/// Both bodies share one material; E* = E / (2 (1 - nu^2)), G* = G / (2 (2 - nu)).
template <class S = double>
struct HertzMindlin {
  struct params {
    S youngs_modulus = 1e9;    ///< [Pa]
    S poisson_ratio = S(0.3);  ///< [-]
    S friction = S(0.3);       ///< [-]
    S restitution = 1;         ///< (0, 1]
    S guard_velocity = 5;      ///< impact speed the time-step guard must cover [m/s]
  };
  params p;
  S e_star = 0, g_star = 0, beta = 0;

  HertzMindlin() : HertzMindlin(params{}) {}
  explicit HertzMindlin(const params& q) : p(q) {
    require_positive("hertz youngs_modulus", static_cast<double>(p.youngs_modulus));
    require(std::isfinite(static_cast<double>(p.poisson_ratio)) && p.poisson_ratio > -1 &&
                p.poisson_ratio < 0.5,
            "hertz poisson_ratio", static_cast<double>(p.poisson_ratio), "in (-1, 0.5)");
    require_non_negative("hertz friction", static_cast<double>(p.friction));
    require(std::isfinite(static_cast<double>(p.restitution)) && p.restitution > 0 &&
                p.restitution <= 1,
            "hertz restitution", static_cast<double>(p.restitution), "in (0, 1]");
    require_positive("hertz guard_velocity", static_cast<double>(p.guard_velocity));
    e_star = p.youngs_modulus / (S(2) * (S(1) - p.poisson_ratio * p.poisson_ratio));
    const S g = p.youngs_modulus / (S(2) * (S(1) + p.poisson_ratio));
    g_star = g / (S(2) * (S(2) - p.poisson_ratio));
    const S l = std::log(p.restitution);
    beta = p.restitution >= S(1) ? S(0) : -l / std::sqrt(l * l + S(pi * pi));
  }

  ContactForce<S> operator()(S delta, S delta_dot, const Vec3<S>& n, const Vec3<S>& vt, S m_eff,
                             S r_eff, S dt, Vec3<S>& xi) const {
    ContactForce<S> out;
    const S a = std::sqrt(r_eff * delta);  // contact radius
    const S kh = S(4.0 / 3.0) * e_star * std::sqrt(r_eff);
    const S fe = kh * delta * std::sqrt(delta);
    const S sn = S(2) * e_star * a;  // normal tangent stiffness dF/d delta
    const S cn = S(2) * std::sqrt(S(5.0 / 6.0)) * beta * std::sqrt(sn * m_eff) *
                 detail::dashpot_weight(delta, delta_dot, dt, false);
    S fn = fe + cn * delta_dot;
    if (fn < S(0)) fn = S(0);
    out.fn = fn;
    out.elastic = S(0.4) * kh * delta * delta * std::sqrt(delta);
    out.dissipated_viscous = (fn - fe) * delta_dot * dt;
    const S kt = S(8) * g_star * a;
    const S ct = S(2) * std::sqrt(S(5.0 / 6.0)) * beta * std::sqrt(kt * m_eff);
    detail::tangential(kt, ct, p.friction, fn, n, vt, dt, xi, out, delta, delta_dot);
    return out;
  }
  /// The Mindlin spring's stiffness 8 G* a vanishes with the overlap: nothing is left at opening.
  /// (Its energy is not conserved while k_t changes under a stretched spring: a known property
  /// of the no-slip Hertz-Mindlin model, so the ledger is exact only for the linear law.)
  [[nodiscard]] S separation_energy(const Vec3<S>&) const { return 0; }
  /// Normal tangent stiffness at the peak overlap of a head-on impact at guard_velocity.
  [[nodiscard]] S max_normal_stiffness(S m_eff, S r_eff) const {
    const S v = p.guard_velocity;
    const S dmax = std::pow(S(15) * m_eff * v * v / (S(16) * e_star * std::sqrt(r_eff)), S(0.4));
    return S(2) * e_star * std::sqrt(r_eff * dmax);
  }
  [[nodiscard]] S max_tangential_stiffness(S m_eff, S r_eff) const {
    return max_normal_stiffness(m_eff, r_eff) * S(4) * g_star / e_star;
  }
  [[nodiscard]] S damping_ratio() const { return beta * std::sqrt(S(5.0 / 6.0)); }
};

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

static_assert(ContactLaw<LinearContact<double>, double>);
static_assert(ContactLaw<HertzMindlin<double>, double>);
static_assert(ContactLaw<NoContact<double>, double>);

}  // namespace icedem
