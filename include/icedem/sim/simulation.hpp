#pragma once
// Simulation: policies composed into one explicit DEM step (DESIGN.md 2-3, docs/architecture.md).
//
// One step, in order (step() below reads as this list):
//   1. integrate, first part   the integrator's kick and drift (velocity Verlet: half kick,
//                              positions to t + dt); structures move
//   2. topology / broadphase   the neighbour lists, rebuilt when a particle or structure has
//                              moved half the Verlet skin            (detail/contact_stage.hpp)
//   3. loads                   bond stage                            (detail/bond_stage.hpp)
//                              contact stage (unbonded pairs)        (detail/contact_stage.hpp)
//                              structure stage                       (detail/structure_stage.hpp)
//                              body forces                           (detail/body_stage.hpp)
//   4. breakage                the breaks the bond stage found, committed in bond order; their
//                              loads are withdrawn, so a bond breaks in the step it fails
//   5. integrate, second part  the integrator's last kick
//   6. watchdog, checkpoint    non-finite check (detail/watchdog.hpp); the periodic checkpoint
//                              (sim/checkpoint.hpp)
// The time-step guard (sim/timestep_guard.hpp) checks dt before the first step and whenever the
// configuration changed; the energy ledger books the work of the boundaries around the loads.
//
// Determinism: every stage either owns what it writes (per-particle loops) or scatters pair
// loads colour by colour (no two pairs of a colour share a particle). Each particle therefore
// receives its contributions in an order fixed by the colourings, not by the threads: results
// are bitwise identical for any thread count and from run to run.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "../bond/concept.hpp"
#include "../bond/crack_log.hpp"
#include "../bond/parallel_bond.hpp"
#include "../broadphase/cell_list.hpp"
#include "../broadphase/neighbor_list.hpp"
#include "../contact/contact_law.hpp"
#include "../contact/linear.hpp"
#include "../core/dispatch.hpp"
#include "../core/error.hpp"
#include "../core/fields.hpp"
#include "../core/parallel.hpp"
#include "../core/types.hpp"
#include "../forces/body_forces.hpp"
#include "../forces/damping.hpp"
#include "../geometry/mount.hpp"
#include "../geometry/shape.hpp"
#include "../geometry/structure.hpp"
#include "../integrate/integrators.hpp"
#include "../io/checkpoint.hpp"
#include "../particles/packing.hpp"
#include "../particles/particle_store.hpp"
#include "checkpoint.hpp"
#include "detail/body_stage.hpp"
#include "detail/bond_stage.hpp"
#include "detail/contact_stage.hpp"
#include "detail/structure_stage.hpp"
#include "detail/watchdog.hpp"
#include "energy.hpp"
#include "options.hpp"
#include "timestep.hpp"
#include "timestep_guard.hpp"

namespace icedem {

template <class S = double, class Contact = LinearContact<S>, class Bond = NoBonds,
          class Broadphase = CellList, class Body = NoBodyForce<S>, class Damping = NoDamping,
          class Integrator = VelocityVerlet>
requires ContactLaw<Contact, S> && BondPolicy<Bond> && BroadphaseFor<Broadphase, S> &&
    BodyForcePolicy<Body, S> && DampingPolicy<Damping, S> && IntegratorFor<Integrator, S>
class Simulation {
  static_assert(check_bond_model<Bond, S>());

 public:
  using scalar = S;
  using contact_type = Contact;
  using bond_type = Bond;
  using structure_type = Structure<S>;
  static constexpr bool bonded = Bond::has_bonds;
  static constexpr bool contacts_on = !is_null_contact<Contact> && Broadphase::finds_pairs;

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
        opt_(std::move(options)) {
    opt_.validate();
    cpu::check_environment();
  }

