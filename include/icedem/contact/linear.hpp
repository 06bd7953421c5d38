#pragma once
// LinearContact: the linear spring-dashpot with Coulomb friction (physics.md 3).
#include <cmath>

#include "contact_law.hpp"

namespace icedem {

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
  /// Duration of a head-on contact of effective mass m_eff (m1 m2 / (m1 + m2); a particle's own
  /// mass against a rigid structure) [s]: half a period of the damped oscillator,
  /// t_c = pi / (omega sqrt(1 - zeta^2)), omega = sqrt(k_n / m_eff) (physics.md 7). With the
  /// force clamped at zero the contact ends earlier, when k x + c x' = 0: by
  /// atan(2 zeta sqrt(1 - zeta^2) / (1 - 2 zeta^2)) / pi of it (zeta = 0.1: 6.4 %).
  [[nodiscard]] double contact_time(double m_eff) const {
    require_positive("contact_time m_eff", m_eff);
    const double z = static_cast<double>(zeta);
    return pi / (std::sqrt(static_cast<double>(p.kn) / m_eff) * std::sqrt(1 - z * z));
  }
};

static_assert(ContactLaw<LinearContact<double>, double>);

}  // namespace icedem
