#pragma once
// Checks for the MPI test programs: a failed check is counted and reported, never thrown, so
// that no rank leaves a collective call the others are in; finish() sums the failures over the
// ranks and gives the program's exit status.
#include <cstdio>
#include <icedem/mpi/exchange.hpp>
#include <string>
#include <vector>

namespace mpi_check {
inline int failures = 0, me = 0, nranks = 1;

/// MPI_Init, and this rank's number and the rank count.
inline void start(int& argc, char**& argv) {
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &me);
  MPI_Comm_size(MPI_COMM_WORLD, &nranks);
}
inline void expect(bool ok, const std::string& what) {
  if (!ok) {
    ++failures;
    if (failures <= 20) std::fprintf(stderr, "rank %d: FAILED: %s\n", me, what.c_str());
  }
}
/// A copy of the particles `items` of `ref` (every field): a rank's share of a scene that
/// every rank built whole.
template <class S>
icedem::ParticleStore<S> share(const icedem::ParticleStore<S>& ref,
                               const std::vector<icedem::index_t>& items) {
  std::vector<std::byte> m;
  icedem::field::pack(ref, items, m);
  icedem::ParticleStore<S> out;
  const std::byte* in = m.data();
  icedem::field::unpack_append(out, 0, items.size(), in, m.data() + m.size());
  if (!out.orientation.empty()) out.set_orientation_flag(true);
  return out;
}
/// The particles i of ref with i % nranks == me, in the order `descending` says.
template <class S>
icedem::ParticleStore<S> round_robin(const icedem::ParticleStore<S>& ref, bool descending = false) {
  std::vector<icedem::index_t> mine;
  for (icedem::index_t k = 0; k < ref.size(); ++k) {
    const icedem::index_t i = descending ? ref.size() - 1 - k : k;
    if (i % nranks == me) mine.push_back(i);
  }
  return share(ref, mine);
}
/// The failures of every rank, summed; rank 0 prints the verdict; MPI_Finalize. Returns the
/// exit status (0: every check passed on every rank).
inline int finish() {
  int all = 0;
  MPI_Allreduce(&failures, &all, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  if (me == 0)
    std::printf("%s: %d failed checks on %d ranks\n", all ? "FAILED" : "passed", all, nranks);
  MPI_Finalize();
  return all ? 1 : 0;
}
}  // namespace mpi_check
