#pragma once
// Shared scene pieces of the level-ice-against-cones examples (cone_ice, multi_leg).
//
// - add_ice_options / read_ice_scene: the options of the cone_ice scene (cone geometry, ice,
//   water, bonds, contacts, run control) with cone_ice's defaults, read and checked into one
//   IceScene (bad values throw cli::UsageError: exit 2, one line naming the option).
// - make_sheet: the level-ice sheet (pack::level_ice), shifted into floating equilibrium by
//   bisection, drifting at v, its upstream column velocity-driven (the far ice field).
// - IceSim / make_sim: the simulation type (ParallelBond + MohrCoulomb, LinearContact, CellList,
//   Water, VelocityVerlet) built from the scene, with every touching pair bonded.
// - LoadRecorder: per-structure load histories (step-group means of force and moment), one CSV
//   per structure; analyse_loads: load::analyse with the breaking-cycle settings of cone_ice.
// - run_ice: the time loop (recording, VTK frames, progress), iso_numbers: ISO 19906 for the
//   same inputs, write_cone_vtp: the cone surface for ParaView.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <icedem/ice_load.hpp>
#include <icedem/icedem.hpp>
#include <icedem/iso19906.hpp>
#include <icedem/water.hpp>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/cli.hpp"

namespace icedem::scene {

namespace fs = std::filesystem;

using Bond = ParallelBond<double, MohrCoulomb<double>>;
template <class Damping>
using IceSim = Simulation<double, LinearContact<double>, Bond, CellList, Water<double>, Damping,
                          VelocityVerlet>;

/// An upward-breaking cone (geom::upward_cone) and the radius the sheet meets.
struct ConeGeometry {
  double alpha_deg = 60, D = 1, DT = 0.4, depth = 0.5, leg = 1.5;
  [[nodiscard]] geom::Profile<double> at(double x, double y) const {
    return geom::upward_cone<double>(D, alpha_deg, DT, depth, leg, x, y);
  }
  /// The cone's radius at the sheet's draft h rho_i / rho_w (an upward cone widens downward):
  /// the widest part of the cone a floating sheet of thickness h can touch.
  [[nodiscard]] double contact_radius(double h, double rho_i, double rho_w) const {
    return 0.5 * D + h * rho_i / rho_w / std::tan(alpha_deg * pi / 180.0);
  }
};

/// Declares the options of the cone_ice scene with cone_ice's defaults (a program may
/// re-declare any of them afterwards: cli::Options::add replaces the default and help).
inline void add_ice_options(cli::Options& o, const std::string& out_default) {
  cli::add_common(o, out_default);
  o.add("cone-angle", "60", "cone angle from the horizontal [deg], in (0, 90)");
  o.add("waterline-diameter", "1.0", "cone diameter at the waterline D [m]");
  o.add("neck-diameter", "0.4", "cone top (neck) diameter D_T [m], < D");
  o.add("cone-depth", "0.5", "extent of the cone below the waterline [m]");
  o.add("leg-height", "1.5", "height of the vertical leg above the neck [m]");
  o.add("ice-thickness", "0.2", "level ice thickness h [m]");
  o.add("ice-speed", "0.8", "drift speed v [m/s], > 0");
  o.add("duration", "3", "simulated time [s]");
  o.add("sheet-length", "0", "sheet length along the drift [m]; 0: v * duration + 1.5 D");
  o.add("sheet-width", "0", "sheet width across the drift [m]; 0: 2.5 D");
  o.add("gap", "0.1", "initial gap between the sheet edge and the cone at the waterline [m]");
  o.add("structure-friction", "0.15", "ice-structure friction mu [-]");
  o.add("water-density", "1025", "sea water density [kg/m^3]");
  o.add("drag-coefficient", "0.8", "water drag coefficient C_d [-]");
  o.add("damping", "0", "Cundall local damping alpha (0: none; water drag damps the sheet)");
  o.add("flexural-strength", "0",
        "ice flexural strength for ISO 19906 [Pa]; 0: from --params or 0.6e6");
  o.add("ice-modulus", "0", "ice modulus E for ISO 19906 [Pa]; 0: the lattice modulus pi/4 E_b");
  o.add("sample-every", "0", "record the load every N steps; 0: every 1 ms");
  o.add("timestep-fraction", "0.5",
        "time step as a fraction of the guard's critical step (with --timestep 0)");
  o.flag("no-plot", "skip the PNG plot");
  // defaults for the common options that suit this scene
  o.add("particle-diameter", "0.1",
        "particle diameter d [m] (h / d spheres through the thickness)");
}

/// Everything read from the options of add_ice_options, checked.
struct IceScene {
  ConeGeometry cone;
  double h = 0.2, d = 0.1, v = 0.8, duration = 3, rho_i = 920, rho_w = 1025;
  double sheet_length = 0, sheet_width = 0;  ///< as given (0: the program's default)
  double gap = 0.1, mu_s = 0.15, damping = 0;
  double sigma_f = 0.6e6, E_ice = 0;  ///< ISO 19906 inputs
  double timestep = 0, timestep_fraction = 0.5;
  std::int64_t sample_every = 0, vtk_every = 0;
  int threads = 0;
  bool quiet = false, no_plot = false;
  pack::SheetSpec sheet;  ///< lattice, diameter, thickness, jitter, scatter, seed (no size)
  ParallelBondParams bp;
  MohrCoulomb<double>::params mc{};
  LinearContact<double>::params ice_ice{}, ice_steel{};
  WaterParams<double> wp;
  SimulationOptions so;
  fs::path out;
  std::string params_file;   ///< the bond parameters applied ("" : the option defaults)
  bool params_note = false;  ///< no calibration for this h and d was found
  std::string note;  ///< a line for stderr about the bond parameters (printed by the program)
  /// The widest radius of a cone the sheet meets.
  [[nodiscard]] double r_contact() const { return cone.contact_radius(h, rho_i, rho_w); }
};

/// The calibrated parameter file for ice thickness h and particle diameter d, "" if none:
/// docs/calibration/cone/h<h>_d<d>/params.json, h with %g, d with 3 decimals (trailing zeros
/// dropped), e.g. h0.2_d0.1, h0.2_d0.067.
inline std::string default_params_file(double h, double d) {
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
  const fs::path p = (fs::path(ICEDEM_EXAMPLE_DIR) / ".." / ".." / "docs" / "calibration" / "cone" /
                      ("h" + fmt(h, "%g") + "_d" + fmt(d, "%.3f")) / "params.json")
                         .lexically_normal();
  return fs::exists(p) ? p.string() : std::string();
}

/// Reads and checks the options of add_ice_options (applies --params first). Sets the OpenMP
/// thread count and creates the output directory.
inline IceScene read_ice_scene(cli::Options& o) {
  IceScene s;
  // Bond parameters: by default the calibration for this sheet's thickness and particle size
  // (docs/calibration/cone/h<h>_d<d>/params.json: sigma_f = 0.6 MPa, sigma_c = 2.0 MPa with a
  // bending beam of the sheet's own depth), when there is one; --params FILE names another,
  // --params none keeps the built-in option defaults.
  s.params_file = o.str("params");
  if (s.params_file.empty()) {
    s.params_file =
        default_params_file(o.positive("ice-thickness"), o.positive("particle-diameter"));
    s.params_note = s.params_file.empty();
  }
  if (s.params_file == "none") s.params_file.clear();
  if (!s.params_file.empty()) o.apply_params_file(s.params_file);
  s.cone.alpha_deg = o.in_range("cone-angle", 0, 90, true, true);
  s.cone.D = o.positive("waterline-diameter");
  s.cone.DT = o.non_negative("neck-diameter");
  if (!(s.cone.DT < s.cone.D))
    throw cli::UsageError("--neck-diameter = " + o.str("neck-diameter") +
                          ": must be < --waterline-diameter = " + o.str("waterline-diameter"));
  s.cone.depth = o.positive("cone-depth");
  s.cone.leg = o.positive("leg-height");
  s.h = o.positive("ice-thickness");
  s.d = o.positive("particle-diameter");
  if (s.h < s.d)
    throw cli::UsageError(
        "--ice-thickness = " + o.str("ice-thickness") +
        ": thinner than one particle (--particle-diameter = " + o.str("particle-diameter") + ")");
  s.v = o.positive("ice-speed");
  s.duration = o.non_negative("duration");
  s.rho_i = o.positive("density");
  s.rho_w = o.positive("water-density");
  if (!(s.rho_i < s.rho_w))
    throw cli::UsageError(
        "--density = " + o.str("density") +
        ": ice must be lighter than water (--water-density = " + o.str("water-density") + ")");
  s.sheet_length = o.non_negative("sheet-length");
  s.sheet_width = o.non_negative("sheet-width");
  s.gap = o.non_negative("gap");
  s.mu_s = o.non_negative("structure-friction");
  s.threads = static_cast<int>(o.integer("threads", 0, 1024));
  if (s.threads > 0) set_threads(s.threads);
  s.quiet = o.flag_value("quiet");
  s.no_plot = o.flag_value("no-plot");
  s.out = o.str("out");

  s.sheet.thickness = s.h;
  s.sheet.diameter = s.d;
  s.sheet.lattice = pack::parse_lattice(o.str("packing"));
  s.sheet.jitter = o.in_range("jitter", 0, 0.2);
  s.sheet.radius_scatter = o.in_range("radius-scatter", 0, 0.5, false, true);
  s.sheet.seed = static_cast<std::uint64_t>(o.integer("seed", 0, 1LL << 62));
  s.sheet.top = 0;

  s.bp.bond_modulus = o.positive("bond-modulus");
  s.bp.stiffness_ratio = o.positive("stiffness-ratio");
  s.bp.radius_multiplier = o.in_range("bond-radius", 0, 2, true);
  // touching pairs within the jitter's displacement, and the gaps radius scatter opens (radii
  // shrink by up to a fraction rs: a gap of up to rs / (1 - rs) of r_a + r_b)
  s.bp.bond_gap_tolerance = std::min(
      0.49, 0.01 + 2 * s.sheet.jitter + s.sheet.radius_scatter / (1 - s.sheet.radius_scatter));
  const double cov = o.in_range("strength-cov", 0, 0.5, false, true);
  if (cov > 0) {
    s.bp.scatter.kind = StrengthScatter::Kind::normal;
    s.bp.scatter.spread = cov;
    s.bp.scatter.seed = s.sheet.seed + 17;
  }
  s.mc = {o.positive("bond-tensile-strength"), o.positive("bond-shear-strength"),
          o.non_negative("bond-friction")};
  const double R = 0.5 * s.d;
  const double kn = pi * s.bp.bond_modulus * R / 2 * s.bp.radius_multiplier *
                    s.bp.radius_multiplier;  // = bond k_n A
  s.ice_ice.kn = kn;
  s.ice_ice.ks = kn / s.bp.stiffness_ratio;
  s.ice_ice.friction = o.non_negative("friction");
  s.ice_ice.restitution = o.in_range("restitution", 0, 1, true);
  s.ice_steel = s.ice_ice;
  s.ice_steel.friction = s.mu_s;
  s.wp.water_density = s.rho_w;
  s.wp.drag_coefficient = o.non_negative("drag-coefficient");
  s.damping = o.in_range("damping", 0, 1, false, true);
  s.so.track_energy = true;
  s.so.skin = 0.1 * s.d;
  // Unbonded contacts occur only between broken pieces, which ride up a narrow cone in a single
  // layer: the guard assumes two unbonded neighbours pressing a sphere at once (not the six of
  // a dense granular pile), documented in the summary as contact_coordination.
  s.so.contact_coordination = 2;

  s.sigma_f = o.non_negative("flexural-strength");
  if (s.sigma_f == 0) s.sigma_f = 0.6e6;
  s.E_ice = o.non_negative("ice-modulus");
  if (s.E_ice == 0) s.E_ice = pi / 4 * s.bp.bond_modulus;
  s.timestep = o.non_negative("timestep");
  s.timestep_fraction = o.in_range("timestep-fraction", 0, 1, true);
  s.sample_every = o.integer("sample-every", 0, 1LL << 40);
  s.vtk_every = o.integer("vtk-every", 0, 1LL << 40);
  fs::create_directories(s.out);
  if (!s.quiet && !s.params_file.empty()) {
    // calibrated strengths hold for the particle size and sheet depth they were fitted at
    std::ifstream pin(s.params_file);
    std::stringstream pss;
    pss << pin.rdbuf();
    const auto kv = cli::Json::parse_flat(pss.str(), "--params " + s.params_file);
    auto num_of = [&](const char* key) {
      const auto it = kv.find(key);
      return it == kv.end() ? 0.0 : std::strtod(it->second.c_str(), nullptr);
    };
    const double cd = num_of("particle-diameter"), ch = num_of("calibration_bending_depth_m");
    if ((cd > 0 && std::abs(cd - s.d) > 1e-6 * s.d) || (ch > 0 && std::abs(ch - s.h) > 1e-6 * s.h))
      s.note = o.program() + ": note: the bond parameters in " + s.params_file +
               " were calibrated for d = " + cli::Json::num(cd) + " m, h = " + cli::Json::num(ch) +
               " m; this run has d = " + cli::Json::num(s.d) + " m, h = " + cli::Json::num(s.h) +
               " m (calibrate for it: docs/calibration.md)\n";
  }
  if (!s.quiet && s.params_note)
    s.note = o.program() + ": note: no calibrated bond parameters for h = " + cli::Json::num(s.h) +
             " m, d = " + cli::Json::num(s.d) +
             " m in docs/calibration/cone; the option defaults are used (calibrate: "
             "docs/calibration.md)\n";
  return s;
}

/// The sheet: level ice of length x width, its downstream edge at x_front, centred on y_centre,
/// in floating equilibrium (bisection on the vertical offset until the spheres' buoyancy equals
/// their weight: exact for the discrete sheet, not just h rho_i / rho_w), drifting at v along +x,
/// its upstream column (x < x_min + d / 2) velocity-driven. *driven receives that column's size.
inline ParticleStore<double> make_sheet(const IceScene& s, double x_front, double y_centre,
                                        double length, double width, index_t* driven = nullptr) {
  pack::SheetSpec sp = s.sheet;
  sp.length = length;
  sp.width = width;
  sp.x0 = x_front - length;
  auto pk = pack::level_ice<double>(sp);
  ParticleStore<double> ps;
  ps.append(pk.positions, pk.radii, s.rho_i);
  ps.x.row(1).array() += y_centre;
  {
    const Buoyancy<double> b({s.rho_w, standard_gravity, 0.0});
    double weight = 0;
    for (index_t i = 0; i < ps.size(); ++i) weight += ps.mass[i] * standard_gravity;
    auto lift = [&](double dz) {
      double f = 0;
      for (index_t i = 0; i < ps.size(); ++i) f += b.force(ps.radius[i], ps.x(2, i) + dz);
      return f - weight;
    };
    double lo = -s.h - s.d, hi = s.h + s.d;
    for (int it = 0; it < 100; ++it) ((lift(0.5 * (lo + hi)) > 0) ? lo : hi) = 0.5 * (lo + hi);
    ps.x.row(2).array() += 0.5 * (lo + hi);
  }
  const double xmin = ps.x.row(0).minCoeff();
  index_t n = 0;
  for (index_t i = 0; i < ps.size(); ++i) {
    ps.v(0, i) = s.v;  // the whole sheet drifts
    if (ps.x(0, i) < xmin + 0.5 * s.d) {
      ps.set_driven(i, {s.v, 0, 0});
      ++n;
    }
  }
  if (driven) *driven = n;
  return ps;
}

/// The simulation of a sheet (every touching pair bonded); add the structures to it.
template <class Damping>
std::unique_ptr<IceSim<Damping>> make_sim(const IceScene& s, ParticleStore<double> ps,
                                          Damping damping) {
  auto sim = std::make_unique<IceSim<Damping>>(std::move(ps), LinearContact<double>(s.ice_ice),
                                               Bond(s.bp, MohrCoulomb<double>(s.mc)), CellList{},
                                               make_water(s.wp), damping, VelocityVerlet{}, s.so);
  sim->bond_touching();
  return sim;
}

/// Calls f(NoDamping{}) or f(LocalDamping(alpha)): no damping policy at all unless asked for
/// (a null policy costs nothing).
template <class F>
int with_damping(const IceScene& s, F&& f) {
  if (s.damping > 0) return f(LocalDamping(s.damping));
  return f(NoDamping{});
}

/// The time step (--timestep, or --timestep-fraction of the guard's critical step) and the
/// sampling interval in steps (--sample-every, or 1 ms).
struct StepPlan {
  double dt = 0, dt_crit = 0;
  std::string mode;
  std::int64_t steps = 0, every = 1;
};
template <class Sim>
StepPlan plan_steps(const IceScene& s, Sim& sim, double duration) {
  StepPlan p;
  const auto lim = sim.timestep_limit();
  p.dt_crit = lim.dt_crit;
  p.mode = lim.mode;
  p.dt = s.timestep > 0 ? s.timestep : s.timestep_fraction * lim.dt_crit;
  p.steps = static_cast<std::int64_t>(std::ceil(duration / p.dt));
  p.every = s.sample_every;
  if (p.every == 0)
    p.every = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(1e-3 / p.dt)));
  return p;
}

