#pragma once
// A bonded simulation distributed over MPI ranks, bit for bit the same on any rank count
// (issue 18; docs/distributed.md). Each rank steps an ordinary Simulation of its owned particles
// and its ghosts side by side, sorted by global id, with every bond that touches an owned
// particle: the bonds it holds (lower-id end owned) and copies of those held across a face
// (higher-id end owned), in (lower id, higher id) order, summed by bond and contacts summed by
// pair (SimulationOptions::bond_sum_order = by_bond, contact_sum_order = by_pair: each particle
// sums its terms in the order of the other end's id, which no decomposition changes). A ghost
// is a particle the rank steps but does not keep: its owner sends its position, velocity, spin
// (and, with contacts, its last loads, which a dashpot's predicted velocity reads) after every
// drift (Simulation::set_before_loads), so a bond or a contact across a face sees the same bits
// on both ranks, finds the same loads and the same break. The neighbour lists are rebuilt on
// every rank in the same steps (any rank that asks makes all rebuild: Simulation::
// set_rebuild_vote). Every `rebuild_every` steps, on every rank count at the same steps, the
// particles, the bonds and the tangential histories (of contacts and of structure contacts,
// keyed by global id) migrate and the rank's Simulation is re-assembled from them (their loads
// carried: the step after continues as if nothing had happened). A structure's load is the sum
// of its spheres' terms in id order, gathered from every rank after every step.
//
// What it covers: bonds, sphere-sphere contacts, rigid structures, body forces and damping that
// act per particle (or read the particle's own bonds), velocity Verlet; the crack log and the
// energy ledger of the whole run; compliant mounts (the structures' loads are summed over the
// ranks inside the step, before the mounts take them: Simulation::set_before_settle; every rank
// integrates the same mount); particles added or removed between steps (open boundaries:
// reshape, the whole run through rank 0).
//
// Needs MPI (link icedem::mpi). Collective: every rank constructs it and calls run() and
// state_hash() alike.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "../sim/energy.hpp"
#include "../sim/options.hpp"
#include "assembly.hpp"
#include "balance.hpp"
#include "bonds.hpp"
#include "carried.hpp"
#include "exchange.hpp"
#include "gather.hpp"
#include "items.hpp"
#include "launch.hpp"

namespace icedem::mpi {

template <class Sim>
class BondedRun {
 public:
  using S = typename Sim::scalar;
  using BS = typename Sim::bond_type::store_type;
  /// Builds the rank's Simulation from its particles (the same policies and parameters on
  /// every rank).
  using Make = std::function<Sim(ParticleStore<S>)>;
  static_assert(Sim::bonded, "BondedRun: the simulation has no bonds");

  /// owned: this rank's particles (any that another rank owns are sent there); bonds: the bonds
  /// it holds (own_bonds); halo: the ghost width (domain::check_halo against `needs`);
  /// rebuild_every: steps between migrations (a particle may leave its sub-domain by at most
  /// what it moves in that many steps: the halo beyond the longer of the longest bond and the
  /// contact range must cover twice that, checked at every migration).
  /// loads_carried: the particles' f and torque are already their last step's (a restart):
  /// they are kept, not recomputed.
  BondedRun(ParticleStore<S> owned, RankBonds<BS> bonds, Make make, domain::Decomposition d,
            double halo, const domain::HaloNeeds& needs, std::int64_t rebuild_every, MPI_Comm comm,
            bool loads_carried = false)
      : BondedRun(std::move(owned), std::move(bonds), std::move(make), std::move(d), halo, needs,
                  rebuild_every, comm, loads_carried, {}, {}, 0.0, 0, {}) {}

