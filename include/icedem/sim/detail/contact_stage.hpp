#pragma once
// The contact stage: sphere-sphere contacts between spheres that no intact bond joins. It owns
// the neighbour list (rebuilt by the broadphase with the tangential histories carried over),
// the list of active pairs and its edge colouring, and the pairs whose bond broke since the
// last rebuild.
//
// Determinism: active pairs are scattered colour by colour (no two pairs of a colour share a
// particle), the broken pairs serially in break order. With ContactSumOrder::by_pair
// (compute's by_pair) each pair's loads go to a per-entry buffer and each particle sums its
// entries in ascending index of the other sphere: an order that no rebuild, colouring or split
// of the list changes (the list then keeps the bonded pairs in reach, inactive, so that a pair
// whose bond breaks has its entry at once).
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "../../bond/coloring.hpp"
#include "../../broadphase/neighbor_list.hpp"
#include "../../contact/contact_law.hpp"
#include "../../core/parallel.hpp"
#include "../../particles/particle_store.hpp"
#include "../energy.hpp"

namespace icedem::detail {

template <class S>
class ContactStage {
 public:
  /// A pair whose bond broke since the last rebuild, with its neighbour entry where the list
  /// has the pair (contacts acting beside bonds), else -1 and a tangential history of its own.
  struct BrokenPair {
    index_t i, j, entry;
    Vec3<S> h = Vec3<S>::Zero();
    [[nodiscard]] S* history(Mat3X<S>& hist) {
      return entry >= 0 ? hist.col(static_cast<Eigen::Index>(entry)).data() : h.data();
    }
  };
  NeighborList nl;                           ///< pairs in reach that a contact may act on
  Mat3X<S> hist;                             ///< tangential spring per neighbour entry
  std::vector<index_t> row;                  ///< the lower index of each entry
  std::vector<index_t> act_u, act_v, act_e;  ///< active pairs (not bonded) and their entries
  std::vector<index_t> color_offset{0}, order;
  std::vector<BrokenPair> broken;
  std::vector<std::uint8_t> listed;  ///< entry e is in the active lists (act_e)
  /// The list holds every bonded pair in reach as well (built for the by-pair order): a pair
  /// whose bond breaks then always has its entry, or is out of reach until the next rebuild.
  bool keeps_bonded = false;
  index_t active = 0;  ///< pairs in contact, last step
  double elastic = 0;  ///< elastic energy of the contacts, last step [J]