/// Per-structure load histories: the mean of force and moment over each group of steps (the
/// raw force rings at the contact frequency). Columns of each CSV as cone_ice's loads.csv.
class LoadRecorder {
 public:
  /// One CSV per structure index (csv[k] for structures[k]); an empty path writes none.
  LoadRecorder(std::vector<std::size_t> structures, std::vector<fs::path> csv)
      : ids_(std::move(structures)), series_(ids_.size()), acc_(ids_.size(), Acc{}) {
    for (const auto& p : csv) {
      if (p.empty()) {
        csv_.emplace_back();
        continue;
      }
      csv_.push_back(
          std::make_unique<io::CsvWriter>(p, std::vector<io::Column>{{"time", "s"},
                                                                     {"force_x", "N"},
                                                                     {"force_y", "N"},
                                                                     {"force_z", "N"},
                                                                     {"moment_y", "N m"},
                                                                     {"contacts", "-"},
                                                                     {"bonds_broken", "-"}}));
    }
    csv_.resize(ids_.size());
  }
  /// Adds this step's loads (call after every step).
  template <class Sim>
  void accumulate(const Sim& sim) {
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      const auto& c = sim.structure(ids_[k]);
      acc_[k].f += c.force;
      acc_[k].my += c.moment.y();
    }
    ++n_;
  }
  /// Closes the step group: one row per structure.
  template <class Sim>
  void sample(const Sim& sim) {
    if (n_ == 0) return;
    const auto n = static_cast<double>(n_);  // (divided, not times 1 / n: as cone_ice did)
    t_.push_back(sim.time());
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      const Vec3<double> f = acc_[k].f / n;
      const auto& c = sim.structure(ids_[k]);
      if (csv_[k])
        csv_[k]->row({sim.time(), f.x(), f.y(), f.z(), acc_[k].my / n,
                      static_cast<double>(c.contacts), static_cast<double>(sim.cracks().size())});
      series_[k].fx.push_back(f.x());
      series_[k].fy.push_back(f.y());
      series_[k].fz.push_back(f.z());
      acc_[k] = Acc{};
    }
    n_ = 0;
  }
  void close() {
    for (auto& c : csv_)
      if (c) c->close();
  }
  struct Series {
    std::vector<double> fx, fy, fz;
  };
  [[nodiscard]] const std::vector<double>& time() const { return t_; }
  [[nodiscard]] const Series& series(std::size_t k) const { return series_.at(k); }
  [[nodiscard]] std::size_t size() const { return ids_.size(); }

 private:
  struct Acc {
    Vec3<double> f = Vec3<double>::Zero();
    double my = 0;
  };
  std::vector<std::size_t> ids_;
  std::vector<std::unique_ptr<io::CsvWriter>> csv_;
  std::vector<double> t_;
  std::vector<Series> series_;
  std::vector<Acc> acc_;
  std::int64_t n_ = 0;
};