  /// Restarts a run from save_checkpoint's file on this communicator's ranks, however many
  /// wrote it: every rank reads the file, keeps what decomposition d gives it (none: recursive
  /// bisection of the checkpoint's positions over the communicator's ranks), and the run
  /// continues bit for bit; restored_payload() is what save_checkpoint was given. Collective.
  static std::unique_ptr<BondedRun> from_checkpoint(const std::filesystem::path& path, Make make,
                                                    std::optional<domain::Decomposition> d,
                                                    double halo, const domain::HaloNeeds& needs,
                                                    std::int64_t rebuild_every, MPI_Comm comm) {
    Sim whole = make(ParticleStore<S>{});
    whole.load_checkpoint(path);
    std::string restored = detail::caller_payload(whole.restored_payload(), path.string());
    const auto& p = whole.particles();
    if (!d) d = domain::Decomposition::rcb(p.x.template cast<double>(), size_of(comm));
    auto share = share_of(p, whole.bonds(), *d, rank_of(comm));
    // every rank reads every history; each keeps those of its particles at the assembly
    std::vector<detail::Carried<S>> carried;
    std::vector<detail::StructureState<S>> states;
    detail::histories_of(
        whole, [](index_t) { return true; }, carried, states);
    std::unique_ptr<BondedRun> r(
        new BondedRun(std::move(share.particles), std::move(share.bonds), std::move(make),
                      std::move(*d), halo, needs, rebuild_every, comm, true, std::move(carried),
                      std::move(states), whole.time(), whole.steps(), whole.mounts()));
    r->restored_ = std::move(restored);
    r->keep_books(whole);
    return r;
  }

  /// Writes the whole run's state as an ordinary Simulation checkpoint (docs/checkpoint.md):
  /// gathered on rank 0, particles by id, bonds by id pair, the run's step count in its
  /// payload; from_checkpoint restarts it on any rank count, and a serial Simulation of the
  /// same scene can load it. payload (rank 0's counts): the caller's own bytes, given back by
  /// the restart's restored_payload(). The file is written atomically and complete when this
  /// returns on any rank. Collective.
  void save_checkpoint(const std::filesystem::path& path, const std::string& payload = {}) {
    auto whole = gather_whole();
    if (whole) {
      const std::int64_t n = steps_;
      whole->options().checkpoint_payload = [n, &payload] {
        return "BondedRun steps " + std::to_string(n) + "\n" + payload;
      };
      whole->save_checkpoint(path);
    }
    check(MPI_Barrier(comm_), "MPI_Barrier");
    // the run goes on re-assembled, as its restart does: the same neighbour-list builds either way
    assemble(false);
  }

  /// The whole run as one Simulation on rank 0 (null elsewhere): the particles in id order, the
  /// bonds in id-pair order, the tangential histories, the structures' state, the clock, the
  /// crack log and the ledger's running sums, initialised with the carried loads (by-bond and
  /// by-pair order): its state_hash() is the run's, its energy() the run's ledger, and it could
  /// go on stepping serially. The run itself continues unchanged. Collective.
  std::unique_ptr<Sim> gather_whole() {
    harvest();
    auto all = gather(owned_, comm_);
    auto bonds = gather(bonds_, all, comm_);
    const auto carried = gather_items(carried_, comm_);
    auto cracks_all = gather_items(cracks_, comm_);
    const EnergyLedger sums = energy();
    if (rank_of(comm_) != 0) return nullptr;
    auto whole = std::make_unique<Sim>(make_(std::move(all)));
    whole->bonds() = std::move(bonds.store);
    whole->invalidate();
    whole->options().bond_sum_order = BondSumOrder::by_bond;
    whole->options().contact_sum_order = ContactSumOrder::by_pair;
    if (whole->options().skin < 0) whole->options().skin = skin_;
    detail::put_structures(*whole, structures_);
    whole->continue_from(time_, steps_, detail::crack_log(std::move(cracks_all)), sums);
    whole->initialize_with_loads();  // a serial load continues from the carried loads too
    detail::put_mounts(*whole, mounts_);
    detail::put_histories(*whole, carried, nullptr);
    return whole;
  }