  /// New neighbour list from the broadphase, without the pairs skip(i, j) excludes (an intact
  /// bond joins them: a bonded sheet's list and histories shrink to its free pairs); histories
  /// carried over by (i, j), from the old entries and from the broken pairs' columns.
  /// keep_skipped: the excluded pairs stay in the list, inactive (the by-pair order).
  template <class Broadphase, class Skip>
  void rebuild(Broadphase& bp, const ParticleStore<S>& p, S skin, Skip&& skip,
               bool keep_skipped = false) {
    const index_t n = p.size();
    NeighborList fresh;
    bp.build(p.x, p.radius, skin, fresh);
    std::vector<std::uint8_t> keep;
    excluded(fresh, n, skip, keep);
    if (!keep_skipped) compact(fresh, n, keep);
    const std::size_t e = fresh.nbr.size();
    Mat3X<S> h = Mat3X<S>::Zero(3, static_cast<Eigen::Index>(e));
    row.resize(e);
    ICEDEM_OMP_FOR(n)
    for (index_t i = 0; i < n; ++i) {
      const auto b0 = static_cast<std::size_t>(fresh.offset[static_cast<std::size_t>(i)]);
      const auto b1 = static_cast<std::size_t>(fresh.offset[static_cast<std::size_t>(i) + 1]);
      for (std::size_t q = b0; q < b1; ++q) row[q] = i;
      if (static_cast<std::size_t>(i) + 1 >= nl.offset.size()) continue;
      // merge the sorted old and new rows
      auto o = static_cast<std::size_t>(nl.offset[static_cast<std::size_t>(i)]);
      const auto o1 = static_cast<std::size_t>(nl.offset[static_cast<std::size_t>(i) + 1]);
      for (std::size_t q = b0; q < b1 && o < o1; ++q) {
        while (o < o1 && nl.nbr[o] < fresh.nbr[q]) ++o;
        if (o < o1 && nl.nbr[o] == fresh.nbr[q])
          h.col(static_cast<Eigen::Index>(q)) = hist.col(static_cast<Eigen::Index>(o));
      }
    }
    for (auto& b : broken)
      if (const index_t q = find(fresh, b.i, b.j); q >= 0)
        h.col(static_cast<Eigen::Index>(q)) = Eigen::Map<const Vec3<S>>(b.history(hist));
    broken.clear();
    nl = std::move(fresh);
    hist = std::move(h);
    // every entry is active now unless the excluded pairs stay (keep_skipped); a list restored
    // from a version 3 or 4 checkpoint may still have inactive ones until this rebuild
    if (keep_skipped) {
      act_u.clear(), act_v.clear(), act_e.clear();
      for (std::size_t q = 0; q < e; ++q)
        if (keep[q]) {
          act_u.push_back(row[q]);
          act_v.push_back(nl.nbr[q]);
          act_e.push_back(static_cast<index_t>(q));
        }
    } else {
      act_u = row;
      act_v = nl.nbr;
      act_e.resize(e);
      std::iota(act_e.begin(), act_e.end(), index_t{0});
    }
    keeps_bonded = keep_skipped;
    // the previous list and the colouring masks are scratch of the rebuild: they go out of
    // scope here (docs/performance.md)
    prepared(n);
  }
  /// Particles were removed: map[i] is particle i's new index, or -1; n_new particles remain.
  /// The neighbour list keeps the pairs of remaining particles with their histories, and the
  /// broken pairs of remaining particles theirs (the next rebuild carries them over); the
  /// active lists wait for that rebuild.
  void remap(const std::vector<index_t>& map, index_t n_new) {
    NeighborList out;
    out.offset.assign(static_cast<std::size_t>(n_new) + 1, 0);
    std::vector<Eigen::Index> cols;
    const index_t rows = nl.rows();
    for (index_t i = 0; i < rows; ++i) {
      const index_t ni = map[static_cast<std::size_t>(i)];
      if (ni < 0) continue;
      for (index_t q = nl.offset[static_cast<std::size_t>(i)];
           q < nl.offset[static_cast<std::size_t>(i) + 1]; ++q) {
        const index_t nj = map[static_cast<std::size_t>(nl.nbr[static_cast<std::size_t>(q)])];
        if (nj < 0) continue;
        out.nbr.push_back(nj);  // ascending still: the map keeps the order
        cols.push_back(static_cast<Eigen::Index>(q));
      }
      out.offset[static_cast<std::size_t>(ni) + 1] = static_cast<index_t>(out.nbr.size());
    }
    for (std::size_t i = 1; i < out.offset.size(); ++i)
      out.offset[i] = std::max(out.offset[i], out.offset[i - 1]);
    Mat3X<S> h(3, static_cast<Eigen::Index>(cols.size()));
    for (std::size_t q = 0; q < cols.size(); ++q)
      h.col(static_cast<Eigen::Index>(q)) = hist.col(cols[q]);
    std::vector<BrokenPair> kept;
    for (auto& b : broken) {
      const index_t ni = map[static_cast<std::size_t>(b.i)],
                    nj = map[static_cast<std::size_t>(b.j)];
      if (ni < 0 || nj < 0) continue;
      const index_t q = find(out, ni, nj);
      kept.push_back({ni, nj, q, Eigen::Map<const Vec3<S>>(b.history(hist))});
    }
    nl = std::move(out);
    hist = std::move(h);
    broken = std::move(kept);
    act_u.clear(), act_v.clear(), act_e.clear(), row.clear();
    color_offset.assign(1, 0);
    order.clear();
    prepared(n_new);
  }
  /// What follows from the list and its active entries (after a rebuild, a remap or a restore):
  /// the edge colouring of the active pairs, the entries' flags, the by-pair gather's
  /// adjacency (built when first needed).
  void prepared(index_t n) {
    std::vector<std::uint64_t> mask;
    std::vector<std::uint8_t> colors;
    color_pairs(n, act_u, act_v, color_offset, order, mask, colors);
    listed.assign(nl.nbr.size(), 0);
    for (const index_t e : act_e) listed[static_cast<std::size_t>(e)] = 1;
    touch_.assign(nl.nbr.size(), 0);
    adj_valid_ = false;
  }
  /// The pair (a, b) lost its bond: a contact candidate at once, without a rebuild (its
  /// neighbour entry where the list has the pair, as when contacts act beside bonds; else a
  /// history of its own, from zero). A pair out of reach costs a distance check until the next
  /// rebuild.
  void broke(index_t a, index_t b) { broken.push_back({a, b, find(nl, a, b)}); }
  /// Elastic energy of the contact a pair (i, j) forms at its present overlap, from rest and
  /// without tangential history (0 apart): what a pair whose bond broke in compression holds
  /// the moment its contact first acts.
  template <class Law>
  [[nodiscard]] static double born_elastic(const Law& law, const ParticleStore<S>& p, index_t i,
                                           index_t j) {
    const Vec3<S> d = p.x.col(j) - p.x.col(i);
    const S rsum = p.radius[i] + p.radius[j];
    const S d2 = dot3(d, d);
    if (d2 >= rsum * rsum) return 0.0;
    const S L = std::sqrt(d2);
    const S im = p.inv_mass[i] + p.inv_mass[j];
    const S meff = im > S(0) ? S(1) / im : p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
    Vec3<S> h = Vec3<S>::Zero();
    const ContactForce<S> cf = law(rsum - L, S(0), Vec3<S>(d / L), Vec3<S>::Zero(), meff,
                                   p.radius[i] * p.radius[j] / rsum, S(0), h);
    return static_cast<double>(cf.elastic);
  }