/// The breaking-cycle settings of cone_ice: smoothing 0.05 h / v (>= 10 ms), events at least
/// 0.5 h / v apart (faster than v / (2 h) is not a bending cycle), prominence 0.25 of the max.
inline load::PeakOptions peak_options(double h, double v) {
  load::PeakOptions po;
  po.smooth_s = std::max(0.01, 0.05 * h / v);
  po.min_separation_s = 0.5 * h / v;
  po.min_prominence = 0.25;
  return po;
}

/// When a structure's statistics start: the sheet edge reaches it (gap / v after the start,
/// plus travel / v for a structure that far downstream of the first one), and the first impact
/// of the square-cut edge (the sheet's first 2 h of travel) has passed: it is an artefact of
/// the start, not a breaking cycle.
inline double settled_time(const IceScene& s, double travel = 0) {
  return (s.gap + travel) / s.v + 2 * s.h / s.v;
}

/// load::analyse of y(t) over t >= t_from, with cone_ice's settings (abs_value: |y|, for the
/// vertical load, which pushes an upward-breaking cone down).
inline load::LoadStats analyse_loads(const IceScene& s, const std::vector<double>& t,
                                     const std::vector<double>& y, double t_from,
                                     bool abs_value = false) {
  std::vector<double> ti, yi;
  for (std::size_t k = 0; k < t.size() && k < y.size(); ++k)
    if (t[k] >= t_from) ti.push_back(t[k]), yi.push_back(abs_value ? std::abs(y[k]) : y[k]);
  if (ti.size() < 3) return {};  // nothing to analyse (the ice never got there)
  return load::analyse(ti, yi, peak_options(s.h, s.v), 0.2 * s.v / (10 * s.h), 10 * s.v / s.h);
}

