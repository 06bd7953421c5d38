// cone_ice: level ice drifting against a narrow upward-breaking cone (Di et al. 2017, section 4).
//
// The sheet floats (gravity, buoyancy of each sphere's submerged cap, quadratic drag), starts in
// floating equilibrium a short gap upstream of the cone, and is pushed at the drift speed by its
// upstream edge (the last column of spheres is velocity-driven: the far ice field). The lateral
// edges are free: the sheet is several cone diameters wide, so they carry no load that matters
// and guiding them would add a confinement the paper does not have. The ice rides up the cone,
// fails in bending, and the broken pieces slide up and off. The load of the ice on the cone is
// recorded every step group, analysed (mean, maximum, breaking-event peaks, breaking frequency,
// broken-piece sizes) and set beside ISO 19906 (Croasdale and Ralston) for the same inputs.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <icedem/ice_load.hpp>
#include <icedem/icedem.hpp>
#include <icedem/iso19906.hpp>
#include <icedem/water.hpp>
#include <iostream>
#include <sstream>
#include <string>

#include "common/cli.hpp"

using namespace icedem;
namespace fs = std::filesystem;

namespace {

using Bond = ParallelBond<double, MohrCoulomb<double>>;
template <class Damping>
using Sim = Simulation<double, LinearContact<double>, Bond, CellList, Water<double>, Damping,
                       VelocityVerlet>;

// ParaView needs to see the cone: its surface of revolution as a triangle-strip-free line mesh
// (meridians and parallels), written once.
void write_cone_vtp(const fs::path& path, const geom::Profile<double>& prof, double cx, double cy) {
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

}  // namespace

int main(int argc, char** argv) {
  return cli::guarded_main("cone_ice", [&]() -> int {
    cli::Options o(
        "cone_ice",
        "level ice against a narrow upward-breaking cone; load history, ISO 19906 comparison");
    cli::add_common(o, "out/cone_ice");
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
    if (!o.parse(argc, argv)) return 0;
    // Bond parameters: calibrated by default (examples/calibrate, docs/calibration.md) for this
    // scene's ice thickness and particle size: sigma_f = 0.6 MPa, sigma_c = 2.0 MPa with a beam
    // of the sheet's own depth (2 spheres of 0.1 m through 0.2 m). --params none: the built-in
    // option defaults instead.
    std::string params_file = o.str("params");
    if (params_file.empty())
      params_file = (fs::path(ICEDEM_EXAMPLE_DIR) / ".." / ".." / "docs" / "calibration" / "cone" /
                     "h0.2_d0.1" / "params.json")
                        .lexically_normal()
                        .string();
    if (params_file == "none")
      params_file.clear();
    else
      o.apply_params_file(params_file);

    const double alpha_deg = o.in_range("cone-angle", 0, 90, true, true);
    const double D = o.positive("waterline-diameter");
    const double DT = o.non_negative("neck-diameter");
    if (!(DT < D))
      throw cli::UsageError("--neck-diameter = " + o.str("neck-diameter") +
                            ": must be < --waterline-diameter = " + o.str("waterline-diameter"));
    const double depth = o.positive("cone-depth");
    const double leg = o.positive("leg-height");
    const double h = o.positive("ice-thickness");
    const double d = o.positive("particle-diameter");
    if (h < d)
      throw cli::UsageError(
          "--ice-thickness = " + o.str("ice-thickness") +
          ": thinner than one particle (--particle-diameter = " + o.str("particle-diameter") + ")");
    if (!params_file.empty() && !o.flag_value("quiet")) {
      // calibrated strengths hold for the particle size and sheet depth they were fitted at
      std::ifstream pin(params_file);
      std::stringstream pss;
      pss << pin.rdbuf();
      const auto kv = cli::Json::parse_flat(pss.str(), "--params " + params_file);
      auto num_of = [&](const char* key) {
        const auto it = kv.find(key);
        return it == kv.end() ? 0.0 : std::strtod(it->second.c_str(), nullptr);
      };
      const double cd = num_of("particle-diameter"), ch = num_of("calibration_bending_depth_m");
      if ((cd > 0 && std::abs(cd - d) > 1e-6 * d) || (ch > 0 && std::abs(ch - h) > 1e-6 * h))
        std::cerr << "cone_ice: note: the bond parameters in " << params_file
                  << " were calibrated for d = " << cd << " m, h = " << ch
                  << " m; this run has d = " << d << " m, h = " << h
                  << " m (calibrate for it: docs/calibration.md)\n";
    }
    const double v = o.positive("ice-speed");
    const double T = o.positive("duration");
    const double rho_i = o.positive("density");
    const double rho_w = o.positive("water-density");
    if (!(rho_i < rho_w))
      throw cli::UsageError(
          "--density = " + o.str("density") +
          ": ice must be lighter than water (--water-density = " + o.str("water-density") + ")");
    double Ls = o.non_negative("sheet-length"), W = o.non_negative("sheet-width");
    if (Ls == 0) Ls = v * T + 1.5 * D;
    if (W == 0) W = 2.5 * D;
    const double gap = o.non_negative("gap");
    const double mu_s = o.non_negative("structure-friction");
    const int threads = static_cast<int>(o.integer("threads", 0, 1024));
    if (threads > 0) set_threads(threads);
    const bool quiet = o.flag_value("quiet");
    const fs::path out = o.str("out");
    fs::create_directories(out);

    // ---------------------------------------------------------------- the sheet
    pack::SheetSpec sp;
    sp.length = Ls;
    sp.width = W;
    sp.thickness = h;
    sp.diameter = d;
    // the gap is measured from the widest part of the cone the sheet can touch: the cone's
    // radius at the sheet's draft (an upward cone widens downward)
    const double r_contact = 0.5 * D + h * rho_i / rho_w / std::tan(alpha_deg * pi / 180.0);
    sp.x0 = -r_contact - gap - Ls;
    sp.lattice = pack::parse_lattice(o.str("packing"));
    sp.jitter = o.in_range("jitter", 0, 0.2);
    sp.radius_scatter = o.in_range("radius-scatter", 0, 0.5, false, true);
    sp.seed = static_cast<std::uint64_t>(o.integer("seed", 0, 1LL << 62));
    sp.top = 0;
    auto pk = pack::level_ice<double>(sp);
    ParticleStore<double> ps;
    ps.append(pk.positions, pk.radii, rho_i);
    // floating equilibrium: shift the sheet vertically until the spheres' buoyancy equals their
    // weight (bisection on the offset; exact for the discrete sheet, not just h rho_i / rho_w)
    {
      const Buoyancy<double> b({rho_w, standard_gravity, 0.0});
      double weight = 0;
      for (index_t i = 0; i < ps.size(); ++i) weight += ps.mass[i] * standard_gravity;
      auto lift = [&](double dz) {
        double f = 0;
        for (index_t i = 0; i < ps.size(); ++i) f += b.force(ps.radius[i], ps.x(2, i) + dz);
        return f - weight;
      };
      double lo = -h - d, hi = h + d;
      for (int it = 0; it < 100; ++it) ((lift(0.5 * (lo + hi)) > 0) ? lo : hi) = 0.5 * (lo + hi);
      ps.x.row(2).array() += 0.5 * (lo + hi);
    }
    // the upstream edge: pushed by the far ice field at the drift speed
    const double xmin = ps.x.row(0).minCoeff();
    index_t driven = 0;
    for (index_t i = 0; i < ps.size(); ++i) {
      ps.v(0, i) = v;  // the whole sheet drifts
      if (ps.x(0, i) < xmin + 0.5 * d) {
        ps.set_driven(i, {v, 0, 0});
        ++driven;
      }
    }

    // ---------------------------------------------------------------- models
    ParallelBondParams bp;
    bp.bond_modulus = o.positive("bond-modulus");
    bp.stiffness_ratio = o.positive("stiffness-ratio");
    bp.radius_multiplier = o.in_range("bond-radius", 0, 2, true);
    bp.bond_gap_tolerance = 0.01 + 2 * sp.jitter;
    const double cov = o.in_range("strength-cov", 0, 0.5, false, true);
    if (cov > 0) {
      bp.scatter.kind = StrengthScatter::Kind::normal;
      bp.scatter.spread = cov;
      bp.scatter.seed = sp.seed + 17;
    }
    const MohrCoulomb<double> mc({o.positive("bond-tensile-strength"),
                                  o.positive("bond-shear-strength"),
                                  o.non_negative("bond-friction")});
    const double R = 0.5 * d;
    const double kn =
        pi * bp.bond_modulus * R / 2 * bp.radius_multiplier * bp.radius_multiplier;  // = bond k_n A
    LinearContact<double>::params ice_ice;
    ice_ice.kn = kn;
    ice_ice.ks = kn / bp.stiffness_ratio;
    ice_ice.friction = o.non_negative("friction");
    ice_ice.restitution = o.in_range("restitution", 0, 1, true);
    LinearContact<double>::params ice_steel = ice_ice;
    ice_steel.friction = mu_s;
    WaterParams<double> wp;
    wp.water_density = rho_w;
    wp.drag_coefficient = o.non_negative("drag-coefficient");
    const double damping = o.in_range("damping", 0, 1, false, true);
    SimulationOptions so;
    so.track_energy = true;
    so.skin = 0.1 * d;
    // Unbonded contacts occur only between broken pieces, which ride up a narrow cone in a single
    // layer: the guard assumes two unbonded neighbours pressing a sphere at once (not the six of
    // a dense granular pile), documented in the summary as contact_coordination.
    so.contact_coordination = 2;
    // no damping policy at all unless asked for (a null policy costs nothing)
    auto scene = [&](auto damping_policy) -> int {
      Sim<decltype(damping_policy)> sim(std::move(ps), LinearContact<double>(ice_ice), Bond(bp, mc),
                                        CellList{}, make_water(wp), damping_policy,
                                        VelocityVerlet{}, so);
      sim.bond_touching();
      const auto cone_shape = geom::upward_cone<double>(D, alpha_deg, DT, depth, leg, 0.0, 0.0);
      const std::size_t cone =
          sim.add_structure(cone_shape, LinearContact<double>(ice_steel), "cone");

      const auto lim = sim.timestep_limit();
      double dt = o.non_negative("timestep");
      if (dt == 0) dt = o.in_range("timestep-fraction", 0, 1, true) * lim.dt_crit;
      const auto steps = static_cast<std::int64_t>(std::ceil(T / dt));
      std::int64_t every = o.integer("sample-every", 0, 1LL << 40);
      if (every == 0)
        every = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(1e-3 / dt)));
      const std::int64_t vtk_every = o.integer("vtk-every", 0, 1LL << 40);
      if (!quiet)
        std::cerr << "cone_ice: " << sim.particles().size() << " particles, " << sim.bonds().size()
                  << " bonds, dt = " << dt << " s (" << lim.mode << " limit " << lim.dt_crit
                  << " s), " << steps << " steps\n";

      // ---------------------------------------------------------------- run
      io::CsvWriter csv(out / "loads.csv", {{"time", "s"},
                                            {"force_x", "N"},
                                            {"force_y", "N"},
                                            {"force_z", "N"},
                                            {"moment_y", "N m"},
                                            {"contacts", "-"},
                                            {"bonds_broken", "-"}});
      io::PvdCollection pvd_p(out / "particles.pvd"), pvd_b(out / "bonds.pvd");
      if (vtk_every > 0) write_cone_vtp(out / "cone.vtp", cone_shape, 0.0, 0.0);
      std::vector<double> t_s, fx_s, fy_s, fz_s;
      // sample the mean over each group of steps (the raw force rings at the contact frequency)
      Vec3<double> acc = Vec3<double>::Zero();
      double acc_my = 0, vmax = 0;
      std::int64_t acc_n = 0, frame = 0;
      sim.initialize();
      const EnergyLedger e0 = sim.energy();
      const double e0_total = e0.total();
      cli::Stopwatch clock;
      for (std::int64_t s = 1; s <= steps; ++s) {
        sim.step(dt);
        const auto& c = sim.structure(cone);
        acc += c.force;
        acc_my += c.moment.y();
        ++acc_n;
        if (s % every == 0) {
          const Vec3<double> f = acc / static_cast<double>(acc_n);
          csv.row({sim.time(), f.x(), f.y(), f.z(), acc_my / static_cast<double>(acc_n),
                   static_cast<double>(c.contacts), static_cast<double>(sim.cracks().size())});
          t_s.push_back(sim.time());
          fx_s.push_back(f.x());
          fy_s.push_back(f.y());
          fz_s.push_back(f.z());
          acc.setZero();
          acc_my = 0;
          acc_n = 0;
          // the fastest free particle (stability: nothing may be flung off)
          const auto& p = sim.particles();
          for (index_t i = 0; i < p.size(); ++i)
            if (p.motion[static_cast<std::size_t>(i)] == Motion::free)
              vmax = std::max(vmax, p.v.col(i).norm());
        }
        if (vtk_every > 0 && s % vtk_every == 0) {
          const std::string pf = "particles_" + std::to_string(frame) + ".vtp",
                            bf = "bonds_" + std::to_string(frame) + ".vtp";
          io::particle_frame(sim.particles(), sim.intact_bond_counts()).write(out / pf);
          std::vector<double> intact(sim.bonds().intact.begin(), sim.bonds().intact.end());
          io::bond_frame(sim.particles(), sim.bonds().a, sim.bonds().b, intact, "intact")
              .write(out / bf);
          pvd_p.add(sim.time(), pf);
          pvd_b.add(sim.time(), bf);
          ++frame;
        }
        if (!quiet && s % std::max<std::int64_t>(1, steps / 20) == 0)
          std::cerr << "  t = " << sim.time() << " s, F_x = " << c.force.x() << " N, broken "
                    << sim.cracks().size() << ", " << clock.seconds() << " s wall\n";
      }
      const double wall = clock.seconds();
      csv.close();

      // ---------------------------------------------------------------- analysis
      const double t_contact = gap / v;  // the sheet edge reaches the cone
      // the statistics leave out the first impact of the square-cut edge (the sheet's first
      // 2 h of travel): it is an artefact of the start, not a breaking cycle
      const double t_settled = t_contact + 2 * h / v;
      load::PeakOptions po;
      po.smooth_s = std::max(0.01, 0.05 * h / v);
      po.min_separation_s = 0.5 * h / v;  // faster than v / (2 h) is not a bending cycle
      po.min_prominence = 0.25;
      // statistics over the interaction once the first impact has passed
      std::vector<double> ti, fxi;
      for (std::size_t k = 0; k < t_s.size(); ++k)
        if (t_s[k] >= t_settled) ti.push_back(t_s[k]), fxi.push_back(fx_s[k]);
      const auto sx = load::analyse(ti, fxi, po, 0.2 * v / (10 * h), 10 * v / h);
      // vertical load as a magnitude: the ice pushes an upward-breaking cone down (F_z < 0) and a
      // downward-breaking one up
      std::vector<double> fzi;
      for (std::size_t k = 0; k < t_s.size(); ++k)
        if (t_s[k] >= t_settled) fzi.push_back(std::abs(fz_s[k]));
      const auto sz = load::analyse(ti, fzi, po, 0.2 * v / (10 * h), 10 * v / h);
      const auto pieces = load::piece_sizes(sim.particles().size(), sim.bonds().a, sim.bonds().b,
                                            sim.bonds().intact);
      double piece_mean = 0;
      std::size_t npieces = 0;
      for (std::size_t k = 1; k < pieces.size(); ++k)
        if (pieces[k] >= 2) piece_mean += pieces[k], ++npieces;
      if (npieces) piece_mean /= static_cast<double>(npieces);
      const double layers = std::max(1.0, std::floor(h / d + 1e-9));
      const double piece_size_m = npieces ? std::sqrt(piece_mean / layers) * d : 0.0;

      // ISO 19906 for the same inputs
      double sigma_f = o.non_negative("flexural-strength");
      if (sigma_f == 0) sigma_f = 0.6e6;
      double E_ice = o.non_negative("ice-modulus");
      if (E_ice == 0) E_ice = pi / 4 * bp.bond_modulus;
      iso::ConeIceInput in;
      in.h = h;
      in.D = D;
      in.D_T = DT;
      in.alpha = alpha_deg;
      in.mu = mu_s;
      in.mu_i = ice_ice.friction;
      in.sigma_f = sigma_f;
      in.E = E_ice;
      in.rho_i = rho_i;
      in.rho_w = rho_w;
      in.h_r = h;  // ride-up thickness = the level ice thickness (narrow cone: no rubble pile)
      in.e = 0.0;
      iso::CroasdaleOptions co;
      co.pushing =
          false;  // narrow cone, D / h < 30: the broken ice clears, no rubble to push or lift
      co.lifting = false;
      const auto cr = iso::croasdale(in, co);
      const auto ra = iso::ralston(in, {});
      const auto band = iso::breaking_frequency_band(v, h);
      const auto e = sim.energy();
      const double turnover = e.dissipated() + std::abs(e.work_in());
      const double balance = turnover > 0 ? std::abs(e.total() - e0_total) / turnover : 0.0;

      cli::Json j;
      j.set("peak_force_x_n", sx.max);
      j.set("mean_force_x_n", sx.mean);
      j.set("mean_peak_force_x_n", sx.mean_peak);
      j.set("peak_events", static_cast<std::size_t>(sx.peaks.size()));
      j.set("peak_force_z_n", sz.max);   // |F_z|
      j.set("mean_force_z_n", sz.mean);  // mean |F_z|
      j.set("mean_peak_force_z_n", sz.mean_peak);
      j.set("breaking_frequency_hz",
            sx.frequency_peaks > 0 ? sx.frequency_peaks : sx.frequency_spectrum);
      j.set("breaking_frequency_spectrum_hz", sx.frequency_spectrum);
      j.set("breaking_period_s", sx.mean_period);
      j.set("iec_frequency_band_low_hz", band.f_min);
      j.set("iec_frequency_band_high_hz", band.f_max);
      j.set("iso_croasdale_n", cr.H);
      j.set("iso_croasdale_breaking_n", cr.H_B);
      j.set("iso_ralston_n", ra.H);
      j.set("iso_ralston_breaking_n", ra.H_B);
      j.set("mean_peak_over_croasdale", cr.H > 0 ? sx.mean_peak / cr.H : 0.0);
      j.set("mean_peak_over_ralston", ra.H > 0 ? sx.mean_peak / ra.H : 0.0);
      j.set("mean_peak_per_sigma_f_h2", sx.mean_peak / (sigma_f * h * h));
      j.set("broken_pieces", npieces);
      j.set("mean_piece_size_m", piece_size_m);
      j.set("max_particle_speed_m_s", vmax);
      j.set("max_speed_over_drift", vmax / v);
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
      j.set("particles", static_cast<long long>(sim.particles().size()));
      j.set("bonds", static_cast<long long>(sim.bonds().size()));
      j.set("bonds_broken", static_cast<long long>(sim.cracks().size()));
      j.set("bonds_broken_tensile", sim.cracks().tensile());
      j.set("bonds_broken_shear", sim.cracks().shear());
      j.set("steps", static_cast<long long>(steps));
      j.set("timestep_s", dt);
      j.set("statistics_from_s", t_settled);
      j.set("simulated_s", sim.time());
      j.set("wall_s", wall);
      j.set("ns_per_particle_step",
            wall * 1e9 / (static_cast<double>(steps) * sim.particles().size()));
      j.set("cone_angle_deg", alpha_deg);
      j.set("waterline_diameter_m", D);
      j.set("neck_diameter_m", DT);
      j.set("ice_thickness_m", h);
      j.set("ice_speed_m_s", v);
      j.set("particle_diameter_m", d);
      j.set("flexural_strength_pa", sigma_f);
      j.set("threads", max_threads());
      j.set("contact_coordination", so.contact_coordination);
      j.set("damping", damping);
      j.set("params_file", params_file);
      if (!o.flag_value("no-plot"))
        cli::plot(
            fs::path(ICEDEM_EXAMPLE_DIR) / "plot.py",
            {(out / "loads.csv").string(), (out / "cone_ice.png").string(), cli::Json::num(cr.H),
             cli::Json::num(ra.H), cli::Json::num(sx.mean_peak), cli::Json::num(t_settled)},
            quiet);
      if (!quiet) {
        std::cerr << "cone_ice: mean peak F_x " << sx.mean_peak / 1e3 << " kN over "
                  << sx.peaks.size() << " events, max " << sx.max / 1e3 << " kN, mean "
                  << sx.mean / 1e3 << " kN; ISO Croasdale " << cr.H / 1e3 << " kN, Ralston "
                  << ra.H / 1e3 << " kN; breaking "
                  << (sx.frequency_peaks > 0 ? sx.frequency_peaks : sx.frequency_spectrum)
                  << " Hz (IEC band " << band.f_min << " - " << band.f_max << " Hz)\n";
      }
      cli::finish(j, out);
      return 0;
    };
    if (damping > 0) return scene(LocalDamping(damping));
    return scene(NoDamping{});
  });
}
