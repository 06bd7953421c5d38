#pragma once
// Time integrators for translation and rotation of spheres (inertia 2/5 m r^2).
//
// The simulation calls before_forces() (positions move to t + dt for velocity Verlet) and then,
// once the loads of the step are known, after_forces(). Fixed particles never move; driven
// particles move with their prescribed velocity; free particles follow their loads.
#include <concepts>

#include "../core/parallel.hpp"
#include "../core/types.hpp"
#include "../forces/damping.hpp"
#include "../particles/particle_store.hpp"

namespace icedem {

/// Energy the damping policy removed during one integration call (for the ledger).
template <class S>
struct IntegrationReport {
  double damping_work = 0;  ///< work done by damping forces (<= 0) [J]
};

namespace detail {
template <class S>
inline void rotate_orientation(Eigen::Quaternion<S>& q, const Vec3<S>& w, S dt) {
  const S a = w.norm() * dt;
  if (a == S(0)) return;
  const Eigen::Quaternion<S> dq(Eigen::AngleAxis<S>(a, w / w.norm()));
  q = (dq * q).normalized();
}

/// Kicks a free particle's velocity and spin with its (damped) loads; returns the damping work.
/// A guided particle keeps its prescribed horizontal velocity (the damping sees its vertical
/// motion and spin only).
template <class S, class D>
ICEDEM_INLINE double kick(ParticleStore<S>& p, index_t i, S h, const D& damping, KickPart part) {
  Vec3<S> v = p.v.col(i), w = p.omega.col(i);
  const bool guided = p.motion[static_cast<std::size_t>(i)] == Motion::guided;
  Vec3<S> f = p.f.col(i);
  if (guided) f.x() = f.y() = S(0);
  const double wd =
      damping.kick(v, f, p.inv_mass[i], p.mass[i], h, part) +
      damping.kick(w, Vec3<S>(p.torque.col(i)), p.inv_inertia[i], p.inertia(i), h, part);
  if (guided) v.x() = p.v(0, i), v.y() = p.v(1, i);
  p.v.col(i) = v;
  p.omega.col(i) = w;
  return wd;
}
/// One particle's kick (free particles) and drift (free and driven), as velocity Verlet's first
/// half and leapfrog's whole step do it; returns the damping work of the kick.
template <class S, class D>
ICEDEM_INLINE double kick_drift(ParticleStore<S>& p, index_t i, S h, KickPart part, S dt,
                                bool orient, const D& damping) {
  const Motion m = p.motion[static_cast<std::size_t>(i)];
  if (m == Motion::fixed || m == Motion::ghost) return 0.0;
  const double w = integrated(m) ? kick(p, i, h, damping, part) : 0.0;
  p.x.col(i) += p.v.col(i) * dt;
  if (orient)
    rotate_orientation(p.orientation[static_cast<std::size_t>(i)], Vec3<S>(p.omega.col(i)), dt);
  return w;
}
}  // namespace detail

/// Velocity Verlet (kick-drift-kick): second order, time-reversible without damping.
struct VelocityVerlet {
  static constexpr const char* name = "velocity_verlet";
  /// Loads at t are in p.f / p.torque: half kick, then drift to t + dt.
  template <class S, class D>
  IntegrationReport<S> before_forces(ParticleStore<S>& p, S dt, const D& damping) const {
    const index_t n = p.size();
    const bool orient = p.has_orientation();
    const double w =
        parallel_sum(n >= parallel_threshold, 0, n, 0.0, [&](std::int64_t i) ICEDEM_LAMBDA_INLINE {
          return detail::kick_drift(p, static_cast<index_t>(i), S(0.5) * dt, KickPart::first_half,
                                    dt, orient, damping);
        });
    return {w};
  }
  /// Loads at t + dt are known: second half kick.
  template <class S, class D>
  IntegrationReport<S> after_forces(ParticleStore<S>& p, S dt, const D& damping) const {
    const index_t n = p.size();
    const double w =
        parallel_sum(n >= parallel_threshold, 0, n, 0.0, [&](std::int64_t ii) ICEDEM_LAMBDA_INLINE {
          const auto i = static_cast<index_t>(ii);
          return integrated(p.motion[static_cast<std::size_t>(i)])
                     ? detail::kick(p, i, S(0.5) * dt, damping, KickPart::second_half)
                     : 0.0;
        });
    return {w};
  }
  /// First step: the same as any other.
  template <class S, class D>
  IntegrationReport<S> start(ParticleStore<S>& p, S dt, const D& damping) const {
    return before_forces(p, dt, damping);
  }
  /// Whether the velocities after a step are synchronous with the positions.
  static constexpr bool synchronous_velocity = true;
};

/// PFC-style leapfrog (symplectic Euler): v(t+dt/2) = v(t-dt/2) + a(t) dt, x += v dt.
/// Stored velocities are staggered: after a step they belong to t + dt/2, the positions to t + dt.
struct Leapfrog {
  static constexpr const char* name = "leapfrog";
  template <class S, class D>
  IntegrationReport<S> before_forces(ParticleStore<S>&, S, const D&) const {
    return {};
  }
  template <class S, class D>
  IntegrationReport<S> after_forces(ParticleStore<S>& p, S dt, const D& damping) const {
    const index_t n = p.size();
    const bool orient = p.has_orientation();
    const double w =
        parallel_sum(n >= parallel_threshold, 0, n, 0.0, [&](std::int64_t i) ICEDEM_LAMBDA_INLINE {
          return detail::kick_drift(p, static_cast<index_t>(i), dt, KickPart::full, dt, orient,
                                    damping);
        });
    return {w};
  }
  /// First step from synchronous initial data (x_0, v_0, loads at x_0): a half kick to
  /// v(dt/2) and the drift to x(dt). A plain first leapfrog step would take v_0 for v(-dt/2),
  /// an O(dt) start error that makes the scheme first order overall.
  template <class S, class D>
  IntegrationReport<S> start(ParticleStore<S>& p, S dt, const D& damping) const {
    return VelocityVerlet{}.before_forces(p, dt, damping);
  }
  static constexpr bool synchronous_velocity = false;
};

/// Integrator contract.
template <class I, class S>
concept IntegratorFor = requires(const I& in, ParticleStore<S>& p, S dt, const NoDamping& d) {
  { in.before_forces(p, dt, d) } -> std::same_as<IntegrationReport<S>>;
  { in.after_forces(p, dt, d) } -> std::same_as<IntegrationReport<S>>;
  { in.start(p, dt, d) } -> std::same_as<IntegrationReport<S>>;
  { I::synchronous_velocity } -> std::convertible_to<bool>;
};

static_assert(IntegratorFor<VelocityVerlet, double>);
static_assert(IntegratorFor<Leapfrog, double>);

}  // namespace icedem