  /// Every active contact's loads, colour by colour, then the broken pairs in break order
  /// (by_pair: into the per-entry buffer, then summed per particle, compute_by_pair).
  /// Bonded(i, j) says whether an intact bond joins i and j (with compress_only: such a pair
  /// keeps a normal compression contact beside its bond, no friction).
  template <bool Energy, class Law, class Bonded>
  void compute(const Law& law, ParticleStore<S>& p, const Mat3X<S>& vpred, S dt, bool pred,
               bool compress_only, Bonded&& bonded, EnergyLedger& ledger, bool by_pair = false) {
    if (by_pair) {
      compute_by_pair<Energy>(law, p, vpred, dt, pred, compress_only, bonded, ledger);
      return;
    }
    const index_t ncol = static_cast<index_t>(color_offset.size()) - 1;
    StageSums tot;
    for (index_t c = 0; c < ncol; ++c) {
      const index_t b0 = color_offset[static_cast<std::size_t>(c)],
                    b1 = color_offset[static_cast<std::size_t>(c) + 1];
      parallel_accumulate(
          b1 - b0 >= parallel_threshold, b0, b1, tot,
          [&](std::int64_t q, StageSums& acc) ICEDEM_LAMBDA_INLINE {
            const auto a = static_cast<std::size_t>(order[static_cast<std::size_t>(q)]);
            Sums sum;
            entry<Energy, false>(law, p, vpred, act_u[a], act_v[a], act_e[a],
                                 hist.col(static_cast<Eigen::Index>(act_e[a])).data(), dt, pred,
                                 compress_only, bonded, sum);
            acc.el += sum.el, acc.dv += sum.dv, acc.df += sum.df, acc.count += sum.active;
          });
    }
    // pairs whose bond broke since the last rebuild, serially in break order (deterministic);
    // the next rebuild puts them into the coloured lists with their history. One whose entry
    // is active already (a contact beside its bond) was computed above.
    Sums extra;
    for (auto& b : broken)
      if (!(b.entry >= 0 && listed[static_cast<std::size_t>(b.entry)]))
        entry<Energy, false>(law, p, vpred, b.i, b.j, b.entry, b.history(hist), dt, pred,
                             compress_only, bonded, extra);
    finish<Energy>(tot, extra, ledger);
  }