  // ---------------------------------------------------------------- access
  [[nodiscard]] ParticleStore<S>& particles() noexcept { return p_; }
  [[nodiscard]] const ParticleStore<S>& particles() const noexcept { return p_; }
  [[nodiscard]] const auto& bonds() const noexcept { return bonds_.store; }
  [[nodiscard]] auto& bonds() noexcept { return bonds_.store; }
  /// Per-particle bond adjacency and the chunk colouring (rebuilt from the bond list).
  [[nodiscard]] const detail::BondTopology& bond_topology() const noexcept requires bonded {
    return bonds_.topo;
  }
  [[nodiscard]] const CrackLog& cracks() const noexcept { return cracks_; }
  /// Takes over a longer run's clock, crack log and the energy ledger's running sums (a
  /// distributed run's rank re-assembled, or its whole state gathered: mpi/bonded_run.hpp).
  void continue_from(double time, std::int64_t steps, CrackLog log, EnergyLedger sums = {}) {
    time_ = time, step_ = steps, cracks_ = std::move(log);
    ledger_ = running(sums);
  }
  [[nodiscard]] const Contact& contact_law() const noexcept { return contact_; }
  [[nodiscard]] const Bond& bond_model() const noexcept { return bond_; }
  [[nodiscard]] const Body& body_forces() const noexcept { return body_; }
  [[nodiscard]] Body& body_forces() noexcept { return body_; }
  [[nodiscard]] const Damping& damping() const noexcept { return damping_; }
  [[nodiscard]] SimulationOptions& options() noexcept { return opt_; }
  [[nodiscard]] const SimulationOptions& options() const noexcept { return opt_; }
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] std::int64_t steps() const noexcept { return step_; }
  [[nodiscard]] std::int64_t rebuilds() const noexcept { return rebuilds_; }
  /// The neighbour list of the last rebuild: the pairs in reach (centre distance below r_i + r_j
  /// + skin) that no intact bond joins (all of them when contacts act beside bonds).
  [[nodiscard]] const NeighborList& neighbors() const noexcept { return contacts_.nl; }
  [[nodiscard]] index_t active_contacts() const noexcept { return contacts_.active; }
  [[nodiscard]] std::vector<structure_type>& structures() noexcept { return structures_.list; }
  [[nodiscard]] const std::vector<structure_type>& structures() const noexcept {
    return structures_.list;
  }
  [[nodiscard]] structure_type& structure(std::size_t k) { return structures_.list.at(k); }
  [[nodiscard]] const structure_type& structure(std::size_t k) const {
    return structures_.list.at(k);
  }

  /// Marks the configuration changed (particles added or moved by hand): the broadphase, the
  /// bond adjacency and the time-step guard are redone before the next step.
  void invalidate() { dirty_ = true, guard_dt_ = -1, initialized_ = false; }

  // ---------------------------------------------------------------- open boundaries
  /// Adds the particles of `more` between steps (an inflow boundary), with the bonds `pairs`
  /// (indices into the store after the append: the new particles are numbered from size() on;
  /// each bond at its current distance, checked as add_bonds checks). The new particles keep
  /// their positions, velocities, spins, masses and motion flags and get fresh ids. The energy
  /// they bring (kinetic, potential, the elastic energy of any contact they start in) goes to
  /// the ledger's carried_in, so the books still balance. On a refusal (InputError naming the
  /// value) nothing is added. Returns the index of the first new particle.
  index_t add_particles(const ParticleStore<S>& more,
                        const std::vector<std::pair<index_t, index_t>>& pairs = {});
  /// Removes every particle i for which drop(i) is true, between steps (an outflow boundary:
  /// broken ice far downstream). The others keep their order and state, their bonds and their
  /// contact histories; bonds with a removed end go with it. The energy the removed particles
  /// carry out (kinetic, potential, the elastic energy of their bonds and contacts) is taken
  /// off the ledger's carried_in. A particle touching a structure is not removed: InputError
  /// naming it. Returns how many were removed.
  template <class Drop>
  index_t remove_particles(Drop&& drop);

  // ---------------------------------------------------------------- bonds
  /// Bonds particles i and j at their current distance (reference length L0).
  /// Refuses self bonds, duplicates, indices out of range and pairs that do not touch within the
  /// bond gap tolerance.
  index_t add_bond(index_t i, index_t j) requires bonded;
  /// Bonds many pairs at once (faster than add_bond for large sets: one sort, one check).
  void add_bonds(const std::vector<std::pair<index_t, index_t>>& pairs) requires bonded;
  /// Bonds every touching pair (centre distance <= (r_i + r_j)(1 + gap tolerance)).
  index_t bond_touching() requires bonded {
    auto pairs = pack::bonded_pairs(p_.x, p_.radius, bond_.creation().gap_tolerance);
    add_bonds(pairs);
    return static_cast<index_t>(pairs.size());
  }
  /// Intact bonds per particle (for output).
  [[nodiscard]] std::vector<int> intact_bond_counts() const {
    return bonds_.intact_counts(p_.size());
  }

