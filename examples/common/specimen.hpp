#pragma once
// Shared pieces of the numerical laboratory tests (uniaxial_compression, three_point_bending):
// the material and numerics read from the common command line, the bonded specimen, the contact
// laws (sphere-sphere and sphere-platen/roller), the time step, VTK frames, progress on stderr,
// and the small analysis helpers (linear fit on the rising branch).
//
// Model choices (stated once here, printed in every summary):
// - bonds: Potyondy-Cundall parallel bonds (ParallelBond) with the Mohr-Coulomb criterion of
//   Di et al. 2017 / Ji et al. 2016 (MohrCoulomb), signed normal force (tensile_uses_abs_normal
//   off), moment factor beta = 1;
// - every lattice neighbour is bonded: the bond gap tolerance is widened to cover the jitter and
//   the radius scatter of the packing (2.2 jitter + s / (1 - s) + 0.01, at most 0.49);
// - unbonded sphere-sphere contact (after a bond broke): LinearContact with
//   k_n = K_n = k_n_bar A = pi E_b (lambda R)^2 / (2 R) = pi E_b lambda^2 R / 2 for the nominal
//   radius R = d / 2 -- the axial stiffness of the intact bond between the same two spheres
//   (physics.md 3), so a pair is as stiff in compression after breaking as before;
//   k_s = k_n / kappa (the bond's stiffness ratio), Coulomb friction --friction, restitution
//   --restitution;
// - sphere-structure contact (platens, rollers): the same k_n and k_s, friction
//   --platen-friction (ice on steel, 0.1), restitution --restitution;
// - no gravity, no water: a laboratory test whose loads dwarf the specimen's weight;
// - Cundall local damping --damping (0.7) for a quasi-static response; velocity Verlet; the
//   driven platen / roller starts from rest and reaches --loading-speed after a linear ramp over
//   --ramp-time (a sudden start rings the specimen, and local damping is slow to quieten a
//   vibration riding on a steady drift);
// - no mass (density) scaling: the default runs are fast enough at the real ice density;
// - time step: --timestep, or 0.2 of the guard's critical step when 0.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <icedem/icedem.hpp>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/cli.hpp"

namespace icedem::lab {

namespace fs = std::filesystem;
using cli::Json;
using cli::Options;
using cli::UsageError;

/// The lab specimen's policies in scalar S (three_point_bending --scalar float measures what
/// single precision costs; everything else runs in double).
template <class S>
using BondOf = ParallelBond<S, MohrCoulomb<S>>;
template <class S>
using ContactOf = LinearContact<S>;
template <class S>
using SimOf =
    Simulation<S, ContactOf<S>, BondOf<S>, CellList, NoBodyForce<S>, LocalDamping, VelocityVerlet>;
using Bond = BondOf<double>;
using Contact = ContactOf<double>;
using Sim = SimOf<double>;

/// Declares the options the lab tests share beyond add_common().
inline void add_lab_options(Options& o) {
  o.add("damping", "0.7", "Cundall local damping alpha in [0, 1) (quasi-static test)");
  o.add("platen-friction", "0.1",
        "sphere-platen / sphere-roller friction coefficient [-] (ice on steel)");
  o.add("stop-fraction", "0.5",
        "stop when the load has dropped below this fraction of the peak, in (0, 1)");
  o.add("csv-every", "10", "write a CSV row every N steps (>= 1)");
  o.flag("no-plot", "do not run plot.py (no PNG)");
  o.flag("contact-beside-bond",
         "a frictional contact acts beside every intact bond in compression (PFC's linear "
         "parallel-bond formulation); default: contacts only between unbonded pairs");
  o.flag("unbreakable",
         "bonds never break (elastic checks): both bond strengths set to the largest double");
}

/// Everything read from the common and lab options, validated.
struct Settings {
  double diameter = 0.05;
  pack::Lattice lattice = pack::Lattice::simple_cubic;
  double jitter = 0, radius_scatter = 0, density = 920;
  double bond_modulus = 1e9, stiffness_ratio = 2.5, bond_radius = 1;
  double tensile_strength = 0.6e6, shear_strength = 0.6e6, bond_friction = 0.3, strength_cov = 0;
  double friction = 0.3, restitution = 0.5, timestep = 0;
  std::uint64_t seed = 1;
  int threads = 0;
  fs::path out;
  long long vtk_every = 0, csv_every = 10;
  std::string params;
  bool quiet = false, no_plot = false, unbreakable = false, contact_beside_bond = false;
  double damping = 0.7, platen_friction = 0.1, stop_fraction = 0.5;