  /// The tangential history of every contact that has one (not zero), by pair (i < j).
  struct PairHistory {
    index_t i, j;
    Vec3<S> h;
  };
  [[nodiscard]] std::vector<PairHistory> histories() const {
    std::vector<PairHistory> out;
    for (std::size_t e = 0; e < nl.nbr.size(); ++e) {
      const auto c = static_cast<Eigen::Index>(e);
      if (!hist.col(c).isZero(0)) out.push_back({row[e], nl.nbr[e], hist.col(c)});
    }
    for (const auto& b : broken)
      if (b.entry < 0 && !b.h.isZero(0)) out.push_back({b.i, b.j, b.h});
    std::sort(out.begin(), out.end(), [](const PairHistory& x, const PairHistory& y) {
      return x.i != y.i ? x.i < y.i : x.j < y.j;
    });
    return out;
  }
  /// Whether the list has the pair (i < j).
  [[nodiscard]] bool has(index_t i, index_t j) const { return find(nl, i, j) >= 0; }
  /// Sets the tangential history of pair (i < j) in the list; false if the list lacks it.
  bool set_history(index_t i, index_t j, const Vec3<S>& h) {
    const index_t q = find(nl, i, j);
    if (q < 0) return false;
    hist.col(static_cast<Eigen::Index>(q)) = h;
    return true;
  }

 private:
  struct Sums {
    double el = 0, dv = 0, df = 0;
    index_t active = 0;
  };
  std::vector<index_t> adj_off_, adj_;  ///< per particle: 2 entry + (1 if it is the higher end)
  std::vector<S> buf_;                  ///< per entry: force on the higher end, contact point
  std::vector<std::uint8_t> touch_;     ///< entry e touched in its last computation
  bool adj_valid_ = false;

  template <bool Energy>
  void finish(const StageSums& tot, const Sums& extra, EnergyLedger& ledger) {
    active = static_cast<index_t>(tot.count) + extra.active;
    if constexpr (Energy) {
      elastic = tot.el + extra.el;
      ledger.dissipated_viscous += tot.dv + extra.dv;
      ledger.dissipated_friction += tot.df + extra.df;
    }
  }

