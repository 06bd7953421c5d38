#pragma once
// Scenes shared by the robustness tests (unit/test_checkpoint.cpp, regression/test_stability.cpp),
// the structure tests (unit/geometry/test_structure.cpp, test_mount.cpp) and the loaded bonded
// blocks of the bond-order, resume and MPI tests.
#include <icedem/packing.hpp>
#include <icedem/simulation.hpp>

namespace icedem::scenes {

/// A simple cubic packing of spheres of d = 0.1 m filling `size`, with random velocities in
/// +-vmax (plus drift_x along x) and spins in +-wmax, seeded: once bonded, its bonds carry loads.
inline ParticleStore<double> moving_block(const Vec3<double>& size, std::uint64_t seed,
                                          double vmax = 0.05, double wmax = 1.0,
                                          double drift_x = 0) {
  pack::BoxSpec spec;
  spec.size = size;
  spec.diameter = 0.1;
  const auto pk = pack::box<double>(spec);
  ParticleStore<double> p;
  p.append(pk.positions, pk.radii, 920.0);
  Rng rng(seed);
  for (index_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      p.v(k, i) = rng.uniform(-vmax, vmax) + (k == 0 ? drift_x : 0.0);
      p.omega(k, i) = rng.uniform(-wmax, wmax);
    }
  return p;
}

/// The parallel bond of those blocks: K_n = 1e8 N/m a bond (the benchmark plate's), k_n / k_s
/// = 4, Mohr-Coulomb tensile and shear strengths `strength` [Pa].
inline ParallelBond<double, MohrCoulomb<double>> block_bond(double strength) {
  ParallelBondParams bp;
  bp.kn_per_area = 1e8 / (pi * 0.05 * 0.05);
  bp.stiffness_ratio = 4;
  MohrCoulomb<double>::params mp;
  mp.tensile_strength = strength;
  mp.shear_strength = strength;
  return {bp, MohrCoulomb<double>(mp)};
}

/// A frictionless, undamped linear contact of normal stiffness kn (no tangential spring).
inline LinearContact<double> elastic_linear(double kn) {
  LinearContact<double>::params p;
  p.kn = kn;
  p.ks = 0;
  p.friction = 0;
  p.restitution = 1;
  return LinearContact<double>(p);
}

template <class S, class Integrator = VelocityVerlet, class Body = NoBodyForce<S>, class State = S>
using ImpactSim = Simulation<S, LinearContact<S>, ParallelBond<S, MohrCoulomb<S>, State>, CellList,
                             Body, NoDamping, Integrator>;

struct ImpactSpec {
  int n = 4;                 ///< spheres per edge of the cubic block
  double d = 0.05;           ///< sphere diameter [m]
  double speed = 20;         ///< initial velocity towards the plate (-x) [m/s]
  double gap = 0.1;          ///< distance of the block's lower corner from the plate [m]
  double strength = 0.6e6;   ///< bond tensile and shear strength [Pa]
  double scatter_cov = 0.2;  ///< per-bond strength scatter (exercises the scale arrays)
  double skin = -1;          ///< Verlet skin [m] (SimulationOptions::skin; < 0: its default)
  bool compression_contact = false;  ///< contacts act beside intact bonds in compression
};

/// A bonded simple-cubic block (n^3 spheres of ice, every lattice neighbour bonded, Mohr-Coulomb
/// bonds with scattered strengths) flying at `speed` into a fixed rigid plate, the plane x = 0;
/// frictional linear contacts between fragments and with the plate; no gravity. State: the
/// bonds' load type (float beside a double S: mixed precision).
template <class S, class Integrator = VelocityVerlet, class Body = NoBodyForce<S>, class State = S>
ImpactSim<S, Integrator, Body, State> impact_block(const ImpactSpec& sp = {}) {
  pack::BoxSpec b;
  b.origin = {sp.gap, 0, 0};
  b.size = {sp.n * sp.d, sp.n * sp.d, sp.n * sp.d};
  b.diameter = sp.d;
  const auto pk = pack::box<S>(b);
  ParticleStore<S> ps;
  ps.append(pk.positions, pk.radii, S(920));
  for (index_t i = 0; i < ps.size(); ++i) ps.v.col(i) = Vec3<S>(S(-sp.speed), 0, 0);
  ParallelBondParams bp;
  bp.scatter.kind = StrengthScatter::Kind::normal;
  bp.scatter.spread = sp.scatter_cov;
  bp.scatter.seed = 3;
  bp.keep_compression_contact = sp.compression_contact;
  typename MohrCoulomb<S>::params mc{S(sp.strength), S(sp.strength), S(0.3)};
  typename LinearContact<S>::params cp{S(1e7), S(4e6), S(0.3), S(0.5)};
  SimulationOptions so;
  so.skin = sp.skin;
  ImpactSim<S, Integrator, Body, State> sim(
      std::move(ps), LinearContact<S>(cp),
      ParallelBond<S, MohrCoulomb<S>, State>(bp, MohrCoulomb<S>(mc)), {}, {}, {}, {}, so);
  sim.bond_touching();
  sim.add_structure(geom::Plane<S>{Vec3<S>(0, 0, 0), Vec3<S>(1, 0, 0)}, LinearContact<S>(cp),
                    "plate");
  return sim;
}

/// The same block at rest between the fixed plate (x = 0, touching it) and a press (a plane
/// facing -x, tilted by `tilt` towards +y so that it shears the block, 1 mm from it) that moves
/// in at `press_speed`: the block is crushed, bonds
/// break progressively and the fragments stay packed in frictional contact with each other and
/// with both plates.
template <class S, class Integrator = VelocityVerlet, class Body = NoBodyForce<S>, class State = S>
ImpactSim<S, Integrator, Body, State> crushed_block(ImpactSpec sp = {}, double press_speed = 5,
                                                    double tilt = 0.5) {
  sp.speed = 0;
  sp.gap = 0;
  auto sim = impact_block<S, Integrator, Body, State>(sp);
  typename LinearContact<S>::params cp{S(1e7), S(4e6), S(0.3), S(0.5)};
  sim.add_structure(geom::Plane<S>{Vec3<S>(S(sp.n * sp.d + 0.001), 0, 0), Vec3<S>(-1, S(tilt), 0)},
                    LinearContact<S>(cp), "press", Vec3<S>(S(-press_speed), 0, 0));
  return sim;
}

/// Total momentum of the particles [kg m/s] (in double whatever S is).
template <class Sim>
Vec3<double> momentum(const Sim& sim) {
  const auto& p = sim.particles();
  Vec3<double> m = Vec3<double>::Zero();
  for (index_t i = 0; i < p.size(); ++i)
    m += static_cast<double>(p.mass[i]) * p.v.col(i).template cast<double>();
  return m;
}

}  // namespace icedem::scenes
