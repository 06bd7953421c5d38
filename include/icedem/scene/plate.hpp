#pragma once
// The standard bonded benchmark plate (shared/reference/benchmark_plate.md): the scene peer DEM
// codes run too, built here for the example program benchmark_plate and the micro-benchmarks.
//
// Simple cubic lattice, d = 0.1 m, R = 0.05 m, rho = 920 kg/m^3, NX x NY x NZ spheres along
// x, y, z, the first centre at the origin. Every touching pair is bonded (parallel bond,
// lambda = 1, K_n = 1e8 N/m, kappa = 4, strengths 6000 N / (pi R^2), mu_b = 0: TensionShear).
// Unbonded contacts: linear, kn 1e8, ks 2.5e7, friction 0.5, restitution 1. Cundall local
// damping 0.05. The layer x = 0 is fixed; the indenter strip (ix = NX - 1,
// NY/2 - 5 <= iy <= NY/2 + 4, all z) moves at (-1, 0, 0) m/s. dt = 1e-5 s.
#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "../bond/parallel_bond.hpp"
#include "../broadphase/cell_list.hpp"
#include "../contact/linear.hpp"
#include "../forces/damping.hpp"
#include "../sim/simulation.hpp"

namespace icedem::scene::plate {

/// The plate's parameters; the defaults are the standard scene (small plate).
struct Spec {
  long nx = 100, ny = 100, nz = 1;
  double diameter = 0.1;              ///< d = lattice spacing [m] (R = d / 2)
  double density = 920;               ///< [kg/m^3]
  double bond_kn = 1e8;               ///< axial bond stiffness K_n = kn_bar A [N/m]
  double stiffness_ratio = 4;         ///< kappa = kn_bar / ks_bar [-]
  double bond_strength_force = 6000;  ///< sigma_b^n = sigma_b^s = this / (pi R^2) [Pa]
  double contact_kn = 1e8, contact_ks = 2.5e7, friction = 0.5, restitution = 1;
  double damping = 0.05;      ///< Cundall local damping alpha (LocalDamping scenes)
  double indenter_speed = 1;  ///< [m/s], along -x
  double dt = 1e-5;           ///< [s]