  /// Changes the whole run between steps as a serial Simulation would be changed: the run is
  /// gathered on rank 0 (gather_whole), f(whole) adds or removes particles there (open
  /// boundaries: scene::SheetInflow, SheetOutflow) or changes them otherwise, and what it left
  /// is shared out again (broadcast as checkpoint bytes, then cut by the present decomposition)
  /// and goes on, loads carried. f sees the same whole run on every rank count, so the run stays
  /// the same bits on any. Returns f's count (broadcast). The whole run passes through rank 0:
  /// for rare events (an inflow every lattice period), not every step. Collective.
  template <class F>
  long long reshape(F&& f) {
    auto whole = gather_whole();
    std::string bytes, error;
    long long count = 0;
    if (whole) {
      try {  // a refusal (InputError naming the value) stops every rank, not only rank 0
        count = static_cast<long long>(f(*whole));
        bytes = whole->checkpoint_bytes();
        if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
          error = "BondedRun::reshape: the whole run is " + std::to_string(bytes.size()) +
                  " bytes, more than one broadcast carries (2^31 - 1)";
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    agree_or_throw(error, comm_);
    check(MPI_Bcast(&count, 1, MPI_LONG_LONG, 0, comm_), "MPI_Bcast");
    auto size = static_cast<long long>(bytes.size());
    check(MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, comm_), "MPI_Bcast");
    bytes.resize(static_cast<std::size_t>(size));
    check(MPI_Bcast(bytes.data(), static_cast<int>(size), MPI_BYTE, 0, comm_), "MPI_Bcast");
    Sim w = make_(ParticleStore<S>{});
    w.restore_checkpoint(std::move(bytes), "BondedRun::reshape");
    auto share = share_of(w.particles(), w.bonds(), d_, rank_of(comm_));
    owned_ = std::move(share.particles);
    bonds_ = std::move(share.bonds);
    parked_ = {};
    detail::histories_of(
        w, [](index_t) { return true; }, carried_, structures_);
    everywhere_ = true;
    mounts_ = w.mounts();
    time_ = w.time();
    steps_ = w.steps();
    builds_ += sim_->rebuilds();
    sim_.reset();  // its running sums are in w's ledger
    keep_books(w);
    assemble(false);
    return count;
  }
  /// Whether local particle i (of local()) is owned here (not a ghost).
  [[nodiscard]] bool owns(index_t i) const {
    return is_owned_.at(static_cast<std::size_t>(i)) != 0;
  }

  // the rank's Simulation calls back into this object (the ghost refresh): it stays in place
  BondedRun(const BondedRun&) = delete;
  BondedRun& operator=(const BondedRun&) = delete;

  /// Runs n steps of dt (a migration every rebuild_every steps); after each, the structures'
  /// loads summed over every rank (local().structure(k).force). Collective.
  void run(std::int64_t n, S dt) {
    for (std::int64_t k = 0; k < n; ++k) {
      if (since_ == every_) rebuild();
      sim_->step(dt);
      detail::collect_cracks(*sim_, is_owned_, seen_, cracks_);
      if (mounts_.empty()) reduce_structures();  // (with mounts: summed inside the step)
      ++since_;
      ++steps_;
    }
  }

  /// Migrates and re-assembles now (what run() does every rebuild_every steps; the count
  /// starts again). Collective.
  void rebuild() {
    harvest();
    assemble(false);
  }

  /// The state hash of the whole run (mpi::state_hash over the owned particles and the held
  /// bonds), the same on every rank. Collective.
  std::uint64_t state_hash() {
    harvest();
    return mpi::state_hash(owned_, bonds_, comm_);
  }

  /// Every particle of the run on rank 0, sorted by id (an empty store elsewhere). Collective.
  ParticleStore<S> gathered() {
    harvest();
    return gather(owned_, comm_);
  }
  /// Load balance: at every migration the imbalance (the largest share of particles over the
  /// mean) is measured; above `threshold` the particles' positions are gathered, cut anew by
  /// recursive bisection, and the particles migrate to that decomposition. The run stays the
  /// same bit for bit (nothing it computes depends on the cut). 0: never (the default).
  void set_rebalance(double threshold) {
    if (!(threshold == 0 || (threshold >= 1 && std::isfinite(threshold))))
      throw InputError("BondedRun: rebalance threshold = " + domain::detail::g6(threshold) +
                       ", must be 0 (never) or >= 1");
    rebalance_ = threshold;
  }
  /// The imbalance measured at the last migration (after its re-partition, if any): the largest
  /// rank's owned particles x ranks / all particles (1: perfect).
  [[nodiscard]] double imbalance() const noexcept { return imbalance_; }
  /// Re-partitions so far (set_rebalance).
  [[nodiscard]] std::int64_t repartitions() const noexcept { return repartitions_; }
  /// What the checkpoint this run was restarted from carried for its caller (save_checkpoint's
  /// payload; empty for a run not restarted).
  [[nodiscard]] const std::string& restored_payload() const noexcept { return restored_; }
  /// The communicator of the run.
  [[nodiscard]] MPI_Comm comm() const noexcept { return comm_; }
  /// The decomposition in use.
  [[nodiscard]] const domain::Decomposition& decomposition() const noexcept { return d_; }
  /// The run's crack log on rank 0: every break once, in the order a serial run commits them
  /// (by step, then by bond); an empty log elsewhere. Collective.
  [[nodiscard]] CrackLog cracks() const {
    auto all = gather_items(cracks_, comm_);
    return rank_of(comm_) == 0 ? detail::crack_log(std::move(all)) : CrackLog{};
  }
  /// The energy ledger of the whole run (SimulationOptions::track_energy in the factory's
  /// options for the running sums): each rank's Simulation books its owned particles and half
  /// of every pair and bond it shares with a ghost (Motion::ghost), and the ranks' ledgers are
  /// summed, the same on every rank; equal to a serial run's to rounding, not bit for bit (the
  /// sums are taken in another order). Not yet right for structures that move (their work
  /// reads each rank's part of the load at the end of a step). Collective.
  [[nodiscard]] EnergyLedger energy() const {
    EnergyLedger e = add_running(sim_->energy(), base_);
    if (!mounts_.empty() && rank_of(comm_) != 0) {
      // every rank integrates the same mounts under the same summed loads: rank 0's books
      e.structure_kinetic = e.structure_elastic = 0;
      e.dissipated_structure = e.work_structures = 0;
    }
    return detail::sum_ledgers(e, comm_);
  }
  /// The bonds broken so far in the whole run (the crack log's size). Collective.
  [[nodiscard]] long long breaks() const {
    long long mine = static_cast<long long>(cracks_.size()), all = 0;
    check(MPI_Allreduce(&mine, &all, 1, MPI_LONG_LONG, MPI_SUM, comm_), "MPI_Allreduce");
    return all;
  }
  /// The run's clock: simulated time [s] and steps.
  [[nodiscard]] double time() const { return sim_->time(); }
  /// The intact bonds of the whole run. Collective.
  [[nodiscard]] long long count_intact() const {
    long long mine = detail::held_intact(sim_->bonds(), held_), all = 0;
    check(MPI_Allreduce(&mine, &all, 1, MPI_LONG_LONG, MPI_SUM, comm_), "MPI_Allreduce");
    return all;
  }
  /// Neighbour-list builds so far (the same on every rank), re-assemblies included.
  [[nodiscard]] std::int64_t list_builds() const { return builds_ + sim_->rebuilds(); }
  /// Re-assemblies so far (migrations), the first one included.
  [[nodiscard]] std::int64_t assemblies() const noexcept { return assemblies_; }
  /// This rank's Simulation (owned particles and ghosts sorted by id; ghosts are stepped and
  /// overwritten by their owners).
  [[nodiscard]] const Sim& local() const { return *sim_; }
  [[nodiscard]] index_t owned() const { return static_cast<index_t>(owned_at_.size()); }
  [[nodiscard]] index_t ghosts() const { return static_cast<index_t>(ghost_at_.size()); }
  [[nodiscard]] std::int64_t steps() const noexcept { return steps_; }
  /// Traffic of the migrations and halo builds, and of the per-step refreshes, so far.
  [[nodiscard]] const Traffic& rebuild_traffic() const noexcept { return rebuild_t_; }
  [[nodiscard]] const Traffic& refresh_traffic() const noexcept { return refresh_t_; }

 private:
  ParticleStore<S> owned_;
  RankBonds<BS> bonds_;
  Make make_;
  domain::Decomposition d_;
  double halo_w_, cover_, skin_ = 0, rebalance_ = 0, imbalance_ = 1;
  std::int64_t every_, since_ = 0, steps_ = 0, builds_ = 0, assemblies_ = 0, repartitions_ = 0;
  MPI_Comm comm_;
  Halo<S> halo_;
  std::unique_ptr<Sim> sim_;
  std::vector<index_t> owned_at_, ghost_at_;  ///< local index of owned particle i, of ghost k
  std::vector<std::uint8_t> held_;            ///< local bond k is held here (not a copy)
  RankBonds<BS> parked_;                      ///< broken bonds held here, outside the Simulation
  std::vector<std::uint8_t> is_owned_;        ///< local particle i is owned here
  Mat3X<S> x_assembled_;                      ///< the owned particles' positions at assembly
  /// Histories to carry into the next assembly: those this rank holds (a contact whose lower-id
  /// end it owns, a structure contact of a sphere it owns), or (everywhere_) all of the run's.
  std::vector<detail::Carried<S>> carried_;
  bool everywhere_ = false;
  std::vector<detail::StructureState<S>> structures_;  ///< to carry (empty: the factory's)
  std::vector<Mount<S>> mounts_;                       ///< the mounts' state to carry
  double time_ = 0;                                    ///< the run's clock at the last harvest
  std::vector<detail::CrackRecord> cracks_;  ///< the breaks of the bonds held here (when held)
  std::size_t seen_ = 0;                     ///< events of the rank's Simulation collected
  EnergyLedger base_;     ///< the running sums of this rank's earlier Simulations
  std::string restored_;  ///< the caller's payload of the checkpoint restarted from
  Traffic rebuild_t_, refresh_t_;

  BondedRun(ParticleStore<S> owned, RankBonds<BS> bonds, Make make, domain::Decomposition d,
            double halo, const domain::HaloNeeds& needs, std::int64_t rebuild_every, MPI_Comm comm,
            bool loads_carried, std::vector<detail::Carried<S>> carried,
            std::vector<detail::StructureState<S>> states, double time, std::int64_t steps,
            std::vector<Mount<S>> mounts)
      : owned_(std::move(owned)),
        bonds_(std::move(bonds)),
        make_(std::move(make)),
        d_(std::move(d)),
        halo_w_(halo),
        cover_(halo - std::max(needs.longest_bond, needs.contact_range)),
        every_(rebuild_every),
        comm_(comm),
        carried_(std::move(carried)),
        everywhere_(true),
        structures_(std::move(states)),
        mounts_(std::move(mounts)),
        time_(time) {
    steps_ = steps;
    domain::check_halo(halo, needs);
    detail::check_run(rebuild_every, d_.ranks(), size_of(comm));
    // the Verlet skin where the factory leaves it to the radius (0.2 r_max): of the whole run's
    // largest sphere, the same on every rank
    double r = 0, rmax = 0;
    for (index_t i = 0; i < owned_.size(); ++i) r = std::max(r, double(owned_.radius[i]));
    check(MPI_Allreduce(&r, &rmax, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
    skin_ = 0.2 * rmax;
    rebuild_t_ += mpi::migrate(owned_, d_, comm_);  // to their owners, with whom the bonds are
    assemble(!loads_carried);
  }

  /// The events and the ledger's running sums of a whole run w (a restart, a reshape): rank 0
  /// keeps them, the other ranks start from none.
  void keep_books(const Sim& w) {
    cracks_.clear();
    base_ = EnergyLedger{};
    if (rank_of(comm_) != 0) return;
    for (const auto& e : w.cracks().events()) cracks_.push_back(detail::record(e));
    base_ = running(w.energy());
  }

  /// The owned particles, the held bonds, the histories to carry and the structures' state back
  /// from the rank's Simulation; refuses a run whose particles moved further than the halo
  /// covers since the last assembly.
  void harvest() {
    const auto& p = sim_->particles();
    double moved = 0, most = 0;
    for (std::size_t k = 0; k < owned_at_.size(); ++k)
      moved = std::max(
          moved,
          double((p.x.col(owned_at_[k]) - x_assembled_.col(static_cast<Eigen::Index>(k))).norm()));
    check(MPI_Allreduce(&moved, &most, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
    detail::check_motion(most, cover_, halo_w_);
    ParticleStore<S> o = p;
    field::select(o, owned_at_, static_cast<std::size_t>(p.size()));
    o.set_next_id(owned_.next_id());
    owned_ = std::move(o);
    // parked_ stays until the next assembly sets it aside anew
    bonds_ = detail::held_bonds(sim_->bonds(), held_, p, parked_);
    time_ = sim_->time();
    // the histories, with where their spheres are (their owners at the assembly receive them)
    everywhere_ = false;
    detail::histories_of(
        *sim_, [&](index_t i) { return is_owned_[static_cast<std::size_t>(i)] != 0; }, carried_,
        structures_);
    mounts_ = sim_->mounts();
  }

  /// Migration, halo, copies of the bonds held across faces, and the rank's Simulation.
  void assemble(bool first) {
    rebuild_t_ += mpi::migrate(owned_, bonds_, d_, comm_);
    imbalance_ = mpi::imbalance(owned_.size(), comm_);
    if (rebalance_ > 0 && imbalance_ > rebalance_) {
      d_ = rebisect(owned_, rebuild_t_, comm_);
      ++repartitions_;
      rebuild_t_ += mpi::migrate(owned_, bonds_, d_, comm_);
      imbalance_ = mpi::imbalance(owned_.size(), comm_);
    }
    rebuild_t_ += halo_.build(owned_, d_, halo_w_, comm_, Sim::contacts_on);
    const auto& gh = halo_.ghosts;
    // only the intact bonds enter the rank's Simulation; the broken ones stay aside here
    std::tie(bonds_, parked_) = detail::split_broken(bonds_);
    // copies: a held bond whose higher-id end is a ghost here goes to that ghost's owner
    RankBonds<BS> local = bonds_;
    held_.assign(static_cast<std::size_t>(bonds_.size()), 1);
    rebuild_t_ += copies(detail::copy_routes(bonds_, owned_, gh, d_), local);
    // the particles: owned and ghosts merged in id order (a ghost keeps its mass)
    ParticleStore<S> p = detail::merge_in_id_order(owned_, gh, owned_at_, ghost_at_);
    is_owned_.assign(static_cast<std::size_t>(p.size()), 0);
    x_assembled_.resize(3, static_cast<Eigen::Index>(owned_at_.size()));
    for (std::size_t k = 0; k < owned_at_.size(); ++k) {
      is_owned_[static_cast<std::size_t>(owned_at_[k])] = 1;
      x_assembled_.col(static_cast<Eigen::Index>(k)) = p.x.col(owned_at_[k]);
    }
    // the bonds: held and copies in (ga, gb) order, ends resolved to local indices
    detail::sort_bonds_with(local, held_);
    // every rank stops, not only the one that found a missing end
    agree_or_throw(detail::resolve_ends(local, p, halo_w_), comm_);
    if (sim_) builds_ += sim_->rebuilds(), base_ = add_running(base_, sim_->energy());
    ++assemblies_;
    sim_ = std::make_unique<Sim>(make_(std::move(p)));
    auto& opt = sim_->options();
    opt.bond_sum_order = BondSumOrder::by_bond;
    opt.contact_sum_order = ContactSumOrder::by_pair;
    opt.check_timestep = false;  // ghosts are stepped with partial loads: the caller checks dt
    opt.checkpoint_every = 0;    // the run's checkpoints are save_checkpoint's
    if (opt.skin < 0) opt.skin = skin_;
    sim_->bonds() = std::move(local.store);
    sim_->invalidate();
    sim_->continue_from(time_, steps_, {});  // the run's clock; its crack log is cracks_
    seen_ = 0;
    sim_->set_before_loads([this](ParticleStore<S>& q) {
      refresh_t_ += halo_.refresh(q, owned_at_.data(), q, ghost_at_.data());
    });
    sim_->set_rebuild_vote([this](bool need) {
      int v = need ? 1 : 0, any = 0;
      check(MPI_Allreduce(&v, &any, 1, MPI_INT, MPI_LOR, comm_), "MPI_Allreduce");
      return any != 0;
    });
    // compliant mounts take the loads summed over every rank, inside the step
    if (!sim_->mounts().empty()) sim_->set_before_settle([this] { reduce_structures(); });
    detail::put_structures(*sim_, structures_);
    if (first) {
      sim_->initialize();  // the loads of the first configuration, as a serial run's first step
      reduce_structures();
      mounts_ = sim_->mounts();
    } else {
      sim_->initialize_with_loads();
      detail::put_mounts(*sim_, mounts_);  // (their accelerations as carried, not recomputed)
    }
    // the histories into the new lists: routed to the owners of their ends, unless every rank
    // has all of them (a restart)
    std::vector<detail::Carried<S>> mine;
    if (everywhere_) {
      mine = std::move(carried_);
    } else {
      mine = exchange_items(detail::route_histories(carried_, d_), rebuild_t_, comm_);
    }
    carried_.clear();
    everywhere_ = false;
    detail::put_histories(*sim_, mine, &is_owned_);
    since_ = 0;
  }

  /// Each structure's force, moment and contact count: its owned spheres' terms from every
  /// rank, summed in id order (a serial run's candidate order), the same bits on every rank.
  void reduce_structures() {
    if (sim_->structures().empty()) return;
    detail::sum_structure_terms(
        *sim_, all_gather_items(detail::structure_terms(*sim_, is_owned_), refresh_t_, comm_));
  }

  /// Sends copies of the held bonds to[r] to rank r and appends those that arrive to `local`
  /// (held_ grows with them, 0 for a copy).
  Traffic copies(const std::vector<std::vector<index_t>>& to, RankBonds<BS>& local) {
    Traffic t;
    detail::send_bonds(bonds_, to, local, t, comm_);
    held_.resize(local.ga.size(), 0);
    return t;
  }
};

}  // namespace icedem::mpi
