#pragma once
// Simulation: policies composed into one explicit DEM step (DESIGN.md 2-3).
//
// Determinism: every stage either owns what it writes (per-particle loops) or scatters pair
// loads colour by colour (a greedy edge colouring, computed serially, guarantees that no two
// pairs of one colour share a particle). Each particle therefore receives its contributions in
// an order fixed by the colouring, not by the threads: results are bitwise identical for any
// thread count and from run to run.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "body_forces.hpp"
#include "bond.hpp"
#include "broadphase.hpp"
#include "contact.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/types.hpp"
#include "damping.hpp"
#include "energy.hpp"
#include "integrators.hpp"
#include "io/checkpoint.hpp"
#include "packing.hpp"
#include "particles.hpp"
#include "structure.hpp"
#include "timestep.hpp"

namespace icedem {

/// Run-time options of a simulation (policies carry the physics; these carry the numerics).
struct SimulationOptions {
  bool check_timestep = true;    ///< refuse a step above safety * dt_crit (explicit opt-out)
  double timestep_safety = 1.0;  ///< fraction of the guard's limit a step may reach
  int contact_coordination = 6;  ///< contacts per sphere the guard assumes for unbonded contact
  double skin = -1;              ///< Verlet skin [m]; < 0: 0.2 r_max; 0: rebuild every step
  bool track_energy = false;     ///< keep the energy ledger's running sums (costs a little)
  bool check_finite = true;      ///< non-finite watchdog after every step
  /// Write a checkpoint every this many steps (0: never) to checkpoint_path, atomically, after
  /// the step has passed the watchdog: the file on disk is always the last good state.
  std::int64_t checkpoint_every = 0;
  std::string checkpoint_path;  ///< file the periodic checkpoint replaces
  void validate() const {
    require(checkpoint_every >= 0, "checkpoint_every", static_cast<double>(checkpoint_every),
            ">= 0");
    if (checkpoint_every > 0 && checkpoint_path.empty())
      throw InputError("checkpoint_path is empty: a path is needed when checkpoint_every = " +
                       std::to_string(checkpoint_every));
    require(std::isfinite(timestep_safety) && timestep_safety > 0 && timestep_safety <= 1,
            "timestep_safety", timestep_safety, "in (0, 1]");
    require(contact_coordination >= 1 && contact_coordination <= 64, "contact_coordination",
            contact_coordination, "in [1, 64]");
    require(!std::isnan(skin) && std::isfinite(skin), "skin", skin, "finite");
  }
};

template <class S = double, class Contact = LinearContact<S>, class Bond = NoBonds,
          class Broadphase = CellList, class Body = NoBodyForce<S>, class Damping = NoDamping,
          class Integrator = VelocityVerlet>
requires ContactLaw<Contact, S> && BondPolicy<Bond> && BroadphaseFor<Broadphase, S> &&
    BodyForcePolicy<Body, S> && DampingPolicy<Damping, S> && IntegratorFor<Integrator, S>
class Simulation {
 public:
  using scalar = S;
  using contact_type = Contact;
  using bond_type = Bond;
  using structure_type = Structure<S, Contact>;
  static constexpr bool bonded = Bond::has_bonds;
  static constexpr bool contacts_on = !is_null_contact<Contact> && Broadphase::finds_pairs;
  /// Bonds per chunk of the bond colouring (docs/performance.md: 512 keeps the colours few and
  /// a chunk's particles in cache) and per vectorised batch (its buffers fit in L1).
  static constexpr index_t bond_chunk = 512;
  static constexpr int bond_batch = 64;

  Simulation(ParticleStore<S> particles, Contact contact = {}, Bond bond = {},
             Broadphase broadphase = {}, Body body = {}, Damping damping = {},
             Integrator integrator = {}, SimulationOptions options = {})
      : p_(std::move(particles)),
        contact_(std::move(contact)),
        bond_(std::move(bond)),
        bp_(std::move(broadphase)),
        body_(std::move(body)),
        damping_(std::move(damping)),
        integrator_(std::move(integrator)),
        opt_(options) {
    opt_.validate();
    dirty_ = true;
  }

  // ---------------------------------------------------------------- access
  [[nodiscard]] ParticleStore<S>& particles() noexcept { return p_; }
  [[nodiscard]] const ParticleStore<S>& particles() const noexcept { return p_; }
  [[nodiscard]] const auto& bonds() const noexcept { return bs_; }
  [[nodiscard]] auto& bonds() noexcept { return bs_; }
  [[nodiscard]] const CrackLog& cracks() const noexcept { return cracks_; }
  [[nodiscard]] const Contact& contact_law() const noexcept { return contact_; }
  [[nodiscard]] const Bond& bond_model() const noexcept { return bond_; }
  [[nodiscard]] const Body& body_forces() const noexcept { return body_; }
  [[nodiscard]] Body& body_forces() noexcept { return body_; }
  [[nodiscard]] const Damping& damping() const noexcept { return damping_; }
  [[nodiscard]] SimulationOptions& options() noexcept { return opt_; }
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] std::int64_t steps() const noexcept { return step_; }
  [[nodiscard]] std::int64_t rebuilds() const noexcept { return rebuilds_; }
  [[nodiscard]] const NeighborList& neighbors() const noexcept { return nl_; }
  [[nodiscard]] index_t active_contacts() const noexcept { return ncontacts_; }
  [[nodiscard]] std::vector<structure_type>& structures() noexcept { return st_; }
  [[nodiscard]] structure_type& structure(std::size_t k) { return st_.at(k); }
  [[nodiscard]] const structure_type& structure(std::size_t k) const { return st_.at(k); }

  /// Marks the configuration changed (particles added or moved by hand): the broadphase, the
  /// bond adjacency and the time-step guard are redone before the next step.
  void invalidate() { dirty_ = true, guard_dt_ = -1, initialized_ = false; }

  // ---------------------------------------------------------------- bonds
  /// Bonds particles i and j at their current distance (reference length L0).
  /// Refuses self bonds, duplicates, indices out of range and pairs that do not touch within the
  /// bond gap tolerance.
  index_t add_bond(index_t i, index_t j) {
    static_assert(bonded, "add_bond needs a bond policy (e.g. ParallelBond)");
    add_bond_unsorted(i, j);
    finish_bulk_bonds();  // checks duplicates and the gap, sets L0 and the section
    return bs_.size() - 1;
  }

  /// Bonds many pairs at once (faster than add_bond for large sets: one sort, one check).
  void add_bonds(const std::vector<std::pair<index_t, index_t>>& pairs) {
    static_assert(bonded, "add_bonds needs a bond policy (e.g. ParallelBond)");
    reserve_bonds(bs_.a.size() + pairs.size());
    for (const auto& [i, j] : pairs) add_bond_unsorted(i, j);
    finish_bulk_bonds();
  }

  /// Bonds every touching pair (centre distance <= (r_i + r_j)(1 + tolerance)).
  index_t bond_touching() {
    auto pairs = pack::bonded_pairs(p_.x, p_.radius, bond_.p.bond_gap_tolerance);
    add_bonds(pairs);
    return static_cast<index_t>(pairs.size());
  }

  /// Intact bonds per particle (for output).
  [[nodiscard]] std::vector<int> intact_bond_counts() const {
    std::vector<int> c(static_cast<std::size_t>(p_.size()), 0);
    if constexpr (bonded)
      for (index_t k = 0; k < bs_.size(); ++k)
        if (bs_.intact[static_cast<std::size_t>(k)]) {
          ++c[static_cast<std::size_t>(bs_.a[static_cast<std::size_t>(k)])];
          ++c[static_cast<std::size_t>(bs_.b[static_cast<std::size_t>(k)])];
        }
    return c;
  }

  // ---------------------------------------------------------------- structures
  /// Adds a rigid structure with its own contact law; returns its index.
  template <class Geometry>
  std::size_t add_structure(const Geometry& g, const Contact& law, std::string name = {},
                            const Vec3<S>& velocity = Vec3<S>::Zero()) {
    g.validate();
    for (int k = 0; k < 3; ++k)
      require_finite("structure velocity", static_cast<double>(velocity[k]));
    structure_type s{};
    s.name = name.empty() ? "structure" + std::to_string(st_.size()) : std::move(name);
    s.shape = g;
    s.law = law;
    s.velocity = velocity;
    st_.push_back(std::move(s));
    invalidate();
    return st_.size() - 1;
  }

  // ---------------------------------------------------------------- time-step guard
  /// The critical time step of the current configuration and the mode that limits it.
  [[nodiscard]] TimestepLimit timestep_limit() {
    prepare_topology();
    TimestepLimit best;
    const index_t n = p_.size();
    std::vector<double> row(static_cast<std::size_t>(n), 0.0);
    if constexpr (bonded) {
      // bonded network: exact pair blocks, per particle
      ICEDEM_OMP_FOR(n)
      for (index_t i = 0; i < n; ++i) {
        if (p_.motion[static_cast<std::size_t>(i)] != Motion::free) continue;
        GershgorinRows g;
        const auto si = scales(i);
        for (index_t q = bs_.adj_offset[static_cast<std::size_t>(i)];
             q < bs_.adj_offset[static_cast<std::size_t>(i) + 1]; ++q) {
          const index_t k = bs_.adj[static_cast<std::size_t>(q)];
          if (!bs_.intact[static_cast<std::size_t>(k)]) continue;
          g.add(bond_link(k, i, all_modes()), si, scales(other(k, i)));
        }
        row[static_cast<std::size_t>(i)] = g.bound(si);
      }
      index_t arg = -1;
      double mx = 0;
      for (index_t i = 0; i < n; ++i)
        if (row[static_cast<std::size_t>(i)] > mx) mx = row[static_cast<std::size_t>(i)], arg = i;
      if (arg >= 0) {
        const double dt = critical_step(mx);
        if (dt < best.dt_crit) {
          best.dt_crit = dt;
          best.particle = p_.id[static_cast<std::size_t>(arg)];
          best.mode = dominant_bond_mode(arg);
        }
      }
    }
    if constexpr (contacts_on) {
      // unbonded contact: the lightest free sphere with contact_coordination identical partners
      index_t arg = lightest_free();
      if (arg >= 0) {
        const double m = static_cast<double>(p_.mass[arg]), r = static_cast<double>(p_.radius[arg]);
        const double kn = static_cast<double>(contact_.max_normal_stiffness(S(m / 2), S(r / 2)));
        const double ks =
            static_cast<double>(contact_.max_tangential_stiffness(S(m / 2), S(r / 2)));
        const double w2 = opt_.contact_coordination * pair_row(m, r, {kn, ks, 0, 0}, true);
        const double dt = critical_step(w2, static_cast<double>(contact_.damping_ratio()));
        if (dt < best.dt_crit)
          best = {dt, ks > kn ? "contact tangential" : "contact normal",
                  p_.id[static_cast<std::size_t>(arg)]};
      }
    }
    for (const auto& s : st_) {
      index_t arg = lightest_free();
      if (arg < 0) break;
      const double m = static_cast<double>(p_.mass[arg]), r = static_cast<double>(p_.radius[arg]);
      const double kn = static_cast<double>(s.law.max_normal_stiffness(S(m), S(r)));
      const double ks = static_cast<double>(s.law.max_tangential_stiffness(S(m), S(r)));
      const double dt = critical_step(pair_row(m, r, {kn, ks, 0, 0}, false),
                                      static_cast<double>(s.law.damping_ratio()));
      if (dt < best.dt_crit)
        best = {dt, "structure contact (" + s.name + ")", p_.id[static_cast<std::size_t>(arg)]};
    }
    return best;
  }

