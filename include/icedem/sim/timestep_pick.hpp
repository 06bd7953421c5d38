#pragma once
// The time step a scene runs at: the one asked for, checked against the guard's limit, or a
// fraction of that limit. One picker for every program (the lab tests, the cone scenes).
#include <cmath>
#include <sstream>
#include <string>

#include "../core/error.hpp"
#include "timestep.hpp"

namespace icedem {

/// The chosen step and the guard's limit it was chosen against.
struct TimestepChoice {
  double dt = 0;
  TimestepLimit limit;
  /// dt as a fraction of the critical step.
  [[nodiscard]] double fraction() const { return dt / limit.dt_crit; }
};

/// requested > 0: that step, refused (InputError naming both values and the limiting mode) when
/// it exceeds the critical step; requested == 0: fraction (in (0, 1]) of the critical step.
/// A scene with nothing to limit the step (no bonds, contacts or structures) is refused too.
template <class Sim>
TimestepChoice pick_timestep(Sim& sim, double requested, double fraction) {
  require(std::isfinite(requested) && requested >= 0, "time step", requested, ">= 0 (0: pick)");
  require(std::isfinite(fraction) && fraction > 0 && fraction <= 1, "time step fraction", fraction,
          "in (0, 1]");
  TimestepChoice c;
  c.limit = sim.timestep_limit();
  if (!std::isfinite(c.limit.dt_crit))
    throw InputError("no stiffness to limit the time step (no bonds, contacts or structures)");
  if (requested == 0) {
    c.dt = fraction * c.limit.dt_crit;
    return c;
  }
  if (requested > c.limit.dt_crit) {
    std::ostringstream os;
    os.precision(4);
    os << "time step = " << requested << " s: above the stable limit " << c.limit.dt_crit
       << " s (limiting mode: " << c.limit.mode << ")";
    throw InputError(os.str());
  }
  c.dt = requested;
  return c;
}

}  // namespace icedem
