#pragma once
// Bonds across MPI ranks (docs/distributed.md): a bond lives on the rank that owns its
// lower-id end, carries the global ids of both ends, and moves with that end; the bonds of a
// rank are sorted by (lower id, higher id), the global bond order, so a particle's bonds are
// summed in the same order on any rank count (SimulationOptions::bond_sum_order = by_bond).
// After each halo build, resolve() points the bond ends at the rank's owned particles and its
// ghosts, and refuses a bond whose far end is in neither (the "bond atoms missing" of codes
// whose ghost cutoff is shorter than a bond) with the numbers that explain it.
//
// Needs MPI (link icedem::mpi); migrate() is collective, resolve() is local.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "../bond/concept.hpp"
#include "exchange.hpp"

namespace icedem::mpi {

/// A rank's bonds: those whose lower-id end it owns, sorted by (ga, gb). After resolve(),
/// store.a and store.b index the rank's owned particles [0, n) followed by its ghosts.
/// Settings a store keeps outside its field list (the parallel bond's shared section) must be
/// the same on every rank: they do not travel.
template <class BS>
struct RankBonds {
  BS store;
  std::vector<id_t> ga, gb;  ///< global ids of the ends, ga < gb
  [[nodiscard]] index_t size() const noexcept { return static_cast<index_t>(ga.size()); }
};

namespace detail {
/// Index of global id `id` in p (sorted by id), or -1.
template <class S>
index_t find_id(const ParticleStore<S>& p, id_t id) {
  const auto it = std::lower_bound(p.id.begin(), p.id.end(), id);
  return it != p.id.end() && *it == id ? static_cast<index_t>(it - p.id.begin()) : index_t{-1};
}
/// Sorts the bonds by (ga, gb); returns the permutation (new k holds old perm[k]).
/// The bonds `keep` of r.
template <class BS>
RankBonds<BS> subset(const RankBonds<BS>& r, const std::vector<index_t>& keep) {
  RankBonds<BS> out;
  out.store = r.store;
  field::select(out.store, keep, static_cast<std::size_t>(r.size()));
  for (const index_t k : keep) {
    out.ga.push_back(r.ga[static_cast<std::size_t>(k)]);
    out.gb.push_back(r.gb[static_cast<std::size_t>(k)]);
  }
  return out;
}
template <class BS>
std::vector<index_t> sort_bonds(RankBonds<BS>& r) {
  std::vector<index_t> perm(r.ga.size());
  std::iota(perm.begin(), perm.end(), index_t{0});
  std::sort(perm.begin(), perm.end(), [&](index_t x, index_t y) {
    const auto xu = static_cast<std::size_t>(x), yu = static_cast<std::size_t>(y);
    return r.ga[xu] != r.ga[yu] ? r.ga[xu] < r.ga[yu] : r.gb[xu] < r.gb[yu];
  });
  field::permute(r.store, perm);
  std::vector<id_t> a(perm.size()), b(perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k)
    a[k] = r.ga[static_cast<std::size_t>(perm[k])], b[k] = r.gb[static_cast<std::size_t>(perm[k])];
  r.ga = std::move(a);
  r.gb = std::move(b);
  return perm;
}
/// sort_bonds, and a per-bond vector along with them.
template <class BS, class T>
void sort_bonds_with(RankBonds<BS>& r, std::vector<T>& along) {
  const auto perm = sort_bonds(r);
  std::vector<T> t(perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k) t[k] = along[static_cast<std::size_t>(perm[k])];
  along = std::move(t);
}
}  // namespace detail

namespace detail {
/// Appends one message of bonds to m: the count, the two global ids of each, then the store's
/// fields (field::pack).
template <class BS>
void pack_bonds(const RankBonds<BS>& b, const std::vector<index_t>& items,
                std::vector<std::byte>& m) {
  put_count(m, static_cast<std::int64_t>(items.size()));
  for (const index_t k : items)
    for (const id_t id : {b.ga[static_cast<std::size_t>(k)], b.gb[static_cast<std::size_t>(k)]}) {
      const std::size_t o = m.size();
      m.resize(o + sizeof id);
      std::memcpy(m.data() + o, &id, sizeof id);
    }
  field::pack(b.store, items, m);
}
/// Appends the bonds of one message [in, end) that pack_bonds wrote to `into`; returns their
/// number.
template <class BS>
std::size_t unpack_bonds(RankBonds<BS>& into, const std::byte* in, const std::byte* end) {
  const auto c = static_cast<std::size_t>(get_count(in, end));
  if (static_cast<std::size_t>(end - in) < 2 * c * sizeof(id_t))
    throw FormatError("mpi bonds: a bond message ends inside its ids");
  for (std::size_t k = 0; k < c; ++k) {
    id_t x = 0, y = 0;
    std::memcpy(&x, in, sizeof x);
    std::memcpy(&y, in + sizeof x, sizeof y);
    in += 2 * sizeof x;
    into.ga.push_back(x), into.gb.push_back(y);
  }
  field::unpack_append(into.store, into.ga.size() - c, c, in, end);
  if (in != end) throw FormatError("mpi bonds: a bond message has bytes past its items");
  return c;
}
/// Sends the bonds lists[r] of `b` (both global ids and every field of the store) to rank r
/// and appends what arrives to `into`, in rank order (unsorted). Collective.
template <class BS>
void send_bonds(const RankBonds<BS>& b, const std::vector<std::vector<index_t>>& lists,
                RankBonds<BS>& into, Traffic& t, MPI_Comm comm) {
  std::vector<std::vector<std::byte>> out(lists.size());
  for (std::size_t r = 0; r < lists.size(); ++r) {
    const auto& g = lists[r];
    if (g.empty()) continue;
    auto& m = out[r];
    pack_bonds(b, g, m);
    t.items_sent += static_cast<std::int64_t>(g.size());
    t.bytes_sent += static_cast<std::int64_t>(m.size());
    ++t.messages_sent;
  }
  std::vector<std::size_t> from;
  const auto recv = all_to_all(out, from, comm);
  for (std::size_t r = 0; r + 1 < from.size(); ++r) {
    if (from[r + 1] == from[r]) continue;
    t.items_received += static_cast<std::int64_t>(
        unpack_bonds(into, recv.data() + from[r], recv.data() + from[r + 1]));
  }
  t.bytes_received += static_cast<std::int64_t>(recv.size());
}
}  // namespace detail

/// This rank's share of a bond list that every rank holds whole (a scene built the same way
/// on every rank): the bonds of `all`, whose ends index `p_all`, with their lower-id end in
/// sub-domain `rank` of d.
template <class S, class BS>
RankBonds<BS> own_bonds(const BS& all, const ParticleStore<S>& p_all,
                        const domain::Decomposition& d, int rank) {
  RankBonds<BS> r;
  r.store = all;
  std::vector<index_t> keep;
  for (index_t k = 0; k < all.size(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const index_t i = all.a[ku], j = all.b[ku];
    const id_t ia = p_all.id[static_cast<std::size_t>(i)],
               ib = p_all.id[static_cast<std::size_t>(j)];
    const index_t lo = ia < ib ? i : j;
    if (d.owner(p_all.x.col(lo).template cast<double>()) != rank) continue;
    keep.push_back(k);
    r.ga.push_back(std::min(ia, ib));
    r.gb.push_back(std::max(ia, ib));
  }
  field::select(r.store, keep, static_cast<std::size_t>(all.size()));
  detail::sort_bonds(r);
  return r;
}

/// Migrates the particles (mpi::migrate) and each bond to the new owner of its lower-id end,
/// with every field of the bond store; then sorts the bonds by (ga, gb). p must hold the
/// lower-id end of every bond in `bonds`, sorted by id (as migrate leaves it). Collective.
template <class S, class BS>
Traffic migrate(ParticleStore<S>& p, RankBonds<BS>& bonds, const domain::Decomposition& d,
                MPI_Comm comm) {
  const int me = rank_of(comm), n = size_of(comm);
  if (!std::is_sorted(p.id.begin(), p.id.end()))
    throw InputError("migrate: the particles are not sorted by id (migrate them once first)");
  std::vector<std::vector<index_t>> go(static_cast<std::size_t>(n));
  std::vector<index_t> keep;
  for (index_t k = 0; k < bonds.size(); ++k) {
    const id_t lo = bonds.ga[static_cast<std::size_t>(k)];
    const index_t i = detail::find_id(p, lo);
    if (i < 0)
      throw SimulationError("migrate: bond (" + std::to_string(lo) + ", " +
                            std::to_string(bonds.gb[static_cast<std::size_t>(k)]) +
                            ") is on rank " + std::to_string(me) +
                            ", which does not own its lower-id end");
    const int o = d.owner(detail::position(p, i));
    (o == me ? keep : go[static_cast<std::size_t>(o)]).push_back(k);
  }
  RankBonds<BS> kept;
  kept.store = bonds.store;
  field::select(kept.store, keep, static_cast<std::size_t>(bonds.size()));
  for (const index_t k : keep)
    kept.ga.push_back(bonds.ga[static_cast<std::size_t>(k)]),
        kept.gb.push_back(bonds.gb[static_cast<std::size_t>(k)]);
  Traffic t;
  detail::send_bonds(bonds, go, kept, t, comm);
  bonds = std::move(kept);
  detail::sort_bonds(bonds);
  t += mpi::migrate(p, d, comm);
  return t;
}

/// Points every bond's ends at the rank's particles: owned p (sorted by id) [0, n), then the
/// ghosts (sorted by id) [n, n + g). A bond whose higher-id end is neither is refused with a
/// SimulationError that names the bond, the rank and the halo width: the halo must be wider
/// (domain::check_halo).
template <class S, class BS>
void resolve(RankBonds<BS>& bonds, const ParticleStore<S>& p, const ParticleStore<S>& ghosts,
             double halo, int rank) {
  const index_t n = p.size();
  for (index_t k = 0; k < bonds.size(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const index_t i = detail::find_id(p, bonds.ga[ku]);
    if (i < 0)
      throw SimulationError("resolve: rank " + std::to_string(rank) + " holds bond (" +
                            std::to_string(bonds.ga[ku]) + ", " + std::to_string(bonds.gb[ku]) +
                            ") but does not own particle " + std::to_string(bonds.ga[ku]) +
                            " (migrate the bonds with the particles)");
    index_t j = detail::find_id(p, bonds.gb[ku]);
    if (j < 0) {
      const index_t g = detail::find_id(ghosts, bonds.gb[ku]);
      if (g < 0)
        throw SimulationError(
            "resolve: bond (" + std::to_string(bonds.ga[ku]) + ", " + std::to_string(bonds.gb[ku]) +
            ") on rank " + std::to_string(rank) + ": particle " + std::to_string(bonds.gb[ku]) +
            " is neither owned nor a ghost here; the halo (" + domain::detail::g6(halo) +
            " m) must cover the longest bond + the contact range + the skin "
            "(domain::check_halo)");
      j = n + g;
    }
    bonds.store.a[ku] = i;
    bonds.store.b[ku] = j;
  }
}

}  // namespace icedem::mpi