  /// Throws SimulationError when dt exceeds safety * dt_crit (unless the check is off).
  void check_timestep(S dt) {
    require_positive("time step", static_cast<double>(dt));
    if (!opt_.check_timestep) return;
    if (guard_dt_ == static_cast<double>(dt)) return;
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

  // ---------------------------------------------------------------- stepping
  /// Advances one step of size dt [s].
  void step(S dt) {
    check_timestep(dt);
    if (!initialized_) initialize();
    constexpr bool sync = Integrator::synchronous_velocity;
    if constexpr (!sync) {
      if (step_ == 0) {  // staggered schemes start with a half kick on the loads at x_0
        const auto r0 = integrator_.start(p_, dt, damping_);
        move_structures(dt);
        ledger_.dissipated_damping -= r0.damping_work;
        if (opt_.track_energy) accumulate_boundary_work(dt, 1.0);
        time_ += static_cast<double>(dt);
        ++step_;
        end_of_step();
        return;
      }
    }
    // work of the boundaries by the trapezoidal rule (old and new loads) for velocity Verlet;
    // the leapfrog drift follows the new loads, so it takes them alone
    if (opt_.track_energy && sync) accumulate_boundary_work(dt, 0.5);
    const auto r1 = integrator_.before_forces(p_, dt, damping_);
    if constexpr (sync) move_structures(dt);
    update_broadphase();
    compute_loads(dt);
    if (opt_.track_energy) accumulate_boundary_work(dt, sync ? 0.5 : 1.0);
    commit_breaks();
    const auto r2 = integrator_.after_forces(p_, dt, damping_);
    if constexpr (!sync) move_structures(dt);
    ledger_.dissipated_damping -= r1.damping_work + r2.damping_work;
    time_ += static_cast<double>(dt);
    ++step_;
    end_of_step();
  }

  /// Runs n steps, calling observe(*this) after each (return false from a bool observer to stop).
  template <class F>
  void run(std::int64_t n, S dt, F&& observe) {
    for (std::int64_t k = 0; k < n; ++k) {
      step(dt);
      if constexpr (std::is_invocable_r_v<bool, F, Simulation&>) {
        if (!observe(*this)) return;
      } else {
        observe(*this);
      }
    }
  }
  void run(std::int64_t n, S dt) {
    for (std::int64_t k = 0; k < n; ++k) step(dt);
  }

  /// Energy ledger with the state functions evaluated now.
  [[nodiscard]] EnergyLedger energy() const {
    EnergyLedger e = ledger_;
    double kt = 0, kr = 0, pot = 0;
    for (index_t i = 0; i < p_.size(); ++i) {
      kt += 0.5 * static_cast<double>(p_.mass[i] * p_.v.col(i).squaredNorm());
      kr += 0.5 * static_cast<double>(p_.inertia(i) * p_.omega.col(i).squaredNorm());
      pot += static_cast<double>(body_.potential(body_state(i)));
    }
    e.kinetic_translational = kt;
    e.kinetic_rotational = kr;
    e.potential = pot;
    e.contact_elastic = contact_elastic_ + struct_elastic_;
    double be = 0;
    if constexpr (bonded)
      for (index_t k = 0; k < bs_.size(); ++k)
        if (bs_.intact[static_cast<std::size_t>(k)]) be += static_cast<double>(bond_energy_of(k));
    e.bond_elastic = be;
    return e;
  }

  /// FNV-1a hash of the dynamic state (positions, velocities, spins, bond loads and flags).
  [[nodiscard]] std::uint64_t state_hash() const {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&](const void* d, std::size_t bytes) {
      const auto* c = static_cast<const unsigned char*>(d);
      for (std::size_t k = 0; k < bytes; ++k) h = (h ^ c[k]) * 1099511628211ull;
    };
    const auto n = static_cast<std::size_t>(p_.size());
    mix(p_.x.data(), 3 * n * sizeof(S));
    mix(p_.v.data(), 3 * n * sizeof(S));
    mix(p_.omega.data(), 3 * n * sizeof(S));
    if constexpr (bonded) {
      const auto m = static_cast<std::size_t>(bs_.size());
      mix(bs_.fn.data(), m * sizeof(S));
      mix(bs_.fs.data(), 3 * m * sizeof(S));
      mix(bs_.mb.data(), 3 * m * sizeof(S));
      mix(bs_.mt.data(), m * sizeof(S));
      mix(bs_.intact.data(), m);
    }
    return h;
  }

  // ---------------------------------------------------------------- checkpoint and restart
  /// The complete state between two steps as checkpoint bytes (format: docs/checkpoint.md):
  /// time and step count, every particle field, every bond array (loads, reference lengths,
  /// strength scales, flags), the neighbour list with the tangential history of every contact
  /// and the positions it was built at, the structures' motion, candidates and histories, the
  /// crack log and the energy ledger's running sums. The configuration (policies, their
  /// parameters, the structures' shapes and laws, the options) is code, not data: the restart
  /// builds the same Simulation and then loads the state into it.
  [[nodiscard]] std::string checkpoint_bytes() const {
    io::ckpt::Writer w(static_cast<std::uint32_t>(sizeof(S)));
    const auto n = static_cast<std::size_t>(p_.size());
    w.begin("META");
    w.value<std::uint8_t>(bonded);
    w.value<std::uint8_t>(contacts_on);
    w.string(Integrator::name);
    w.value(time_);
    w.value(step_);
    w.value(rebuilds_);
    w.value(ncontacts_);
    w.value<std::uint8_t>(initialized_);
    w.value<std::uint8_t>(need_rebuild_);
    w.value(skin_for(p_.radius));
    w.value(contact_elastic_);
    w.value(struct_elastic_);
    const double led[7] = {ledger_.work_driven,        ledger_.work_structures,
                           ledger_.work_body,          ledger_.dissipated_damping,
                           ledger_.dissipated_viscous, ledger_.dissipated_friction,
                           ledger_.released_by_breaks};
    w.array(led, 7);
    w.end();

    w.begin("PART");
    w.value(static_cast<std::uint64_t>(n));
    for (const Mat3X<S>* m : {&p_.x, &p_.v, &p_.omega, &p_.f, &p_.torque})
      w.array(m->data(), static_cast<std::size_t>(m->size()));
    for (const ArrayX<S>* a : {&p_.radius, &p_.mass, &p_.inv_mass, &p_.inv_inertia})
      w.array(a->data(), static_cast<std::size_t>(a->size()));
    w.array(p_.id);
    std::vector<std::uint8_t> motion(n);
    for (std::size_t i = 0; i < n; ++i) motion[i] = static_cast<std::uint8_t>(p_.motion[i]);
    w.array(motion);
    w.value<std::uint8_t>(p_.has_orientation());
    std::vector<S> q;
    q.reserve(4 * p_.orientation.size());
    for (const auto& o : p_.orientation)
      for (int k = 0; k < 4; ++k) q.push_back(o.coeffs()[k]);
    w.array(q);
    w.value(p_.next_id());
    w.end();

    w.begin("BOND");
    if constexpr (bonded) {
      w.value(static_cast<std::uint64_t>(bs_.size()));
      w.array(bs_.a);
      w.array(bs_.b);
      for (const ArrayX<S>* a : {&bs_.L0, &bs_.rbar, &bs_.knbar, &bs_.ksbar, &bs_.fn, &bs_.mt,
                                 &bs_.scale_n, &bs_.scale_s})
        w.array(a->data(), static_cast<std::size_t>(a->size()));
      for (const Mat3X<S>* m : {&bs_.fs, &bs_.mb, &bs_.n_prev})
        w.array(m->data(), static_cast<std::size_t>(m->size()));
      w.array(bs_.intact);
    } else {
      w.value(std::uint64_t{0});
    }
    w.end();

    w.begin("NBRS");
    w.array(x_build_.data(), static_cast<std::size_t>(x_build_.size()));
    w.array(nl_.offset);
    w.array(nl_.nbr);
    w.array(hist_.data(), static_cast<std::size_t>(hist_.size()));
    w.array(act_e_);
    std::vector<index_t> bp;
    for (const auto& b : broken_pairs_) bp.insert(bp.end(), {b.i, b.j, b.entry});
    w.array(bp);
    w.end();

    w.begin("STRU");
    w.value(static_cast<std::uint64_t>(st_.size()));
    for (const auto& s : st_) {
      w.string(s.name);
      for (const Vec3<S>* v : {&s.velocity, &s.displacement, &s.reference, &s.force, &s.moment,
                               &s.displacement_at_build})
        w.array(v->data(), 3);
      w.value(s.contacts);
      w.array(s.candidates);
      w.array(s.history.data(), static_cast<std::size_t>(s.history.size()));
    }
    w.end();

    w.begin("CRAK");
    w.value(static_cast<std::uint64_t>(cracks_.size()));
    for (const auto& e : cracks_.events()) {
      w.value(e.time);
      w.value(e.step);
      w.value(e.id_a);
      w.value(e.id_b);
      w.array(e.position.data(), 3);
      w.value(static_cast<std::uint8_t>(e.mode));
      w.value(static_cast<std::uint8_t>(e.term));
      w.value(e.ratio);
      w.value(e.energy);
    }
    w.end();
    return w.finish();
  }

  /// Writes checkpoint_bytes() to path atomically (a temporary file renamed over the target:
  /// the previous checkpoint survives until the new one is complete).
  void save_checkpoint(const std::filesystem::path& path) const {
    io::write_atomic(path, checkpoint_bytes());
  }

  /// Replaces the state with a checkpoint's (see checkpoint_bytes). The run then continues
  /// bitwise identically to one that never stopped. The file is read, checked (lengths,
  /// checksums, every index and count against the state it describes) and only then applied:
  /// on any FormatError the simulation is left unchanged.
  void load_checkpoint(const std::filesystem::path& path) {
    restore_checkpoint(io::ckpt::read_file(path), path.string());
  }

