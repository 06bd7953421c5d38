#pragma once
// A bonded simulation distributed over MPI ranks, bit for bit the same on any rank count
// (issue 18; docs/distributed.md). Each rank steps an ordinary Simulation of its owned particles
// and its ghosts side by side, sorted by global id, with every bond that touches an owned
// particle: the bonds it holds (lower-id end owned) and copies of those held across a face
// (higher-id end owned), in (lower id, higher id) order, summed by bond
// (SimulationOptions::bond_sum_order = by_bond). A ghost is a fixed particle whose position,
// velocity and spin its owner sends after every drift (Simulation::set_before_loads), so a bond
// across a face sees the same bits on both ranks, finds the same loads and the same break. Every
// `rebuild_every` steps, on every rank count at the same steps, the particles and the bonds
// migrate and the rank's Simulation is re-assembled from them (their loads carried: the step
// after continues as if nothing had happened).
//
// What it covers: bonds, body forces and damping that act per particle, velocity Verlet. Not
// yet: contacts (their pair loads would need the same by-particle order) and structures (their
// loads need a reduction in id order); a Simulation with them is refused at compile time.
//
// Needs MPI (link icedem::mpi). Collective: every rank constructs it and calls run() and
// state_hash() alike.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../sim/options.hpp"
#include "bonds.hpp"
#include "exchange.hpp"
#include "gather.hpp"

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
  static_assert(!Sim::contacts_on,
                "BondedRun: contacts are not distributed yet (their pair loads need the "
                "by-particle order of the bonds; docs/distributed.md)");

  /// owned: this rank's particles (any that another rank owns are sent there); bonds: the bonds
  /// it holds (own_bonds); halo: the ghost width (domain::check_halo against `needs`);
  /// rebuild_every: steps between migrations (a particle may leave its sub-domain by at most
  /// what it moves in that many steps: the halo's skin must cover it).
  /// loads_carried: the particles' f and torque are already their last step's (a restart):
  /// they are kept, not recomputed.
  BondedRun(ParticleStore<S> owned, RankBonds<BS> bonds, Make make, domain::Decomposition d,
            double halo, const domain::HaloNeeds& needs, std::int64_t rebuild_every, MPI_Comm comm,
            bool loads_carried = false)
      : owned_(std::move(owned)),
        bonds_(std::move(bonds)),
        make_(std::move(make)),
        d_(std::move(d)),
        halo_w_(halo),
        every_(rebuild_every),
        comm_(comm) {
    domain::check_halo(halo, needs);
    if (rebuild_every < 1)
      throw InputError("BondedRun: rebuild_every = " + std::to_string(rebuild_every) +
                       ", must be >= 1");
    if (d_.ranks() != size_of(comm))
      throw InputError("BondedRun: the decomposition has " + std::to_string(d_.ranks()) +
                       " sub-domains for " + std::to_string(size_of(comm)) + " ranks");
    rebuild_t_ += mpi::migrate(owned_, d_, comm_);  // to their owners, with whom the bonds are
    assemble(!loads_carried);
  }

  /// Restarts a run from save_checkpoint's file on this communicator's ranks, however many
  /// wrote it: every rank reads the file, keeps what decomposition d gives it, and the run
  /// continues bit for bit. Collective.
  static std::unique_ptr<BondedRun> from_checkpoint(const std::filesystem::path& path, Make make,
                                                    domain::Decomposition d, double halo,
                                                    const domain::HaloNeeds& needs,
                                                    std::int64_t rebuild_every, MPI_Comm comm) {
    Sim whole = make(ParticleStore<S>{});
    whole.load_checkpoint(path);
    const std::string& pay = whole.restored_payload();
    const std::string key = "BondedRun steps ";
    if (pay.rfind(key, 0) != 0)
      throw FormatError(path.string() + ": not a BondedRun checkpoint (its payload is '" + pay +
                        "')");
    const std::int64_t steps = std::stoll(pay.substr(key.size()));
    const auto& p = whole.particles();
    const int me = rank_of(comm);
    std::vector<index_t> mine;
    for (index_t i = 0; i < p.size(); ++i)
      if (d.owner(detail::position(p, i)) == me) mine.push_back(i);
    ParticleStore<S> owned = p;
    field::select(owned, mine, static_cast<std::size_t>(p.size()));
    if (!p.orientation.empty()) owned.set_orientation_flag(true);
    auto bonds = own_bonds(whole.bonds(), p, d, me);
    auto r = std::make_unique<BondedRun>(std::move(owned), std::move(bonds), std::move(make),
                                         std::move(d), halo, needs, rebuild_every, comm, true);
    r->steps_ = steps;
    return r;
  }

  /// Writes the whole run's state as an ordinary Simulation checkpoint (docs/checkpoint.md):
  /// gathered on rank 0, particles by id, bonds by id pair, the run's step count in its
  /// payload; from_checkpoint restarts it on any rank count, and a serial Simulation of the
  /// same scene can load it. The file is written atomically and complete when this returns on
  /// any rank. Collective.
  void save_checkpoint(const std::filesystem::path& path) {
    harvest();
    auto all = gather(owned_, comm_);
    auto bonds = gather(bonds_, all, comm_);
    if (rank_of(comm_) == 0) {
      Sim whole = make_(std::move(all));
      whole.bonds() = std::move(bonds.store);
      whole.invalidate();
      whole.options().bond_sum_order = BondSumOrder::by_bond;
      whole.initialize_with_loads();  // a serial load continues from the carried loads too
      const std::int64_t n = steps_;
      whole.options().checkpoint_payload = [n] { return "BondedRun steps " + std::to_string(n); };
      whole.save_checkpoint(path);
    }
    check(MPI_Barrier(comm_), "MPI_Barrier");
  }

  // the rank's Simulation calls back into this object (the ghost refresh): it stays in place
  BondedRun(const BondedRun&) = delete;
  BondedRun& operator=(const BondedRun&) = delete;

  /// Runs n steps of dt (a migration every rebuild_every steps). Collective.
  void run(std::int64_t n, S dt) {
    for (std::int64_t k = 0; k < n; ++k) {
      if (since_ == every_) rebuild();
      sim_->step(dt);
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

  /// This rank's Simulation (owned particles and ghosts sorted by id; ghosts are fixed).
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
  double halo_w_;
  std::int64_t every_, since_ = 0, steps_ = 0;
  MPI_Comm comm_;
  Halo<S> halo_;
  std::unique_ptr<Sim> sim_;
  std::vector<index_t> owned_at_, ghost_at_;  ///< local index of owned particle i, of ghost k
  std::vector<std::uint8_t> held_;            ///< local bond k is held here (not a copy)
  Traffic rebuild_t_, refresh_t_;

  /// The owned particles and the held bonds back from the rank's Simulation.
  void harvest() {
    const auto& p = sim_->particles();
    ParticleStore<S> o = p;
    field::select(o, owned_at_, static_cast<std::size_t>(p.size()));
    o.set_next_id(owned_.next_id());
    owned_ = std::move(o);
    const auto& st = sim_->bonds();
    std::vector<index_t> keep;
    for (index_t k = 0; k < st.size(); ++k)
      if (held_[static_cast<std::size_t>(k)]) keep.push_back(k);
    RankBonds<BS> b;
    b.store = st;
    field::select(b.store, keep, static_cast<std::size_t>(st.size()));
    for (const index_t k : keep) {
      const auto ku = static_cast<std::size_t>(k);
      b.ga.push_back(p.id[static_cast<std::size_t>(st.a[ku])]);
      b.gb.push_back(p.id[static_cast<std::size_t>(st.b[ku])]);
    }
    bonds_ = std::move(b);
  }

  /// Migration, halo, copies of the bonds held across faces, and the rank's Simulation.
  void assemble(bool first) {
    rebuild_t_ += mpi::migrate(owned_, bonds_, d_, comm_);
    rebuild_t_ += halo_.build(owned_, d_, halo_w_, comm_);
    const auto& gh = halo_.ghosts;
    // copies: a held bond whose higher-id end is a ghost here goes to that ghost's owner
    const int n = size_of(comm_);
    std::vector<std::vector<index_t>> to(static_cast<std::size_t>(n));
    for (index_t k = 0; k < bonds_.size(); ++k) {
      const id_t b = bonds_.gb[static_cast<std::size_t>(k)];
      if (detail::find_id(owned_, b) >= 0) continue;
      const index_t g = detail::find_id(gh, b);
      if (g < 0) continue;  // resolve() below names it
      to[static_cast<std::size_t>(d_.owner(detail::position(gh, g)))].push_back(k);
    }
    RankBonds<BS> local = bonds_;
    held_.assign(static_cast<std::size_t>(bonds_.size()), 1);
    rebuild_t_ += copies(to, local);
    // the particles: owned and ghosts merged in id order; the ghosts fixed, keeping their motion
    ParticleStore<S> p = owned_;
    owned_at_.assign(static_cast<std::size_t>(owned_.size()), 0);
    ghost_at_.assign(static_cast<std::size_t>(gh.size()), 0);
    {
      field::append(p, gh, static_cast<std::size_t>(owned_.size()),
                    static_cast<std::size_t>(gh.size()));
      const auto perm = detail::id_order(p);
      p.permute(perm);
      for (std::size_t k = 0; k < perm.size(); ++k) {
        const auto was = static_cast<std::size_t>(perm[k]);
        if (was < owned_at_.size())
          owned_at_[was] = static_cast<index_t>(k);
        else
          ghost_at_[was - owned_at_.size()] = static_cast<index_t>(k);
      }
    }
    for (const index_t i : ghost_at_) {
      const Vec3<S> v = p.v.col(i), w = p.omega.col(i);
      p.set_fixed(i);
      p.v.col(i) = v, p.omega.col(i) = w;
    }
    // the bonds: held and copies in (ga, gb) order, ends resolved to local indices
    detail::sort_bonds_with(local, held_);
    std::string error;
    for (index_t k = 0; k < local.size() && error.empty(); ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const index_t i = detail::find_id(p, local.ga[ku]), j = detail::find_id(p, local.gb[ku]);
      if (i < 0 || j < 0)
        error = "BondedRun: bond (" + std::to_string(local.ga[ku]) + ", " +
                std::to_string(local.gb[ku]) + "): particle " +
                std::to_string(i < 0 ? local.ga[ku] : local.gb[ku]) +
                " is neither owned nor a ghost here; the halo (" + domain::detail::g6(halo_w_) +
                " m) must cover the longest bond + the contact range + the skin";
      else
        local.store.a[ku] = i, local.store.b[ku] = j;
    }
    agree_or_throw(error, comm_);  // every rank stops, not only the one that found it
    sim_ = std::make_unique<Sim>(make_(std::move(p)));
    sim_->options().bond_sum_order = BondSumOrder::by_bond;
    sim_->options().check_timestep = false;  // ghosts are fixed: the caller checks dt whole
    sim_->bonds() = std::move(local.store);
    sim_->invalidate();
    sim_->set_before_loads([this](ParticleStore<S>& q) {
      refresh_t_ += halo_.refresh(q, owned_at_.data(), q, ghost_at_.data());
    });
    if (first)
      sim_->initialize();  // the loads of the first configuration, as a serial run's first step
    else
      sim_->initialize_with_loads();
    since_ = 0;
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
