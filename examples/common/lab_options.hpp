#pragma once
// The command line of the laboratory programs (uniaxial_compression, three_point_bending): the
// common options read into the library's scene::LabMaterial, the lab options, and the output a
// lab run writes (settings in the summary, progress, the plot).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <icedem/io/csv.hpp>
#include <icedem/io/frame_series.hpp>
#include <icedem/scene/lab.hpp>
#include <icedem/sim/timestep_pick.hpp>
#include <iostream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "common/cli.hpp"

namespace icedem::cli {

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

/// The library's material plus what a lab program adds.
struct LabRun {
  scene::LabMaterial m;
  double timestep = 0, stop_fraction = 0.5;
  int threads = 0;
  std::filesystem::path out;
  long long vtk_every = 0, csv_every = 10;
  std::string params;
  bool quiet = false, no_plot = false;
};

/// Reads the common options (after applying --params) and the lab options.
inline LabRun read_lab(Options& o) {
  LabRun s;
  auto& m = s.m;
  s.params = o.str("params");
  if (!s.params.empty()) o.apply_params_file(s.params);
  m.diameter = o.positive("particle-diameter");
  try {
    m.lattice = pack::parse_lattice(o.str("packing"));
  } catch (const InputError&) {
    throw UsageError("--packing = " + o.str("packing") + ": must be sc, fcc or hcp");
  }
  m.jitter = o.in_range("jitter", 0, 0.2);
  m.radius_scatter = o.in_range("radius-scatter", 0, 0.5, false, true);
  m.density = o.positive("density");
  m.bond_modulus = o.positive("bond-modulus");
  m.stiffness_ratio = o.positive("stiffness-ratio");
  m.bond_radius = o.in_range("bond-radius", 0, 2, true, false);
  m.tensile_strength = o.positive("bond-tensile-strength");
  m.shear_strength = o.positive("bond-shear-strength");
  m.bond_friction = o.non_negative("bond-friction");
  m.strength_cov = o.in_range("strength-cov", 0, 0.5, false, true);
  m.friction = o.non_negative("friction");
  m.restitution = o.in_range("restitution", 0, 1, true, false);
  m.seed = static_cast<std::uint64_t>(o.integer("seed", 0, std::numeric_limits<long long>::max()));
  m.damping = o.in_range("damping", 0, 1, false, true);
  m.platen_friction = o.non_negative("platen-friction");
  m.unbreakable = o.flag_value("unbreakable");
  m.contact_beside_bond = o.flag_value("contact-beside-bond");
  s.timestep = o.non_negative("timestep");
  s.threads = static_cast<int>(o.integer("threads", 0, 4096));
  s.out = o.str("out");
  if (s.out.empty()) throw UsageError("--out: must not be empty");
  s.vtk_every = o.integer("vtk-every", 0, std::numeric_limits<long long>::max());
  s.quiet = o.flag_value("quiet");
  s.stop_fraction = o.in_range("stop-fraction", 0, 1, true, true);
  s.csv_every = o.integer("csv-every", 1, std::numeric_limits<long long>::max());
  s.no_plot = o.flag_value("no-plot");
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

/// --timestep, or 0.2 of the guard's critical step; a step above the limit is bad input.
template <class Sim>
TimestepChoice lab_timestep(Sim& sim, const LabRun& s) {
  try {
    return pick_timestep(sim, s.timestep, 0.2);
  } catch (const InputError& e) {
    throw UsageError(std::string("--timestep: ") + e.what() + "; 0 picks 0.2 of the limit");
  }
}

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
  Stopwatch clock_;
  double last_ = 0;
};

/// "[a, b, c]" for a JSON array of three numbers.
inline std::string json_vec(const Vec3<double>& v) {
  std::string s = "[";
  s += Json::num(v.x());
  s += ", ";
  s += Json::num(v.y());
  s += ", ";
  s += Json::num(v.z());
  s += "]";
  return s;
}

/// Records the material and numerics of a run in the summary.
inline void put_lab_settings(Json& j, const LabRun& s, const TimestepChoice& dt) {
  const auto& m = s.m;
  j.set("particle_diameter_m", m.diameter);
  j.set("packing", pack::to_string(m.lattice));
  j.set("jitter", m.jitter);
  j.set("radius_scatter", m.radius_scatter);
  j.set("density_kg_m3", m.density);
  j.set("bond_modulus_pa", m.bond_modulus);
  j.set("stiffness_ratio", m.stiffness_ratio);
  j.set("bond_radius_multiplier", m.bond_radius);
  j.set("bond_tensile_strength_pa", m.tensile_strength);
  j.set("unbreakable", m.unbreakable);
  j.set("contact_beside_bond", m.contact_beside_bond);
  j.set("bond_shear_strength_pa", m.shear_strength);
  j.set("bond_friction", m.bond_friction);
  j.set("strength_cov", m.strength_cov);
  j.set("bond_gap_tolerance", m.bond_gap_tolerance());
  j.set("breakage", "mohr_coulomb, signed normal force, beta = 1");
  j.set("friction", m.friction);
  j.set("restitution", m.restitution);
  j.set("platen_friction", m.platen_friction);
  j.set("contact_kn_n_m", m.contact_kn());
  j.set("contact_ks_n_m", m.contact_ks());
  j.set("contact_stiffness_choice",
        "k_n = K_n of an intact bond = pi E_b lambda^2 R / 2, k_s = k_n / kappa");
  j.set("damping", m.damping);
  j.set("gravity", false);
  j.set("mass_scaling", false);
  j.set("timestep_s", dt.dt);
  j.set("dt_crit_s", dt.limit.dt_crit);
  j.set("timestep_limit_mode", dt.limit.mode);
  j.set("seed", static_cast<long long>(m.seed));
  j.set("threads", max_threads());
  if (!s.params.empty()) j.set("params_file", s.params);
  j.set("out", s.out.string());
}

/// Runs the example's plot.py into s.out / png_name (an old plot is removed first, so a failed
/// plot never leaves a stale picture) and records the PNG in the summary when it was written.
inline void plot_into(Json& j, const LabRun& s, const char* example_dir,
                      const std::string& png_name, std::vector<std::string> args) {
  if (s.no_plot) return;
  const std::filesystem::path png = s.out / png_name;
  std::error_code ec;
  std::filesystem::remove(png, ec);
  args.insert(args.begin() + 1, png.string());
  plot(std::filesystem::path(example_dir) / "plot.py", args, s.quiet);
  if (std::filesystem::exists(png)) j.set("png", png.string());
}

}  // namespace icedem::cli
