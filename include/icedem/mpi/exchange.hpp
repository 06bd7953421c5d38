#pragma once
// Moving particles between MPI ranks (docs/distributed.md): migration of the particles whose
// owner changed, with every field the particle store declares (core/field_pack.hpp), and the
// halo: each rank's ghosts (the particles of other ranks within the halo width of its
// sub-domain), built once per neighbour-list rebuild and refreshed every step. Everything is
// sorted by global id on arrival, so what a rank holds depends on the decomposition only, not
// on where the particles were before or in which order messages came.
//
// Needs MPI (link icedem::mpi). Collective calls: every rank of the communicator calls them in
// the same order.
// the C API only (Open MPI's and MPICH's deprecated C++ bindings are not needed, and theirs
// do not compile warning-free)
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/field_pack.hpp"
#include "../domain/decomposition.hpp"
#include "../particles/particle_store.hpp"

namespace icedem::mpi {

/// Throws SimulationError naming the call when an MPI call fails.
inline void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char msg[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, msg, &len);
    throw SimulationError(std::string(what) + ": " +
                          std::string(msg, static_cast<std::size_t>(len)));
  }
}
inline int rank_of(MPI_Comm comm) {
  int r = 0;
  check(MPI_Comm_rank(comm, &r), "MPI_Comm_rank");
  return r;
}
inline int size_of(MPI_Comm comm) {
  int n = 0;
  check(MPI_Comm_size(comm, &n), "MPI_Comm_size");
  return n;
}

/// Collective: when any rank's `error` is not empty, every rank throws a SimulationError with
/// the message of the lowest such rank (prefixed by its number), so that no rank is left
/// waiting in a collective call the others have left.
inline void agree_or_throw(const std::string& error, MPI_Comm comm) {
  const int me = rank_of(comm);
  int mine = error.empty() ? INT_MAX : me, first = INT_MAX;
  check(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm), "MPI_Allreduce");
  if (first == INT_MAX) return;
  int len = me == first ? static_cast<int>(error.size()) : 0;
  check(MPI_Bcast(&len, 1, MPI_INT, first, comm), "MPI_Bcast");
  std::string msg = me == first ? error : std::string(static_cast<std::size_t>(len), ' ');
  check(MPI_Bcast(msg.data(), len, MPI_CHAR, first, comm), "MPI_Bcast");
  throw SimulationError("rank " + std::to_string(first) + ": " + msg);
}

/// Traffic of one exchange on this rank.
struct Traffic {
  std::int64_t items_sent = 0, items_received = 0;
  std::int64_t bytes_sent = 0, bytes_received = 0;
  int messages_sent = 0;  ///< ranks this one sent a non-empty message to
  Traffic& operator+=(const Traffic& o) {
    items_sent += o.items_sent, items_received += o.items_received;
    bytes_sent += o.bytes_sent, bytes_received += o.bytes_received;
    messages_sent += o.messages_sent;
    return *this;
  }
};

namespace detail {
/// from[r] = the sum of counts[0..r) (from[n] the total) and displs[r] = from[r] as MPI's int
/// displacements; refused when the total passes 2^31 bytes (`what` names the call).
inline void offsets(const std::vector<int>& counts, std::vector<std::size_t>& from,
                    std::vector<int>& displs, const char* what) {
  const std::size_t n = counts.size();
  from.assign(n + 1, 0);
  displs.assign(n, 0);
  for (std::size_t r = 0; r < n; ++r) {
    if (from[r] + static_cast<std::size_t>(counts[r]) > static_cast<std::size_t>(INT_MAX))
      throw SimulationError(std::string(what) +
                            ": more than 2^31 bytes to receive in one exchange");
    displs[r] = static_cast<int>(from[r]);
    from[r + 1] = from[r] + static_cast<std::size_t>(counts[r]);
  }
}
}  // namespace detail

