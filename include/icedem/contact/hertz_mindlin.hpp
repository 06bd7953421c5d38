#pragma once
// HertzMindlin: Hertz normal force, no-slip Mindlin tangential stiffness (physics.md 3).
#include <cmath>

#include "contact_law.hpp"

namespace icedem {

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

static_assert(ContactLaw<HertzMindlin<double>, double>);

}  // namespace icedem
