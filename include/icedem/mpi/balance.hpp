#pragma once
// Load balance of a distributed run (mpi/bonded_run.hpp, BondedRun::set_rebalance): the
// imbalance of the ranks' shares, and a new recursive bisection of every particle's position.
// Collective calls.
#include <cstddef>
#include <vector>

#include "../domain/decomposition.hpp"
#include "../particles/particle_store.hpp"
#include "exchange.hpp"
#include "items.hpp"

namespace icedem::mpi {

/// The largest rank's share over the mean: max(owned) x ranks / sum(owned) (1: perfect; 1 for
/// an empty run). Collective.
inline double imbalance(index_t owned, MPI_Comm comm) {
  long long mine = owned, most = 0, all = 0;
  check(MPI_Allreduce(&mine, &most, 1, MPI_LONG_LONG, MPI_MAX, comm), "MPI_Allreduce");
  check(MPI_Allreduce(&mine, &all, 1, MPI_LONG_LONG, MPI_SUM, comm), "MPI_Allreduce");
  return all > 0 ? static_cast<double>(most) * size_of(comm) / static_cast<double>(all) : 1.0;
}

/// A recursive bisection of every rank's particles p for the communicator's ranks (the
/// positions gathered on every rank: 24 B a particle; the cut is a function of the set of
/// points, so every rank finds the same). Collective.
template <class S>
domain::Decomposition rebisect(const ParticleStore<S>& p, Traffic& t, MPI_Comm comm) {
  std::vector<double> mine(3 * static_cast<std::size_t>(p.size()));
  for (index_t i = 0; i < p.size(); ++i) {
    const auto x = detail::position(p, i);
    for (int c = 0; c < 3; ++c)
      mine[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(c)] = x[c];
  }
  const auto all = all_gather_items(mine, t, comm);
  const Mat3X<double> x =
      Eigen::Map<const Mat3X<double>>(all.data(), 3, static_cast<Eigen::Index>(all.size() / 3));
  return domain::Decomposition::rcb(x, size_of(comm));
}

}  // namespace icedem::mpi