  // ---------------------------------------------------------------- structures
  /// Adds a rigid structure of any shape (geom::ShapeFor) with its own contact law (any
  /// ContactLaw, independent of the sphere-sphere law); returns its index.
  template <class Geometry, class Law>
  std::size_t add_structure(const Geometry& g, const Law& law, std::string name = {},
                            const Vec3<S>& velocity = Vec3<S>::Zero()) {
    static_assert(geom::ShapeFor<Geometry, S>,
                  "add_structure: the shape needs `geom::SurfacePoint<S> closest(const Vec3<S>&) "
                  "const` and `void validate() const` (geometry/shape.hpp)");
    static_assert(
        ContactLaw<Law, S>,
        "add_structure: the contact law must satisfy ContactLaw (contact/contact_law.hpp)");
    g.validate();
    for (int k = 0; k < 3; ++k)
      require_finite("structure velocity", static_cast<double>(velocity[k]));
    const std::size_t k = structures_.add(g, law, std::move(name), velocity);
    invalidate();
    return k;
  }

  /// Puts structures on a compliant mount (geometry/mount.hpp): a linear oscillator per
  /// horizontal direction that carries them as one (one structure: a compliant leg; several: a
  /// deck that couples the legs of a jacket). u0 and v0 start it displaced and moving relative
  /// to the structures' prescribed path. The ice load drives it, and its velocity enters the
  /// contacts. Needs an integrator with synchronous velocities (velocity Verlet). Returns the
  /// mount's index; InputError naming the value for a bad mount.
  std::size_t add_mount(const MountParams<S>& params, std::vector<std::size_t> structures,
                        const Vec3<S>& u0 = Vec3<S>::Zero(), const Vec3<S>& v0 = Vec3<S>::Zero()) {
    if constexpr (!Integrator::synchronous_velocity)
      throw InputError(std::string("add_mount: the ") + integrator_name() +
                       " integrator's velocities lag the positions by half a step; compliant "
                       "mounts need one with synchronous velocities (VelocityVerlet)");
    const std::size_t k = structures_.add_mount(params, std::move(structures), u0, v0);
    guard_dt_ = -1;  // the mount's period bounds the step
    dirty_ = true;
    return k;
  }
  [[nodiscard]] const std::vector<Mount<S>>& mounts() const noexcept { return structures_.mounts; }
  /// The mounts, to carry their state into another Simulation of the same scene (a distributed
  /// run's re-assembly: u, v, a and force).
  [[nodiscard]] std::vector<Mount<S>>& mounts() noexcept { return structures_.mounts; }
  [[nodiscard]] const Mount<S>& mount(std::size_t k) const { return structures_.mounts.at(k); }

  // ---------------------------------------------------------------- time-step guard
  /// The critical time step of the current configuration and the mode that limits it.
  [[nodiscard]] TimestepLimit timestep_limit();
  /// Throws SimulationError when dt exceeds safety * dt_crit (unless the check is off).
  void check_timestep(S dt);

  // ---------------------------------------------------------------- stepping
  /// Advances one step of size dt [s]: the stages of the header comment, in order.
  void step(S dt);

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

