#pragma once
// The distributed state gathered on rank 0 in the global order (particles by id, bonds by
// (lower id, higher id)), and its state hash: the walk of Simulation::state_hash over the
// gathered stores, so a run's hash does not depend on how many ranks held it (issue 18,
// must-show 1; docs/distributed.md). Collective calls.
#include <algorithm>
#include <climits>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "bonds.hpp"
#include "exchange.hpp"

namespace icedem::mpi {

namespace detail {
/// Every rank's bytes on rank 0, concatenated in rank order (other ranks: empty); from[r] is
/// where rank r's part begins.
inline std::vector<std::byte> gather_bytes(const std::vector<std::byte>& mine,
                                           std::vector<std::size_t>& from, MPI_Comm comm) {
  const int me = rank_of(comm), n = size_of(comm);
  if (mine.size() > static_cast<std::size_t>(INT_MAX))
    throw SimulationError("gather: more than 2^31 bytes on one rank");
  int len = static_cast<int>(mine.size());
  std::vector<int> lens(static_cast<std::size_t>(n)), offs(static_cast<std::size_t>(n));
  check(MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, comm), "MPI_Gather");
  if (me == 0)
    offsets(lens, from, offs, "gather");
  else
    from.assign(static_cast<std::size_t>(n) + 1, 0);
  std::vector<std::byte> all(me == 0 ? from.back() : 0);
  std::byte dummy{};
  check(MPI_Gatherv(mine.empty() ? &dummy : mine.data(), len, MPI_BYTE,
                    all.empty() ? &dummy : all.data(), lens.data(), offs.data(), MPI_BYTE, 0, comm),
        "MPI_Gatherv");
  return all;
}
}  // namespace detail

/// Every rank's particles on rank 0, sorted by id (an empty store on the other ranks).
template <class S>
ParticleStore<S> gather(const ParticleStore<S>& p, MPI_Comm comm) {
  std::vector<index_t> items(static_cast<std::size_t>(p.size()));
  for (std::size_t k = 0; k < items.size(); ++k) items[k] = static_cast<index_t>(k);
  std::vector<std::byte> mine;
  detail::put_count(mine, p.size());
  field::pack(p, items, mine);
  std::vector<std::size_t> from;
  const auto bytes = detail::gather_bytes(mine, from, comm);
  long long next = p.next_id(), most = 0;  // the id counter: the largest of any rank's
  check(MPI_Reduce(&next, &most, 1, MPI_LONG_LONG, MPI_MAX, 0, comm), "MPI_Reduce");
  ParticleStore<S> all;
  if (rank_of(comm) != 0) return all;
  Traffic t;
  detail::unpack_all(all, bytes, from, t);
  all.permute(detail::id_order(all));
  for (const id_t id : all.id) most = std::max(most, static_cast<long long>(id) + 1);
  all.set_next_id(most);
  return all;
}

/// Every rank's bonds on rank 0, sorted by (ga, gb), their ends indices into `all` (the
/// gathered particles, rank 0); an empty list elsewhere. Every bond's ends must be in `all`.
template <class S, class BS>
RankBonds<BS> gather(const RankBonds<BS>& b, const ParticleStore<S>& all, MPI_Comm comm) {
  std::vector<index_t> items(static_cast<std::size_t>(b.size()));
  for (std::size_t k = 0; k < items.size(); ++k) items[k] = static_cast<index_t>(k);
  std::vector<std::byte> mine;
  detail::pack_bonds(b, items, mine);
  std::vector<std::size_t> from;
  const auto bytes = detail::gather_bytes(mine, from, comm);
  RankBonds<BS> out;
  out.store = b.store;  // for the settings outside the field list (shared section), emptied
  field::select(out.store, std::vector<index_t>{}, static_cast<std::size_t>(b.size()));
  if (rank_of(comm) != 0) return out;
  for (std::size_t r = 0; r + 1 < from.size(); ++r)
    detail::unpack_bonds(out, bytes.data() + from[r], bytes.data() + from[r + 1]);
  detail::sort_bonds(out);
  for (index_t k = 0; k < out.size(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const index_t i = detail::find_id(all, out.ga[ku]), j = detail::find_id(all, out.gb[ku]);
    if (i < 0 || j < 0)
      throw SimulationError("gather: bond (" + std::to_string(out.ga[ku]) + ", " +
                            std::to_string(out.gb[ku]) + ") has an end no rank owns");
    out.store.a[ku] = i;
    out.store.b[ku] = j;
  }
  return out;
}

/// The state hash of the particles and bonds that the ranks hold together: Simulation::
/// state_hash's walk (the particle store's state fields, then the bond store's) over the
/// gathered stores, particles in id order, bonds in (ga, gb) order; the same on every rank.
template <class S, class BS>
std::uint64_t state_hash(const ParticleStore<S>& p, const RankBonds<BS>& b, MPI_Comm comm) {
  const auto all = gather(p, comm);
  const auto bonds = gather(b, all, comm);
  unsigned long long h = 0;
  if (rank_of(comm) == 0) h = field::hash(bonds.store, field::hash(all, 1469598103934665603ull));
  check(MPI_Bcast(&h, 1, MPI_UNSIGNED_LONG_LONG, 0, comm), "MPI_Bcast");
  return h;
}

}  // namespace icedem::mpi
