#pragma once
// Open boundaries (scene/inflow.hpp: level ice entering upstream, ice leaving downstream or off
// the sheet's lane) on a distributed run, the same bits on any rank count. Every step one
// reduction decides whether either acts (the guided edge's position over every rank, any owned
// sphere past the outflow); when one does, the run is reshaped (BondedRun::reshape): the
// serial SheetInflow and SheetOutflow act on the whole run on rank 0, and it is shared out
// again. An inflow acts once per lattice period of drift (every ~5 000 steps on the default
// scene), so the gather costs little there; at 10^7 spheres and more a rank-local inflow would
// be needed. Needs MPI (link icedem::mpi). Collective.
#include <cmath>
#include <limits>

#include "../core/error.hpp"
#include "../scene/inflow.hpp"
#include "bonded_run.hpp"

namespace icedem::mpi {

/// Applies the inflow and the outflow to the run between steps, as a serial run's between-step
/// in.apply(sim), out.apply(sim) does. Returns the spheres that entered and left (0 on the
/// steps where neither acts). InputError for a run without a guided column. Collective.
template <class Sim>
long long apply_open_boundaries(BondedRun<Sim>& run, const scene::SheetInflow& in,
                                const scene::SheetOutflow& out) {
  const auto& p = run.local().particles();
  const double inf = std::numeric_limits<double>::infinity();
  double edge = inf, leaving = 0;
  for (index_t i = 0; i < p.size(); ++i) {
    if (!run.owns(i)) continue;
    const double x = static_cast<double>(p.x(0, i)), y = static_cast<double>(p.x(1, i));
    if (p.motion[static_cast<std::size_t>(i)] == Motion::guided) edge = std::min(edge, x);
    if (x > out.x_out || std::abs(y - out.y_centre) > out.y_half) leaving = 1;
  }
  double mine[2] = {edge, -leaving}, all[2] = {0, 0};
  check(MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_MIN, run.comm()), "MPI_Allreduce");
  if (all[0] == inf)
    throw InputError("sheet inflow: the sheet has no guided column (its upstream edge)");
  const bool enters = all[0] >= in.x_in + in.period * (1 - 1e-9);  // (SheetInflow::apply's test)
  if (!enters && !(all[1] < 0)) return 0;
  return run.reshape([&](Sim& whole) {
    const index_t added = in.apply(whole);
    return static_cast<long long>(added) + static_cast<long long>(out.apply(whole));
  });
}

}  // namespace icedem::mpi