  /// The by-pair order: every active entry and broken pair writes its loads into buf_, then
  /// each particle sums the entries that touch, in ascending index of the other sphere.
  template <bool Energy, class Law, class Bonded>
  void compute_by_pair(const Law& law, ParticleStore<S>& p, const Mat3X<S>& vpred, S dt, bool pred,
                       bool compress_only, Bonded&& bonded, EnergyLedger& ledger) {
    const index_t n = p.size();
    if (!adj_valid_) build_adjacency(n);
    buf_.resize(6 * nl.nbr.size());
    const auto na = static_cast<index_t>(act_e.size());
    StageSums tot;
    parallel_accumulate(na >= parallel_threshold, 0, na, tot,
                        [&](std::int64_t q, StageSums& acc) ICEDEM_LAMBDA_INLINE {
                          const auto a = static_cast<std::size_t>(q);
                          Sums sum;
                          entry<Energy, true>(law, p, vpred, act_u[a], act_v[a], act_e[a],
                                              hist.col(static_cast<Eigen::Index>(act_e[a])).data(),
                                              dt, pred, compress_only, bonded, sum);
                          acc.el += sum.el, acc.dv += sum.dv, acc.df += sum.df,
                              acc.count += sum.active;
                        });
    Sums extra;
    for (auto& b : broken) {
      if (b.entry >= 0) {
        if (!listed[static_cast<std::size_t>(b.entry)])
          entry<Energy, true>(law, p, vpred, b.i, b.j, b.entry, b.history(hist), dt, pred,
                              compress_only, bonded, extra);
        continue;
      }
      // out of reach at the last rebuild (the list keeps the bonded pairs: the simulation
      // rebuilds one that does not before this order is used), so it cannot touch before the
      // next one, no sphere moving half the skin in between: nothing to sum
      Sums none;
      entry<Energy, true>(law, p, vpred, b.i, b.j, -1, b.history(hist), dt, pred, compress_only,
                          bonded, none);
      if (none.active != 0)
        throw SimulationError("contact stage: the pair (" + std::to_string(b.i) + ", " +
                              std::to_string(b.j) +
                              ") touches but was out of the neighbour list's reach");
      extra.df += none.df;
    }
    const index_t* const off = adj_off_.data();
    const index_t* const adj = adj_.data();
    const std::uint8_t* const touch = touch_.data();
    const S* const L = buf_.data();
    parallel_for(n >= parallel_threshold, 0, n, [&](std::int64_t ii) ICEDEM_LAMBDA_INLINE {
      const auto i = static_cast<index_t>(ii);
      const Vec3<S> xi = p.x.col(i);
      Vec3<S> f = Vec3<S>::Zero(), t = Vec3<S>::Zero();
      for (index_t q = off[i]; q < off[i + 1]; ++q) {
        const auto e = static_cast<std::size_t>(adj[static_cast<std::size_t>(q)]);
        const std::size_t k = e >> 1;
        if (!touch[k]) continue;
        const Vec3<S> fj(L[6 * k], L[6 * k + 1], L[6 * k + 2]);
        const Vec3<S> r = Vec3<S>(L[6 * k + 3], L[6 * k + 4], L[6 * k + 5]) - xi;
        if (e & 1) {
          f += fj;
          t += cross3(r, fj);
        } else {
          f -= fj;
          t -= cross3(r, fj);
        }
      }
      p.f.col(i) += f;
      p.torque.col(i) += t;
    });
    finish<Energy>(tot, extra, ledger);
  }
  /// Each particle's entries, those with a lower other sphere first (from the rows above it,
  /// in row order), then its own row: ascending index of the other sphere.
  void build_adjacency(index_t n) {
    const std::size_t E = nl.nbr.size();
    adj_off_.assign(static_cast<std::size_t>(n) + 1, 0);
    for (std::size_t e = 0; e < E; ++e) {
      ++adj_off_[static_cast<std::size_t>(row[e]) + 1];
      ++adj_off_[static_cast<std::size_t>(nl.nbr[e]) + 1];
    }
    for (std::size_t i = 1; i < adj_off_.size(); ++i) adj_off_[i] += adj_off_[i - 1];
    std::vector<index_t> at(adj_off_.begin(), adj_off_.end() - 1);
    adj_.resize(2 * E);
    for (std::size_t e = 0; e < E; ++e) {  // rows ascending: the lower others in order
      const auto j = static_cast<std::size_t>(nl.nbr[e]);
      adj_[static_cast<std::size_t>(at[j]++)] = 2 * static_cast<index_t>(e) + 1;
    }
    for (std::size_t e = 0; e < E; ++e) {  // then each row's own entries, ascending
      const auto i = static_cast<std::size_t>(row[e]);
      adj_[static_cast<std::size_t>(at[i]++)] = 2 * static_cast<index_t>(e);
    }
    adj_valid_ = true;
  }
  /// The entry of pair (a < b) in list l, or -1.
  static index_t find(const NeighborList& l, index_t a, index_t b) {
    if (static_cast<std::size_t>(a) + 1 >= l.offset.size()) return -1;
    const auto r0 = l.nbr.begin() + l.offset[static_cast<std::size_t>(a)];
    const auto r1 = l.nbr.begin() + l.offset[static_cast<std::size_t>(a) + 1];
    const auto it = std::lower_bound(r0, r1, b);
    return it != r1 && *it == b ? static_cast<index_t>(it - l.nbr.begin()) : index_t{-1};
  }
  /// The share of pair (i, j)'s energy terms the simulation books: the mean of its spheres'.
  static double share(const ParticleStore<S>& p, index_t i, index_t j) {
    const Motion mi = p.motion[static_cast<std::size_t>(i)],
                 mj = p.motion[static_cast<std::size_t>(j)];
    if (mi != Motion::ghost && mj != Motion::ghost) return 1.0;
    return 0.5 * (ledger_share(mi) + ledger_share(mj));
  }
  /// keep[q] = !skip(i, j) for every entry q of l (on the team).
  template <class Skip>
  static void excluded(const NeighborList& l, index_t n, Skip&& skip,
                       std::vector<std::uint8_t>& keep) {
    keep.resize(l.nbr.size());
    ICEDEM_OMP_FOR(n)
    for (index_t i = 0; i < n; ++i)
      for (index_t q = l.offset[static_cast<std::size_t>(i)];
           q < l.offset[static_cast<std::size_t>(i) + 1]; ++q)
        keep[static_cast<std::size_t>(q)] = !skip(i, l.nbr[static_cast<std::size_t>(q)]);
  }
  /// Removes the entries keep does not keep from l, in place, in one pass, keeping the rows
  /// sorted; keep ends all ones.
  static void compact(NeighborList& l, index_t n, std::vector<std::uint8_t>& keep) {
    std::size_t w = 0, q = 0;
    for (index_t i = 0; i < n; ++i) {
      const auto end = static_cast<std::size_t>(l.offset[static_cast<std::size_t>(i) + 1]);
      for (; q < end; ++q)
        if (keep[q]) l.nbr[w++] = l.nbr[q];
      l.offset[static_cast<std::size_t>(i) + 1] = static_cast<index_t>(w);
    }
    l.nbr.resize(w);
    l.nbr.shrink_to_fit();
    keep.assign(w, 1);
  }
  /// One contact (neighbour entry e between i < j, or -1): scatters its loads, or (ByPair)
  /// writes them into the entry's buffer and marks whether it touches.
  template <bool Energy, bool ByPair, class Law, class Bonded>
  ICEDEM_INLINE void entry(const Law& law, ParticleStore<S>& p, const Mat3X<S>& vpred, index_t i,
                           index_t j, index_t e, S* const hp, S dt, bool pred, bool compress_only,
                           Bonded&& bonded, Sums& sum) {
    if constexpr (ByPair)
      if (e >= 0) touch_[static_cast<std::size_t>(e)] = 0;
    const Vec3<S> d = p.x.col(j) - p.x.col(i);
    const S rsum = p.radius[i] + p.radius[j];
    const S d2 = dot3(d, d);
    if (d2 >= rsum * rsum) {
      Eigen::Map<Vec3<S>> hm(hp);
      if constexpr (Energy)
        sum.df += share(p, i, j) * static_cast<double>(law.separation_energy(Vec3<S>(hm)));
      hm.setZero();
      return;
    }
    const S L = std::sqrt(d2);
    const Vec3<S> n = d / L;
    const S delta = rsum - L;
    const Vec3<S> xc = p.x.col(i) + (p.radius[i] - S(0.5) * delta) * n;
    const Vec3<S> ri = xc - p.x.col(i), rj = xc - p.x.col(j);
    const Vec3<S> vrel =
        (p.v.col(j) + cross3(p.omega.col(j), rj)) - (p.v.col(i) + cross3(p.omega.col(i), ri));
    const S vn = dot3(vrel, n);
    const Vec3<S> vt = vrel - vn * n;
    const S vn_end = pred ? dot3(Vec3<S>(vpred.col(j) - vpred.col(i)), n) : vn;
    const S im = p.inv_mass[i] + p.inv_mass[j];
    const S meff = im > S(0) ? S(1) / im : p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
    const S reff = p.radius[i] * p.radius[j] / rsum;
    Vec3<S> h = Eigen::Map<const Vec3<S>>(hp);
    ContactForce<S> cf = law(delta, -vn_end, n, vt, meff, reff, dt, h);
    if (compress_only && bonded(i, j)) {  // beside a bond: normal compression only
      cf.ft.setZero();
      h.setZero();
    }
    Eigen::Map<Vec3<S>> hout(hp);
    hout = h;
    const Vec3<S> fj = cf.fn * n + cf.ft;
    if constexpr (ByPair) {
      if (e >= 0) {
        S* const l = buf_.data() + 6 * static_cast<std::size_t>(e);
        l[0] = fj.x(), l[1] = fj.y(), l[2] = fj.z();
        l[3] = xc.x(), l[4] = xc.y(), l[5] = xc.z();
        touch_[static_cast<std::size_t>(e)] = 1;
      }
    } else {
      p.f.col(i) -= fj;
      p.f.col(j) += fj;
      p.torque.col(i) -= cross3(ri, fj);
      p.torque.col(j) += cross3(rj, fj);
    }
    ++sum.active;
    if constexpr (Energy) {
      const double w = share(p, i, j);
      sum.el += w * static_cast<double>(cf.elastic);
      sum.dv += w * static_cast<double>(cf.dissipated_viscous);
      sum.df += w * static_cast<double>(cf.dissipated_friction);
    }
  }
};

}  // namespace icedem::detail
