#pragma once
// The numerical laboratory (Di et al. 2017, the calibration): what the uniaxial compression and
// three-point bending tests share.
//
// Model choices (stated once here; the programs print them in every summary):
// - bonds: Potyondy-Cundall parallel bonds (ParallelBond) with the Mohr-Coulomb criterion of
//   Di et al. 2017 / Ji et al. 2016 (MohrCoulomb), signed normal force (tensile_uses_abs_normal
//   off), moment factor beta = 1;
// - every lattice neighbour is bonded: the bond gap tolerance is widened to cover the jitter and
//   the radius scatter of the packing (pack::bond_gap_tolerance);
// - unbonded sphere-sphere contact (after a bond broke): LinearContact with k_n = K_n of the
//   intact bond between the same two nominal spheres (bond_matched_contact), k_s = k_n / kappa,
//   Coulomb friction and restitution of the material;
// - sphere-structure contact (platens, rollers): the same k_n and k_s, the platen friction;
// - no gravity, no water: a laboratory test whose loads dwarf the specimen's weight;
// - Cundall local damping for a quasi-static response; velocity Verlet; the driven platen or
//   roller starts from rest and reaches its speed after a linear ramp (a sudden start rings
//   the specimen, and local damping is slow to quieten a vibration riding on a steady drift);
// - no mass scaling.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../bond/parallel_bond.hpp"
#include "../broadphase/cell_list.hpp"
#include "../contact/linear.hpp"
#include "../forces/body_forces.hpp"
#include "../forces/damping.hpp"
#include "../io/record_bytes.hpp"
#include "../particles/packing.hpp"
#include "../sim/simulation.hpp"

namespace icedem::scene {

/// The material and numerics of a lab specimen (SI units).
struct LabMaterial {
  double diameter = 0.05;
  pack::Lattice lattice = pack::Lattice::simple_cubic;
  double jitter = 0, radius_scatter = 0, density = 920;
  double bond_modulus = 1e9, stiffness_ratio = 2.5, bond_radius = 1;
  double tensile_strength = 0.6e6, shear_strength = 0.6e6, bond_friction = 0.3, strength_cov = 0;
  double friction = 0.3, restitution = 0.5, platen_friction = 0.1;
  double damping = 0.7;
  std::uint64_t seed = 1;
  bool unbreakable = false;          ///< both strengths the largest finite value: no bond breaks
  bool contact_beside_bond = false;  ///< a compression contact acts beside every intact bond

  [[nodiscard]] ParallelBondParams bond_params() const {
    ParallelBondParams bp;
    bp.bond_modulus = bond_modulus;
    bp.stiffness_ratio = stiffness_ratio;
    bp.radius_multiplier = bond_radius;
    bp.bond_gap_tolerance = bond_gap_tolerance();
    bp.keep_compression_contact = contact_beside_bond;
    if (strength_cov > 0) bp.scatter = {StrengthScatter::Kind::normal, strength_cov, seed};
    return bp;
  }
  /// Axial stiffness of an intact bond between two nominal spheres, the contacts' k_n.
  [[nodiscard]] double contact_kn() const {
    return bond_matched_contact(bond_params(), 0.5 * diameter).kn;
  }
  [[nodiscard]] double contact_ks() const {
    return bond_matched_contact(bond_params(), 0.5 * diameter).ks;
  }
  [[nodiscard]] double bond_gap_tolerance() const {
    return pack::bond_gap_tolerance(jitter, radius_scatter);
  }
};

/// The lab specimen's policies in scalar S (float measures what single precision costs), the
/// bonds' loads kept in State (float beside a double S: mixed precision).
template <class S, class State = S>
using LabBond = ParallelBond<S, MohrCoulomb<S>, State>;
template <class S, class State = S>
using LabSim = Simulation<S, LinearContact<S>, LabBond<S, State>, CellList, NoBodyForce<S>,
                          LocalDamping, VelocityVerlet>;

/// Linear contact law in scalar S with the lab's stiffness and the given friction.
template <class S = double>
LinearContact<S> lab_contact(const LabMaterial& m, double friction) {
  typename LinearContact<S>::params p;
  p.kn = static_cast<S>(m.contact_kn());
  p.ks = static_cast<S>(m.contact_ks());
  p.friction = static_cast<S>(friction);
  p.restitution = static_cast<S>(m.restitution);
  return LinearContact<S>(p);
}

/// Lattice box of spheres of the material (origin = lower corner of the box).
inline pack::Packing<double> lab_packing(const LabMaterial& m, const Vec3<double>& size,
                                         const Vec3<double>& origin = Vec3<double>::Zero()) {
  pack::BoxSpec b;
  b.origin = origin;
  b.size = size;
  b.diameter = m.diameter;
  b.lattice = m.lattice;
  b.jitter = m.jitter;
  b.radius_scatter = m.radius_scatter;
  b.seed = m.seed;
  return pack::box<double>(b);
}

/// The simulation over the given spheres, every lattice neighbour bonded (scalar S: the packing
/// is generated in double and rounded once). InputError when the specimen holds fewer than two
/// spheres or no touching pair.
template <class S = double, class State = S>
LabSim<S, State> make_lab_simulation(const LabMaterial& m, const pack::Packing<double>& pk) {
  if (pk.size() < 2)
    throw InputError(
        "the specimen holds fewer than 2 particles: enlarge it or reduce the particle diameter");
  ParticleStore<S> ps;
  std::vector<Vec3<S>> pos;
  std::vector<S> radii;
  const auto n = pk.positions.size();
  pos.reserve(n);
  radii.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    pos.emplace_back(pk.positions[i].template cast<S>());
    radii.push_back(static_cast<S>(pk.radii[i]));
  }
  ps.append(pos, radii, static_cast<S>(m.density));
  typename MohrCoulomb<S>::params mc;
  mc.tensile_strength = static_cast<S>(m.tensile_strength);
  mc.shear_strength = static_cast<S>(m.shear_strength);
  mc.friction = static_cast<S>(m.bond_friction);
  if (m.unbreakable)  // a finite stress never exceeds it: no bond breaks, nothing is clamped
    mc.tensile_strength = mc.shear_strength = std::numeric_limits<S>::max();
  LabSim<S, State> sim(std::move(ps), lab_contact<S>(m, m.friction),
                       LabBond<S, State>(m.bond_params(), MohrCoulomb<S>(mc)), CellList{},
                       NoBodyForce<S>{}, LocalDamping(m.damping), VelocityVerlet{},
                       SimulationOptions{});
  if (sim.bond_touching() == 0)
    throw InputError("the packing has no touching pairs: no bonds (check the packing and jitter)");
  return sim;
}