/// Broken pieces of two or more spheres and their mean size (square root of the mean plan
/// area, from the mean sphere count over h / d layers).
struct Pieces {
  std::size_t count = 0;
  double mean_size_m = 0;
};
template <class Sim>
Pieces broken_pieces(const IceScene& s, const Sim& sim) {
  const auto pieces =
      load::piece_sizes(sim.particles().size(), sim.bonds().a, sim.bonds().b, sim.bonds().intact);
  double mean = 0;
  Pieces p;
  for (std::size_t k = 1; k < pieces.size(); ++k)
    if (pieces[k] >= 2) mean += pieces[k], ++p.count;
  if (p.count) mean /= static_cast<double>(p.count);
  const double layers = std::max(1.0, std::floor(s.h / s.d + 1e-9));
  p.mean_size_m = p.count ? std::sqrt(mean / layers) * s.d : 0.0;
  return p;
}

/// ISO 19906 (Croasdale, Ralston) and the IEC breaking-frequency band for the same inputs, one
/// cone in level ice (narrow cone, D / h < 30: the broken ice clears, no rubble to push or lift).
struct IsoNumbers {
  iso::CroasdaleTerms croasdale;
  iso::RalstonTerms ralston;
  iso::FrequencyBand band;
};
inline IsoNumbers iso_numbers(const IceScene& s) {
  iso::ConeIceInput in;
  in.h = s.h;
  in.D = s.cone.D;
  in.D_T = s.cone.DT;
  in.alpha = s.cone.alpha_deg;
  in.mu = s.mu_s;
  in.mu_i = s.ice_ice.friction;
  in.sigma_f = s.sigma_f;
  in.E = s.E_ice;
  in.rho_i = s.rho_i;
  in.rho_w = s.rho_w;
  in.h_r = s.h;  // ride-up thickness = the level ice thickness (narrow cone: no rubble pile)
  in.e = 0.0;
  iso::CroasdaleOptions co;
  co.pushing = false;
  co.lifting = false;
  return {iso::croasdale(in, co), iso::ralston(in, {}), iso::breaking_frequency_band(s.v, s.h)};
}