/// Sends out[r] to rank r and returns what every rank sent here, concatenated in rank order;
/// from[r] is where rank r's part begins (from[size] = the total). known: the bytes each rank
/// sends here, where the caller knows them (one collective instead of two). Collective.
inline std::vector<std::byte> all_to_all(const std::vector<std::vector<std::byte>>& out,
                                         std::vector<std::size_t>& from, MPI_Comm comm,
                                         const std::vector<int>* known = nullptr) {
  const int n = size_of(comm);
  if (static_cast<int>(out.size()) != n)
    throw InputError("all_to_all: " + std::to_string(out.size()) + " messages for " +
                     std::to_string(n) + " ranks");
  std::vector<int> sc(static_cast<std::size_t>(n)), rc(static_cast<std::size_t>(n)),
      sd(static_cast<std::size_t>(n)), rd(static_cast<std::size_t>(n));
  std::vector<std::byte> send;
  for (int r = 0; r < n; ++r) {
    const auto& m = out[static_cast<std::size_t>(r)];
    if (m.size() > static_cast<std::size_t>(INT_MAX) ||
        send.size() > static_cast<std::size_t>(INT_MAX) - m.size())
      throw SimulationError("all_to_all: more than 2^31 bytes to send in one exchange");
    sd[static_cast<std::size_t>(r)] = static_cast<int>(send.size());
    sc[static_cast<std::size_t>(r)] = static_cast<int>(m.size());
    send.insert(send.end(), m.begin(), m.end());
  }
  if (known && static_cast<int>(known->size()) == n)
    rc = *known;
  else
    check(MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, comm), "MPI_Alltoall");
  detail::offsets(rc, from, rd, "all_to_all");
  std::vector<std::byte> recv(from.back());
  // a zero-length vector's data() may be null; MPI wants a valid pointer either way
  std::byte dummy{};
  check(MPI_Alltoallv(send.empty() ? &dummy : send.data(), sc.data(), sd.data(), MPI_BYTE,
                      recv.empty() ? &dummy : recv.data(), rc.data(), rd.data(), MPI_BYTE, comm),
        "MPI_Alltoallv");
  return recv;
}

namespace detail {
inline void put_count(std::vector<std::byte>& m, std::int64_t c) {
  const std::size_t o = m.size();
  m.resize(o + sizeof c);
  std::memcpy(m.data() + o, &c, sizeof c);
}
inline std::int64_t get_count(const std::byte*& in, const std::byte* end) {
  std::int64_t c = 0;
  if (end - in < static_cast<std::ptrdiff_t>(sizeof c))
    throw FormatError("mpi exchange: a message ends before its item count");
  std::memcpy(&c, in, sizeof c);
  in += sizeof c;
  if (c < 0) throw FormatError("mpi exchange: a message gives a negative item count");
  return c;
}
/// The permutation that sorts a store by global id.
template <class S>
std::vector<index_t> id_order(const ParticleStore<S>& p) {
  std::vector<index_t> perm(static_cast<std::size_t>(p.size()));
  std::iota(perm.begin(), perm.end(), index_t{0});
  std::sort(perm.begin(), perm.end(), [&](index_t a, index_t b) {
    return p.id[static_cast<std::size_t>(a)] < p.id[static_cast<std::size_t>(b)];
  });
  return perm;
}
template <class S>
Vec3<double> position(const ParticleStore<S>& p, index_t i) {
  return p.x.col(i).template cast<double>();
}
/// Sends the items lists[r] of p (every field) to rank r, each list as one message (its item
/// count, then field::pack's bytes); returns what arrived, as all_to_all. Collective.
template <class S>
std::vector<std::byte> send_items(const ParticleStore<S>& p,
                                  const std::vector<std::vector<index_t>>& lists,
                                  std::vector<std::size_t>& from, Traffic& t, MPI_Comm comm) {
  std::vector<std::vector<std::byte>> out(lists.size());
  for (std::size_t r = 0; r < lists.size(); ++r) {
    const auto& g = lists[r];
    if (g.empty()) continue;
    put_count(out[r], static_cast<std::int64_t>(g.size()));
    field::pack(p, g, out[r]);
    t.items_sent += static_cast<std::int64_t>(g.size());
    t.bytes_sent += static_cast<std::int64_t>(out[r].size());
    ++t.messages_sent;
  }
  return all_to_all(out, from, comm);
}
/// Appends every message of `recv` (item count, then field::pack bytes) to p, which holds n.
template <class S>
void unpack_all(ParticleStore<S>& p, const std::vector<std::byte>& recv,
                const std::vector<std::size_t>& from, Traffic& t) {
  const std::size_t nr = from.size() - 1;
  for (std::size_t r = 0; r < nr; ++r) {
    if (from[r + 1] == from[r]) continue;
    const std::byte* in = recv.data() + from[r];
    const std::byte* end = recv.data() + from[r + 1];
    const auto c = static_cast<std::size_t>(get_count(in, end));
    field::unpack_append(p, static_cast<std::size_t>(p.size()), c, in, end);
    if (in != end) throw FormatError("mpi exchange: a message has bytes past its items");
    t.items_received += static_cast<std::int64_t>(c);
  }
  t.bytes_received += static_cast<std::int64_t>(recv.size());
  if (!p.orientation.empty()) p.set_orientation_flag(true);
}
}  // namespace detail

