#pragma once
// Simulation's out-of-line members (sim/simulation.hpp includes this file at its end; it may
// also be included on its own). The entry points that pull in the stages are defined outside the
// class: they are not inline, so a build may compile a configuration once (an explicit
// instantiation, e.g. the in-tree programs' icedem_instances library) and let other translation
// units refer to it.
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../simulation.hpp"

namespace icedem {

#define ICEDEM_SIMULATION_TEMPLATE                                                           \
  template <class S, class Contact, class Bond, class Broadphase, class Body, class Damping, \
            class Integrator>                                                                \
  requires ContactLaw<Contact, S> && BondPolicy<Bond> && BroadphaseFor<Broadphase, S> &&     \
      BodyForcePolicy<Body, S> && DampingPolicy<Damping, S> && IntegratorFor<Integrator, S>
#define ICEDEM_SIMULATION Simulation<S, Contact, Bond, Broadphase, Body, Damping, Integrator>

ICEDEM_SIMULATION_TEMPLATE
index_t ICEDEM_SIMULATION::add_bond(index_t i, index_t j) requires bonded {
  bonds_.add_unsorted(i, j, p_.size());
  if (bonds_.finish(bond_, p_)) invalidate();
  return bonds_.size() - 1;
}

ICEDEM_SIMULATION_TEMPLATE
void ICEDEM_SIMULATION::add_bonds(
    const std::vector<std::pair<index_t, index_t>>& pairs) requires bonded {
  bonds_.reserve(bonds_.store.a.size() + pairs.size());
  for (const auto& [i, j] : pairs) bonds_.add_unsorted(i, j, p_.size());
  if (bonds_.finish(bond_, p_)) invalidate();
}

ICEDEM_SIMULATION_TEMPLATE
index_t ICEDEM_SIMULATION::add_particles(const ParticleStore<S>& more,
                                         const std::vector<std::pair<index_t, index_t>>& pairs) {
  const index_t n = p_.size(), m = more.size();
  if (m == 0 && pairs.empty()) return n;
  for (index_t i = 0; i < m; ++i) {
    const std::string at =
        "add_particles: particle " + std::to_string(i) + " of " + std::to_string(m) + ": ";
    for (int k = 0; k < 3; ++k) {
      require_finite(at + "position", static_cast<double>(more.x(k, i)));
      require_finite(at + "velocity", static_cast<double>(more.v(k, i)));
      require_finite(at + "angular velocity", static_cast<double>(more.omega(k, i)));
    }
    require_positive(at + "radius", static_cast<double>(more.radius[i]));
    require_positive(at + "mass", static_cast<double>(more.mass[i]));
  }
  if constexpr (!bonded)
    if (!pairs.empty()) throw InputError("add_particles: bonds in a simulation without bonds");
  const bool was = initialized_;
  const double before = was && opt_.track_energy ? energy().stored() : 0.0;
  field::append(p_, more, static_cast<std::size_t>(n), static_cast<std::size_t>(m));
  if (p_.has_orientation())
    p_.orientation.resize(static_cast<std::size_t>(n + m), Eigen::Quaternion<S>::Identity());
  id_t next = p_.next_id();
  for (index_t i = n; i < n + m; ++i) {
    p_.id[static_cast<std::size_t>(i)] = next++;
    p_.f.col(i).setZero();
    p_.torque.col(i).setZero();
  }
  if constexpr (bonded) {
    try {
      bonds_.reserve(bonds_.store.a.size() + pairs.size());
      for (const auto& [i, j] : pairs) bonds_.add_unsorted(i, j, n + m);
      bonds_.finish(bond_, p_);
    } catch (...) {
      // the bond list is as it was (finish() undoes its own); the particles go again
      std::vector<index_t> keep(static_cast<std::size_t>(n));
      for (index_t i = 0; i < n; ++i) keep[static_cast<std::size_t>(i)] = i;
      field::select(p_, keep, static_cast<std::size_t>(n + m));
      bonds_.clear_pending();
      throw;
    }
  }
  p_.set_next_id(next);
  invalidate();
  if (was) {
    initialize();
    if (opt_.track_energy) ledger_.carried_in += energy().stored() - before;
  }
  return n;
}

ICEDEM_SIMULATION_TEMPLATE
template <class Drop>
index_t ICEDEM_SIMULATION::remove_particles(Drop&& drop) {
  const index_t n = p_.size();
  std::vector<index_t> keep, map(static_cast<std::size_t>(n), -1);
  keep.reserve(static_cast<std::size_t>(n));
  for (index_t i = 0; i < n; ++i)
    if (!drop(i)) {
      map[static_cast<std::size_t>(i)] = static_cast<index_t>(keep.size());
      keep.push_back(i);
    }
  const auto removed = static_cast<index_t>(n - static_cast<index_t>(keep.size()));
  if (removed == 0) return 0;
  if (const auto [k, i] = structures_.dropped_in_contact(map); k >= 0)
    throw InputError("remove_particles: particle id " +
                     std::to_string(p_.id[static_cast<std::size_t>(i)]) + " touches structure '" +
                     structures_.list[static_cast<std::size_t>(k)].name +
                     "' (only particles off the structures can leave)");
  const bool was = initialized_;
  const double before = was && opt_.track_energy ? energy().stored() : 0.0;
  const auto nn = static_cast<std::size_t>(n);
  field::select(p_, keep, nn);
  if (static_cast<std::size_t>(x_build_.cols()) == nn) {
    for (std::size_t k = 0; k < keep.size(); ++k)
      x_build_.col(static_cast<Eigen::Index>(k)) = x_build_.col(keep[k]);
    x_build_.conservativeResize(3, static_cast<Eigen::Index>(keep.size()));
  }
  if constexpr (bonded) bonds_.remap(map);
  if constexpr (contacts_on) contacts_.remap(map, static_cast<index_t>(keep.size()));
  structures_.remap(map);
  invalidate();
  if (was) {
    initialize();
    if (opt_.track_energy) ledger_.carried_in += energy().stored() - before;
  }
  return removed;
}

ICEDEM_SIMULATION_TEMPLATE
TimestepLimit ICEDEM_SIMULATION::timestep_limit() {
  prepare_topology();
  const Contact* c = nullptr;
  if constexpr (contacts_on) c = &contact_;
  return detail::timestep_limit(p_, bond_, bonds_, c, structures_.list, opt_.contact_coordination,
                                body_, opt_.guard_speed);
}

ICEDEM_SIMULATION_TEMPLATE
void ICEDEM_SIMULATION::check_timestep(S dt) {
  require_positive("time step", static_cast<double>(dt));
  if (!opt_.check_timestep) return;
  if (guard_dt_ == static_cast<double>(dt)) return;
  if (const double w = structures_.max_mount_omega(); w * static_cast<double>(dt) > 0.2) {
    // velocity Verlet's period error (omega dt)^2 / 24 is 0.17 % at omega dt = 0.2
    std::ostringstream os;
    os.precision(4);
    os << "time step " << static_cast<double>(dt)
       << " s: a compliant mount's omega dt = " << w * static_cast<double>(dt)
       << " exceeds 0.2 (omega = " << w << " rad/s; the period would be off by more than 0.17 %)";
    throw SimulationError(os.str());
  }
  const TimestepLimit lim = timestep_limit();
  const double allowed = opt_.timestep_safety * lim.dt_crit;
  if (static_cast<double>(dt) > allowed) {
    std::ostringstream os;
    os.precision(4);
    os << "time step " << static_cast<double>(dt) << " s exceeds the stable limit " << lim.dt_crit
       << " s";
    if (opt_.timestep_safety != 1.0) os << " x safety " << opt_.timestep_safety;
    os << " (limiting mode: " << lim.mode << ", particle id " << lim.particle
       << "); reduce the step or set options().check_timestep = false to override";
    throw SimulationError(os.str());
  }
  guard_dt_ = static_cast<double>(dt);
}

ICEDEM_SIMULATION_TEMPLATE
void ICEDEM_SIMULATION::step(S dt) {
  check_timestep(dt);
  check_sum_order();
  if (!initialized_) initialize();
  constexpr bool sync = Integrator::synchronous_velocity;
  if constexpr (!sync) {
    if (step_ == 0) {  // staggered schemes start with a half kick on the loads at x_0
      const auto r0 = integrator_.start(p_, dt, damping_);
      structures_.move(dt);
      ledger_.dissipated_damping -= r0.damping_work;
      if (opt_.track_energy) boundary_work(dt, 1.0);
      end_of_step(dt);
      return;
    }
  }
  // work of the boundaries by the trapezoidal rule (old and new loads) for velocity Verlet;
  // the leapfrog drift follows the new loads, so it takes them alone
  if (opt_.track_energy && sync) boundary_work(dt, 0.5);
  const auto r1 = integrator_.before_forces(p_, dt, damping_);  // 1. integrate, first part
  if constexpr (sync) structures_.move(dt);
  if (before_loads_) before_loads_(p_);  // a distributed run's ghosts (set_before_loads)
  update_broadphase();                   // 2. topology / broadphase
  compute_loads(dt);                     // 3. bond, contact, structure and body-force stages
  commit_breaks(dt);  // 4. breakage (the broken bonds' loads come off: they break now)
  if constexpr (sync) {
    if (before_settle_) before_settle_();  // a distributed run's structure loads, summed
    structures_.settle(dt, ledger_);       // compliant mounts, second half
  }
  if (opt_.track_energy) boundary_work(dt, sync ? 0.5 : 1.0);
  const auto r2 = integrator_.after_forces(p_, dt, damping_);  // 5. integrate, second part
  if constexpr (!sync) structures_.move(dt);
  ledger_.dissipated_damping -= r1.damping_work + r2.damping_work;
  end_of_step(dt);  // 6. watchdog, checkpoint
}

ICEDEM_SIMULATION_TEMPLATE
void ICEDEM_SIMULATION::initialize() {
  check_sum_order();
  prepare_topology();
  update_broadphase(true);
  compute_loads(S(0));
  if (before_settle_) before_settle_();
  structures_.start_mounts();
  initialized_ = true;
}

ICEDEM_SIMULATION_TEMPLATE
void ICEDEM_SIMULATION::set_before_loads(std::function<void(ParticleStore<S>&)> f) {
  if (f && !Integrator::synchronous_velocity)
    throw InputError(
        "set_before_loads: needs a synchronous-velocity integrator (velocity Verlet); this one "
        "is " +
        std::string(Integrator::name));
  before_loads_ = std::move(f);
}

ICEDEM_SIMULATION_TEMPLATE
void ICEDEM_SIMULATION::initialize_with_loads() {
  check_sum_order();
  prepare_topology();
  update_broadphase(true);
  structures_.start_mounts();
  initialized_ = true;
}

ICEDEM_SIMULATION_TEMPLATE
EnergyLedger ICEDEM_SIMULATION::energy() const {
  EnergyLedger e = ledger_;
  double kt = 0, kr = 0, pot = 0;
  for (index_t i = 0; i < p_.size(); ++i) {
    if (p_.motion[static_cast<std::size_t>(i)] == Motion::ghost) continue;  // its owner's
    kt += 0.5 * static_cast<double>(p_.mass[i] * p_.v.col(i).squaredNorm());
    kr += 0.5 * static_cast<double>(p_.inertia(i) * p_.omega.col(i).squaredNorm());
    pot += static_cast<double>(body_.potential(detail::body_state(p_, i)));
  }
  e.kinetic_translational = kt;
  e.kinetic_rotational = kr;
  e.potential = pot;
  e.contact_elastic = contacts_.elastic + structures_.elastic;
  e.structure_kinetic = structures_.mount_kinetic();
  e.structure_elastic = structures_.mount_spring();
  if constexpr (bonded) e.bond_elastic = bonds_.energy(bond_, p_.motion);
  return e;
}

ICEDEM_SIMULATION_TEMPLATE
void ICEDEM_SIMULATION::update_broadphase(bool force) {
  prepare_topology();
  if constexpr (!contacts_on) {
    if (structures_.list.empty()) return;
  }
  bool need = force || need_rebuild_ || skin_ == S(0) || x_build_.cols() != p_.x.cols();
  if constexpr (contacts_on) need = need || (by_pair() && !contacts_.keeps_bonded);
  if (!need) {
    const index_t n = p_.size();
    const S mx2 =
        parallel_max(n >= parallel_threshold, 0, n, S(0), [&](std::int64_t i) ICEDEM_LAMBDA_INLINE {
          return S((p_.x.col(static_cast<index_t>(i)) - x_build_.col(static_cast<index_t>(i)))
                       .squaredNorm());
        });
    need = std::sqrt(mx2) + structures_.moved() > S(0.5) * skin_;
  }
  if (rebuild_vote_) need = rebuild_vote_(need);  // a distributed run: every rank alike
  if (need) rebuild();
}

ICEDEM_SIMULATION_TEMPLATE
bool ICEDEM_SIMULATION::list_keeps_bonded() const {
  if constexpr (!contacts_on) return true;
  if constexpr (bonded) {
    if (x_build_.cols() != p_.x.cols()) return false;
    const auto& st = bonds_.store;
    for (std::size_t k = 0; k < st.a.size(); ++k) {
      if (!st.intact[k]) continue;
      const index_t a = std::min(st.a[k], st.b[k]), b = std::max(st.a[k], st.b[k]);
      const S reach = p_.radius[a] + p_.radius[b] + skin_;
      if ((x_build_.col(b) - x_build_.col(a)).squaredNorm() < reach * reach && !contacts_.has(a, b))
        return false;
    }
  }
  return true;
}

ICEDEM_SIMULATION_TEMPLATE
void ICEDEM_SIMULATION::set_contact_histories(const std::vector<PairHistory>& h) {
  if constexpr (!contacts_on) {
    if (!h.empty()) throw InputError("set_contact_histories: this simulation has no contacts");
  } else {
    for (const auto& c : h) {
      const bool ok = c.i >= 0 && c.i < c.j && c.j < p_.size();
      if (!ok || !contacts_.set_history(c.i, c.j, c.h))
        throw InputError("set_contact_histories: the pair (" + std::to_string(c.i) + ", " +
                         std::to_string(c.j) + ") is " +
                         (ok ? "not in the neighbour list (out of reach)"
                             : "not a pair i < j of particles below " + std::to_string(p_.size())));
    }
  }
}

ICEDEM_SIMULATION_TEMPLATE
std::string ICEDEM_SIMULATION::checkpoint_bytes() const {
  return detail::CheckpointIO::write(*this);
}

ICEDEM_SIMULATION_TEMPLATE
void ICEDEM_SIMULATION::restore_checkpoint(std::string bytes, const std::string& source) {
  detail::CheckpointIO::read(*this, std::move(bytes), source);
}

#undef ICEDEM_SIMULATION
#undef ICEDEM_SIMULATION_TEMPLATE

}  // namespace icedem

// A build that compiles shared configurations once names their explicit-instantiation
// declarations here (the in-tree programs: examples/common/instances/instances.hpp).
#ifdef ICEDEM_EXTERN_INSTANCES_HEADER
#include ICEDEM_EXTERN_INSTANCES_HEADER
#endif
