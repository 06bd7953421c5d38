#pragma once
// Open boundaries for a drifting level-ice sheet: level ice enters upstream as the sheet
// advances, and ice far downstream of the structures leaves, so that the particle count stays
// bounded however long the record (issue 15, item 2).
//
// SheetInflow keeps the sheet's upstream edge at a fixed x_in. The edge is the guided column of
// floating_sheet() (pushed at the drift speed, free to heave and pitch); once it has advanced
// one lattice period P_x past x_in, a copy of the sheet's upstream period (every sphere within
// P_x of the edge, with its radius, mass, height, heave and spin) is added P_x upstream of it,
// bonded to it and within itself wherever the spheres touch (as the sheet was bonded), and
// becomes the new guided column; the old one is let free. The copy continues the lattice and
// the floating equilibrium the edge is in, so the new ice enters unstrained.
//
// SheetOutflow removes every sphere downstream of x_out (ice that has passed the structures and
// no longer acts on them) or pushed off the sheet's lane (beyond y_half of its centre line). Both
// act between steps through Simulation::add_particles and remove_particles, so the energy ledger
// books what enters and leaves, and both read their state from the particle store alone (the guided
// column is the edge): a run restarted from a checkpoint continues as an uninterrupted one.
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../particles/packing.hpp"
#include "../particles/particle_store.hpp"

namespace icedem::scene {

/// The period of a sheet's lattice along x (the drift) for spheres of diameter d: simple cubic
/// d, fcc sqrt(2) d (its cubic cell), hcp d (rows along x).
inline double lattice_period_x(pack::Lattice l, double d) {
  return l == pack::Lattice::fcc ? std::sqrt(2.0) * d : d;
}

/// Level ice entering at x_in (see the header).
struct SheetInflow {
  double x_in = 0;              ///< where the upstream edge's guided column stays [m]
  double period = 0;            ///< the lattice period along x [m]
  double d = 0;                 ///< particle diameter [m]
  double vx = 0, vy = 0;        ///< the guided column's prescribed horizontal velocity [m/s]
  double gap_tolerance = 1e-6;  ///< the bond model's touching tolerance (relative)

  /// For a sheet built by floating_sheet(): the edge as it is now, the sheet's lattice and
  /// drift. InputError for a store without a guided column.
  template <class Sim>
  static SheetInflow of(const Sim& sim, pack::Lattice lattice, double d, double v) {
    SheetInflow in;
    in.period = lattice_period_x(lattice, d);
    in.d = d;
    in.vx = v;
    in.gap_tolerance = sim.bond_model().creation().gap_tolerance;
    in.x_in = edge(sim.particles());
    return in;
  }
  /// The x of the guided column (its most upstream sphere); InputError when there is none.
  template <class S>
  static double edge(const ParticleStore<S>& p) {
    double x = 0;
    bool any = false;
    for (index_t i = 0; i < p.size(); ++i)
      if (p.motion[static_cast<std::size_t>(i)] == Motion::guided) {
        x = any ? std::min(x, static_cast<double>(p.x(0, i))) : static_cast<double>(p.x(0, i));
        any = true;
      }
    if (!any) throw InputError("sheet inflow: the sheet has no guided column (its upstream edge)");
    return x;
  }

  /// Adds the periods the edge has advanced past x_in (none, usually one); returns how many
  /// spheres entered.
  template <class Sim>
  index_t apply(Sim& sim) const {
    index_t added = 0;
    for (int guard = 0; guard < 16; ++guard) {
      const double xe = edge(sim.particles());
      if (xe < x_in + period * (1 - 1e-9)) break;
      added += add_period(sim, xe);
    }
    return added;
  }

 private:
  template <class Sim>
  index_t add_period(Sim& sim, double xe) const {
    using S = typename Sim::scalar;
    auto& p = sim.particles();
    const double tol = 0.25 * d;  // jitter and round-off; well inside half a site spacing
    std::vector<index_t> slab, guided;
    for (index_t i = 0; i < p.size(); ++i) {
      const double x = static_cast<double>(p.x(0, i));
      if (x < xe + period - tol) slab.push_back(i);
      if (p.motion[static_cast<std::size_t>(i)] == Motion::guided) guided.push_back(i);
    }
    ParticleStore<S> more;
    std::vector<Vec3<S>> pos;
    std::vector<S> rad;
    for (const index_t i : slab) {
      pos.emplace_back(Vec3<S>(p.x.col(i)) - Vec3<S>(static_cast<S>(period), 0, 0));
      rad.push_back(p.radius[i]);
    }
    more.append(pos, rad, S(1));
    for (std::size_t k = 0; k < slab.size(); ++k) {
      const index_t i = slab[k], j = static_cast<index_t>(k);
      more.set_mass(j, p.mass[i]);
      more.v.col(j) = p.v.col(i);
      more.omega.col(j) = p.omega.col(i);
      if (static_cast<double>(more.x(0, j)) < xe - period + 0.5 * d)
        more.set_guided(j, static_cast<S>(vx), static_cast<S>(vy), p.v(2, i));
    }
    // bonds: every touching pair among the new spheres, and between them and the slab
    const index_t n = p.size(), m = more.size();
    std::vector<std::pair<index_t, index_t>> pairs;
    for (index_t a = 0; a < m; ++a) {
      for (index_t b = a + 1; b < m; ++b)
        if (touching<S>(more.x.col(a), more.radius[a], more.x.col(b), more.radius[b]))
          pairs.emplace_back(n + a, n + b);
      for (const index_t i : slab)
        if (touching<S>(more.x.col(a), more.radius[a], p.x.col(i), p.radius[i]))
          pairs.emplace_back(i, n + a);
    }
    for (const index_t i : guided) p.set_free(i);
    try {
      sim.add_particles(more, pairs);
    } catch (...) {
      for (const index_t i : guided)
        p.set_guided(i, static_cast<S>(vx), static_cast<S>(vy), p.v(2, i));
      throw;
    }
    return m;
  }
  template <class S>
  bool touching(const Vec3<S>& a, S ra, const Vec3<S>& b, S rb) const {
    const double L = static_cast<double>((a - b).norm());
    return L <= static_cast<double>(ra + rb) * (1.0 + gap_tolerance);
  }
};

/// Ice leaving downstream of x_out, or off the sheet's lane: farther than y_half from its centre
/// line y_centre (broken pieces the structures pushed aside; in still water nothing brings them
/// back, and at y_half >= half the sheet's width plus the structure's width they can no longer
/// reach it).
struct SheetOutflow {
  double x_out = 0;  ///< spheres with x > x_out leave [m]
  double y_centre = 0;
  double y_half = std::numeric_limits<double>::infinity();  ///< and those with |y - y_c| > this
  /// Removes them; returns how many left.
  template <class Sim>
  index_t apply(Sim& sim) const {
    const auto& p = sim.particles();
    return sim.remove_particles([&](index_t i) {
      return static_cast<double>(p.x(0, i)) > x_out ||
             std::abs(static_cast<double>(p.x(1, i)) - y_centre) > y_half;
    });
  }
};

}  // namespace icedem::scene
