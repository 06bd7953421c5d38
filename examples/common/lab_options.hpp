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
#include <icedem/scene/three_point_bending.hpp>
#include <icedem/sim/timestep_pick.hpp>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/checkpointing.hpp"
#include "common/cli.hpp"

namespace icedem::cli {

/// Declares the options the lab tests share beyond add_common().
inline void add_lab_options(Options& o) {
  o.add("damping", "0.7", "Cundall local damping alpha (quasi-static test)", {0, 1, false, true});
  o.add("platen-friction", "0.1",
        "sphere-platen / sphere-roller friction coefficient [-] (ice on steel)", within(0, 10));
  o.add("stop-fraction", "0.5", "stop when the load has dropped below this fraction of the peak",
        {0, 1, true, true});
  o.add("csv-every", "10", "write a CSV row every N steps", within(1, 1e12));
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
  m.lattice = lattice_option(o);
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
  s.out = prepare_out(o);
  s.vtk_every = o.integer("vtk-every", 0, std::numeric_limits<long long>::max());
  s.quiet = o.flag_value("quiet");
  s.stop_fraction = o.in_range("stop-fraction", 0, 1, true, true);
  s.csv_every = o.integer("csv-every", 1, std::numeric_limits<long long>::max());
  s.no_plot = o.flag_value("no-plot");
  return s;
}

/// A specimen box of the material is refused, before it is built, above max_particles.
inline void check_specimen(const scene::LabMaterial& m, const Vec3<double>& size,
                           const std::string& what) {
  pack::BoxSpec b;
  b.size = size;
  b.diameter = m.diameter;
  b.lattice = m.lattice;
  check_particles(pack::site_bound(b), what + ", --particle-diameter = " + Json::num(m.diameter));
}

/// A specimen dimension must hold at least one particle.
inline double dimension(const Options& o, const std::string& name, double diameter) {
  const double v = o.positive(name);
  if (v < diameter)
    throw UsageError("--" + name + " = " + o.str(name) + ": must be >= the particle diameter " +
                     o.str("particle-diameter") + " m");
  return v;
}

/// The beam and loading options of three_point_bending (scene::BendingSpec).
inline void add_bending_options(Options& o) {
  o.add("span", "1.5", "support distance L [m]", positive_up_to(100));
  o.add("width", "0.25", "beam width b, along y and the roller axes [m]", positive_up_to(100));
  o.add("depth", "0.25", "beam depth h, along z (the load direction) [m]", positive_up_to(100));
  o.add("overhang", "0.1",
        "beam length beyond each support [m] (the lattice may shorten it by up to d / 2)",
        within(0, 100));
  o.add("roller-radius", "0.05", "radius of the three rollers [m]", positive_up_to(10));
  o.add("loading-speed", "0.01", "speed of the loading roller [m/s]", positive_up_to(10));
  o.add("ramp-time", "0.01",
        "the roller speed rises linearly from 0 over this time [s] (0: a sudden start)",
        within(0, 100));
  o.add("max-deflection", "0.005",
        "stop at this load-roller travel if the post-peak drop has not come [m]",
        positive_up_to(10));
  o.add("poisson-ratio", "0.3", "nu for the Timoshenko shear correction, G = E / (2 (1 + nu))",
        {0, 0.5, false, true});
}

/// Reads and checks add_bending_options (s: the common lab options, for the particle size).
inline scene::BendingSpec read_bending(const Options& o, const LabRun& s) {
  scene::BendingSpec b;
  b.span = o.positive("span");
  b.width = dimension(o, "width", s.m.diameter);
  b.depth = dimension(o, "depth", s.m.diameter);
  b.overhang = o.non_negative("overhang");
  b.roller_radius = o.positive("roller-radius");
  b.speed = o.positive("loading-speed");
  b.ramp_time = o.non_negative("ramp-time");
  b.max_deflection = o.positive("max-deflection");
  b.poisson_ratio = o.in_range("poisson-ratio", 0, 0.5, false, true);
  b.stop_fraction = s.stop_fraction;
  if (b.span < 2 * s.m.diameter)
    throw UsageError("--span = " + o.str("span") + ": must be >= 2 particle diameters (" +
                     Json::num(2 * s.m.diameter) + " m)");
  check_specimen(s.m, {b.span + 2 * b.overhang + 2 * s.m.diameter, b.width, b.depth},
                 "--span = " + o.str("span") + ", --overhang = " + o.str("overhang") +
                     ", --width = " + o.str("width") + ", --depth = " + o.str("depth"));
  return b;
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
    info() << prog_ << ": " << line() << "\n";
  }
  void say(const std::string& s) const {
    if (!quiet_) info() << prog_ << ": " << s << "\n";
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

/// The loop of a lab test (ThreePointBending, UniaxialCompression): steps until the test
/// reports the post-peak drop or max_steps; a CSV row (row()) every --csv-every steps and at the
/// end, the frame series, progress (line()). A run restored from a checkpoint (resumed) first
/// records the step its checkpoint was taken in. Returns the stop reason: "post_peak_drop" or
/// `no_drop` (the test ran out of steps first).
template <class Test, class Sim, class Row, class Line>
std::string run_lab(Test& test, Sim& sim, double dt, std::int64_t last_step, bool resumed,
                    const LabRun& s, io::CsvWriter& csv, io::FrameSeries<Sim>& vtk,
                    Progress& progress, const char* no_drop, Row&& row, Line&& line) {
  start_log();
  std::string reason = no_drop;
  auto after = [&](bool dropped) {
    if (sim.steps() % s.csv_every == 0 || dropped || sim.steps() >= last_step) csv.row(row());
    vtk.maybe(sim);
    progress.tick(line);
    if (dropped) reason = "post_peak_drop";
    return dropped;
  };
  if (resumed) {
    after(test.record());
  } else {
    vtk.maybe(sim, true);
  }
  while (reason != "post_peak_drop" && sim.steps() < last_step) after(test.step(dt));
  vtk.maybe(sim, true);
  csv.close();
  std::string option = no_drop;  // the limit's option: max_strain -> --max-strain
  for (char& ch : option) ch = ch == '_' ? '-' : ch;
  if (reason != "post_peak_drop")
    progress.say("note: no post-peak drop before --" + option +
                 ": the peak is the largest load reached, not a failure");
  return reason;
}

/// Checkpointing of a lab test: the configuration (every option that shapes the state; the
/// stop criteria and the cadence may change), the test's history and its CSV rows as payload;
/// a restart restores them. Returns the step the run starts from.
template <class Test, class Sim>
std::int64_t lab_checkpointing(const Options& o, Test& test, Sim& sim, const LabRun& s,
                               io::CsvWriter& csv, const std::vector<std::string>& may_change) {
  std::vector<std::string> except = {"stop-fraction", "csv-every"};
  except.insert(except.end(), may_change.begin(), may_change.end());
  const std::int64_t start = apply_checkpointing(o, sim, s.out, configuration(o, except), [&] {
    Payload p;
    p.put("history", test.history());
    p.put("csv", csv.body());
    p.put("csv_rows", std::to_string(csv.rows()));
    return p.str();
  });
  if (start > 0) {
    const Payload p = Payload::parse(sim.restored_payload());
    try {
      test.restore_history(p.get("history"));
    } catch (const InputError& e) {
      throw UsageError(std::string("--restart: ") + e.what());
    }
    csv.append_rows(p.get("csv"), std::stoul(p.get("csv_rows")));
  }
  return start;
}

/// The crack log's counts and its first crack (position, distance from x = 0, height above z0,
/// mode, dominant term, time) in a summary.
inline void put_cracks(Json& j, const CrackLog& c, double z0) {
  if (c.size() > 0) {
    const auto& c0 = c.events().front();
    j.set_raw("first_crack_position_m", json_vec(c0.position));
    j.set("first_crack_distance_from_midspan_m", std::abs(c0.position.x()));
    j.set("first_crack_height_m", c0.position.z() - z0);
    j.set("first_crack_mode", to_string(c0.mode));
    j.set("first_crack_term", to_string(c0.term));
    j.set("first_crack_time_s", c0.time);
  } else {
    j.set_raw("first_crack_position_m", "null");
  }
  j.set("bonds_broken", c.size());
  j.set("bonds_broken_tensile", c.tensile());
  j.set("bonds_broken_shear", c.shear());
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
