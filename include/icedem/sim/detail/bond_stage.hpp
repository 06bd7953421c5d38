#pragma once
// The bond stage: the bond list's creation and checks, its adjacency and chunk colouring, the
// per-step update through the bond model (bond/concept.hpp), and the commit of the breaks it
// found. The model owns the physics of a bond; this stage owns the list and the order.
//
// Determinism: bonds are cut into chunks of consecutive bonds and chunks that share a particle
// get different colours; a colour's chunks run in parallel, each in bond order, so every
// particle receives its bond loads in an order fixed by the bond list, not by the threads.
// With SimulationOptions::bond_sum_order = by_bond, each bond's loads go to a per-bond buffer
// and each particle sums its own, in ascending bond index, into a zero before adding the sum:
// an order no colouring and no split of the list changes (docs/distributed.md).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../../bond/coloring.hpp"
#include "../../bond/concept.hpp"
#include "../../bond/crack_log.hpp"
#include "../../core/error.hpp"
#include "../../core/parallel.hpp"
#include "../../particles/particle_store.hpp"
#include "../energy.hpp"

namespace icedem::detail {

/// Per-particle bond adjacency (CSR of bond indices) and the chunk colouring of the bond list.
struct BondTopology {
  /// Bonds per chunk (docs/performance.md: 512 keeps the colours few and a chunk's particles in
  /// cache); smaller chunks if the bond order is so scattered that 256 colours do not suffice.
  static constexpr index_t chunk = 512;
  index_t chunk_size = 1;
  std::vector<index_t> chunk_color_offset{0}, chunk_order;
  std::vector<index_t> adj_offset{0}, adj;
  /// adj's entries as 2 k + (1 if the particle is bond k's end b): the by-bond gather's list
  std::vector<index_t> gadj;
  [[nodiscard]] std::size_t bytes() const noexcept {
    return (chunk_order.size() + adj.size() + gadj.size()) * sizeof(index_t);
  }
};

/// Bond stage of a simulation with bonds.
template <class S, class Bond, bool = Bond::has_bonds>
class BondStage {
 public:
  using store_type = typename Bond::store_type;
  store_type store;
  BondTopology topo;

  [[nodiscard]] index_t size() const { return store.size(); }
  [[nodiscard]] bool intact(index_t k) const { return store.intact[static_cast<std::size_t>(k)]; }
  [[nodiscard]] index_t other(index_t k, index_t i) const {
    const auto ku = static_cast<std::size_t>(k);
    return store.a[ku] == i ? store.b[ku] : store.a[ku];
  }
  /// Calls f(k) for every bond k of particle i (broken ones too).
  template <class F>
  void for_each_of(index_t i, F&& f) const {
    for (index_t q = topo.adj_offset[static_cast<std::size_t>(i)];
         q < topo.adj_offset[static_cast<std::size_t>(i) + 1]; ++q)
      f(topo.adj[static_cast<std::size_t>(q)]);
  }
  /// Whether particles i and j are joined by an intact bond.
  [[nodiscard]] bool intact_between(index_t i, index_t j) const {
    for (index_t q = topo.adj_offset[static_cast<std::size_t>(i)];
         q < topo.adj_offset[static_cast<std::size_t>(i) + 1]; ++q) {
      const index_t k = topo.adj[static_cast<std::size_t>(q)];
      if (other(k, i) == j && intact(k)) return true;
    }
    return false;
  }