/// ParaView needs to see a cone: its surface of revolution as a line mesh (meridians and
/// parallels), written once.
inline void write_cone_vtp(const fs::path& path, const geom::Profile<double>& prof, double cx,
                           double cy) {
  io::VtkPolyData d;
  const int nseg = 48;
  for (const auto& q : prof.points)
    for (int k = 0; k < nseg; ++k) {
      const double r = q.x(), z = q.y();
      const double a = 2 * pi * k / nseg;
      d.points.insert(d.points.end(), {cx + r * std::cos(a), cy + r * std::sin(a), z});
    }
  const auto nr = static_cast<std::int64_t>(prof.points.size());
  for (std::int64_t i = 0; i < nr; ++i)
    for (std::int64_t k = 0; k < nseg; ++k) {
      const std::int64_t p = i * nseg + k;
      d.lines.push_back(p);
      d.lines.push_back(i * nseg + (k + 1) % nseg);  // parallel
      if (i + 1 < nr) {
        d.lines.push_back(p);
        d.lines.push_back(p + nseg);  // meridian
      }
    }
  d.write(path);
}

/// What run_ice measured.
struct RunResult {
  double wall_s = 0;
  double vmax = 0;  ///< fastest free particle at the samples [m/s]
  double energy_balance_error = 0;
  EnergyLedger energy_start, energy_end;  ///< the ledger before the first and after the last step
};