  /// Loads of the current configuration without advancing (dt = 0: no incremental change).
  /// True once initialize() ran (or a checkpoint restored an initialized state).
  [[nodiscard]] bool initialized() const { return initialized_; }
  void initialize();
  /// initialize() for a state whose f and torque are already the loads of its last step (a
  /// distributed run's rank re-assembled after a migration, mpi/bonded_run.hpp): the topology
  /// and the broadphase are prepared, the loads are not recomputed, so the next step continues
  /// as if it had never stopped.
  void initialize_with_loads();
  /// Called in every step after the first half of the integration (the drift) and before the
  /// loads, with the particle store: where a distributed run brings its ghosts up to date
  /// (mpi/bonded_run.hpp). Empty: nothing is called. Velocity Verlet only (a staggered scheme
  /// would need it at its starting half kick too): refused for the others.
  void set_before_loads(std::function<void(ParticleStore<S>&)> f);
  /// Called in every step once the structures' loads are known and before the compliant mounts
  /// take them (and in initialize(), before the mounts' first accelerations): where a
  /// distributed run sums its structures' loads over the ranks (mpi/bonded_run.hpp). Empty:
  /// nothing is called.
  void set_before_settle(std::function<void()> f) { before_settle_ = std::move(f); }
  /// Called in every step with whether this simulation's particles ask for a neighbour-list
  /// rebuild; it rebuilds if f says so (a distributed run: any rank asks, all rebuild, so that
  /// the rebuilds fall on the same steps on every rank count). Empty: its own decision.
  void set_rebuild_vote(std::function<bool(bool)> f) { rebuild_vote_ = std::move(f); }
  /// The tangential history of every sphere-sphere contact that has one (not zero), by pair
  /// (i < j); set_contact_histories puts such a list into the current neighbour list (after a
  /// re-assembly: mpi/bonded_run.hpp), refusing a pair the list lacks.
  using PairHistory = typename detail::ContactStage<S>::PairHistory;
  [[nodiscard]] std::vector<PairHistory> contact_histories() const { return contacts_.histories(); }
  void set_contact_histories(const std::vector<PairHistory>& h);

  // ---------------------------------------------------------------- results
  /// Energy ledger with the state functions evaluated now.
  [[nodiscard]] EnergyLedger energy() const;

  /// FNV-1a-walk hash of the dynamic state: the state fields of the particle store (positions,
  /// velocities, spins) and of the bond store (loads and intact flags), in field-list order.
  /// The seed is 1469598103934665603, not the FNV offset basis (a slip of the first version,
  /// kept so that every state hash quoted in the docs stays comparable).
  [[nodiscard]] std::uint64_t state_hash() const {
    std::uint64_t h = field::hash(p_, 1469598103934665603ull);
    if constexpr (bonded) h = field::hash(bonds_.store, h);
    // compliant mounts' motion (absent for rigid structures: their hashes are unchanged)
    for (const auto& m : structures_.mounts)
      for (const Vec3<S>* v : {&m.u, &m.v, &m.a}) h = io::ckpt::fnv1a(v->data(), 3 * sizeof(S), h);
    return h;
  }

  // ---------------------------------------------------------------- checkpoint and restart
  /// The complete state between two steps as checkpoint bytes (format: docs/checkpoint.md):
  /// time and step count, every particle and bond field, the neighbour list with the tangential
  /// history of every contact and the positions it was built at, the structures' motion,
  /// candidates and histories, the crack log and the energy ledger's running sums. The
  /// configuration (policies, their parameters, the structures' shapes and laws, the options)
  /// is code, not data: the restart builds the same Simulation and then loads the state into
  /// it; options().configuration, when set, is stored and must match on restart.
  [[nodiscard]] std::string checkpoint_bytes() const;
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
  void restore_checkpoint(std::string bytes, const std::string& source = "<memory>");
  /// What the last restored checkpoint carried of the program's own state
  /// (SimulationOptions::checkpoint_payload); empty before any restore.
  [[nodiscard]] const std::string& restored_payload() const noexcept { return restored_payload_; }

 private:
  friend struct detail::CheckpointIO;
  static constexpr const char* integrator_name() { return Integrator::name; }

  /// bond_sum_order = by_bond needs a bond model with update_loads(): refused before a step.
  void check_sum_order() const {
    if constexpr (bonded) {
      if constexpr (!detail::BondStage<S, Bond>::can_sum_by_bond)
        if (opt_.bond_sum_order == BondSumOrder::by_bond)
          throw InputError(
              "bond_sum_order = by_bond: the bond model has no update_loads() to write its "
              "loads per bond (bond/concept.hpp); use BondSumOrder::colours");
    }
  }

