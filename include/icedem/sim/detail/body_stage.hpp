#pragma once
// The body-force stage (gravity, buoyancy, drag, point loads: per particle, no shared writes)
// and the boundary work the energy ledger books (driven particles, moving structures,
// non-conservative body forces).
#include <vector>

#include "../../core/parallel.hpp"
#include "../../forces/body_forces.hpp"
#include "../../geometry/structure.hpp"
#include "../../particles/particle_store.hpp"
#include "../energy.hpp"

namespace icedem::detail {

template <class S>
[[nodiscard]] BodyState<S> body_state(const ParticleStore<S>& p, index_t i) {
  return {p.x.col(i), p.v.col(i), p.omega.col(i), p.radius[i], p.mass[i], i};
}

/// Adds every particle's body force and torque.
template <class S, class Body>
void body_stage(const Body& body, ParticleStore<S>& p) {
  const index_t n = p.size();
  parallel_for(n >= parallel_threshold, 0, n, [&](std::int64_t ii) ICEDEM_LAMBDA_INLINE {
    const auto i = static_cast<index_t>(ii);
    Vec3<S> f = Vec3<S>::Zero(), t = Vec3<S>::Zero();
    body.apply(body_state(p, i), f, t);
    p.f.col(i) += f;
    p.torque.col(i) += t;
  });
}

/// Work of driven particles and moving structures over the weight w of the step (called with
/// the loads at the start and at the end of the step: the trapezoidal rule). Also the work of
/// non-conservative body forces.
template <class S, class Body>
void accumulate_boundary_work(const Body& body, const ParticleStore<S>& p,
                              const std::vector<Structure<S>>& structures, S dt, double w,
                              EnergyLedger& ledger) {
  const double h = static_cast<double>(dt) * w;
  double wd = 0, wb = 0;
  for (index_t i = 0; i < p.size(); ++i) {
    const Motion m = p.motion[static_cast<std::size_t>(i)];
    if (m == Motion::ghost) continue;  // its owner books it
    if (m == Motion::driven) {
      // the agent holds the particle on its path against every load on it (the potential of
      // conservative body forces is in the ledger's potential term)
      wd -=
          static_cast<double>(p.f.col(i).dot(p.v.col(i)) + p.torque.col(i).dot(p.omega.col(i))) * h;
    } else if (m == Motion::guided) {
      // a guided particle is held on its horizontal path only
      wd -= static_cast<double>(p.f(0, i) * p.v(0, i) + p.f(1, i) * p.v(1, i)) * h;
    }
    if constexpr (!Body::conservative) {
      if (p.motion[static_cast<std::size_t>(i)] != Motion::fixed) {
        // non-conservative body forces: their power (drag), on driven particles too: the
        // agent's work above includes holding them against their drag, which the water
        // dissipates (leaving them out overstated the work in by the drag on the driven
        // edge: 4 % of the turnover of a drifting sheet)
        Vec3<S> f = Vec3<S>::Zero(), t = Vec3<S>::Zero();
        if constexpr (requires { body.apply_nonconservative(body_state(p, i), f, t); })
          body.apply_nonconservative(body_state(p, i), f, t);
        else
          body.apply(body_state(p, i), f, t);
        wb += static_cast<double>(f.dot(p.v.col(i)) + t.dot(p.omega.col(i))) * h;
      }
    }
  }
  double ws = 0;
  // the agent holds a structure on its prescribed path; in a compliant mount's directions it
  // moves the mount's base instead, and the mount books that work (StructureStage::settle)
  for (const auto& s : structures)
    ws -= static_cast<double>(s.force.cwiseProduct(s.rigid_axes).dot(s.velocity)) * h;
  ledger.work_driven += wd;
  ledger.work_structures += ws;
  ledger.work_body += wb;
}

}  // namespace icedem::detail
