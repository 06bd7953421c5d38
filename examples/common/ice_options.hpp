#pragma once
// The command line of the level-ice programs (cone_ice, multi_leg): add_ice_options declares
// the options with cone_ice's defaults, read_ice_scene reads and checks them into an IceScene,
// the library's scene::LevelIce plus what only a program has (output, cadence, run length).
// Bad values throw cli::UsageError: exit status 2, one line naming the option.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <icedem/analysis/response.hpp>
#include <icedem/scene/level_ice.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/checkpointing.hpp"
#include "common/cli.hpp"

namespace icedem::cli {

/// Declares the options of the cone_ice scene with cone_ice's defaults (a program may
/// re-declare any of them afterwards: Options::add replaces the default and help).
inline void add_ice_options(Options& o, const std::string& out_default) {
  add_common(o, out_default);
  o.add("cone-angle", "60", "cone angle from the horizontal [deg]", within(5, 85));
  o.add("waterline-diameter", "1.0", "cone diameter at the waterline D [m]", positive_up_to(100));
  o.add("neck-diameter", "0.4", "cone top (neck) diameter D_T [m], < D", within(0, 100));
  o.add("cone-depth", "0.5", "extent of the cone below the waterline [m]", positive_up_to(100));
  o.add("leg-height", "1.5", "height of the vertical leg above the neck [m]", positive_up_to(100));
  o.add("ice-thickness", "0.2", "level ice thickness h [m]", positive_up_to(10));
  o.add("ice-speed", "0.8", "drift speed v [m/s]", positive_up_to(20));
  o.add("duration", "3", "simulated time [s]", within(0, 1e5));
  o.add("sheet-length", "0",
        "sheet length along the drift [m]; 0: v * duration + 1.5 D (with --inflow: 2 L_c)",
        within(0, 1e4));
  o.add("sheet-width", "0",
        "sheet width across the drift [m]; 0: 2.5 D (with --inflow: the "
        "larger of 2.5 D and 2 L_c)",
        within(0, 1e4));
  o.flag("inflow",
         "open boundaries: level ice enters upstream as the sheet advances and leaves past "
         "--outflow-distance (or off the sheet's lane by more than D), so the sheet's size is "
         "its own, not the record's");
  o.add("outflow-distance", "0",
        "with --inflow: ice leaves this far downstream of the cone's axis [m]; 0: the cone's "
        "contact radius + 1.5 D",
        within(0, 1e4));
  o.add("gap", "0.1", "initial gap between the sheet edge and the cone at the waterline [m]",
        within(0, 100));
  o.add("structure-friction", "0.15", "ice-structure friction mu [-]", within(0, 10));
  o.add("water-density", "1025", "sea water density [kg/m^3]", within(10, 1e5));
  o.add("drag-coefficient", "0.8", "form drag coefficient C_d of an exposed ice face [-]",
        within(0, 10));
  o.add("skin-friction", "0.004",
        "skin-friction coefficient C_w of the water on the ice underside [-]", within(0, 1));
  o.add("contact-steps", "10",
        "time steps per shortest contact (ice-ice, ice-structure): dt <= t_c / N (with "
        "--timestep 0)",
        within(1, 1e4));
  o.add("damping", "0", "Cundall local damping alpha (0: none; water drag damps the sheet)",
        {0, 1, false, true});
  o.add("flexural-strength", "0",
        "ice flexural strength for ISO 19906 [Pa]; 0: from --params or 0.6e6", within(0, 1e10));
  o.add("ice-modulus", "0", "ice modulus E for ISO 19906 [Pa]; 0: the lattice modulus pi/4 E_b",
        within(0, 1e13));
  o.add("sample-every", "0", "record the load every N steps; 0: every 1 ms", within(0, 1e9));
  o.add("timestep-fraction", "0.5",
        "time step as a fraction of the guard's critical step (with --timestep 0)",
        positive_up_to(1));
  o.flag("no-plot", "skip the PNG plot");
  o.flag("no-iso", "skip ISO 19906 (for scenes the standard's formulas do not cover)");
  o.add("particle-diameter", "0.1", "particle diameter d [m] (h / d spheres through the thickness)",
        positive_up_to(10));
  o.add("structure-frequency", "0",
        "natural frequency f_n of the structure's mount in each horizontal direction [Hz]; 0: a "
        "rigid structure",
        within(0, 1e4));
  o.add("structure-damping", "0.02", "damping ratio of the structure's mount [-] (< 1)",
        within(0, 1));
  o.add("structure-mass", "0",
        "modal mass of the structure's mount [kg] (needed with --structure-frequency)",
        within(0, 1e12));
}

/// The library's level-ice scene plus what the programs add.
struct IceScene : scene::LevelIce {
  scene::ConeGeometry cone;
  double duration = 3, sheet_length = 0, sheet_width = 0;  ///< as given (0: the default)
  bool inflow = false;          ///< --inflow: open boundaries (scene/inflow.hpp)
  double outflow_distance = 0;  ///< as given (0: the default)
  double gap = 0.1;
  double sigma_f = 0.6e6, E_ice = 0;  ///< ISO 19906 inputs
  double timestep = 0, timestep_fraction = 0.5, contact_steps = 10;
  std::int64_t sample_every = 0, vtk_every = 0;
  int threads = 0;
  bool quiet = false, no_plot = false;
  std::filesystem::path out;
  std::string params_file;  ///< the bond parameters applied ("" : the option defaults)
  std::string note;         ///< a line for stderr about the bond parameters
  bool no_iso = false;      ///< --no-iso: no ISO 19906 numbers
  scene::IsoNumbers iso;    ///< ISO 19906 for the scene (checked before the run)
  /// The structure's mount (--structure-frequency, -damping, -mass; frequency 0: rigid).
  double mount_frequency = 0, mount_damping = 0.02, mount_mass = 0;
  [[nodiscard]] bool compliant() const { return mount_frequency > 0; }
  [[nodiscard]] MountParams<double> mount_params() const {
    return MountParams<double>::isotropic(
        OscillatorParams<double>::from_frequency(mount_frequency, mount_damping, mount_mass));
  }
  [[nodiscard]] double r_contact() const { return contact_radius(cone); }
  /// Croasdale's characteristic length of the ice, [E h^3 / (12 rho_w g (1 - nu^2))]^(1/4)
  /// with ISO's nu = 0.3 and this scene's E (the --ice-modulus ISO is given) [m].
  [[nodiscard]] double characteristic_length() const {
    const double nu = 0.3;
    return std::pow(E_ice * h * h * h / (12 * rho_w * standard_gravity * (1 - nu * nu)), 0.25);
  }
  /// The sheet's length and width: as given, or the defaults (closed: the record's travel
  /// plus 1.5 D by 2.5 D; with --inflow, from L_c: 2 L_c by the larger of 2.5 D and 2 L_c).
  [[nodiscard]] double sheet_length_or_default() const {
    if (sheet_length > 0) return sheet_length;
    return inflow ? 2 * characteristic_length() : v * duration + 1.5 * cone.D;
  }
  [[nodiscard]] double sheet_width_or_default() const {
    if (sheet_width > 0) return sheet_width;
    return inflow ? std::max(2.5 * cone.D, 2 * characteristic_length()) : 2.5 * cone.D;
  }
  /// With --inflow: where the ice leaves (x downstream of the cone's axis) [m].
  [[nodiscard]] double outflow_x() const {
    return outflow_distance > 0 ? outflow_distance : r_contact() + 1.5 * cone.D;
  }
  /// With --inflow: pieces pushed off the lane of a sheet of width W leave beyond |y| of half
  /// its width plus two spheres: beside the sheet they lie in open water, at rest in still
  /// water, and nothing brings them back to the cone [m].
  [[nodiscard]] double outflow_y(double W) const { return 0.5 * W + 2 * d; }
};

/// ISO 19906 for the scene, computed before anything is built: inputs the standard cannot take
/// (a friction too high for the cone angle, a breaking ratio above 1) are refused naming the
/// options that gave them and what the standard says.
inline scene::IsoNumbers iso_for(const Options& o, const IceScene& s) {
  try {
    return scene::iso_numbers(s, s.cone, s.sigma_f, s.E_ice);
  } catch (const InputError& e) {
    throw iso_refusal(o, std::string(e.what()) + " (--no-iso runs without the standard)",
                      {{"mu_i", {"friction"}},
                       {"mu (", {"structure-friction", "cone-angle"}},
                       {"H_B/", {"structure-friction", "cone-angle", "ice-modulus"}},
                       {"sigma_f", {"flexural-strength"}},
                       {"E (", {"ice-modulus", "bond-modulus"}},
                       {"alpha", {"cone-angle"}},
                       {"h (", {"ice-thickness"}},
                       {"D_T", {"neck-diameter"}},
                       {"D (", {"waterline-diameter"}},
                       {"rho", {"density", "water-density"}}},
                      "the scene");
  }
}

/// About how many spheres a level-ice sheet of length x width holds (a bound).
inline double sheet_particles(const IceScene& s, double length, double width) {
  pack::BoxSpec b;
  b.size = {length, width, s.h};
  b.diameter = s.d;
  b.lattice = s.sheet.lattice;
  return pack::site_bound(b);
}

/// The calibrated parameter file for a sheet of lattice l, ice thickness h and particle diameter
/// d, "" if none: docs/calibration/cone/h<h>_d<d>/params.json for simple cubic (its compression
/// block is hcp: sc never fails along its axis), <packing>_h<h>_d<d>/params.json for fcc and hcp
/// (both specimens of the sheet's own lattice); h with %g, d with 3 decimals (trailing zeros
/// dropped), e.g. h0.2_d0.1, fcc_h0.2_d0.067.
inline std::string default_params_file(pack::Lattice l, double h, double d) {
  auto fmt = [](double x, const char* f) {
    char buf[32];
    std::snprintf(buf, sizeof buf, f, x);
    std::string t = buf;
    if (t.find('.') != std::string::npos) {
      while (!t.empty() && t.back() == '0') t.pop_back();
      if (!t.empty() && t.back() == '.') t.pop_back();
    }
    return t;
  };
  const std::string lattice =
      l == pack::Lattice::simple_cubic ? std::string() : std::string(pack::to_string(l)) + "_";
  const std::string name = lattice + "h" + fmt(h, "%g") + "_d" + fmt(d, "%.3f");
  const auto p = (std::filesystem::path(ICEDEM_EXAMPLE_DIR) / ".." / ".." / "docs" / "calibration" /
                  "cone" / name / "params.json")
                     .lexically_normal();
  return std::filesystem::exists(p) ? p.string() : std::string();
}

/// Reads and checks the options of add_ice_options (applies --params first). Sets the OpenMP
/// thread count and creates the output directory.
inline IceScene read_ice_scene(Options& o) {
  IceScene s;
  // Bond parameters: by default the calibration for this sheet's lattice, thickness and particle
  // size (docs/calibration/cone/[<packing>_]h<h>_d<d>/params.json: sigma_f = 0.6 MPa, sigma_c = 2.0
  // MPa with a bending beam of the sheet's own depth), when there is one; --params FILE names
  // another,
  // --params none keeps the built-in option defaults.
  s.params_file = o.str("params");
  bool no_calibration = false;
  if (s.params_file.empty()) {
    s.params_file = default_params_file(lattice_option(o), o.positive("ice-thickness"),
                                        o.positive("particle-diameter"));
    no_calibration = s.params_file.empty();
  }
  if (s.params_file == "none") s.params_file.clear();
  if (!s.params_file.empty()) o.apply_params_file(s.params_file);
  s.cone.alpha_deg = o.in_range("cone-angle", 0, 90, true, true);
  s.cone.D = o.positive("waterline-diameter");
  s.cone.DT = o.non_negative("neck-diameter");
  if (!(s.cone.DT < s.cone.D))
    throw UsageError("--neck-diameter = " + o.str("neck-diameter") +
                     ": must be < --waterline-diameter = " + o.str("waterline-diameter"));
  s.cone.depth = o.positive("cone-depth");
  s.cone.leg = o.positive("leg-height");
  s.h = o.positive("ice-thickness");
  s.d = o.positive("particle-diameter");
  if (s.h < s.d)
    throw UsageError(
        "--ice-thickness = " + o.str("ice-thickness") +
        ": thinner than one particle (--particle-diameter = " + o.str("particle-diameter") + ")");
  s.v = o.positive("ice-speed");
  s.duration = o.non_negative("duration");
  s.rho_i = o.positive("density");
  s.rho_w = o.positive("water-density");
  if (!(s.rho_i < s.rho_w))
    throw UsageError(
        "--density = " + o.str("density") +
        ": ice must be lighter than water (--water-density = " + o.str("water-density") + ")");
  s.sheet_length = o.non_negative("sheet-length");
  s.sheet_width = o.non_negative("sheet-width");
  s.inflow = o.flag_value("inflow");
  s.outflow_distance = o.non_negative("outflow-distance");
  if (!s.inflow && s.outflow_distance > 0)
    throw UsageError("--outflow-distance = " + o.str("outflow-distance") +
                     ": needs --inflow (a closed sheet has no outflow)");
  s.gap = o.non_negative("gap");
  s.threads = static_cast<int>(o.integer("threads", 0, 1024));
  if (s.threads > 0) set_threads(s.threads);
  s.quiet = o.flag_value("quiet");
  s.no_plot = o.flag_value("no-plot");

  s.sheet.lattice = lattice_option(o);
  s.sheet.jitter = o.in_range("jitter", 0, 0.2);
  s.sheet.radius_scatter = o.in_range("radius-scatter", 0, 0.5, false, true);
  s.sheet.seed = static_cast<std::uint64_t>(o.integer("seed", 0, 1LL << 62));
  s.sheet.top = 0;
  s.bp.bond_modulus = o.positive("bond-modulus");
  s.bp.stiffness_ratio = o.positive("stiffness-ratio");
  s.bp.radius_multiplier = o.in_range("bond-radius", 0, 2, true);
  s.bp.bond_gap_tolerance = pack::bond_gap_tolerance(s.sheet.jitter, s.sheet.radius_scatter);
  const double cov = o.in_range("strength-cov", 0, 0.5, false, true);
  if (cov > 0) s.bp.scatter = {StrengthScatter::Kind::normal, cov, s.sheet.seed + 17};
  s.mc = {o.positive("bond-tensile-strength"), o.positive("bond-shear-strength"),
          o.non_negative("bond-friction")};
  const MatchedStiffness k = bond_matched_contact(s.bp, 0.5 * s.d);
  s.ice_ice.kn = k.kn;
  s.ice_ice.ks = k.ks;
  s.ice_ice.friction = o.non_negative("friction");
  s.ice_ice.restitution = o.in_range("restitution", 0, 1, true);
  s.ice_steel = s.ice_ice;
  s.ice_steel.friction = o.non_negative("structure-friction");
  s.wp.water_density = s.rho_w;
  s.wp.drag_coefficient = o.non_negative("drag-coefficient");
  s.wp.skin_friction_coefficient = o.non_negative("skin-friction");
  s.damping = o.in_range("damping", 0, 1, false, true);
  s.so.track_energy = true;
  s.so.skin = 0.1 * s.d;
  // Unbonded contacts occur only between broken pieces, which ride up a narrow cone in a single
  // layer: the guard assumes two unbonded neighbours pressing a sphere at once (not the six of
  // a dense granular pile), documented in the summary as contact_coordination.
  s.so.contact_coordination = 2;
  // the guard covers drag at the speed of the fastest particle a sane run has (10 v)
  s.so.guard_speed = 10 * s.v;

  s.sigma_f = o.non_negative("flexural-strength");
  if (s.sigma_f == 0) s.sigma_f = 0.6e6;
  s.E_ice = o.non_negative("ice-modulus");
  if (s.E_ice == 0) s.E_ice = pi / 4 * s.bp.bond_modulus;
  s.timestep = o.non_negative("timestep");
  s.timestep_fraction = o.in_range("timestep-fraction", 0, 1, true);
  s.contact_steps = o.in_range("contact-steps", 1, 1e4);
  s.sample_every = o.integer("sample-every", 0, 1LL << 40);
  s.vtk_every = o.integer("vtk-every", 0, 1LL << 40);
  s.mount_frequency = o.non_negative("structure-frequency");
  s.mount_damping = o.in_range("structure-damping", 0, 1, false, true);
  s.mount_mass = o.non_negative("structure-mass");
  if (s.compliant() && !(s.mount_mass > 0))
    throw UsageError("--structure-frequency = " + o.str("structure-frequency") +
                     ": needs --structure-mass (the modal mass [kg], > 0)");
  if (!s.compliant() && s.mount_mass > 0)
    throw UsageError("--structure-mass = " + o.str("structure-mass") +
                     ": needs --structure-frequency (> 0; 0 is a rigid structure)");
  s.no_iso = o.flag_value("no-iso");
  if (!s.no_iso) s.iso = iso_for(o, s);  // before anything is built: refused inputs name options
  if (!s.quiet && !s.params_file.empty()) {
    // calibrated strengths hold for the particle size and sheet depth they were fitted at
    std::ifstream pin(s.params_file);
    std::stringstream pss;
    pss << pin.rdbuf();
    const auto kv = Json::parse_flat(pss.str(), "--params " + s.params_file);
    auto num_of = [&](const char* key) {
      const auto it = kv.find(key);
      return it == kv.end() ? 0.0 : std::strtod(it->second.c_str(), nullptr);
    };
    const double cd = num_of("particle-diameter"), ch = num_of("calibration_bending_depth_m");
    if ((cd > 0 && std::abs(cd - s.d) > 1e-6 * s.d) || (ch > 0 && std::abs(ch - s.h) > 1e-6 * s.h))
      s.note = o.program() + ": note: the bond parameters in " + s.params_file +
               " were calibrated for d = " + Json::num(cd) + " m, h = " + Json::num(ch) +
               " m; this run has d = " + Json::num(s.d) + " m, h = " + Json::num(s.h) +
               " m (calibrate for it: docs/calibration.md)\n";
  }
  if (!s.quiet && no_calibration)
    s.note = o.program() + ": note: no calibrated bond parameters for packing " +
             pack::to_string(s.sheet.lattice) + ", h = " + Json::num(s.h) +
             " m, d = " + Json::num(s.d) +
             " m in docs/calibration/cone; the option defaults are used (calibrate: "
             "docs/calibration.md)\n";
  if (s.inflow && s.outflow_distance > 0 && s.outflow_distance < s.r_contact() + 2 * s.d)
    throw UsageError("--outflow-distance = " + o.str("outflow-distance") +
                     ": the ice would leave while on the cone (at least its contact radius + 2 "
                     "d = " +
                     Json::num(s.r_contact() + 2 * s.d) + " m)");
  if (s.inflow && 0.5 * s.sheet_width_or_default() <= s.r_contact())
    throw UsageError(
        "--sheet-width = " + o.str("sheet-width") +
        ": with --inflow the sheet must be wider than the cone's contact diameter " +
        Json::num(2 * s.r_contact()) +
        " m (ice leaves its lane at half its width plus 2 d, never while on the cone)");
  s.out = prepare_out(o);  // the last check: a refused run creates nothing
  return s;
}

/// What a level-ice run must be restarted with (the checkpoint's configuration): every option
/// that shapes the state but `except` and those that may change on a restart (the end time,
/// ISO-only inputs, the output cadence), and the sheet the program built from them.
inline std::string ice_configuration(const Options& o, double length, double width,
                                     std::vector<std::string> except = {}) {
  except.insert(except.end(), {"duration", "sample-every", "no-iso", "flexural-strength",
                               "ice-modulus", "sheet-length", "sheet-width"});
  std::ostringstream c;
  c.precision(17);
  c << configuration(o, except) << "sheet length [m] = " << length
    << "\nsheet width [m] = " << width << "\n";
  return c.str();
}

/// The time step (--timestep, or the smaller of --timestep-fraction of the guard's critical
/// step and the shortest contact time over --contact-steps; a step above the guard's limit is
/// bad input) and the sampling interval in steps (--sample-every, or 1 ms).
struct StepPlan {
  TimestepChoice dt;
  scene::ContactTimes contact;  ///< the scene's contact durations
  std::string chosen_by;        ///< "--timestep", "guard" or "contact"
  std::int64_t steps = 0, every = 1;
  /// dt over the shortest contact time (physics.md 7: <= 0.1 resolves impacts).
  [[nodiscard]] double over_contact() const { return dt.dt / contact.shortest(); }
  /// One line for stderr: dt, what chose it, the guard's limit, steps per contact.
  [[nodiscard]] std::string describe() const {
    std::ostringstream os;
    os.precision(4);
    os << "dt = " << dt.dt << " s (by " << chosen_by << "; " << dt.limit.mode << " limit "
       << dt.limit.dt_crit << " s; " << 1 / over_contact() << " steps per "
       << contact.shortest_mode() << " of " << contact.shortest() << " s), " << steps << " steps";
    return os.str();
  }
};
template <class Sim>
StepPlan plan_steps(const IceScene& s, Sim& sim, double duration) {
  StepPlan p;
  try {
    p.dt = pick_timestep(sim, s.timestep, s.timestep_fraction);
  } catch (const InputError& e) {
    throw UsageError(std::string("--timestep: ") + e.what());
  }
  p.contact = scene::contact_times(s);
  p.chosen_by = s.timestep > 0 ? "--timestep" : "guard";
  if (s.timestep == 0 && p.contact.shortest() / s.contact_steps < p.dt.dt) {
    p.dt.dt = p.contact.shortest() / s.contact_steps;
    p.chosen_by = "contact";
  }
  if (s.compliant() && 2 * pi * s.mount_frequency * p.dt.dt > 0.2) {
    // the library refuses omega dt > 0.2 (a period error above 0.17 %)
    std::ostringstream os;
    os.precision(4);
    os << "--structure-frequency = " << s.mount_frequency
       << " Hz: omega dt = " << 2 * pi * s.mount_frequency * p.dt.dt << " at dt = " << p.dt.dt
       << " s, above 0.2 (lower the frequency or give a smaller --timestep)";
    throw UsageError(os.str());
  }
  const double steps = std::ceil(duration / p.dt.dt);
  if (!(steps <= max_steps)) {
    std::ostringstream os;
    os.precision(4);
    os << "--duration = " << duration << " s at a time step of " << p.dt.dt << " s ("
       << (s.timestep > 0 ? "--timestep"
                          : "--timestep-fraction of the " + p.dt.limit.mode + " limit")
       << "): " << steps << " steps, above the " << max_steps << " a program here runs";
    throw UsageError(os.str());
  }
  p.steps = static_cast<std::int64_t>(steps);
  p.every = scene::sample_interval(p.dt.dt, s.sample_every);
  return p;
}

/// The response recorder's record from a restored checkpoint's payload.
/// The program's part of a checkpoint's payload: a distributed run's checkpoint
/// (mpi::BondedRun::save_checkpoint) puts its step count first.
inline std::string program_payload(const std::string& payload) {
  const std::string key = "BondedRun steps ";
  const std::size_t eol = payload.rfind(key, 0) == 0 ? payload.find('\n') : std::string::npos;
  return eol == std::string::npos ? payload : payload.substr(eol + 1);
}

inline void restore_response(const std::string& payload, load::ResponseRecorder& resp,
                             const std::string& key = "response") {
  try {
    resp.restore(Payload::parse(program_payload(payload)).get(key));
  } catch (const InputError& e) {
    throw UsageError(std::string("--restart: the checkpoint's response record does not fit this "
                                 "run: ") +
                     e.what());
  }
}

/// The recorder's and the run's records from a restored checkpoint's payload.
inline void restore_records(const std::string& payload, load::LoadRecorder& rec,
                            scene::RunResult& run) {
  const Payload p = Payload::parse(program_payload(payload));
  try {
    rec.restore(p.get("recorder"));
    run.restore(p.get("run"));
  } catch (const InputError& e) {
    throw UsageError(std::string("--restart: the checkpoint's records do not fit this run: ") +
                     e.what());
  }
}

/// Progress on stderr, 20 lines over the run (none when quiet): F_x of one structure.
template <class Sim>
auto ice_progress(const IceScene& s, const StepPlan& plan, std::string label, std::size_t id) {
  return [&s, &plan, label = std::move(label), id, clock = Stopwatch{}](const Sim& sim) {
    if (s.quiet || sim.steps() % std::max<std::int64_t>(1, plan.steps / 20) != 0) return;
    std::cerr << "  " << label << ": t = " << sim.time()
              << " s, F_x = " << sim.structure(id).force.x() << " N, broken " << sim.cracks().size()
              << ", " << clock.seconds() << " s wall\n";
  };
}

/// Energy ledger keys of a summary (the state at the end, the running sums, the balance).
inline void put_energy(Json& j, const EnergyLedger& e, const EnergyLedger& e0, double balance) {
  j.set("energy_balance_error", balance);
  j.set("energy_kinetic_j", e.kinetic());
  j.set("energy_potential_change_j", e.potential - e0.potential);
  j.set("energy_bond_elastic_j", e.bond_elastic);
  j.set("energy_contact_elastic_j", e.contact_elastic);
  j.set("energy_work_driven_j", e.work_driven);
  j.set("energy_work_drag_j", e.work_body);
  j.set("energy_dissipated_contact_viscous_j", e.dissipated_viscous);
  j.set("energy_dissipated_friction_j", e.dissipated_friction);
  j.set("energy_dissipated_damping_j", e.dissipated_damping);
  j.set("energy_released_by_breaks_j", e.released_by_breaks);
  j.set("energy_structure_kinetic_j", e.structure_kinetic);
  j.set("energy_structure_spring_j", e.structure_elastic);
  j.set("energy_dissipated_structure_j", e.dissipated_structure);
  j.set("energy_carried_in_j", e.carried_in);  // by the ice entering and leaving (--inflow)
}

/// The structure's mount in a summary (null for a rigid structure).
inline void put_mount(Json& j, const IceScene& sc) {
  if (!sc.compliant()) {
    for (const char* k : {"structure_frequency_hz", "structure_damping_ratio",
                          "structure_modal_mass_kg", "structure_stiffness_n_m"})
      j.set_na(k);
    return;
  }
  const auto mp = sc.mount_params();
  j.set("structure_frequency_hz", sc.mount_frequency);
  j.set("structure_damping_ratio", sc.mount_damping);
  j.set("structure_modal_mass_kg", sc.mount_mass);
  j.set("structure_stiffness_n_m", mp.x.stiffness);
}

/// The keys every level-ice run reports: size, numerics, cost, state hash, the scene.
template <class Sim>
void put_ice_run(Json& j, const IceScene& sc, const Sim& sim, const StepPlan& plan,
                 const scene::RunResult& run, std::int64_t start = 0) {
  const auto n = static_cast<double>(sim.particles().size());
  const auto ran = static_cast<double>(std::max<std::int64_t>(1, plan.steps - start));
  j.set("max_particle_speed_m_s", run.vmax);
  j.set("max_speed_over_drift", run.vmax / sc.v);
  j.set("particles", static_cast<long long>(sim.particles().size()));
  j.set("bonds", static_cast<long long>(sim.bonds().size()));
  j.set("bonds_broken", static_cast<long long>(sim.cracks().size()));
  j.set("bonds_broken_tensile", sim.cracks().tensile());
  j.set("bonds_broken_shear", sim.cracks().shear());
  j.set("steps", static_cast<long long>(plan.steps));
  j.set("timestep_s", plan.dt.dt);
  j.set("timestep_chosen_by", plan.chosen_by);
  j.set("timestep_guard_limit_s", plan.dt.limit.dt_crit);
  j.set("contact_time_ice_ice_s", plan.contact.ice_ice);
  j.set("contact_time_ice_structure_s", plan.contact.ice_structure);
  j.set("timestep_over_contact_time", plan.over_contact());
  j.set("skin_friction_coefficient", sc.wp.skin_friction_coefficient);
  j.set("drag_coefficient", sc.wp.drag_coefficient);
  j.set("particle_mass_kg", sc.particle_mass());
  j.set("simulated_s", sim.time());
  j.set("wall_s", run.wall_s);
  j.set("restart_step", static_cast<long long>(start));
  j.set("ns_per_particle_step", run.wall_s * 1e9 / (ran * n));  // of this process's steps
  j.set("state_hash", hex64(sim.state_hash()));
  j.set("cone_angle_deg", sc.cone.alpha_deg);
  j.set("waterline_diameter_m", sc.cone.D);
  j.set("neck_diameter_m", sc.cone.DT);
  j.set("ice_thickness_m", sc.h);
  j.set("ice_speed_m_s", sc.v);
  j.set("particle_diameter_m", sc.d);
  j.set("threads", max_threads());
  j.set("simd", cpu::name(cpu::simd_level()));  // the bond update's vector clone
  j.set("damping", sc.damping);
  j.set("scalar", sc.mixed_precision ? "mixed" : "double");  // mixed: float bond loads
  j.set("contact_coordination", sc.so.contact_coordination);
  j.set("params_file", sc.params_file);
}

}  // namespace icedem::cli