  /// load_checkpoint from bytes in memory; `source` names them in error messages.
  void restore_checkpoint(std::string bytes, const std::string& source = "<memory>") {
    io::ckpt::Reader rd(std::move(bytes), source, static_cast<std::uint32_t>(sizeof(S)));
    constexpr std::uint64_t any = std::numeric_limits<std::uint64_t>::max();
    constexpr std::uint64_t max_index =
        static_cast<std::uint64_t>(std::numeric_limits<index_t>::max());  // counts must fit index_t
    // ---- META
    io::ckpt::Section m = rd.next("META");
    const auto b_on = m.value<std::uint8_t>("bonded flag");
    const auto c_on = m.value<std::uint8_t>("contacts flag");
    if (b_on != static_cast<std::uint8_t>(bonded) || c_on != static_cast<std::uint8_t>(contacts_on))
      m.fail("policies",
             std::string("bonds ") + (bonded ? "on" : "off") + ", contacts " +
                 (contacts_on ? "on" : "off") + " (this simulation)",
             std::string("bonds ") + (b_on ? "on" : "off") + ", contacts " + (c_on ? "on" : "off"));
    const std::string integ = m.string("integrator name", 64);
    if (integ != Integrator::name)
      m.fail("integrator", std::string(Integrator::name), "'" + integ + "'");
    const auto t = m.value<double>("time");
    const auto stp = m.value<std::int64_t>("step count");
    const auto reb = m.value<std::int64_t>("rebuild count");
    const auto nct = m.value<index_t>("active contacts");
    const auto init = m.value<std::uint8_t>("initialized flag");
    const auto need = m.value<std::uint8_t>("rebuild flag");
    const auto skin = m.value<S>("skin");
    const auto cel = m.value<double>("contact elastic energy");
    const auto sel = m.value<double>("structure elastic energy");
    double led[7];
    m.exact("energy ledger", led, 7);
    m.expect_end();
    if (!std::isfinite(t) || t < 0) m.fail("time", "finite and >= 0", detail::fmt_value(t));
    if (stp < 0 || reb < 0 || nct < 0 || init > 1 || need > 1)
      m.fail("counters and flags", "step, rebuilds, contacts >= 0 and flags 0 or 1",
             std::to_string(stp) + ", " + std::to_string(reb) + ", " + std::to_string(nct) + ", " +
                 std::to_string(init) + ", " + std::to_string(need));
    if (!std::isfinite(cel) || !std::isfinite(sel))
      m.fail("elastic energies", "finite", detail::fmt_value(cel) + ", " + detail::fmt_value(sel));
    for (double v : led)
      if (!std::isfinite(v)) m.fail("energy ledger", "finite sums", detail::fmt_value(v));

    // ---- PART
    io::ckpt::Section ps = rd.next("PART");
    const auto nn = ps.value<std::uint64_t>("particle count");
    if (nn > max_index)
      ps.fail("particle count", "at most " + std::to_string(max_index), std::to_string(nn));
    const auto n = static_cast<std::size_t>(nn);
    ParticleStore<S> np;
    for (Mat3X<S>* f : {&np.x, &np.v, &np.omega, &np.f, &np.torque})
      read_mat(ps, "particle field", *f, n);
    for (ArrayX<S>* a : {&np.radius, &np.mass, &np.inv_mass, &np.inv_inertia})
      read_arr(ps, "particle field", *a, n);
    np.id = read_vec<id_t>(ps, "particle ids", n);
    const auto motion = read_vec<std::uint8_t>(ps, "motion flags", n);
    const auto orient = ps.value<std::uint8_t>("orientation flag");
    const auto q = ps.vector<S>("orientations", any);
    const auto next_id = ps.value<id_t>("next id");
    ps.expect_end();
    if (orient > 1 || q.size() != (orient ? 4 * n : 0))
      ps.fail("orientations", orient ? std::to_string(4 * n) + " scalars" : "none (flag 0)",
              std::to_string(q.size()) + " scalars, flag " + std::to_string(orient));
    if (!finite_all(np.x) || !finite_all(np.v) || !finite_all(np.omega) || !finite_all(np.f) ||
        !finite_all(np.torque) || !finite_all(np.inv_mass) || !finite_all(np.inv_inertia) ||
        !std::all_of(q.begin(), q.end(), [](S v) { return std::isfinite(v); }))
      ps.fail("particle state", "finite values", "a NaN or Inf");
    if (n > 0 &&
        (!(np.radius > S(0)).all() || !(np.mass > S(0)).all() || !finite_all(np.radius) ||
         !finite_all(np.mass) || (np.inv_mass < S(0)).any() || (np.inv_inertia < S(0)).any()))
      ps.fail("radius and mass", "finite and > 0 (inverses >= 0)", "a non-physical value");
    np.motion.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (motion[i] > 2)
        ps.fail("motion flag of particle " + std::to_string(i), "0, 1 or 2",
                std::to_string(motion[i]));
      np.motion[i] = static_cast<Motion>(motion[i]);
    }
    {
      std::vector<id_t> ids = np.id;
      std::sort(ids.begin(), ids.end());
      if (n > 0 && ids.front() < 0) ps.fail("particle ids", ">= 0", std::to_string(ids.front()));
      const auto d = std::adjacent_find(ids.begin(), ids.end());
      if (d != ids.end())
        ps.fail("particle ids", "unique ids", "id " + std::to_string(*d) + " twice");
      if (n > 0 && next_id <= ids.back())
        ps.fail("next id", "> " + std::to_string(ids.back()), std::to_string(next_id));
    }
    if (orient) {
      np.enable_orientation();
      for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < 4; ++k)
          np.orientation[i].coeffs()[k] = q[4 * i + static_cast<std::size_t>(k)];
    }
    np.set_next_id(std::max<id_t>(next_id, 0));

    // ---- BOND
    io::ckpt::Section bsec = rd.next("BOND");
    [[maybe_unused]] std::conditional_t<bonded, BondStore<S>, NoBondStore> nb;
    const auto mm = bsec.value<std::uint64_t>("bond count");
    if (mm > max_index)
      bsec.fail("bond count", "at most " + std::to_string(max_index), std::to_string(mm));
    if constexpr (bonded) {
      const auto mb = static_cast<std::size_t>(mm);
      nb.a = read_vec<index_t>(bsec, "bond ends a", mb);
      nb.b = read_vec<index_t>(bsec, "bond ends b", mb);
      for (ArrayX<S>* a : {&nb.L0, &nb.rbar, &nb.knbar, &nb.ksbar, &nb.fn, &nb.mt})
        read_arr(bsec, "bond field", *a, mb);
      for (ArrayX<S>* a : {&nb.scale_n, &nb.scale_s}) {
        const std::size_t c = bsec.count("strength scales", sizeof(S), any);
        if (c != 0 && c != mb)
          bsec.fail("strength scales", "0 or " + std::to_string(mb), std::to_string(c));
        a->resize(static_cast<Eigen::Index>(c));
        bsec.array("strength scales", a->data(), c);
      }
      for (Mat3X<S>* f : {&nb.fs, &nb.mb, &nb.n_prev}) read_mat(bsec, "bond field", *f, mb);
      nb.intact = read_vec<std::uint8_t>(bsec, "bond intact flags", mb);
      if (nb.scale_n.size() != nb.scale_s.size())
        bsec.fail("strength scales", "equal lengths",
                  std::to_string(nb.scale_n.size()) + " and " + std::to_string(nb.scale_s.size()));
      std::vector<std::uint64_t> keys(mb);
      for (std::size_t k = 0; k < mb; ++k) {
        const index_t a = nb.a[k], b = nb.b[k];
        if (a < 0 || b <= a || static_cast<std::size_t>(b) >= n)
          bsec.fail("bond " + std::to_string(k), "ends 0 <= a < b < " + std::to_string(n),
                    "(" + std::to_string(a) + ", " + std::to_string(b) + ")");
        if (nb.intact[k] > 1)
          bsec.fail("intact flag of bond " + std::to_string(k), "0 or 1",
                    std::to_string(nb.intact[k]));
        keys[k] = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
                  static_cast<std::uint32_t>(b);
      }
      std::sort(keys.begin(), keys.end());
      if (std::adjacent_find(keys.begin(), keys.end()) != keys.end())
        bsec.fail("bonds", "distinct pairs", "a duplicate bond");
      if (mb > 0 && (!(nb.L0 > S(0)).all() || !(nb.rbar > S(0)).all() || !(nb.knbar > S(0)).all() ||
                     !(nb.ksbar > S(0)).all() || !finite_all(nb.L0) || !finite_all(nb.rbar) ||
                     !finite_all(nb.knbar) || !finite_all(nb.ksbar) || !finite_all(nb.fn) ||
                     !finite_all(nb.mt) || !finite_all(nb.fs) || !finite_all(nb.mb) ||
                     !finite_all(nb.n_prev) || !finite_all(nb.scale_n) || !finite_all(nb.scale_s)))
        bsec.fail("bond state", "finite values (lengths, radii, stiffnesses > 0)",
                  "a non-finite or non-physical value");
      check_degree(bsec, n, nb.a, nb.b, "bonds");
    } else {
      if (mm != 0) bsec.fail("bond count", "0 (no bond policy)", std::to_string(mm));
    }
    bsec.expect_end();

    // ---- NBRS
    io::ckpt::Section ns = rd.next("NBRS");
    Mat3X<S> xb;
    {
      const std::size_t c = ns.count("build positions", sizeof(S), any);
      if (c != 0 && c != 3 * n)
        ns.fail("build positions", "0 or " + std::to_string(3 * n), std::to_string(c));
      xb.resize(3, static_cast<Eigen::Index>(c / 3));
      ns.array("build positions", xb.data(), c);
      if (!finite_all(xb)) ns.fail("build positions", "finite values", "a NaN or Inf");
    }
    NeighborList nl;
    nl.offset = ns.vector<index_t>("neighbour offsets", any);
    nl.nbr = ns.vector<index_t>("neighbours", any);
    Mat3X<S> hist;
    {
      const std::size_t c = ns.count("contact histories", sizeof(S), any);
      if (c != 3 * nl.nbr.size())
        ns.fail("contact histories", std::to_string(3 * nl.nbr.size()) + " scalars",
                std::to_string(c));
      hist.resize(3, static_cast<Eigen::Index>(nl.nbr.size()));
      ns.array("contact histories", hist.data(), c);
      if (!finite_all(hist)) ns.fail("contact histories", "finite values", "a NaN or Inf");
    }
    const auto act = ns.vector<index_t>("active entries", any);
    const auto bp = ns.vector<index_t>("broken pairs", any);
    ns.expect_end();
    const bool empty_list = nl.offset.size() == 1 && nl.offset[0] == 0 && nl.nbr.empty();
    if (!empty_list) {
      if (nl.offset.size() != n + 1 || nl.offset[0] != 0 ||
          static_cast<std::size_t>(nl.offset.back()) != nl.nbr.size())
        ns.fail("neighbour offsets",
                std::to_string(n + 1) + " offsets from 0 to " + std::to_string(nl.nbr.size()),
                std::to_string(nl.offset.size()) + " offsets");
      for (std::size_t i = 0; i < n; ++i) {
        const index_t b0 = nl.offset[i], b1 = nl.offset[i + 1];
        if (b1 < b0 || b0 < 0)
          ns.fail("neighbour offsets", "non-decreasing", "a decrease at row " + std::to_string(i));
        for (index_t e = b0; e < b1; ++e) {
          const index_t j = nl.nbr[static_cast<std::size_t>(e)];
          const index_t lo =
              e > b0 ? nl.nbr[static_cast<std::size_t>(e) - 1] : static_cast<index_t>(i);
          if (j <= lo || static_cast<std::size_t>(j) >= n)
            ns.fail("neighbours of row " + std::to_string(i),
                    "increasing partners in (" + std::to_string(i) + ", " + std::to_string(n) + ")",
                    std::to_string(j));
        }
      }
    }
    if (!contacts_on && !empty_list) ns.fail("neighbour list", "none (no contacts)", "a list");
    if (xb.cols() == 0 && !empty_list) ns.fail("build positions", "present with a list", "none");
    std::vector<index_t> row(nl.nbr.size());
    if (!empty_list)
      for (std::size_t i = 0; i < n; ++i)
        for (index_t e = nl.offset[i]; e < nl.offset[i + 1]; ++e)
          row[static_cast<std::size_t>(e)] = static_cast<index_t>(i);
    std::vector<index_t> au, av;
    for (std::size_t k = 0; k < act.size(); ++k) {
      const index_t e = act[k];
      if (e < 0 || static_cast<std::size_t>(e) >= nl.nbr.size() || (k > 0 && e <= act[k - 1]))
        ns.fail("active entries", "increasing entries below " + std::to_string(nl.nbr.size()),
                std::to_string(e));
      au.push_back(row[static_cast<std::size_t>(e)]);
      av.push_back(nl.nbr[static_cast<std::size_t>(e)]);
    }
    check_degree(ns, n, au, av, "contacts");
    if (bp.size() % 3 != 0)
      ns.fail("broken pairs", "triples", std::to_string(bp.size()) + " indices");
    std::vector<BrokenPair> broken;
    for (std::size_t k = 0; k < bp.size(); k += 3) {
      const index_t e = bp[k + 2];
      if (e < 0 || static_cast<std::size_t>(e) >= nl.nbr.size() ||
          row[static_cast<std::size_t>(e)] != bp[k] ||
          nl.nbr[static_cast<std::size_t>(e)] != bp[k + 1])
        ns.fail("broken pair " + std::to_string(k / 3), "an entry of the neighbour list",
                "(" + std::to_string(bp[k]) + ", " + std::to_string(bp[k + 1]) + ") at entry " +
                    std::to_string(e));
      broken.push_back({bp[k], bp[k + 1], e});
    }

    // ---- STRU
    io::ckpt::Section ss = rd.next("STRU");
    const auto nst = ss.value<std::uint64_t>("structure count");
    if (nst != st_.size())
      ss.fail("structure count", std::to_string(st_.size()) + " (this simulation's)",
              std::to_string(nst));
    struct StructState {
      Vec3<S> v[6];
      index_t contacts;
      std::vector<index_t> cand;
      Mat3X<S> hist;
    };
    std::vector<StructState> sst(st_.size());
    for (std::size_t k = 0; k < st_.size(); ++k) {
      const std::string nm = ss.string("structure name", 4096);
      if (nm != st_[k].name)
        ss.fail("structure " + std::to_string(k) + " name", "'" + st_[k].name + "'",
                "'" + nm + "'");
      auto& z = sst[k];
      for (auto& v : z.v) {
        ss.exact("structure motion", v.data(), 3);
        if (!v.allFinite()) ss.fail("structure motion", "finite values", "a NaN or Inf");
      }
      z.contacts = ss.value<index_t>("structure contacts");
      z.cand = ss.vector<index_t>("structure candidates", n);
      for (std::size_t c = 0; c < z.cand.size(); ++c)
        if (z.cand[c] < 0 || static_cast<std::size_t>(z.cand[c]) >= n ||
            (c > 0 && z.cand[c] <= z.cand[c - 1]))
          ss.fail("structure candidates", "increasing indices below " + std::to_string(n),
                  std::to_string(z.cand[c]));
      const std::size_t c = ss.count("structure histories", sizeof(S), any);
      if (c != 3 * z.cand.size())
        ss.fail("structure histories", std::to_string(3 * z.cand.size()) + " scalars",
                std::to_string(c));
      z.hist.resize(3, static_cast<Eigen::Index>(z.cand.size()));
      ss.array("structure histories", z.hist.data(), c);
      if (!finite_all(z.hist)) ss.fail("structure histories", "finite values", "a NaN or Inf");
    }
    ss.expect_end();

    // ---- CRAK
    io::ckpt::Section cs = rd.next("CRAK");
    constexpr std::size_t event_bytes = 8 * 4 + 3 * 8 + 2 + 2 * 8;
    const std::size_t nc = cs.count("crack events", event_bytes, any);
    CrackLog log;
    for (std::size_t k = 0; k < nc; ++k) {
      CrackEvent e{};
      e.time = cs.value<double>("crack time");
      e.step = cs.value<std::int64_t>("crack step");
      e.id_a = cs.value<id_t>("crack id a");
      e.id_b = cs.value<id_t>("crack id b");
      cs.exact("crack position", e.position.data(), 3);
      const auto mode = cs.value<std::uint8_t>("crack mode");
      const auto term = cs.value<std::uint8_t>("crack term");
      if (mode > 2 || term > 4)
        cs.fail("crack " + std::to_string(k), "mode <= 2 and term <= 4",
                std::to_string(mode) + " and " + std::to_string(term));
      e.mode = static_cast<BreakMode>(mode);
      e.term = static_cast<BreakTerm>(term);
      e.ratio = cs.value<double>("crack ratio");
      e.energy = cs.value<double>("crack energy");
      log.add(e);
    }
    cs.expect_end();
    rd.finish();

    // the configuration must be the one the checkpoint was written by
    if (skin_for(np.radius) != skin)
      throw FormatError("checkpoint " + source + ": Verlet skin " +
                        detail::fmt_value(static_cast<double>(skin)) +
                        " m differs from this simulation's " +
                        detail::fmt_value(static_cast<double>(skin_for(np.radius))) +
                        " m (options().skin must be the same)");

    // ---- commit (nothing below throws)
    p_ = std::move(np);
    if constexpr (bonded) bs_ = std::move(nb);
    cracks_ = std::move(log);
    time_ = t, step_ = stp, rebuilds_ = reb, ncontacts_ = nct;
    initialized_ = init != 0, need_rebuild_ = need != 0;
    contact_elastic_ = cel, struct_elastic_ = sel;
    ledger_ = EnergyLedger{};
    ledger_.work_driven = led[0], ledger_.work_structures = led[1], ledger_.work_body = led[2];
    ledger_.dissipated_damping = led[3], ledger_.dissipated_viscous = led[4];
    ledger_.dissipated_friction = led[5], ledger_.released_by_breaks = led[6];
    x_build_ = std::move(xb);
    nl_ = std::move(nl);
    hist_ = std::move(hist);
    row_ = std::move(row);
    act_e_ = act;
    act_u_ = std::move(au);
    act_v_ = std::move(av);
    broken_pairs_ = std::move(broken);
    old_nl_ = NeighborList{};
    old_hist_.resize(3, 0);
    for (std::size_t k = 0; k < st_.size(); ++k) {
      auto& s = st_[k];
      auto& z = sst[k];
      s.velocity = z.v[0], s.displacement = z.v[1], s.reference = z.v[2];
      s.force = z.v[3], s.moment = z.v[4], s.displacement_at_build = z.v[5];
      s.contacts = z.contacts;
      s.candidates = std::move(z.cand);
      s.history = std::move(z.hist);
      s.buf_force.setZero(3, static_cast<Eigen::Index>(s.candidates.size()));
      s.buf_point.setZero(3, static_cast<Eigen::Index>(s.candidates.size()));
    }
    pending_.assign(static_cast<std::size_t>(p_.size() > 0 ? bs_.size() : 0), 0);
    pending_count_ = 0;
    bulk_ = false;
    guard_dt_ = -1;
    dirty_ = true;
    prepare_topology();  // bond adjacency and colouring: a function of the bond list alone
    color_pairs(p_.size(), act_u_, act_v_, ccolor_offset_, corder_, mask_, colors_);
  }

  /// Loads of the current configuration without advancing (dt = 0: no incremental change).
  /// True once initialize() ran (or a checkpoint restored an initialized state).
  [[nodiscard]] bool initialized() const { return initialized_; }
  void initialize() {
    prepare_topology();
    update_broadphase(true);
    compute_loads(S(0));
    initialized_ = true;
  }

 private:
  // ---------------------------------------------------------------- helpers
  /// Watchdog, then the periodic checkpoint (only a state that passed the watchdog is saved).
  void end_of_step() {
    if (opt_.check_finite) watchdog("integration");
    if (opt_.checkpoint_every > 0 && step_ % opt_.checkpoint_every == 0) {
      save_checkpoint(opt_.checkpoint_path);
      last_checkpoint_step_ = step_;
    }
  }
  [[nodiscard]] S skin_for(const ArrayX<S>& radius) const {
    return opt_.skin >= 0 ? static_cast<S>(opt_.skin)
                          : (radius.size() > 0 ? S(0.2) * radius.maxCoeff() : S(0));
  }
  template <class M>
  static bool finite_all(const M& m) {
    return m.size() == 0 || m.allFinite();
  }
  static void read_mat(io::ckpt::Section& sec, const char* what, Mat3X<S>& m, std::size_t cols) {
    const std::size_t c = sec.count(what, sizeof(S), std::numeric_limits<std::uint64_t>::max());
    if (c != 3 * cols) sec.fail(what, std::to_string(3 * cols) + " scalars", std::to_string(c));
    m.resize(3, static_cast<Eigen::Index>(cols));
    sec.array(what, m.data(), c);
  }
  static void read_arr(io::ckpt::Section& sec, const char* what, ArrayX<S>& a, std::size_t n) {
    const std::size_t c = sec.count(what, sizeof(S), std::numeric_limits<std::uint64_t>::max());
    if (c != n) sec.fail(what, std::to_string(n) + " scalars", std::to_string(c));
    a.resize(static_cast<Eigen::Index>(n));
    sec.array(what, a.data(), c);
  }
  template <class T>
  static std::vector<T> read_vec(io::ckpt::Section& sec, const char* what, std::size_t n) {
    const std::size_t c = sec.count(what, sizeof(T), std::numeric_limits<std::uint64_t>::max());
    if (c != n) sec.fail(what, std::to_string(n) + " elements", std::to_string(c));
    std::vector<T> v(n);
    sec.array(what, v.data(), c);
    return v;
  }
  /// The greedy colouring needs at most deg(u) + deg(v) - 1 colours per pair: refuse what it
  /// cannot colour (256) before anything is committed.
  static void check_degree(io::ckpt::Section& sec, std::size_t n, const std::vector<index_t>& u,
                           const std::vector<index_t>& v, const char* what) {
    std::vector<index_t> deg(n, 0);
    for (std::size_t k = 0; k < u.size(); ++k)
      ++deg[static_cast<std::size_t>(u[k])], ++deg[static_cast<std::size_t>(v[k])];
    for (std::size_t k = 0; k < u.size(); ++k) {
      const index_t d =
          deg[static_cast<std::size_t>(u[k])] + deg[static_cast<std::size_t>(v[k])] - 1;
      if (d > 256) sec.fail(what, "at most 256 colours per pair", std::to_string(d) + " partners");
    }
  }
  [[nodiscard]] BodyState<S> body_state(index_t i) const {
    return {p_.x.col(i), p_.v.col(i), p_.omega.col(i), p_.radius[i], p_.mass[i], i};
  }
  [[nodiscard]] Eigen::Matrix<double, 6, 1> scales(index_t i) const {
    return mass_scales(static_cast<double>(p_.inv_mass[i]), static_cast<double>(p_.inv_inertia[i]));
  }
  [[nodiscard]] index_t other(index_t k, index_t i) const {
    return bs_.a[static_cast<std::size_t>(k)] == i ? bs_.b[static_cast<std::size_t>(k)]
                                                   : bs_.a[static_cast<std::size_t>(k)];
  }
  [[nodiscard]] index_t lightest_free() const {
    index_t arg = -1;
    for (index_t i = 0; i < p_.size(); ++i)
      if (p_.motion[static_cast<std::size_t>(i)] == Motion::free &&
          (arg < 0 || p_.mass[i] < p_.mass[arg]))
        arg = i;
    return arg;
  }
  struct ModeMask {
    bool axial = true, shear = true, twist = true, bending = true;
  };
  static ModeMask all_modes() { return {}; }
  /// Link stiffness of bond k seen from particle i (i plays A).
  [[nodiscard]] Mat12 bond_link(index_t k, index_t i, ModeMask m) const {
    const index_t j = other(k, i);
    const auto ks = static_cast<std::size_t>(k);
    (void)ks;
    const BondSection<S> sec = BondSection<S>::of(bs_.rbar[k]);
    const double kn = static_cast<double>(bs_.knbar[k]), kss = static_cast<double>(bs_.ksbar[k]);
    LinkStiffness l;
    l.kn = m.axial ? kn * static_cast<double>(sec.area) : 0;
    l.ks = m.shear ? kss * static_cast<double>(sec.area) : 0;
    l.kt = m.twist ? kss * static_cast<double>(sec.polar) : 0;
    l.kb = m.bending ? kn * static_cast<double>(sec.inertia) : 0;
    const Vec3<double> d = (p_.x.col(j) - p_.x.col(i)).template cast<double>();
    const double L = d.norm();
    const Vec3<double> n = d / L;
    const double ri = static_cast<double>(p_.radius[i]), rj = static_cast<double>(p_.radius[j]);
    const double ca = ri + 0.5 * (L - ri - rj);
    return link_stiffness(n, ca * n, (ca - L) * n, l);
  }
  [[nodiscard]] std::string dominant_bond_mode(index_t i) const {
    const char* names[4] = {"bond axial", "bond shear", "bond twist", "bond bending"};
    double best = -1;
    int arg = 0;
    for (int mode = 0; mode < 4; ++mode) {
      ModeMask m{mode == 0, mode == 1, mode == 2, mode == 3};
      GershgorinRows g;
      const auto si = scales(i);
      for (index_t q = bs_.adj_offset[static_cast<std::size_t>(i)];
           q < bs_.adj_offset[static_cast<std::size_t>(i) + 1]; ++q) {
        const index_t k = bs_.adj[static_cast<std::size_t>(q)];
        if (bs_.intact[static_cast<std::size_t>(k)])
          g.add(bond_link(k, i, m), si, scales(other(k, i)));
      }
      const double b = g.bound(si);
      if (b > best) best = b, arg = mode;
    }
    return names[arg];
  }
  /// Row bound of one link between a sphere (mass m, radius r) and an identical free partner
  /// (partner = true) or a rigid wall (false), worst orientation (along x; isotropic in the bound).
  [[nodiscard]] static double pair_row(double m, double r, LinkStiffness l, bool partner) {
    const Vec3<double> n = Vec3<double>::UnitX();
    const Mat12 K = link_stiffness(n, r * n, -r * n, l);
    const auto s = mass_scales(1.0 / m, 1.0 / (0.4 * m * r * r));
    GershgorinRows g;
    g.add(K, s, partner ? s : Eigen::Matrix<double, 6, 1>::Zero());
    return g.bound(s);
  }
  [[nodiscard]] S bond_energy_of(index_t k) const {
    const BondSection<S> sec = BondSection<S>::of(bs_.rbar[k]);
    return bond_energy(sec, bs_.knbar[k], bs_.ksbar[k], bs_.loads(k));
  }

  void reserve_bonds(std::size_t m) {
    bs_.a.reserve(m);
    bs_.b.reserve(m);
    bs_.intact.reserve(m);
  }
  // bulk path: append without the per-bond duplicate search, then check once
  void add_bond_unsorted(index_t i, index_t j) {
    bulk_ = true;
    const index_t n = p_.size();
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw InputError("bond (" + std::to_string(i) + ", " + std::to_string(j) +
                       "): particle index out of range [0, " + std::to_string(n) + ")");
    if (i == j)
      throw InputError("bond (" + std::to_string(i) + ", " + std::to_string(j) + "): self bond");
    if (i > j) std::swap(i, j);
    bs_.a.push_back(i);
    bs_.b.push_back(j);
  }
  void finish_bulk_bonds() {
    if (!bulk_) return;
    bulk_ = false;
    const auto m = static_cast<Eigen::Index>(bs_.a.size());
    const auto old = bs_.L0.size();
    // duplicates
    std::vector<std::uint64_t> keys(static_cast<std::size_t>(m));
    for (Eigen::Index k = 0; k < m; ++k)
      keys[static_cast<std::size_t>(k)] =
          (static_cast<std::uint64_t>(
               static_cast<std::uint32_t>(bs_.a[static_cast<std::size_t>(k)]))
           << 32) |
          static_cast<std::uint32_t>(bs_.b[static_cast<std::size_t>(k)]);
    std::sort(keys.begin(), keys.end());
    auto dup = std::adjacent_find(keys.begin(), keys.end());
    if (dup != keys.end()) {
      const auto i = static_cast<index_t>(*dup >> 32), j = static_cast<index_t>(*dup & 0xffffffffu);
      bs_.a.resize(static_cast<std::size_t>(old));
      bs_.b.resize(static_cast<std::size_t>(old));
      throw InputError("bond (" + std::to_string(i) + ", " + std::to_string(j) +
                       "): duplicate bond");
    }
    bs_.L0.conservativeResize(m);
    bs_.rbar.conservativeResize(m);
    bs_.knbar.conservativeResize(m);
    bs_.ksbar.conservativeResize(m);
    bs_.fn.conservativeResize(m);
    bs_.mt.conservativeResize(m);
    bs_.fs.conservativeResize(3, m);
    bs_.mb.conservativeResize(3, m);
    bs_.n_prev.conservativeResize(3, m);
    bs_.intact.resize(static_cast<std::size_t>(m), 1);
    for (Eigen::Index k = old; k < m; ++k) {
      const index_t i = bs_.a[static_cast<std::size_t>(k)], j = bs_.b[static_cast<std::size_t>(k)];
      const Vec3<S> d = p_.x.col(j) - p_.x.col(i);
      const S L = d.norm();
      const S ri = p_.radius[i], rj = p_.radius[j];
      const bool far = static_cast<double>(L) >
                       static_cast<double>(ri + rj) * (1.0 + bond_.p.bond_gap_tolerance);
      const bool deep =
          static_cast<double>(L) < static_cast<double>(ri + rj) * (1.0 - bond_.p.max_bond_overlap);
      if (far || deep) {
        bs_.a.resize(static_cast<std::size_t>(old));
        bs_.b.resize(static_cast<std::size_t>(old));
        bs_.intact.resize(static_cast<std::size_t>(old));
        finish_resize(old);
        const std::string pair = "bond between particles " +
                                 std::to_string(p_.id[static_cast<std::size_t>(i)]) + " and " +
                                 std::to_string(p_.id[static_cast<std::size_t>(j)]) + ": ";
        if (far)
          throw InputError(pair + "gap " + detail::fmt_value(static_cast<double>(L - ri - rj)) +
                           " m exceeds the bond gap tolerance (the spheres do not touch)");
        const double ov = static_cast<double>(ri + rj - L);
        std::ostringstream os;
        os.precision(3);
        os << pair << "overlap " << ov << " m = " << 100 * ov / static_cast<double>(ri + rj)
           << " % of r_a + r_b exceeds max_bond_overlap = " << bond_.p.max_bond_overlap
           << " (the contact would release the whole overlap when the bond breaks); reduce the "
              "packing jitter or raise max_bond_overlap";
        throw InputError(os.str());
      }
      bs_.L0[k] = L;
      bs_.rbar[k] = bond_.bond_radius(ri, rj);
      const S kn = bond_.kn_bar(ri, rj);
      bs_.knbar[k] = kn;
      bs_.ksbar[k] = kn / static_cast<S>(bond_.p.stiffness_ratio);
      bs_.fn[k] = 0;
      bs_.mt[k] = 0;
      bs_.fs.col(k).setZero();
      bs_.mb.col(k).setZero();
      bs_.n_prev.col(k) = d / L;
    }
    invalidate();
  }
  void finish_resize(Eigen::Index m) {
    bs_.L0.conservativeResize(m);
    bs_.rbar.conservativeResize(m);
    bs_.knbar.conservativeResize(m);
    bs_.ksbar.conservativeResize(m);
    bs_.fn.conservativeResize(m);
    bs_.mt.conservativeResize(m);
    bs_.fs.conservativeResize(3, m);
    bs_.mb.conservativeResize(3, m);
    bs_.n_prev.conservativeResize(3, m);
  }

  /// Bond adjacency, colouring and strength scatter; the skin.
  void prepare_topology() {
    if (!dirty_) return;
    dirty_ = false;
    const index_t n = p_.size();
    if constexpr (bonded) {
      const index_t m = bs_.size();
      bs_.adj_offset.assign(static_cast<std::size_t>(n) + 1, 0);
      for (index_t k = 0; k < m; ++k) {
        ++bs_.adj_offset[static_cast<std::size_t>(bs_.a[static_cast<std::size_t>(k)]) + 1];
        ++bs_.adj_offset[static_cast<std::size_t>(bs_.b[static_cast<std::size_t>(k)]) + 1];
      }
      for (index_t i = 0; i < n; ++i)
        bs_.adj_offset[static_cast<std::size_t>(i) + 1] +=
            bs_.adj_offset[static_cast<std::size_t>(i)];
      bs_.adj.resize(static_cast<std::size_t>(bs_.adj_offset.back()));
      std::vector<index_t> fill(bs_.adj_offset.begin(), bs_.adj_offset.end() - 1);
      for (index_t k = 0; k < m; ++k) {
        bs_.adj[static_cast<std::size_t>(
            fill[static_cast<std::size_t>(bs_.a[static_cast<std::size_t>(k)])]++)] = k;
        bs_.adj[static_cast<std::size_t>(
            fill[static_cast<std::size_t>(bs_.b[static_cast<std::size_t>(k)])]++)] = k;
      }
      // chunks of consecutive bonds (packings create them in spatial order, so a chunk touches
      // a compact group of particles and few chunks conflict); smaller chunks if the order is
      // so scattered that 256 colours do not suffice
      for (index_t cs : {bond_chunk, index_t{64}, index_t{8}, index_t{1}}) {
        bs_.chunk_size = cs;
        if (color_chunks(n, bs_.a, bs_.b, cs, bs_.chunk_color_offset, bs_.chunk_order, mask_,
                         colors_))
          break;
        if (cs == 1) throw SimulationError("bond colouring: more than 256 colours");
      }
      std::vector<std::uint64_t>().swap(mask_);
      const auto& sc = bond_.p.scatter;
      if (sc.kind != StrengthScatter::Kind::none && bs_.scale_n.size() != m) {
        Rng rng(sc.seed);
        bs_.scale_n.resize(m);
        bs_.scale_s.resize(m);
        for (index_t k = 0; k < m; ++k) {
          bs_.scale_n[k] = static_cast<S>(sc.draw(rng));
          bs_.scale_s[k] = static_cast<S>(sc.draw(rng));
        }
      }
    }
    skin_ = skin_for(p_.radius);
  }

  // ---------------------------------------------------------------- broadphase
  void update_broadphase(bool force = false) {
    prepare_topology();
    if constexpr (!contacts_on) {
      if (st_.empty()) return;
    }
    bool need = force || need_rebuild_ || skin_ == S(0) || x_build_.cols() != p_.x.cols();
    if (!need) {
      // Verlet criterion: max particle displacement + max structure displacement > skin / 2
      const index_t n = p_.size();
      const S mx2 = parallel_max(
          n >= parallel_threshold, 0, n, S(0), [&](std::int64_t i) ICEDEM_LAMBDA_INLINE {
            return S((p_.x.col(static_cast<index_t>(i)) - x_build_.col(static_cast<index_t>(i)))
                         .squaredNorm());
          });
      S ms = 0;
      for (const auto& s : st_)
        ms = std::max(ms, (s.displacement - s.displacement_at_build).norm());
      need = std::sqrt(mx2) + ms > S(0.5) * skin_;
    }
    if (!need) return;
    rebuild();
  }

  void rebuild() {
    ++rebuilds_;
    need_rebuild_ = false;
    x_build_ = p_.x;
    broken_pairs_.clear();
    if constexpr (contacts_on) {
      // keep the old histories keyed by (i, j) to carry them over
      old_nl_ = std::move(nl_);
      old_hist_ = std::move(hist_);
      nl_ = NeighborList{};
      bp_.build(p_.x, p_.radius, skin_, nl_);
      const std::size_t e = nl_.nbr.size();
      hist_.setZero(3, static_cast<Eigen::Index>(e));
      row_.resize(e);
      const index_t n = p_.size();
      ICEDEM_OMP_FOR(n)
      for (index_t i = 0; i < n; ++i) {
        const auto b0 = static_cast<std::size_t>(nl_.offset[static_cast<std::size_t>(i)]);
        const auto b1 = static_cast<std::size_t>(nl_.offset[static_cast<std::size_t>(i) + 1]);
        for (std::size_t q = b0; q < b1; ++q) row_[q] = i;
        if (static_cast<std::size_t>(i) + 1 >= old_nl_.offset.size()) continue;
        // merge the sorted old and new rows
        auto o = static_cast<std::size_t>(old_nl_.offset[static_cast<std::size_t>(i)]);
        const auto o1 = static_cast<std::size_t>(old_nl_.offset[static_cast<std::size_t>(i) + 1]);
        for (std::size_t q = b0; q < b1 && o < o1; ++q) {
          while (o < o1 && old_nl_.nbr[o] < nl_.nbr[q]) ++o;
          if (o < o1 && old_nl_.nbr[o] == nl_.nbr[q])
            hist_.col(static_cast<Eigen::Index>(q)) = old_hist_.col(static_cast<Eigen::Index>(o));
        }
      }
      // active entries: not joined by an intact bond (unless the bond keeps a contact)
      act_u_.clear();
      act_v_.clear();
      act_e_.clear();
      for (std::size_t q = 0; q < e; ++q) {
        const index_t i = row_[q], j = nl_.nbr[q];
        if (skip_bonded(i, j)) continue;
        act_u_.push_back(i);
        act_v_.push_back(j);
        act_e_.push_back(static_cast<index_t>(q));
      }
      color_pairs(p_.size(), act_u_, act_v_, ccolor_offset_, corder_, mask_, colors_);
      // the previous list and the colouring masks are scratch of the rebuild: free them (about
      // 120 bytes per particle between rebuilds; docs/performance.md)
      old_nl_ = NeighborList{};
      old_hist_.resize(3, 0);
      std::vector<std::uint64_t>().swap(mask_);
    }
    // structure candidates
    for (auto& s : st_) {
      std::vector<index_t> cand;
      const index_t n = p_.size();
      std::vector<std::uint8_t> near(static_cast<std::size_t>(n), 0);
      std::visit(
          [&](const auto& g) {
            ICEDEM_OMP_FOR(n)
            for (index_t i = 0; i < n; ++i) {
              const auto sp = g.closest(Vec3<S>(p_.x.col(i) - s.displacement));
              if (sp.distance < p_.radius[i] + skin_) near[static_cast<std::size_t>(i)] = 1;
            }
          },
          s.shape);
      for (index_t i = 0; i < n; ++i)
        if (near[static_cast<std::size_t>(i)]) cand.push_back(i);
      Mat3X<S> h = Mat3X<S>::Zero(3, static_cast<Eigen::Index>(cand.size()));
      std::size_t o = 0;
      for (std::size_t q = 0; q < cand.size(); ++q) {
        while (o < s.candidates.size() && s.candidates[o] < cand[q]) ++o;
        if (o < s.candidates.size() && s.candidates[o] == cand[q])
          h.col(static_cast<Eigen::Index>(q)) = s.history.col(static_cast<Eigen::Index>(o));
      }
      s.candidates = std::move(cand);
      s.history = std::move(h);
      s.buf_force.resize(3, static_cast<Eigen::Index>(s.candidates.size()));
      s.buf_point.resize(3, static_cast<Eigen::Index>(s.candidates.size()));
      s.displacement_at_build = s.displacement;
    }
  }

  [[nodiscard]] bool skip_bonded(index_t i, index_t j) const {
    if constexpr (bonded) {
      if (bond_.p.keep_compression_contact) return false;
      for (index_t q = bs_.adj_offset[static_cast<std::size_t>(i)];
           q < bs_.adj_offset[static_cast<std::size_t>(i) + 1]; ++q) {
        const index_t k = bs_.adj[static_cast<std::size_t>(q)];
        if (other(k, i) == j && bs_.intact[static_cast<std::size_t>(k)]) return true;
      }
    }
    (void)i, (void)j;
    return false;
  }
  [[nodiscard]] bool bonded_intact(index_t i, index_t j) const {
    if constexpr (bonded) {
      for (index_t q = bs_.adj_offset[static_cast<std::size_t>(i)];
           q < bs_.adj_offset[static_cast<std::size_t>(i) + 1]; ++q) {
        const index_t k = bs_.adj[static_cast<std::size_t>(q)];
        if (other(k, i) == j && bs_.intact[static_cast<std::size_t>(k)]) return true;
      }
    }
    (void)i, (void)j;
    return false;
  }

  // ---------------------------------------------------------------- loads
  void compute_loads(S dt) {
    // Dashpots read the approach speed at the end of the step, predicted from the half-step
    // velocity with last step's acceleration (v + dt/2 f_old / m): this keeps velocity Verlet
    // and leapfrog second order for viscous contacts (the half-step velocity alone lags by
    // dt / 2 and costs 2-3 % of restitution at t_c / 50). Displacement increments still use the
    // half-step velocity, which is exact for them.
    if (predict_velocity()) {
      vpred_.resize(3, p_.x.cols());
      const index_t n = p_.size();
      parallel_for(n >= parallel_threshold, 0, n, [&](std::int64_t ii) ICEDEM_LAMBDA_INLINE {
        const auto i = static_cast<index_t>(ii);
        vpred_.col(i) = p_.v.col(i) + (S(0.5) * dt * p_.inv_mass[i]) * p_.f.col(i);
      });
    }
    p_.f.setZero();
    p_.torque.setZero();
    if constexpr (bonded) bond_stage(dt);
    if (opt_.check_finite) watchdog("bonds", true);
    if constexpr (contacts_on) {
      if (opt_.track_energy)
        contact_stage<true>(dt);
      else
        contact_stage<false>(dt);
    }
    if (opt_.track_energy)
      structure_stage<true>(dt);
    else
      structure_stage<false>(dt);
    if constexpr (!is_null_body_force<Body>) body_stage();
    if (opt_.check_finite) watchdog("contacts, structures and body forces", true);
  }

  void bond_stage(S dt) {
    const index_t ncol = static_cast<index_t>(bs_.chunk_color_offset.size()) - 1;
    index_t broken = 0;
    const S beta = static_cast<S>(bond_.p.moment_factor);
    const bool absn = bond_.p.tensile_uses_abs_normal;
    const bool scaled = bs_.scale_n.size() == bs_.size() && bs_.size() > 0;
    const index_t m = bs_.size(), cs = bs_.chunk_size;
    pending_.resize(static_cast<std::size_t>(m));
    for (index_t c = 0; c < ncol; ++c) {
      const index_t q0 = bs_.chunk_color_offset[static_cast<std::size_t>(c)],
                    q1 = bs_.chunk_color_offset[static_cast<std::size_t>(c) + 1];
      broken += parallel_sum(static_cast<std::int64_t>(q1 - q0) * cs >= parallel_threshold, q0, q1,
                             index_t{0}, [&](std::int64_t q) ICEDEM_LAMBDA_INLINE {
                               const index_t ch = bs_.chunk_order[static_cast<std::size_t>(q)];
                               const index_t k0 = ch * cs, k1 = std::min(m, k0 + cs);
                               return bond_chunk_update(k0, k1, dt, beta, absn, scaled);
                             });
    }
    pending_count_ = broken;
  }

  /// Bonds [k0, k1) in order, in batches: gather, the vectorised update, then the scatter and
  /// the breakage check bond by bond. Returns the number of bonds marked to break.
  index_t bond_chunk_update(index_t k0, index_t k1, S dt, S beta, bool absn, bool scaled) {
    // raw pointers in locals: a store through a byte pointer (the pending flags) may alias
    // anything, which would make the compiler reload every member's data pointer per bond
    const index_t* const A = bs_.a.data();
    const index_t* const Bp = bs_.b.data();
    const std::uint8_t* const intact = bs_.intact.data();
    std::uint8_t* const pend = pending_.data();
    const S* const X = p_.x.data();
    const S* const V = p_.v.data();
    const S* const W = p_.omega.data();
    const S* const R = p_.radius.data();
    S* const F = p_.f.data();
    S* const T = p_.torque.data();
    S* const FN = bs_.fn.data();
    S* const MT = bs_.mt.data();
    S* const FS = bs_.fs.data();
    S* const MB = bs_.mb.data();
    S* const NP = bs_.n_prev.data();
    const S* const L0 = bs_.L0.data();
    const S* const RB = bs_.rbar.data();
    const S* const KN = bs_.knbar.data();
    const S* const KS = bs_.ksbar.data();
    std::fill(pend + k0, pend + k1, std::uint8_t{0});
    BondBatch<S, bond_batch> B;
    index_t idx[bond_batch];
    index_t broken = 0;
    for (index_t k = k0; k < k1;) {
      int nb = 0;
      for (; k < k1 && nb < bond_batch; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        if (!intact[ku]) continue;
        const auto a = 3 * static_cast<std::size_t>(A[ku]),
                   b = 3 * static_cast<std::size_t>(Bp[ku]);
        const auto k3 = 3 * ku;
        B.dx[nb] = X[b] - X[a], B.dy[nb] = X[b + 1] - X[a + 1], B.dz[nb] = X[b + 2] - X[a + 2];
        B.vax[nb] = V[a], B.vay[nb] = V[a + 1], B.vaz[nb] = V[a + 2];
        B.vbx[nb] = V[b], B.vby[nb] = V[b + 1], B.vbz[nb] = V[b + 2];
        B.wax[nb] = W[a], B.way[nb] = W[a + 1], B.waz[nb] = W[a + 2];
        B.wbx[nb] = W[b], B.wby[nb] = W[b + 1], B.wbz[nb] = W[b + 2];
        B.ra[nb] = R[a / 3], B.rb[nb] = R[b / 3];
        B.L0[nb] = L0[ku], B.rbar[nb] = RB[ku], B.knbar[nb] = KN[ku], B.ksbar[nb] = KS[ku];
        B.fsx[nb] = FS[k3], B.fsy[nb] = FS[k3 + 1], B.fsz[nb] = FS[k3 + 2];
        B.mbx[nb] = MB[k3], B.mby[nb] = MB[k3 + 1], B.mbz[nb] = MB[k3 + 2];
        B.mt[nb] = MT[ku];
        B.nx[nb] = NP[k3], B.ny[nb] = NP[k3 + 1], B.nz[nb] = NP[k3 + 2];
        idx[nb++] = k;
      }
      parallel_bond_update_batch(B, nb, dt, beta, absn);
      for (int j = 0; j < nb; ++j) {
        const auto ku = static_cast<std::size_t>(idx[j]);
        const auto a = 3 * static_cast<std::size_t>(A[ku]),
                   b = 3 * static_cast<std::size_t>(Bp[ku]);
        const auto k3 = 3 * ku;
        FN[ku] = B.fn[j];
        MT[ku] = B.mt[j];
        FS[k3] = B.fsx[j], FS[k3 + 1] = B.fsy[j], FS[k3 + 2] = B.fsz[j];
        MB[k3] = B.mbx[j], MB[k3 + 1] = B.mby[j], MB[k3 + 2] = B.mbz[j];
        NP[k3] = B.nx[j], NP[k3 + 1] = B.ny[j], NP[k3 + 2] = B.nz[j];
        F[a] -= B.Fx[j], F[a + 1] -= B.Fy[j], F[a + 2] -= B.Fz[j];
        F[b] += B.Fx[j], F[b + 1] += B.Fy[j], F[b + 2] += B.Fz[j];
        T[a] += B.tax[j], T[a + 1] += B.tay[j], T[a + 2] += B.taz[j];
        T[b] += B.tbx[j], T[b + 1] += B.tby[j], T[b + 2] += B.tbz[j];
        if constexpr (Bond::breakage_type::can_break) {
          BondStress<S> st;
          st.sigma_normal = B.sig_n[j];
          st.sigma_bending = B.sig_b[j];
          st.tau_shear = B.tau_s[j];
          st.tau_twist = B.tau_t[j];
          st.compression = B.comp[j];
          const auto chk =
              scaled ? bond_.breakage.check(st, bs_.scale_n[static_cast<Eigen::Index>(ku)],
                                            bs_.scale_s[static_cast<Eigen::Index>(ku)])
                     : bond_.breakage.check(st);
          if (chk.broken()) {
            pend[ku] = static_cast<std::uint8_t>(chk.mode);
            ++broken;
          }
        }
      }
    }
    return broken;
  }

  void commit_breaks() {
    if constexpr (bonded) {
      if (pending_count_ == 0) return;
      const S beta = static_cast<S>(bond_.p.moment_factor);
      const bool absn = bond_.p.tensile_uses_abs_normal;
      const bool scaled = bs_.scale_n.size() == bs_.size();
      for (index_t k = 0; k < bs_.size(); ++k) {
        if (!pending_[static_cast<std::size_t>(k)]) continue;
        const index_t a = bs_.a[static_cast<std::size_t>(k)],
                      b = bs_.b[static_cast<std::size_t>(k)];
        const BondSection<S> sec = BondSection<S>::of(bs_.rbar[k]);
        const auto st = bond_stress(sec, bs_.loads(k), beta, absn);
        const auto chk = scaled ? bond_.breakage.check(st, bs_.scale_n[k], bs_.scale_s[k])
                                : bond_.breakage.check(st);
        const double e = static_cast<double>(bond_energy_of(k));
        const S L = (p_.x.col(b) - p_.x.col(a)).norm();
        const Vec3<S> n = (p_.x.col(b) - p_.x.col(a)) / L;
        const Vec3<S> xc =
            p_.x.col(a) + (p_.radius[a] + S(0.5) * (L - p_.radius[a] - p_.radius[b])) * n;
        cracks_.add({time_ + 0.0, step_ + 1, p_.id[static_cast<std::size_t>(a)],
                     p_.id[static_cast<std::size_t>(b)], xc.template cast<double>(), chk.mode,
                     chk.term, static_cast<double>(chk.ratio), e});
        ledger_.released_by_breaks += e;
        bs_.intact[static_cast<std::size_t>(k)] = 0;
        // the pair becomes an ordinary contact candidate at once, without a rebuild: its entry
        // is already in the neighbour list (it was bonded, hence near); if it is not, it is out
        // of reach and the next regular rebuild finds it
        if constexpr (contacts_on) {
          if (static_cast<std::size_t>(a) + 1 < nl_.offset.size()) {
            const auto r0 = nl_.nbr.begin() + nl_.offset[static_cast<std::size_t>(a)];
            const auto r1 = nl_.nbr.begin() + nl_.offset[static_cast<std::size_t>(a) + 1];
            const auto it = std::lower_bound(r0, r1, b);
            if (it != r1 && *it == b)
              broken_pairs_.push_back({a, b, static_cast<index_t>(it - nl_.nbr.begin())});
          }
        }
        bs_.fn[k] = 0;
        bs_.mt[k] = 0;
        bs_.fs.col(k).setZero();
        bs_.mb.col(k).setZero();
        pending_[static_cast<std::size_t>(k)] = 0;
      }
      pending_count_ = 0;
      // breaks only remove stiffness, so the time-step limit can only rise: no new check
    }
  }

  struct ContactSums {
    double el = 0, dv = 0, df = 0;
    index_t active = 0;
  };
  /// One particle-particle contact (neighbour entry e between i < j); scatters its loads.
  template <bool Energy>
  ICEDEM_INLINE void contact_entry(index_t i, index_t j, Eigen::Index e, S dt, bool pred,
                                   bool compress_only, ContactSums& sum) {
    const Vec3<S> d = p_.x.col(j) - p_.x.col(i);
    const S rsum = p_.radius[i] + p_.radius[j];
    const S d2 = dot3(d, d);
    if (d2 >= rsum * rsum) {
      if constexpr (Energy) sum.df += static_cast<double>(contact_.separation_energy(hist_.col(e)));
      hist_.col(e).setZero();
      return;
    }
    const S L = std::sqrt(d2);
    const Vec3<S> n = d / L;
    const S delta = rsum - L;
    const Vec3<S> xc = p_.x.col(i) + (p_.radius[i] - S(0.5) * delta) * n;
    const Vec3<S> ri = xc - p_.x.col(i), rj = xc - p_.x.col(j);
    const Vec3<S> vrel =
        (p_.v.col(j) + cross3(p_.omega.col(j), rj)) - (p_.v.col(i) + cross3(p_.omega.col(i), ri));
    const S vn = dot3(vrel, n);
    const Vec3<S> vt = vrel - vn * n;
    const S vn_end = pred ? dot3(Vec3<S>(vpred_.col(j) - vpred_.col(i)), n) : vn;
    const S im = p_.inv_mass[i] + p_.inv_mass[j];
    const S meff = im > S(0) ? S(1) / im : p_.mass[i] * p_.mass[j] / (p_.mass[i] + p_.mass[j]);
    const S reff = p_.radius[i] * p_.radius[j] / rsum;
    Vec3<S> h = hist_.col(e);
    ContactForce<S> cf = contact_(delta, -vn_end, n, vt, meff, reff, dt, h);
    if (compress_only && bonded_intact(i, j)) {  // beside a bond: normal compression only
      cf.ft.setZero();
      h.setZero();
    }
    hist_.col(e) = h;
    const Vec3<S> fj = cf.fn * n + cf.ft;
    p_.f.col(i) -= fj;
    p_.f.col(j) += fj;
    p_.torque.col(i) -= cross3(ri, fj);
    p_.torque.col(j) += cross3(rj, fj);
    ++sum.active;
    if constexpr (Energy) {
      sum.el += static_cast<double>(cf.elastic);
      sum.dv += static_cast<double>(cf.dissipated_viscous);
      sum.df += static_cast<double>(cf.dissipated_friction);
    }
  }

  template <bool Energy>
  void contact_stage(S dt) {
    const index_t ncol = static_cast<index_t>(ccolor_offset_.size()) - 1;
    StageSums tot;
    const bool compress_only = bonded && keep_compression();
    const bool pred = predict_velocity();
    for (index_t c = 0; c < ncol; ++c) {
      const index_t b0 = ccolor_offset_[static_cast<std::size_t>(c)],
                    b1 = ccolor_offset_[static_cast<std::size_t>(c) + 1];
      parallel_accumulate(
          b1 - b0 >= parallel_threshold, b0, b1, tot,
          [&](std::int64_t q, StageSums& acc) ICEDEM_LAMBDA_INLINE {
            const auto a = static_cast<std::size_t>(corder_[static_cast<std::size_t>(q)]);
            ContactSums sum;
            contact_entry<Energy>(act_u_[a], act_v_[a], static_cast<Eigen::Index>(act_e_[a]), dt,
                                  pred, compress_only, sum);
            acc.el += sum.el, acc.dv += sum.dv, acc.df += sum.df, acc.count += sum.active;
          });
    }
    double el = tot.el, dv = tot.dv, df = tot.df;
    auto active = static_cast<index_t>(tot.count);
    // pairs whose bond broke since the last rebuild, serially in break order (deterministic);
    // the next rebuild puts them into the coloured lists with their history
    ContactSums extra;
    for (const auto& [i, j, e] : broken_pairs_)
      contact_entry<Energy>(i, j, static_cast<Eigen::Index>(e), dt, pred, compress_only, extra);
    el += extra.el, dv += extra.dv, df += extra.df, active += extra.active;
    ncontacts_ = active;
    if constexpr (Energy) {
      contact_elastic_ = el;
      ledger_.dissipated_viscous += dv;
      ledger_.dissipated_friction += df;
    }
  }
  /// Whether any dashpot needs the predicted end-of-step velocity.
  [[nodiscard]] bool predict_velocity() const {
    bool any = false;
    if constexpr (contacts_on) any = contact_.damping_ratio() > S(0);
    for (const auto& s : st_) any = any || s.law.damping_ratio() > S(0);
    return any;
  }
  [[nodiscard]] bool keep_compression() const {
    if constexpr (bonded) return bond_.p.keep_compression_contact;
    return false;
  }

  template <bool Energy>
  void structure_stage(S dt) {
    double el = 0, dv = 0, df = 0;
    const bool pred = predict_velocity();
    for (auto& s : st_) {
      const auto nc = static_cast<index_t>(s.candidates.size());
      StageSums sums;
      std::visit(
          [&](const auto& g) {
            parallel_accumulate(
                nc >= parallel_threshold, 0, nc, sums,
                [&](std::int64_t qq, StageSums& acc) ICEDEM_LAMBDA_INLINE {
                  const auto q = static_cast<Eigen::Index>(qq);
                  const index_t i = s.candidates[static_cast<std::size_t>(q)];
                  auto sp = g.closest(Vec3<S>(p_.x.col(i) - s.displacement));
                  const S delta = p_.radius[i] - sp.distance;
                  if (delta <= S(0)) {
                    if constexpr (Energy)
                      acc.df += static_cast<double>(s.law.separation_energy(s.history.col(q)));
                    s.history.col(q).setZero();
                    s.buf_force.col(q).setZero();
                    return;
                  }
                  const Vec3<S> n = -sp.normal;  // from the sphere (i) to the body (j)
                  const Vec3<S> xc = p_.x.col(i) + (p_.radius[i] - S(0.5) * delta) * n;
                  const Vec3<S> vrel =
                      s.velocity - (p_.v.col(i) + p_.omega.col(i).cross(Vec3<S>(xc - p_.x.col(i))));
                  const S vn = vrel.dot(n);
                  const Vec3<S> vt = vrel - vn * n;
                  const S vn_end = pred ? Vec3<S>(s.velocity - vpred_.col(i)).dot(n) : vn;
                  Vec3<S> h = s.history.col(q);
                  const ContactForce<S> cf =
                      s.law(delta, -vn_end, n, vt, p_.mass[i], p_.radius[i], dt, h);
                  s.history.col(q) = h;
                  const Vec3<S> fbody = cf.fn * n + cf.ft;
                  p_.f.col(i) -= fbody;
                  p_.torque.col(i) += Vec3<S>(xc - p_.x.col(i)).cross(Vec3<S>(-fbody));
                  s.buf_force.col(q) = fbody;
                  s.buf_point.col(q) = xc;
                  ++acc.count;
                  if constexpr (Energy) {
                    acc.el += static_cast<double>(cf.elastic);
                    acc.dv += static_cast<double>(cf.dissipated_viscous);
                    acc.df += static_cast<double>(cf.dissipated_friction);
                  }
                });
          },
          s.shape);
      // serial sum in candidate order: deterministic
      Vec3<S> F = Vec3<S>::Zero(), M = Vec3<S>::Zero();
      const Vec3<S> ref = s.reference + s.displacement;
      for (index_t q = 0; q < nc; ++q) {
        if (s.buf_force.col(q).isZero(0)) continue;
        F += s.buf_force.col(q);
        M += Vec3<S>(s.buf_point.col(q) - ref).cross(Vec3<S>(s.buf_force.col(q)));
      }
      s.force = F;
      s.moment = M;
      s.contacts = static_cast<index_t>(sums.count);
      el += sums.el, dv += sums.dv, df += sums.df;
    }
    if constexpr (Energy) {
      struct_elastic_ = el;
      ledger_.dissipated_viscous += dv;
      ledger_.dissipated_friction += df;
    }
  }

  void body_stage() {
    const index_t n = p_.size();
    parallel_for(n >= parallel_threshold, 0, n, [&](std::int64_t ii) ICEDEM_LAMBDA_INLINE {
      const auto i = static_cast<index_t>(ii);
      Vec3<S> f = Vec3<S>::Zero(), t = Vec3<S>::Zero();
      body_.apply(body_state(i), f, t);
      p_.f.col(i) += f;
      p_.torque.col(i) += t;
    });
  }

  void move_structures(S dt) {
    for (auto& s : st_) s.displacement += s.velocity * dt;
  }

  /// Work of driven particles and moving structures over half of the step (called with the
  /// loads at the start and at the end of the step: the trapezoidal rule). Also the work of
  /// non-conservative body forces.
  void accumulate_boundary_work(S dt, double w) {
    const double h = static_cast<double>(dt) * w;
    double wd = 0, wb = 0;
    for (index_t i = 0; i < p_.size(); ++i) {
      if (p_.motion[static_cast<std::size_t>(i)] == Motion::driven) {
        // the agent holds the particle on its path against every load on it (the potential of
        // conservative body forces is in the ledger's potential term)
        wd -= static_cast<double>(p_.f.col(i).dot(p_.v.col(i)) +
                                  p_.torque.col(i).dot(p_.omega.col(i))) *
              h;
      }
      if constexpr (!Body::conservative) {
        if (p_.motion[static_cast<std::size_t>(i)] != Motion::fixed) {
          // non-conservative body forces: their power (drag), on driven particles too: the
          // agent's work above includes holding them against their drag, which the water
          // dissipates (leaving them out overstated the work in by the drag on the driven
          // edge: 4 % of the turnover of a drifting sheet)
          Vec3<S> f = Vec3<S>::Zero(), t = Vec3<S>::Zero();
          if constexpr (requires { body_.apply_nonconservative(body_state(i), f, t); })
            body_.apply_nonconservative(body_state(i), f, t);
          else
            body_.apply(body_state(i), f, t);
          wb += static_cast<double>(f.dot(p_.v.col(i)) + t.dot(p_.omega.col(i))) * h;
        }
      }
    }
    double ws = 0;
    for (const auto& s : st_) ws -= static_cast<double>(s.force.dot(s.velocity)) * h;
    ledger_.work_driven += wd;
    ledger_.work_structures += ws;
    ledger_.work_body += wb;
  }

  void watchdog(const char* stage, bool loads = false) {
    const Mat3X<S>& a = loads ? p_.f : p_.x;
    const Mat3X<S>& b = loads ? p_.torque : p_.v;
    if (a.allFinite() && b.allFinite() && (loads || p_.omega.allFinite())) return;
    auto bad = [&](index_t i) {
      return !a.col(i).allFinite() || !b.col(i).allFinite() ||
             (!loads && !p_.omega.col(i).allFinite());
    };
    auto bad_state = [&](index_t i) {
      return !p_.x.col(i).allFinite() || !p_.v.col(i).allFinite() || !p_.omega.col(i).allFinite();
    };
    // a non-finite load spreads to the partners of its source within the stage: name the
    // particle whose own state is non-finite when there is one
    index_t first = -1;
    for (index_t i = 0; i < p_.size() && first < 0; ++i)
      if (bad(i) && (!loads || bad_state(i))) first = i;
    for (index_t i = first < 0 ? 0 : first; i < p_.size(); ++i) {
      if (!bad(i)) continue;
      std::ostringstream os;
      os << "non-finite " << (loads ? "load" : "state") << " at step " << step_ + (loads ? 1 : 0)
         << " (t = " << time_ << " s) in stage '" << stage << "': particle id "
         << p_.id[static_cast<std::size_t>(i)] << " (index " << i << ")";
      if constexpr (bonded) {
        for (index_t q = bs_.adj_offset[static_cast<std::size_t>(i)];
             q < bs_.adj_offset[static_cast<std::size_t>(i) + 1]; ++q) {
          const index_t k = bs_.adj[static_cast<std::size_t>(q)];
          if (!std::isfinite(bs_.fn[k]) || !bs_.fs.col(k).allFinite() ||
              !bs_.mb.col(k).allFinite()) {
            os << ", bond " << k;
            break;
          }
        }
      }
      if (last_checkpoint_step_ >= 0)
        os << "; last good checkpoint: " << opt_.checkpoint_path << " (step "
           << last_checkpoint_step_ << ")";
      throw SimulationError(os.str());
    }
  }

  // ---------------------------------------------------------------- data
  ParticleStore<S> p_;
  [[no_unique_address]] Contact contact_;
  [[no_unique_address]] Bond bond_;
  [[no_unique_address]] Broadphase bp_;
  [[no_unique_address]] Body body_;
  [[no_unique_address]] Damping damping_;
  [[no_unique_address]] Integrator integrator_;
  SimulationOptions opt_;
  [[no_unique_address]] std::conditional_t<bonded, BondStore<S>, NoBondStore> bs_;
  CrackLog cracks_;
  std::vector<structure_type> st_;
  EnergyLedger ledger_;
  NeighborList nl_, old_nl_;
  Mat3X<S> hist_, old_hist_, x_build_, vpred_;
  std::vector<index_t> row_, act_u_, act_v_, act_e_, ccolor_offset_{0}, corder_;
  std::vector<std::uint64_t> mask_;
  std::vector<std::uint8_t> colors_, pending_;
  struct BrokenPair {
    index_t i, j, entry;
  };
  std::vector<BrokenPair> broken_pairs_;
  index_t pending_count_ = 0, ncontacts_ = 0;
  S skin_ = 0;
  double time_ = 0, guard_dt_ = -1, contact_elastic_ = 0, struct_elastic_ = 0;
  std::int64_t step_ = 0, rebuilds_ = 0, last_checkpoint_step_ = -1;
  bool dirty_ = true, need_rebuild_ = true, initialized_ = false, bulk_ = false;
};

}  // namespace icedem