/// The time loop: plan.steps steps of plan.dt, loads recorded every plan.every steps, VTK
/// frames every s.vtk_every steps when vtk (particles.pvd, bonds.pvd and their frames in
/// s.out), progress on stderr (label: F_x of structure progress_id) unless s.quiet.
template <class Sim>
RunResult run_ice(const IceScene& s, Sim& sim, const StepPlan& plan, LoadRecorder& rec,
                  const std::string& label, bool vtk = true, std::size_t progress_id = 0) {
  RunResult r;
  vtk = vtk && s.vtk_every > 0;
  std::unique_ptr<io::PvdCollection> pvd_p, pvd_b;
  if (vtk) {
    pvd_p = std::make_unique<io::PvdCollection>(s.out / "particles.pvd");
    pvd_b = std::make_unique<io::PvdCollection>(s.out / "bonds.pvd");
  }
  std::int64_t frame = 0;
  // a simulation restored from a checkpoint (--restart) is initialized already and goes on
  // from the step it holds: initializing it again would rebuild its neighbour lists
  if (!sim.initialized()) sim.initialize();
  r.energy_start = sim.energy();
  const double e0_total = r.energy_start.total();
  cli::Stopwatch clock;
  for (std::int64_t st = sim.steps() + 1; st <= plan.steps; ++st) {
    sim.step(plan.dt);
    rec.accumulate(sim);
    if (st % plan.every == 0) {
      rec.sample(sim);
      // the fastest free particle (stability: nothing may be flung off)
      const auto& p = sim.particles();
      for (index_t i = 0; i < p.size(); ++i)
        if (p.motion[static_cast<std::size_t>(i)] == Motion::free)
          r.vmax = std::max(r.vmax, p.v.col(i).norm());
    }
    if (vtk && st % s.vtk_every == 0) {
      const std::string pf = "particles_" + std::to_string(frame) + ".vtp",
                        bf = "bonds_" + std::to_string(frame) + ".vtp";
      io::particle_frame(sim.particles(), sim.intact_bond_counts()).write(s.out / pf);
      std::vector<double> intact(sim.bonds().intact.begin(), sim.bonds().intact.end());
      io::bond_frame(sim.particles(), sim.bonds().a, sim.bonds().b, intact, "intact")
          .write(s.out / bf);
      pvd_p->add(sim.time(), pf);
      pvd_b->add(sim.time(), bf);
      ++frame;
    }
    if (!s.quiet && st % std::max<std::int64_t>(1, plan.steps / 20) == 0)
      std::cerr << "  " << label << ": t = " << sim.time()
                << " s, F_x = " << sim.structure(progress_id).force.x() << " N, broken "
                << sim.cracks().size() << ", " << clock.seconds() << " s wall\n";
  }
  r.wall_s = clock.seconds();
  rec.close();
  const auto e = sim.energy();
  r.energy_end = e;
  const double turnover = e.dissipated() + std::abs(e.work_in());
  r.energy_balance_error = turnover > 0 ? std::abs(e.total() - e0_total) / turnover : 0.0;
  return r;
}

using cli::hex64;

}  // namespace icedem::scene