/// Axis-aligned bounding box of spheres (surfaces, not centres).
struct Extents {
  Vec3<double> lo = Vec3<double>::Constant(std::numeric_limits<double>::infinity());
  Vec3<double> hi = Vec3<double>::Constant(-std::numeric_limits<double>::infinity());
  [[nodiscard]] Vec3<double> size() const { return hi - lo; }
  [[nodiscard]] Vec3<double> center() const { return 0.5 * (lo + hi); }
  void add(const Vec3<double>& x, double r) {
    lo = lo.cwiseMin(Vec3<double>(x.array() - r));
    hi = hi.cwiseMax(Vec3<double>(x.array() + r));
  }
};
template <class S>
Extents extents(const ParticleStore<S>& p) {
  Extents e;
  for (index_t i = 0; i < p.size(); ++i)
    e.add(p.x.col(i).template cast<double>(), static_cast<double>(p.radius[i]));
  return e;
}
inline Extents extents(const pack::Packing<double>& pk) {
  Extents e;
  for (std::size_t i = 0; i < pk.positions.size(); ++i) e.add(pk.positions[i], pk.radii[i]);
  return e;
}

/// Smooth start of a driven boundary: the fraction of the full speed at time t for a linear
/// ramp over ramp_time (1 when ramp_time is 0).
inline double ramp_factor(double t, double ramp_time) {
  return ramp_time > 0 ? std::min(1.0, t / ramp_time) : 1.0;
}

/// Least-squares line y = slope x + intercept through the rising branch between lo and hi times
/// the peak: from the first sample at or above lo * peak up to the first sample above hi * peak
/// (before the peak). NaN slope when fewer than 3 samples fall in the window.
struct LineFit {
  double slope = std::numeric_limits<double>::quiet_NaN();
  double intercept = std::numeric_limits<double>::quiet_NaN();
  double r2 = std::numeric_limits<double>::quiet_NaN();
  std::size_t samples = 0;
};
inline LineFit rising_fit(const std::vector<double>& x, const std::vector<double>& y,
                          std::size_t ipeak, double lo = 0.2, double hi = 0.5) {
  LineFit f;
  if (y.empty() || ipeak >= y.size()) return f;
  const double peak = y[ipeak];
  std::size_t b = 0;
  while (b < ipeak && y[b] < lo * peak) ++b;
  std::size_t e = b;
  while (e < ipeak && y[e] <= hi * peak) ++e;
  if (e < b + 3) return f;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  const auto n = static_cast<double>(e - b);
  for (std::size_t i = b; i < e; ++i) sx += x[i], sy += y[i];
  const double mx = sx / n, my = sy / n;
  for (std::size_t i = b; i < e; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx, sxy += dx * dy, syy += dy * dy;
  }
  if (!(sxx > 0)) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  f.r2 = syy > 0 ? sxy * sxy / (sxx * syy) : 1.0;
  f.samples = e - b;
  return f;
}

/// A lab test's history as bytes (a checkpoint's payload): the series, then the peak and its
/// index; read_history() fills them back (InputError when the bytes do not fit).
inline std::string write_history(const std::vector<const std::vector<double>*>& series, double peak,
                                 std::size_t ipeak) {
  io::RecordWriter w;
  for (const auto* v : series) w.vec(*v);
  w.value(peak);
  w.value(static_cast<std::uint64_t>(ipeak));
  return w.str();
}
inline void read_history(const std::string& b, const std::vector<std::vector<double>*>& series,
                         double& peak, std::size_t& ipeak) {
  io::RecordReader r(b, "lab test history");
  for (auto* v : series) r.vec(*v);
  std::uint64_t ip = 0;
  r.value(peak);
  r.value(ip);
  ipeak = static_cast<std::size_t>(ip);
  if (r.left() != 0 || (!series.empty() && ipeak > series[0]->size())) r.fail("inconsistent");
}

}  // namespace icedem::scene
