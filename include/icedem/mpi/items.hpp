#pragma once
// Exchanges of small fixed-size records (trivially copyable structs) between ranks: to chosen
// ranks, and to every rank. What a distributed run carries besides particles and bonds (the
// tangential histories across a re-assembly, the structures' load terms every step) travels
// this way. Collective calls.
#include <climits>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "exchange.hpp"

namespace icedem::mpi {

/// Sends to[r] to rank r; returns what every rank sent here, in rank order. Collective.
template <class T>
std::vector<T> exchange_items(const std::vector<std::vector<T>>& to, Traffic& t, MPI_Comm comm) {
  static_assert(std::is_trivially_copyable_v<T>, "exchange_items: a plain record type");
  std::vector<std::vector<std::byte>> out(to.size());
  for (std::size_t r = 0; r < to.size(); ++r) {
    out[r].resize(to[r].size() * sizeof(T));
    if (!to[r].empty()) std::memcpy(out[r].data(), to[r].data(), out[r].size());
    if (static_cast<int>(r) != rank_of(comm) && !to[r].empty()) {
      t.items_sent += static_cast<std::int64_t>(to[r].size());
      t.bytes_sent += static_cast<std::int64_t>(out[r].size());
      ++t.messages_sent;
    }
  }
  std::vector<std::size_t> from;
  const auto recv = all_to_all(out, from, comm);
  if (recv.size() % sizeof(T) != 0)
    throw SimulationError("exchange_items: " + std::to_string(recv.size()) +
                          " bytes arrived, not a whole number of records");
  std::vector<T> items(recv.size() / sizeof(T));
  if (!items.empty()) std::memcpy(items.data(), recv.data(), recv.size());
  t.items_received += static_cast<std::int64_t>(items.size());
  t.bytes_received += static_cast<std::int64_t>(recv.size());
  return items;
}

/// Every rank's records on every rank, in rank order. Collective.
template <class T>
std::vector<T> all_gather_items(const std::vector<T>& mine, Traffic& t, MPI_Comm comm) {
  static_assert(std::is_trivially_copyable_v<T>, "all_gather_items: a plain record type");
  const int n = size_of(comm);
  if (mine.size() * sizeof(T) > static_cast<std::size_t>(INT_MAX))
    throw SimulationError("all_gather_items: more than 2^31 bytes on one rank");
  int len = static_cast<int>(mine.size() * sizeof(T));
  std::vector<int> lens(static_cast<std::size_t>(n)), offs(static_cast<std::size_t>(n));
  check(MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, comm), "MPI_Allgather");
  std::vector<std::size_t> from;
  detail::offsets(lens, from, offs, "all_gather_items");
  std::vector<T> all(from.back() / sizeof(T));
  T dummy{};
  check(MPI_Allgatherv(mine.empty() ? &dummy : mine.data(), len, MPI_BYTE,
                       all.empty() ? &dummy : all.data(), lens.data(), offs.data(), MPI_BYTE, comm),
        "MPI_Allgatherv");
  if (n > 1) {
    t.items_sent += static_cast<std::int64_t>(mine.size());
    t.bytes_sent += len;
    ++t.messages_sent;
    t.items_received += static_cast<std::int64_t>(all.size() - mine.size());
    t.bytes_received += static_cast<std::int64_t>(from.back()) - len;
  }
  return all;
}

/// Every rank's records on rank 0, in rank order (empty elsewhere). Collective.
template <class T>
std::vector<T> gather_items(const std::vector<T>& mine, MPI_Comm comm) {
  static_assert(std::is_trivially_copyable_v<T>, "gather_items: a plain record type");
  const int me = rank_of(comm), n = size_of(comm);
  if (mine.size() * sizeof(T) > static_cast<std::size_t>(INT_MAX))
    throw SimulationError("gather_items: more than 2^31 bytes on one rank");
  int len = static_cast<int>(mine.size() * sizeof(T));
  std::vector<int> lens(static_cast<std::size_t>(n)), offs(static_cast<std::size_t>(n));
  check(MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, comm), "MPI_Gather");
  std::vector<std::size_t> from(static_cast<std::size_t>(n) + 1, 0);
  if (me == 0) detail::offsets(lens, from, offs, "gather_items");
  std::vector<T> all(me == 0 ? from.back() / sizeof(T) : 0);
  T dummy{};
  check(MPI_Gatherv(mine.empty() ? &dummy : mine.data(), len, MPI_BYTE,
                    all.empty() ? &dummy : all.data(), lens.data(), offs.data(), MPI_BYTE, 0, comm),
        "MPI_Gatherv");
  return all;
}

}  // namespace icedem::mpi