  /// Axial stiffness of an intact bond between two nominal spheres, K_n = pi E_b lambda^2 R / 2.
  [[nodiscard]] double contact_kn() const {
    const double R = 0.5 * diameter, rb = bond_radius * R;
    return bond_modulus / (2 * R) * pi * rb * rb;
  }
  [[nodiscard]] double contact_ks() const { return contact_kn() / stiffness_ratio; }
  [[nodiscard]] double bond_gap_tolerance() const {
    return std::min(0.49, 0.01 + 2.2 * jitter + radius_scatter / (1 - radius_scatter));
  }
};

/// Reads the common options (after applying --params) and the lab options.
inline Settings read_settings(Options& o) {
  Settings s;
  s.params = o.str("params");
  if (!s.params.empty()) o.apply_params_file(s.params);
  s.diameter = o.positive("particle-diameter");
  try {
    s.lattice = pack::parse_lattice(o.str("packing"));
  } catch (const InputError&) {
    throw UsageError("--packing = " + o.str("packing") + ": must be sc, fcc or hcp");
  }
  s.jitter = o.in_range("jitter", 0, 0.2);
  s.radius_scatter = o.in_range("radius-scatter", 0, 0.5, false, true);
  s.density = o.positive("density");
  s.bond_modulus = o.positive("bond-modulus");
  s.stiffness_ratio = o.positive("stiffness-ratio");
  s.bond_radius = o.in_range("bond-radius", 0, 2, true, false);
  s.tensile_strength = o.positive("bond-tensile-strength");
  s.shear_strength = o.positive("bond-shear-strength");
  s.bond_friction = o.non_negative("bond-friction");
  s.strength_cov = o.in_range("strength-cov", 0, 0.5, false, true);
  s.friction = o.non_negative("friction");
  s.restitution = o.in_range("restitution", 0, 1, true, false);
  s.timestep = o.non_negative("timestep");
  s.seed = static_cast<std::uint64_t>(o.integer("seed", 0, std::numeric_limits<long long>::max()));
  s.threads = static_cast<int>(o.integer("threads", 0, 4096));
  s.out = o.str("out");
  if (s.out.empty()) throw UsageError("--out: must not be empty");
  s.vtk_every = o.integer("vtk-every", 0, std::numeric_limits<long long>::max());
  s.quiet = o.flag_value("quiet");
  s.damping = o.in_range("damping", 0, 1, false, true);
  s.platen_friction = o.non_negative("platen-friction");
  s.stop_fraction = o.in_range("stop-fraction", 0, 1, true, true);
  s.csv_every = o.integer("csv-every", 1, std::numeric_limits<long long>::max());
  s.no_plot = o.flag_value("no-plot");
  s.unbreakable = o.flag_value("unbreakable");
  s.contact_beside_bond = o.flag_value("contact-beside-bond");
  return s;
}

/// A specimen dimension must hold at least one particle.
inline double dimension(const Options& o, const std::string& name, double diameter) {
  const double v = o.positive(name);
  if (v < diameter)
    throw UsageError("--" + name + " = " + o.str(name) + ": must be >= the particle diameter " +
                     o.str("particle-diameter") + " m");
  return v;
}

/// Linear contact law in scalar S with the lab's stiffness and the given friction.
template <class S>
ContactOf<S> contact_of(const Settings& s, double friction) {
  typename ContactOf<S>::params p;
  p.kn = static_cast<S>(s.contact_kn());
  p.ks = static_cast<S>(s.contact_ks());
  p.friction = static_cast<S>(friction);
  p.restitution = static_cast<S>(s.restitution);
  return ContactOf<S>(p);
}
/// Sphere-sphere contact law (k_n = K_n of an intact bond; see the header comment).
template <class S = double>
ContactOf<S> particle_contact(const Settings& s) {
  return contact_of<S>(s, s.friction);
}
/// Sphere-platen / sphere-roller contact law (same stiffness, steel friction).
template <class S = double>
ContactOf<S> structure_contact(const Settings& s) {
  return contact_of<S>(s, s.platen_friction);
}

/// Lattice box of spheres with the packing options (origin = lower corner of the box).
inline pack::Packing<double> packing(const Settings& s, const Vec3<double>& size,
                                     const Vec3<double>& origin = Vec3<double>::Zero()) {
  pack::BoxSpec b;
  b.origin = origin;
  b.size = size;
  b.diameter = s.diameter;
  b.lattice = s.lattice;
  b.jitter = s.jitter;
  b.radius_scatter = s.radius_scatter;
  b.seed = s.seed;
  return pack::box<double>(b);
}

/// The simulation over the given spheres, every lattice neighbour bonded (scalar S: the packing
/// is generated in double and rounded once).
template <class S = double>
SimOf<S> make_simulation(const Settings& s, const pack::Packing<double>& pk) {
  if (pk.size() < 2)
    throw UsageError(
        "the specimen holds fewer than 2 particles: enlarge it or reduce --particle-diameter");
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
  ps.append(pos, radii, static_cast<S>(s.density));
  ParallelBondParams bp;
  bp.bond_modulus = s.bond_modulus;
  bp.stiffness_ratio = s.stiffness_ratio;
  bp.radius_multiplier = s.bond_radius;
  bp.bond_gap_tolerance = s.bond_gap_tolerance();
  bp.keep_compression_contact = s.contact_beside_bond;
  if (s.strength_cov > 0) bp.scatter = {StrengthScatter::Kind::normal, s.strength_cov, s.seed};
  typename MohrCoulomb<S>::params mc;
  mc.tensile_strength = static_cast<S>(s.tensile_strength);
  mc.shear_strength = static_cast<S>(s.shear_strength);
  mc.friction = static_cast<S>(s.bond_friction);
  if (s.unbreakable)  // a finite stress never exceeds it: no bond breaks, nothing is clamped
    mc.tensile_strength = mc.shear_strength = std::numeric_limits<S>::max();
  SimOf<S> sim(std::move(ps), particle_contact<S>(s), BondOf<S>(bp, MohrCoulomb<S>(mc)), CellList{},
               NoBodyForce<S>{}, LocalDamping(s.damping), VelocityVerlet{}, SimulationOptions{});
  if (sim.bond_touching() == 0)
    throw UsageError("the packing has no touching pairs: no bonds (check --packing / --jitter)");
  return sim;
}

/// Axis-aligned bounding box of the spheres (surfaces, not centres).
struct Extents {
  Vec3<double> lo, hi;
  [[nodiscard]] Vec3<double> size() const { return hi - lo; }
  [[nodiscard]] Vec3<double> center() const { return 0.5 * (lo + hi); }
};
template <class S>
Extents extents(const ParticleStore<S>& p) {
  Extents e{Vec3<double>::Constant(std::numeric_limits<double>::infinity()),
            Vec3<double>::Constant(-std::numeric_limits<double>::infinity())};
  for (index_t i = 0; i < p.size(); ++i) {
    const Vec3<double> x = p.x.col(i).template cast<double>();
    const auto r = static_cast<double>(p.radius[i]);
    e.lo = e.lo.cwiseMin(Vec3<double>(x.array() - r));
    e.hi = e.hi.cwiseMax(Vec3<double>(x.array() + r));
  }
  return e;
}

/// The step: --timestep, or 0.2 dt_crit of the guard; a step above the limit is bad input.
struct StepChoice {
  double dt = 0;
  TimestepLimit limit;
};
template <class SimT>
StepChoice choose_timestep(SimT& sim, const Settings& s) {
  StepChoice c;
  c.limit = sim.timestep_limit();
  if (!std::isfinite(c.limit.dt_crit))
    throw UsageError("no stiffness to limit the time step (no bonds and no contacts)");
  if (s.timestep == 0) {
    c.dt = 0.2 * c.limit.dt_crit;
  } else {
    if (s.timestep > c.limit.dt_crit) {
      std::ostringstream os;
      os.precision(4);
      os << "--timestep = " << s.timestep << ": must be below the stable limit " << c.limit.dt_crit
         << " s (limiting mode: " << c.limit.mode << "); 0 picks 0.2 of it";
      throw UsageError(os.str());
    }
    c.dt = s.timestep;
  }
  return c;
}

/// Per-particle and per-bond VTK frames plus two ParaView collections (particles.pvd,
/// bonds.pvd) in <out>; frames go to <out>/vtk/.
template <class SimT = Sim>
class VtkFrames {
 public:
  VtkFrames(const fs::path& out, long long every, const SimT& sim)
      : out_(out), every_(every), pp_(out / "particles.pvd"), pb_(out / "bonds.pvd") {
    if (every_ > 0) initial_ = sim.intact_bond_counts();
  }
  /// Writes a frame when the step is a multiple of --vtk-every (or when forced).
  void maybe(const SimT& sim, bool force = false) {
    if (every_ <= 0) return;
    if (!force && sim.steps() % every_ != 0) return;
    if (sim.steps() == last_) return;
    last_ = sim.steps();
    char name[64];
    std::snprintf(name, sizeof name, "%09lld", static_cast<long long>(sim.steps()));
    const auto counts = sim.intact_bond_counts();
    auto pd = io::particle_frame(sim.particles(), counts);
    io::VtkArray bf{"broken_fraction", 1, {}};
    bf.values.reserve(counts.size());
    for (std::size_t i = 0; i < counts.size(); ++i)
      bf.values.push_back(initial_[i] > 0 ? 1.0 - static_cast<double>(counts[i]) / initial_[i]
                                          : 0.0);
    pd.point_data.push_back(std::move(bf));
    const std::string pf = std::string("vtk/particles_") + name + ".vtp";
    pd.write(out_ / pf);
    const auto& bs = sim.bonds();
    std::vector<double> intact(bs.intact.begin(), bs.intact.end());
    const std::string bfile = std::string("vtk/bonds_") + name + ".vtp";
    io::bond_frame(sim.particles(), bs.a, bs.b, intact, "intact").write(out_ / bfile);
    pp_.add(sim.time(), pf);
    pb_.add(sim.time(), bfile);
  }
  [[nodiscard]] std::size_t frames() const { return pp_.size(); }