  // ---------------------------------------------------------------- the stages
  /// Bond adjacency, colouring and strength scatter; the skin.
  void prepare_topology() {
    if (!dirty_) return;
    dirty_ = false;
    if constexpr (bonded) bonds_.prepare_topology(bond_, p_.size());
    skin_ = skin_for(p_.radius);
    body_topology();
  }
  /// Body forces that read the bond list (a cell's exposed faces) hear of every change to it.
  /// They see the positions of the last neighbour-list rebuild (the current ones before the
  /// first): those a checkpoint holds, so that a restarted run finds the same faces.
  void body_topology() {
    if constexpr (requires(Body & b) { b.topology(p_.x, BondListView{}); }) {
      BondListView v;
      if constexpr (bonded)
        v = {bonds_.store.a.data(), bonds_.store.b.data(), bonds_.store.intact.data(),
             bonds_.store.a.size()};
      if (x_build_.cols() == p_.x.cols())
        body_.topology(x_build_, v);
      else
        body_.topology(p_.x, v);
    }
  }
  [[nodiscard]] S skin_for(const ArrayX<S>& radius) const {
    return opt_.skin >= 0 ? static_cast<S>(opt_.skin)
                          : (radius.size() > 0 ? S(0.2) * radius.maxCoeff() : S(0));
  }

  /// Topology / broadphase: rebuild the neighbour lists and structure candidates when a
  /// particle plus a structure have moved more than half the Verlet skin since the last build.
  void update_broadphase(bool force = false);
  [[nodiscard]] bool by_pair() const { return opt_.contact_sum_order == ContactSumOrder::by_pair; }
  /// Whether the neighbour list holds every intact bonded pair in reach of its build positions
  /// (what the by-pair order needs of a list restored from a checkpoint).
  [[nodiscard]] bool list_keeps_bonded() const;
  void rebuild() {
    ++rebuilds_;
    need_rebuild_ = false;
    x_build_ = p_.x;
    if constexpr (contacts_on)
      contacts_.rebuild(
          bp_, p_, skin_, [&](index_t i, index_t j) { return skip_bonded(i, j); }, by_pair());
    structures_.rebuild(p_, skin_);
    body_topology();  // pieces turn: the faces follow the bonds' directions
  }
  /// An intact bond joins i and j and no contact acts beside it.
  [[nodiscard]] bool skip_bonded(index_t i, index_t j) const {
    if constexpr (bonded) return !bond_.keep_compression_contact() && bonds_.intact_between(i, j);
    return false;
  }

  /// The loads of the step: bond, contact, structure and body-force stages.
  void compute_loads(S dt) {
    // Dashpots read the approach speed at the end of the step, predicted from the half-step
    // velocity with last step's acceleration (v + dt/2 f_old / m): this keeps velocity Verlet
    // and leapfrog second order for viscous contacts (the half-step velocity alone lags by
    // dt / 2 and costs 2-3 % of restitution at t_c / 50). Displacement increments still use the
    // half-step velocity, which is exact for them.
    const bool pred = predict_velocity();
    if (pred) {
      vpred_.resize(3, p_.x.cols());
      const index_t n = p_.size();
      parallel_for(n >= parallel_threshold, 0, n, [&](std::int64_t ii) ICEDEM_LAMBDA_INLINE {
        const auto i = static_cast<index_t>(ii);
        vpred_.col(i) = p_.v.col(i) + (S(0.5) * dt * p_.inv_mass[i]) * p_.f.col(i);
      });
    }
    zero_loads();
    if constexpr (bonded)
      bonds_.compute(bond_, p_, dt, opt_.bond_sum_order == BondSumOrder::by_bond);
    if constexpr (contacts_on) {
      const bool compress_only = bonded && keep_compression();
      auto joined = [&](index_t i, index_t j) { return bonds_.intact_between(i, j); };
      if (opt_.track_energy)
        contacts_.template compute<true>(contact_, p_, vpred_, dt, pred, compress_only, joined,
                                         ledger_, by_pair());
      else
        contacts_.template compute<false>(contact_, p_, vpred_, dt, pred, compress_only, joined,
                                          ledger_, by_pair());
    }
    if (opt_.track_energy)
      structures_.template compute<true>(p_, vpred_, pred, dt, ledger_);
    else
      structures_.template compute<false>(p_, vpred_, pred, dt, ledger_);
    if constexpr (!is_null_body_force<Body>) detail::body_stage(body_, p_);
    // one scan of the loads for all stages: a bond whose loads are not finite names the bond
    // stage (it ran first, and its loads persist in the bond store), else the later stages did
    if (opt_.check_finite && !(detail::all_finite(p_.f) && detail::all_finite(p_.torque))) {
      bool bond_stage = false;
      if constexpr (bonded) bond_stage = bonds_.any_nonfinite(bond_);
      watchdog(bond_stage ? "bonds" : "contacts, structures and body forces", true);
    }
  }
  /// f = torque = 0, on the team for large stores.
  void zero_loads() {
    constexpr std::int64_t block = 4096;
    const std::int64_t n = p_.f.size(), nb = (n + block - 1) / block;
    S* const f = p_.f.data();
    S* const t = p_.torque.data();
    parallel_for(n >= 3 * parallel_threshold, 0, nb, [&](std::int64_t q) ICEDEM_LAMBDA_INLINE {
      const std::int64_t b = q * block, e = std::min(n, b + block);
      std::fill(f + b, f + e, S(0));
      std::fill(t + b, t + e, S(0));
    });
  }
  /// Whether any dashpot needs the predicted end-of-step velocity.
  [[nodiscard]] bool predict_velocity() const {
    bool any = false;
    if constexpr (contacts_on) any = contact_.damping_ratio() > S(0);
    return any || structures_.damped();
  }
  [[nodiscard]] bool keep_compression() const {
    if constexpr (bonded) return bond_.keep_compression_contact();
    return false;
  }