/// Sends every particle of p that rank d.owner(x) does not own here to its owner, with all its
/// fields, and takes in those sent here; then sorts p by global id. Collective. Every rank
/// must store orientations or none must.
template <class S>
Traffic migrate(ParticleStore<S>& p, const domain::Decomposition& d, MPI_Comm comm) {
  const int me = rank_of(comm), n = size_of(comm);
  if (d.ranks() != n)
    throw InputError("migrate: the decomposition has " + std::to_string(d.ranks()) +
                     " sub-domains for " + std::to_string(n) + " ranks");
  std::vector<std::vector<index_t>> go(static_cast<std::size_t>(n));
  std::vector<index_t> keep;
  for (index_t i = 0; i < p.size(); ++i) {
    const int o = d.owner(detail::position(p, i));
    (o == me ? keep : go[static_cast<std::size_t>(o)]).push_back(i);
  }
  Traffic t;
  std::vector<std::size_t> from;
  const auto recv = detail::send_items(p, go, from, t, comm);
  field::select(p, keep, static_cast<std::size_t>(p.size()));
  detail::unpack_all(p, recv, from, t);
  p.permute(detail::id_order(p));
  const auto twice = std::adjacent_find(p.id.begin(), p.id.end());
  if (twice != p.id.end())
    throw SimulationError("migrate: particle " + std::to_string(*twice) +
                          " is held twice on rank " + std::to_string(me) +
                          " (two ranks held it before the migration)");
  // the id counter: the largest over all ranks, so ids given later stay unique
  long long next = p.next_id(), all = 0;
  for (const id_t id : p.id) next = std::max(next, static_cast<long long>(id) + 1);
  check(MPI_Allreduce(&next, &all, 1, MPI_LONG_LONG, MPI_MAX, comm), "MPI_Allreduce");
  p.set_next_id(all);
  return t;
}

/// A rank's ghosts: every particle owned by another rank whose centre lies within `width` of
/// this rank's sub-domain, sorted by global id. build() chooses them (at a neighbour-list
/// rebuild: the width must cover what HaloNeeds asks, domain::check_halo); refresh() brings
/// their state fields (position, velocity, spin; with_loads: and the loads f of the owner's
/// last step, which a contact's dashpot reads) up to date in every step after that.
template <class S>
class Halo {
 public:
  ParticleStore<S> ghosts;