 private:
  fs::path out_;
  long long every_;
  io::PvdCollection pp_, pb_;
  std::vector<int> initial_;
  std::int64_t last_ = -1;
};

/// Progress lines on stderr, at most one per second of wall time.
class Progress {
 public:
  Progress(std::string prog, bool quiet) : prog_(std::move(prog)), quiet_(quiet) {}
  template <class F>
  void tick(F&& line) {
    if (quiet_) return;
    const double t = clock_.seconds();
    if (t - last_ < 1.0) return;
    last_ = t;
    std::cerr << prog_ << ": " << line() << "\n";
  }
  void say(const std::string& s) const {
    if (!quiet_) std::cerr << prog_ << ": " << s << "\n";
  }

 private:
  std::string prog_;
  bool quiet_;
  cli::Stopwatch clock_;
  double last_ = 0;
};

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

/// Smooth start of a driven boundary: the fraction of the full speed at time t for a linear
/// ramp over ramp_time (1 when ramp_time is 0).
inline double ramp_factor(double t, double ramp_time) {
  return ramp_time > 0 ? std::min(1.0, t / ramp_time) : 1.0;
}

/// Records the material and numerics of a run in the summary.
inline void put_settings(Json& j, const Settings& s, const StepChoice& dt) {
  j.set("particle_diameter_m", s.diameter);
  j.set("packing", pack::to_string(s.lattice));
  j.set("jitter", s.jitter);
  j.set("radius_scatter", s.radius_scatter);
  j.set("density_kg_m3", s.density);
  j.set("bond_modulus_pa", s.bond_modulus);
  j.set("stiffness_ratio", s.stiffness_ratio);
  j.set("bond_radius_multiplier", s.bond_radius);
  j.set("bond_tensile_strength_pa", s.tensile_strength);
  j.set("unbreakable", s.unbreakable);
  j.set("contact_beside_bond", s.contact_beside_bond);
  j.set("bond_shear_strength_pa", s.shear_strength);
  j.set("bond_friction", s.bond_friction);
  j.set("strength_cov", s.strength_cov);
  j.set("bond_gap_tolerance", s.bond_gap_tolerance());
  j.set("breakage", "mohr_coulomb, signed normal force, beta = 1");
  j.set("friction", s.friction);
  j.set("restitution", s.restitution);
  j.set("platen_friction", s.platen_friction);
  j.set("contact_kn_n_m", s.contact_kn());
  j.set("contact_ks_n_m", s.contact_ks());
  j.set("contact_stiffness_choice",
        "k_n = K_n of an intact bond = pi E_b lambda^2 R / 2, k_s = k_n / kappa");
  j.set("damping", s.damping);
  j.set("gravity", false);
  j.set("mass_scaling", false);
  j.set("timestep_s", dt.dt);
  j.set("dt_crit_s", dt.limit.dt_crit);
  j.set("timestep_limit_mode", dt.limit.mode);
  j.set("seed", static_cast<long long>(s.seed));
  j.set("threads", max_threads());
  if (!s.params.empty()) j.set("params_file", s.params);
  j.set("out", s.out.string());
}

/// "[a, b, c]" for a JSON array of three numbers.
inline std::string json_vec(const Vec3<double>& v) {
  return "[" + Json::num(v.x()) + ", " + Json::num(v.y()) + ", " + Json::num(v.z()) + "]";
}

/// The plot script in the example's source directory (ICEDEM_EXAMPLE_DIR).
inline fs::path plot_script(const char* example_dir) { return fs::path(example_dir) / "plot.py"; }

/// Runs the example's plot.py into s.out / png_name (an old plot is removed first, so a failed
/// plot never leaves a stale picture) and records the PNG in the summary when it was written.
inline void plot_into(Json& j, const Settings& s, const char* example_dir,
                      const std::string& png_name, std::vector<std::string> args) {
  if (s.no_plot) return;
  const fs::path png = s.out / png_name;
  std::error_code ec;
  fs::remove(png, ec);
  args.insert(args.begin() + 1, png.string());
  cli::plot(plot_script(example_dir), args, s.quiet);
  if (fs::exists(png)) j.set("png", png.string());
}

}  // namespace icedem::lab