  // ------------------------------------------------------------ creation
  void reserve(std::size_t m) {
    store.a.reserve(m);
    store.b.reserve(m);
    store.intact.reserve(m);
  }
  /// Appends (i, j) without the duplicate and gap checks (finish() does them for the lot).
  void add_unsorted(index_t i, index_t j, index_t n) {
    bulk_ = true;
    if (i < 0 || j < 0 || i >= n || j >= n)
      throw InputError("bond (" + std::to_string(i) + ", " + std::to_string(j) +
                       "): particle index out of range [0, " + std::to_string(n) + ")");
    if (i == j)
      throw InputError("bond (" + std::to_string(i) + ", " + std::to_string(j) + "): self bond");
    if (i > j) std::swap(i, j);
    store.a.push_back(i);
    store.b.push_back(j);
  }
  /// Checks the bonds appended since the last call (duplicates, gap, overlap) and sets their
  /// reference state through the model; on a refusal the list is as it was before them.
  /// Returns whether anything was added.
  bool finish(const Bond& model, const ParticleStore<S>& p) {
    if (!bulk_) return false;
    bulk_ = false;
    const auto m = store.a.size();
    const auto old = store.intact.size();
    std::vector<std::uint64_t> keys(m);
    for (std::size_t k = 0; k < m; ++k)
      keys[k] = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(store.a[k])) << 32) |
                static_cast<std::uint32_t>(store.b[k]);
    std::sort(keys.begin(), keys.end());
    auto dup = std::adjacent_find(keys.begin(), keys.end());
    if (dup != keys.end()) {
      const auto i = static_cast<index_t>(*dup >> 32), j = static_cast<index_t>(*dup & 0xffffffffu);
      field::resize(store, old);
      throw InputError("bond (" + std::to_string(i) + ", " + std::to_string(j) +
                       "): duplicate bond");
    }
    field::resize(store, m);
    const BondCreationLimits lim = model.creation();
    for (std::size_t k = old; k < m; ++k) {
      const index_t i = store.a[k], j = store.b[k];
      const Vec3<S> d = p.x.col(j) - p.x.col(i);
      const S L = d.norm();
      const S ri = p.radius[i], rj = p.radius[j];
      const bool far =
          static_cast<double>(L) > static_cast<double>(ri + rj) * (1.0 + lim.gap_tolerance);
      const bool deep =
          static_cast<double>(L) < static_cast<double>(ri + rj) * (1.0 - lim.max_overlap);
      if (far || deep) {
        field::resize(store, old);
        const std::string pair = "bond between particles " +
                                 std::to_string(p.id[static_cast<std::size_t>(i)]) + " and " +
                                 std::to_string(p.id[static_cast<std::size_t>(j)]) + ": ";
        if (far)
          throw InputError(pair + "gap " + fmt_value(static_cast<double>(L - ri - rj)) +
                           " m exceeds the bond gap tolerance (the spheres do not touch)");
        const double ov = static_cast<double>(ri + rj - L);
        std::ostringstream os;
        os.precision(3);
        os << pair << "overlap " << ov << " m = " << 100 * ov / static_cast<double>(ri + rj)
           << " % of r_a + r_b exceeds max_bond_overlap = " << lim.max_overlap
           << " (the contact would release the whole overlap when the bond breaks); reduce the "
              "packing jitter or raise max_bond_overlap";
        throw InputError(os.str());
      }
    }
    // all checked before any is set: a refusal leaves no trace in the model's state
    for (std::size_t k = old; k < m; ++k) model.init(store, p, static_cast<index_t>(k));
    return true;
  }

  // ------------------------------------------------------------ topology
  /// Adjacency and colouring (a function of the bond list alone), then the model's prepare().
  void prepare_topology(const Bond& model, index_t n) {
    const index_t m = store.size();
    topo.adj_offset.assign(static_cast<std::size_t>(n) + 1, 0);
    for (index_t k = 0; k < m; ++k) {
      ++topo.adj_offset[static_cast<std::size_t>(store.a[static_cast<std::size_t>(k)]) + 1];
      ++topo.adj_offset[static_cast<std::size_t>(store.b[static_cast<std::size_t>(k)]) + 1];
    }
    for (index_t i = 0; i < n; ++i)
      topo.adj_offset[static_cast<std::size_t>(i) + 1] +=
          topo.adj_offset[static_cast<std::size_t>(i)];
    if (m > std::numeric_limits<index_t>::max() / 2)
      throw InputError("bond list: " + std::to_string(m) + " bonds, more than " +
                       std::to_string(std::numeric_limits<index_t>::max() / 2) +
                       " (the adjacency's 2 k + side entries)");
    topo.adj.resize(static_cast<std::size_t>(topo.adj_offset.back()));
    std::vector<index_t> fill(topo.adj_offset.begin(), topo.adj_offset.end() - 1);
    topo.gadj.resize(topo.adj.size());
    for (index_t k = 0; k < m; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      for (const index_t side : {0, 1}) {
        auto& at = fill[static_cast<std::size_t>(side ? store.b[ku] : store.a[ku])];
        topo.adj[static_cast<std::size_t>(at)] = k;
        topo.gadj[static_cast<std::size_t>(at)] = 2 * k + side;
        ++at;
      }
    }
    // chunks of consecutive bonds (packings create them in spatial order, so a chunk touches
    // a compact group of particles and few chunks conflict)
    std::vector<std::uint64_t> mask;
    std::vector<std::uint8_t> colors;
    for (index_t cs : {BondTopology::chunk, index_t{64}, index_t{8}, index_t{1}}) {
      topo.chunk_size = cs;
      if (color_chunks(n, store.a, store.b, cs, topo.chunk_color_offset, topo.chunk_order, mask,
                       colors))
        break;
      if (cs == 1) throw SimulationError("bond colouring: more than 256 colours");
    }
    model.prepare(store);
  }

  // ------------------------------------------------------------ the step
  /// Whether the model can write its loads to a per-bond buffer (update_loads), which the
  /// by-bond summation order needs.
  static constexpr bool can_sum_by_bond =
      requires(const Bond& m, store_type& st, ParticleStore<S>& p, S dt, std::uint8_t* q, S* l) {
    m.update_loads(st, p, index_t{0}, index_t{0}, dt, q, l);
  };
  /// Every intact bond's update through the model; marks the breaks found. by_bond: summed per
  /// particle in bond order (compute_by_bond), else colour by colour.
  void compute(const Bond& model, ParticleStore<S>& p, S dt, bool by_bond = false) {
    if constexpr (can_sum_by_bond) {
      if (by_bond) return compute_by_bond(model, p, dt);
    }
    (void)by_bond;  // Simulation refuses by_bond for a model without update_loads()
    const index_t ncol = static_cast<index_t>(topo.chunk_color_offset.size()) - 1;
    index_t broken = 0;
    const index_t m = store.size(), cs = topo.chunk_size;
    pending_.resize(static_cast<std::size_t>(m));
    std::uint8_t* const pend = pending_.data();
    for (index_t c = 0; c < ncol; ++c) {
      const index_t q0 = topo.chunk_color_offset[static_cast<std::size_t>(c)],
                    q1 = topo.chunk_color_offset[static_cast<std::size_t>(c) + 1];
      broken += parallel_sum(static_cast<std::int64_t>(q1 - q0) * cs >= parallel_threshold, q0, q1,
                             index_t{0}, [&](std::int64_t q) ICEDEM_LAMBDA_INLINE {
                               const index_t ch = topo.chunk_order[static_cast<std::size_t>(q)];
                               const index_t k0 = ch * cs, k1 = std::min(m, k0 + cs);
                               return model.update(store, p, k0, k1, dt, pend);
                             });
    }
    pending_count_ = broken;
  }

  /// Two phases: every intact bond's loads into a per-bond buffer (chunks in parallel, no
  /// colours: nothing is shared), then each particle sums its bonds' loads in ascending bond
  /// index (its adjacency list's order), on the team, a particle per iteration.
  void compute_by_bond(const Bond& model, ParticleStore<S>& p, S dt) {
    const index_t m = store.size(), n = p.size();
    constexpr index_t cs = BondTopology::chunk;
    pending_.resize(static_cast<std::size_t>(m));
    loads_.resize(9 * static_cast<std::size_t>(m));
    std::uint8_t* const pend = pending_.data();
    S* const L = loads_.data();
    const index_t nch = (m + cs - 1) / cs;
    pending_count_ = parallel_sum(static_cast<std::int64_t>(m) >= parallel_threshold, 0, nch,
                                  index_t{0}, [&](std::int64_t q) ICEDEM_LAMBDA_INLINE {
                                    const index_t k0 = static_cast<index_t>(q) * cs,
                                                  k1 = std::min(m, k0 + cs);
                                    return model.update_loads(store, p, k0, k1, dt, pend, L);
                                  });
    const index_t* const off = topo.adj_offset.data();
    const index_t* const adj = topo.gadj.data();
    const std::uint8_t* const intact_ = store.intact.data();
    S* const F = p.f.data();
    S* const T = p.torque.data();
    parallel_for(n >= parallel_threshold, 0, n, [&](std::int64_t ii) ICEDEM_LAMBDA_INLINE {
      const auto i = static_cast<std::size_t>(ii);
      S fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
      for (index_t q = off[i]; q < off[i + 1]; ++q) {
        const auto e = static_cast<std::size_t>(adj[static_cast<std::size_t>(q)]);
        const std::size_t k = e >> 1, side = e & 1;
        if (!intact_[k]) continue;
        const S* const l = L + 9 * k;
        const S sg = side ? S(1) : S(-1);
        const S* const t = l + 3 + 3 * side;
        fx += sg * l[0], fy += sg * l[1], fz += sg * l[2];
        tx += t[0], ty += t[1], tz += t[2];
      }
      F[3 * i] += fx, F[3 * i + 1] += fy, F[3 * i + 2] += fz;
      T[3 * i] += tx, T[3 * i + 1] += ty, T[3 * i + 2] += tz;
    });
  }

  /// Applies the breaks compute() marked, in bond order: a crack-log entry each (the model
  /// says how it failed and what it held), the ledger, the bond's loads released; broke(a, b)
  /// is told each pair (it becomes a contact candidate) and returns the elastic energy that
  /// pair's contact holds at once (a pair broken in compression overlaps): the ledger books the
  /// break's release net of it, since that energy stays stored (in the contact) instead of
  /// leaving the books, and counting it twice made a break in compression create energy (on
  /// fcc sheets, half their breaks in shear, ~1 % of the turnover).
  ///
  /// A model with withdraw() has the broken bond's loads taken off the particles (the break acts
  /// in this step). Velocity Verlet books a load's work over a step by the trapezoid rule, half
  /// with the old load and half with the new: withdrawing the new one leaves its half,
  /// dt / 2 x its power at the half-step velocities, out of the kinetic energy, so the ledger
  /// books it with the energy the break releases (the crack log keeps the bond's own energy).
  template <class F>
  void commit_breaks(const Bond& model, ParticleStore<S>& p, S dt, double time, std::int64_t step,
                     CrackLog& cracks, EnergyLedger& ledger, F&& broke) {
    if (pending_count_ == 0) return;
    for (index_t k = 0; k < store.size(); ++k) {
      if (!pending_[static_cast<std::size_t>(k)]) continue;
      const index_t a = store.a[static_cast<std::size_t>(k)],
                    b = store.b[static_cast<std::size_t>(k)];
      const BondBreak br = model.on_break(store, p, k);
      const S L = (p.x.col(b) - p.x.col(a)).norm();
      const Vec3<S> n = (p.x.col(b) - p.x.col(a)) / L;
      const Vec3<S> xc = p.x.col(a) + (p.radius[a] + S(0.5) * (L - p.radius[a] - p.radius[b])) * n;
      cracks.add({time + 0.0, step + 1, p.id[static_cast<std::size_t>(a)],
                  p.id[static_cast<std::size_t>(b)], xc.template cast<double>(), br.mode, br.term,
                  br.ratio, br.energy});
      double released = br.energy;
      store.intact[static_cast<std::size_t>(k)] = 0;
      released -= static_cast<double>(broke(a, b));
      // the break acts in this step: its loads come off the particles before the last kick
      if constexpr (requires { model.withdraw(store, p, k); })
        released += 0.5 * static_cast<double>(dt) * model.withdraw(store, p, k);
      ledger.released_by_breaks += share(p.motion, k) * released;
      model.release(store, k);
      pending_[static_cast<std::size_t>(k)] = 0;
    }
    pending_count_ = 0;
    // breaks only remove stiffness, so the time-step limit can only rise: no new check
  }
  /// Forgets marked breaks (a checkpoint was restored between the stage and the commit).
  void clear_pending() {
    pending_.assign(static_cast<std::size_t>(store.size()), 0);
    pending_count_ = 0;
    bulk_ = false;
  }

  /// Particles were removed: map[i] is particle i's new index, or -1. Bonds with a removed end
  /// go (broken or not); the rest keep their order and state, their ends renumbered.
  void remap(const std::vector<index_t>& map) {
    const std::size_t m = store.a.size();
    std::vector<std::size_t> keep;
    keep.reserve(m);
    for (std::size_t k = 0; k < m; ++k)
      if (map[static_cast<std::size_t>(store.a[k])] >= 0 &&
          map[static_cast<std::size_t>(store.b[k])] >= 0)
        keep.push_back(k);
    field::select(store, keep, m);
    for (std::size_t k = 0; k < keep.size(); ++k) {
      store.a[k] = map[static_cast<std::size_t>(store.a[k])];
      store.b[k] = map[static_cast<std::size_t>(store.b[k])];
    }
    clear_pending();
  }

  /// The elastic energy of the intact bonds (a bond with a ghost end: half).
  [[nodiscard]] double energy(const Bond& model, const std::vector<Motion>& motion) const {
    double be = 0;
    for (index_t k = 0; k < store.size(); ++k)
      if (intact(k)) be += share(motion, k) * model.energy(store, k);
    return be;
  }
  /// The share of bond k's energy terms the simulation books: the mean of its ends' shares.
  [[nodiscard]] double share(const std::vector<Motion>& motion, index_t k) const {
    const auto ku = static_cast<std::size_t>(k);
    const Motion ma = motion[static_cast<std::size_t>(store.a[ku])],
                 mb = motion[static_cast<std::size_t>(store.b[ku])];
    if (ma != Motion::ghost && mb != Motion::ghost) return 1.0;
    return 0.5 * (ledger_share(ma) + ledger_share(mb));
  }
  /// Intact bonds per particle.
  [[nodiscard]] std::vector<int> intact_counts(index_t n) const {
    std::vector<int> c(static_cast<std::size_t>(n), 0);
    for (index_t k = 0; k < store.size(); ++k)
      if (intact(k)) {
        ++c[static_cast<std::size_t>(store.a[static_cast<std::size_t>(k)])];
        ++c[static_cast<std::size_t>(store.b[static_cast<std::size_t>(k)])];
      }
    return c;
  }
  /// Whether an intact bond's loads are not finite.
  [[nodiscard]] bool any_nonfinite(const Bond& model) const {
    for (index_t k = 0; k < store.size(); ++k)
      if (intact(k) && !model.finite(store, k)) return true;
    return false;
  }
  /// The first bond of particle i whose loads are not finite, or -1.
  [[nodiscard]] index_t first_nonfinite(const Bond& model, index_t i) const {
    index_t bad = -1;
    for_each_of(i, [&](index_t k) {
      if (bad < 0 && !model.finite(store, k)) bad = k;
    });
    return bad;
  }

 private:
  std::vector<std::uint8_t> pending_;
  std::vector<S> loads_;
  index_t pending_count_ = 0;
  bool bulk_ = false;
};

/// Bond stage of a simulation without bonds: holds nothing, does nothing.
template <class S, class Bond>
class BondStage<S, Bond, false> {
 public:
  using store_type = typename Bond::store_type;
  [[no_unique_address]] store_type store;
  [[nodiscard]] index_t size() const { return 0; }
  [[nodiscard]] bool intact_between(index_t, index_t) const { return false; }
  template <class F>
  void for_each_of(index_t, F&&) const {}
  [[nodiscard]] std::vector<int> intact_counts(index_t n) const {
    return std::vector<int>(static_cast<std::size_t>(n), 0);
  }
  void clear_pending() {}
  void remap(const std::vector<index_t>&) {}
};

}  // namespace icedem::detail