  [[nodiscard]] long particles() const { return nx * ny * nz; }
  [[nodiscard]] double radius() const { return 0.5 * diameter; }
  void validate() const {
    require(nx >= 2, "plate nx", static_cast<double>(nx), ">= 2 (fixed layer and indenter)");
    require(ny >= 1, "plate ny", static_cast<double>(ny), ">= 1");
    require(nz >= 1, "plate nz", static_cast<double>(nz), ">= 1");
    require(static_cast<double>(nx) * static_cast<double>(ny) * static_cast<double>(nz) <= 5e7,
            "plate particles",
            static_cast<double>(nx) * static_cast<double>(ny) * static_cast<double>(nz), "<= 5e7");
    require_positive("plate diameter", diameter);
    require_positive("plate dt", dt);
  }
  /// Index of lattice site (ix, iy, iz) in the particle store.
  [[nodiscard]] index_t index(long ix, long iy, long iz) const {
    return static_cast<index_t>(ix + nx * (iy + ny * iz));
  }
  /// Whether lattice column iy belongs to the indenter strip NY/2 - 5 <= iy <= NY/2 + 4.
  [[nodiscard]] bool in_strip(long iy) const { return iy >= ny / 2 - 5 && iy <= ny / 2 + 4; }
};

/// The policies of the plate, in scalar S, the bond loads kept in State (float beside a double
/// S: mixed precision). Damping and body force are the caller's (the null-policy comparison of
/// bench_step: NoDamping against LocalDamping(0), NoBodyForce against zero gravity).
template <class S, class Damping = LocalDamping, class Body = NoBodyForce<S>, class State = S>
using PlateSimulationOf = Simulation<S, LinearContact<S>, ParallelBond<S, TensionShear<S>, State>,
                                     CellList, Body, Damping, VelocityVerlet>;
template <class Damping = LocalDamping, class Body = NoBodyForce<double>>
using PlateSimulation = PlateSimulationOf<double, Damping, Body>;

/// The lattice with the fixed layer and the driven strip set.
template <class S = double>
ParticleStore<S> particles(const Spec& s) {
  s.validate();
  const double d = s.diameter;
  std::vector<Vec3<S>> pos;
  pos.reserve(static_cast<std::size_t>(s.particles()));
  for (long iz = 0; iz < s.nz; ++iz)
    for (long iy = 0; iy < s.ny; ++iy)
      for (long ix = 0; ix < s.nx; ++ix)
        pos.emplace_back(static_cast<S>(static_cast<double>(ix) * d),
                         static_cast<S>(static_cast<double>(iy) * d),
                         static_cast<S>(static_cast<double>(iz) * d));
  const std::vector<S> radii(pos.size(), static_cast<S>(s.radius()));
  ParticleStore<S> p;
  p.append(pos, radii, static_cast<S>(s.density));
  const Vec3<S> v(static_cast<S>(-s.indenter_speed), 0, 0);
  for (long iz = 0; iz < s.nz; ++iz)
    for (long iy = 0; iy < s.ny; ++iy) {
      p.set_fixed(s.index(0, iy, iz));
      if (s.in_strip(iy)) p.set_driven(s.index(s.nx - 1, iy, iz), v);
    }
  return p;
}

template <class S = double, class State = S>
ParallelBond<S, TensionShear<S>, State> bond_policy(const Spec& s) {
  const double area = pi * s.radius() * s.radius();
  ParallelBondParams bp;
  bp.kn_per_area = s.bond_kn / area;
  bp.stiffness_ratio = s.stiffness_ratio;
  bp.radius_multiplier = 1;
  typename TensionShear<S>::params tp;
  tp.tensile_strength = static_cast<S>(s.bond_strength_force / area);
  tp.shear_strength = static_cast<S>(s.bond_strength_force / area);
  return {bp, TensionShear<S>(tp)};
}

template <class S = double>
LinearContact<S> contact_law(const Spec& s) {
  typename LinearContact<S>::params cp;
  cp.kn = static_cast<S>(s.contact_kn);
  cp.ks = static_cast<S>(s.contact_ks);
  cp.friction = static_cast<S>(s.friction);
  cp.restitution = static_cast<S>(s.restitution);
  return LinearContact<S>(cp);
}

/// Builds the plate in scalar S with the given damping policy and bonds every touching pair.
/// The returned simulation has taken no step yet (the first step also builds the broadphase and
/// checks dt).
template <class S, class Damping, class Body = NoBodyForce<S>, class State = S>
PlateSimulationOf<S, Damping, Body, State> make_of(const Spec& s, Damping damping, Body body = {},
                                                   SimulationOptions opt = {}) {
  PlateSimulationOf<S, Damping, Body, State> sim(particles<S>(s), contact_law<S>(s),
                                                 bond_policy<S, State>(s), CellList{},
                                                 std::move(body), damping, VelocityVerlet{}, opt);
  sim.bond_touching();
  return sim;
}
template <class Damping, class Body = NoBodyForce<double>>
PlateSimulation<Damping, Body> make(const Spec& s, Damping damping, Body body = {},
                                    SimulationOptions opt = {}) {
  return make_of<double>(s, damping, std::move(body), opt);
}

/// The standard plate: Cundall local damping spec.damping.
template <class S = double, class State = S>
PlateSimulationOf<S, LocalDamping, NoBodyForce<S>, State> make_standard(
    const Spec& s, SimulationOptions opt = {}) {
  return make_of<S, LocalDamping, NoBodyForce<S>, State>(s, LocalDamping(s.damping),
                                                         NoBodyForce<S>{}, opt);
}
inline PlateSimulation<LocalDamping> make(const Spec& s, SimulationOptions opt = {}) {
  return make_standard<double>(s, opt);
}

/// What the plate did, for comparing runs and scalars: the mean displacement of the particles
/// from their lattice sites and the net x-force on the driven strip.
struct StateFigures {
  double mean_displacement_m = 0, strip_force_x_n = 0;
};
template <class Sim>
StateFigures state_figures(const Sim& sim, const Spec& spec) {
  const auto& p = sim.particles();
  double disp = 0, strip = 0;
  for (long iz = 0; iz < spec.nz; ++iz)
    for (long iy = 0; iy < spec.ny; ++iy)
      for (long ix = 0; ix < spec.nx; ++ix) {
        const auto i = spec.index(ix, iy, iz);
        const Eigen::Vector3d x0(static_cast<double>(ix) * spec.diameter,
                                 static_cast<double>(iy) * spec.diameter,
                                 static_cast<double>(iz) * spec.diameter);
        disp += (p.x.col(i).template cast<double>() - x0).norm();
        if (ix == spec.nx - 1 && spec.in_strip(iy)) strip += static_cast<double>(p.f(0, i));
      }
  return {disp / static_cast<double>(p.size()), strip};
}

}  // namespace icedem::scene::plate

namespace icedem {
namespace plate = scene::plate;  ///< (the name the first version used)
}  // namespace icedem