  /// Breakage: the breaks the bond stage found, in bond order; each pair becomes a contact.
  void commit_breaks(S dt) {
    if constexpr (bonded) {
      const std::size_t before = cracks_.size();
      bonds_.commit_breaks(bond_, p_, dt, time_, step_, cracks_, ledger_,
                           [&](index_t a, index_t b) -> double {
                             if constexpr (contacts_on) {
                               contacts_.broke(a, b);
                               // a contact beside the bond already held its energy
                               if (!keep_compression())
                                 return detail::ContactStage<S>::born_elastic(contact_, p_, a, b);
                             }
                             (void)a, (void)b;
                             return 0.0;
                           });
      if (cracks_.size() != before) body_topology();
    }
  }

  void boundary_work(S dt, double w) {
    detail::accumulate_boundary_work(body_, p_, structures_.list, dt, w, ledger_);
  }

  /// Time, then the watchdog, then the periodic checkpoint (only a state that passed the
  /// watchdog is saved).
  void end_of_step(S dt) {
    time_ += static_cast<double>(dt);
    ++step_;
    if (opt_.check_finite) watchdog("integration");
    if (opt_.checkpoint_every > 0 && step_ % opt_.checkpoint_every == 0) {
      save_checkpoint(opt_.checkpoint_path);
      last_checkpoint_step_ = step_;
    }
  }
  void watchdog(const char* stage, bool loads = false) const {
    const detail::WatchdogContext c{step_, time_, last_checkpoint_step_, &opt_.checkpoint_path};
    detail::watchdog(p_, stage, loads, c, [&](index_t i) -> index_t {
      if constexpr (bonded) return bonds_.first_nonfinite(bond_, i);
      (void)i;
      return -1;
    });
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
  [[no_unique_address]] detail::BondStage<S, Bond> bonds_;
  detail::ContactStage<S> contacts_;
  detail::StructureStage<S> structures_;
  CrackLog cracks_;
  EnergyLedger ledger_;
  Mat3X<S> x_build_, vpred_;  ///< positions at the last rebuild; predicted end-of-step velocity
  std::string restored_payload_;
  std::function<void(ParticleStore<S>&)> before_loads_;
  std::function<void()> before_settle_;
  std::function<bool(bool)> rebuild_vote_;
  S skin_ = 0;
  double time_ = 0, guard_dt_ = -1;
  std::int64_t step_ = 0, rebuilds_ = 0, last_checkpoint_step_ = -1;
  bool dirty_ = true, need_rebuild_ = true, initialized_ = false;
};

}  // namespace icedem

// The out-of-line members (step(), initialize(), energy(), the checkpoint entry points, ...)
// and the explicit-instantiation declarations a build may name.
#include "detail/simulation_members.hpp"
