#pragma once
// Whether an ice program runs distributed (started by mpirun, built where icedem::mpi exists:
// ICEDEM_EXAMPLE_MPI) and this process's rank; without MPI: never, rank 0.
#ifdef ICEDEM_EXAMPLE_MPI
#include <icedem/mpi/launch.hpp>
#endif

namespace icedem::cli {

/// Whether a launcher (mpirun) started this process: the run is then distributed.
inline bool distributed() {
#ifdef ICEDEM_EXAMPLE_MPI
  return mpi::launched_size() > 0;
#else
  return false;
#endif
}

/// This process's rank in a distributed run (0 otherwise, and before MPI starts).
inline int world_rank() {
#ifdef ICEDEM_EXAMPLE_MPI
  int up = 0;
  MPI_Initialized(&up);
  if (up) return mpi::rank_of(MPI_COMM_WORLD);
#endif
  return 0;
}

}  // namespace icedem::cli
