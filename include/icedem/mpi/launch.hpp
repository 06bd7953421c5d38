#pragma once
// Starting a distributed run: whether a launcher (mpirun, mpiexec) started this process among
// others, MPI's lifetime, and a rank's share of a scene that every rank built whole (the
// programs' way: each rank builds the lattice and its bonds from the same options, keeps what
// the decomposition gives it). Needs MPI (link icedem::mpi).
#include <cstdlib>
#include <string>
#include <vector>

#include "bonds.hpp"
#include "exchange.hpp"

namespace icedem::mpi {

/// How many processes the launcher started together with this one (Open MPI's
/// OMPI_COMM_WORLD_SIZE, MPICH's and Slurm's PMI_SIZE), read from the environment without
/// starting MPI; 0 when no launcher started it (a plain command: no MPI at all).
inline int launched_size() noexcept {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name)) {
      char* end = nullptr;
      const long n = std::strtol(v, &end, 10);
      if (end != v && *end == '\0' && n >= 1 && n <= 1 << 24) return static_cast<int>(n);
    }
  return 0;
}

/// MPI for the lifetime of the object (threads: OpenMP inside a rank, MPI called from its main
/// thread only: MPI_THREAD_FUNNELED).
class Session {
 public:
  Session() {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  }
  ~Session() {
    int done = 0;
    MPI_Finalized(&done);
    if (!done) MPI_Finalize();
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

/// A rank's particles and the bonds it holds.
template <class S, class BS>
struct Share {
  ParticleStore<S> particles;
  RankBonds<BS> bonds;
};
/// Rank `rank`'s share of the whole scene p with bonds `bonds` (indices into p) under d: the
/// particles whose position it owns, in p's order, and the bonds whose lower-id end it owns.
template <class S, class BS>
Share<S, BS> share_of(const ParticleStore<S>& p, const BS& bonds, const domain::Decomposition& d,
                      int rank) {
  std::vector<index_t> mine;
  for (index_t i = 0; i < p.size(); ++i)
    if (d.owner(detail::position(p, i)) == rank) mine.push_back(i);
  Share<S, BS> s{p, own_bonds(bonds, p, d, rank)};
  field::select(s.particles, mine, static_cast<std::size_t>(p.size()));
  if (!p.orientation.empty()) s.particles.set_orientation_flag(true);
  s.particles.set_next_id(p.next_id());
  return s;
}

}  // namespace icedem::mpi
