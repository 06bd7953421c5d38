#pragma once
// Checks for the MPI test programs: a failed check is counted and reported, never thrown, so
// that no rank leaves a collective call the others are in; finish() sums the failures over the
// ranks and gives the program's exit status.
#include <cstdio>
#include <icedem/mpi/exchange.hpp>
#include <string>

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