  /// Chooses and receives the ghosts of the owned particles p. Collective.
  Traffic build(const ParticleStore<S>& p, const domain::Decomposition& d, double width,
                MPI_Comm comm, bool with_loads = false) {
    const int me = rank_of(comm), n = size_of(comm);
    if (d.ranks() != n)
      throw InputError("Halo::build: the decomposition has " + std::to_string(d.ranks()) +
                       " sub-domains for " + std::to_string(n) + " ranks");
    if (!(width >= 0) || !std::isfinite(width))
      throw InputError("Halo::build: width = " + std::to_string(width) + ", must be >= 0");
    comm_ = comm;
    fields_ = with_loads ? 4 : 3;
    send_.assign(static_cast<std::size_t>(n), {});
    std::vector<int> near;
    for (index_t i = 0; i < p.size(); ++i) {
      near.clear();
      d.within(detail::position(p, i), width, near);
      for (const int r : near)
        if (r != me) send_[static_cast<std::size_t>(r)].push_back(i);
    }
    // how many ghosts each rank sends here: refresh() then needs one collective, not two
    {
      std::vector<int> sc(static_cast<std::size_t>(n)), rc(static_cast<std::size_t>(n));
      for (int r = 0; r < n; ++r)
        sc[static_cast<std::size_t>(r)] =
            static_cast<int>(send_[static_cast<std::size_t>(r)].size());
      check(MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, comm), "MPI_Alltoall");
      recv_items_ = std::move(rc);
    }
    Traffic t;
    std::vector<std::size_t> from;
    const auto recv = detail::send_items(p, send_, from, t, comm);
    ghosts = ParticleStore<S>{};
    detail::unpack_all(ghosts, recv, from, t);
    // arrival position -> place in id order, for refresh()
    const auto perm = detail::id_order(ghosts);
    place_.assign(perm.size(), 0);
    for (std::size_t k = 0; k < perm.size(); ++k)
      place_[static_cast<std::size_t>(perm[k])] = static_cast<index_t>(k);
    ghosts.permute(perm);
    return t;
  }

  /// Sends the state fields of the particles build() chose to the same ranks again, and writes
  /// what arrives into the ghosts (p: the same owned particles, moved). Collective.
  Traffic refresh(const ParticleStore<S>& p) { return refresh(p, nullptr, ghosts, nullptr); }
  /// refresh() from and into other stores: owned particle i of build() is read from
  /// src at src_at[i] (null: at i), ghost k is written into dst at dst_at[k] (null: at k); src
  /// and dst may be the same store (a rank's owned particles and ghosts side by side).
  Traffic refresh(const ParticleStore<S>& src, const index_t* src_at, ParticleStore<S>& dst,
                  const index_t* dst_at) {
    const int n = size_of(comm_);
    Traffic t;
    std::vector<std::vector<std::byte>> out(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) {
      const auto& g = send_[static_cast<std::size_t>(r)];
      if (g.empty()) continue;
      auto& m = out[static_cast<std::size_t>(r)];
      m.resize(g.size() * state_bytes());
      std::byte* o = m.data();
      for (const index_t i0 : g) {
        const index_t i = src_at ? src_at[i0] : i0;
        const Mat3X<S>* const fs[4] = {&src.x, &src.v, &src.omega, &src.f};
        for (int q = 0; q < fields_; ++q) {
          std::memcpy(o, fs[q]->col(i).data(), 3 * sizeof(S));
          o += 3 * sizeof(S);
        }
      }
      t.items_sent += static_cast<std::int64_t>(g.size());
      t.bytes_sent += static_cast<std::int64_t>(m.size());
      ++t.messages_sent;
    }
    std::vector<std::size_t> from;
    std::vector<int> known(recv_items_.size());
    for (std::size_t r = 0; r < known.size(); ++r)
      known[r] = recv_items_[r] * static_cast<int>(state_bytes());
    const auto recv = all_to_all(out, from, comm_, &known);
    if (recv.size() != place_.size() * state_bytes())
      throw SimulationError("Halo::refresh: " + std::to_string(recv.size()) +
                            " bytes arrived for " + std::to_string(place_.size()) +
                            " ghosts (build() and refresh() disagree on the particles)");
    const std::byte* in = recv.data();
    for (const index_t k0 : place_) {
      const index_t k = dst_at ? dst_at[k0] : k0;
      Mat3X<S>* const fs[4] = {&dst.x, &dst.v, &dst.omega, &dst.f};
      for (int q = 0; q < fields_; ++q) {
        std::memcpy(fs[q]->col(k).data(), in, 3 * sizeof(S));
        in += 3 * sizeof(S);
      }
    }
    t.items_received = static_cast<std::int64_t>(place_.size());
    t.bytes_received = static_cast<std::int64_t>(recv.size());
    return t;
  }

 private:
  [[nodiscard]] std::size_t state_bytes() const {
    return 3 * static_cast<std::size_t>(fields_) * sizeof(S);
  }
  int fields_ = 3;  ///< x, v, omega (and f: with_loads)
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::vector<std::vector<index_t>> send_;
  std::vector<int> recv_items_;  ///< ghosts from each rank (build)
  std::vector<index_t> place_;
};

}  // namespace icedem::mpi
