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
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include "common/checkpointing.hpp"
#include "common/ice_scene.hpp"

using namespace icedem;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  return cli::guarded_main("cone_ice", [&]() -> int {
    cli::Options o(
        "cone_ice",
        "level ice against a narrow upward-breaking cone; load history, ISO 19906 comparison");
    scene::add_ice_options(o, "out/cone_ice");
    cli::add_checkpoint_options(o);
    if (!o.parse(argc, argv)) return 0;
    const scene::IceScene sc = scene::read_ice_scene(o);
    if (!(sc.duration > 0))
      throw cli::UsageError("--duration = " + o.str("duration") + ": must be > 0");
    const double Ls = sc.sheet_length > 0 ? sc.sheet_length : sc.v * sc.duration + 1.5 * sc.cone.D;
    const double W = sc.sheet_width > 0 ? sc.sheet_width : 2.5 * sc.cone.D;
    return scene::with_damping(sc, [&](auto damping_policy) -> int {
      // the gap is measured from the widest part of the cone the sheet can touch
      auto sim = scene::make_sim(sc, scene::make_sheet(sc, -sc.r_contact() - sc.gap, 0, Ls, W),
                                 damping_policy);
      const auto shape = sc.cone.at(0, 0);
      const std::size_t cone =
          sim->add_structure(shape, LinearContact<double>(sc.ice_steel), "cone");
      const auto plan = scene::plan_steps(sc, *sim, sc.duration);
      // --checkpoint-every / --restart (docs/checkpoint.md): a restarted run's CSV and
      // statistics cover the steps after the restart
      const std::int64_t start = cli::apply_checkpointing(o, *sim, sc.out);
      if (!sc.quiet) std::cerr << sc.note;
      if (!sc.quiet)
        std::cerr << "cone_ice: " << sim->particles().size() << " particles, "
                  << sim->bonds().size() << " bonds, dt = " << plan.dt << " s (" << plan.mode
                  << " limit " << plan.dt_crit << " s), " << plan.steps << " steps"
                  << (start > 0 ? ", restarted at step " + std::to_string(start) : std::string())
                  << "\n";
      scene::LoadRecorder rec({cone}, {sc.out / "loads.csv"});
      if (sc.vtk_every > 0) scene::write_cone_vtp(sc.out / "cone.vtp", shape, 0.0, 0.0);
      const auto run = scene::run_ice(sc, *sim, plan, rec, "cone", true, cone);

      // ---------------------------------------------------------------- analysis
      // the statistics leave out the first impact of the square-cut edge (the sheet's first
      // 2 h of travel): it is an artefact of the start, not a breaking cycle
      const double t_settled = scene::settled_time(sc);
      const auto sx = scene::analyse_loads(sc, rec.time(), rec.series(0).fx, t_settled);
      // vertical load as a magnitude: the ice pushes an upward-breaking cone down
      const auto sz = scene::analyse_loads(sc, rec.time(), rec.series(0).fz, t_settled, true);
      const auto pieces = scene::broken_pieces(sc, *sim);
      const auto iso = scene::iso_numbers(sc);
      const auto& cr = iso.croasdale;
      const auto& ra = iso.ralston;
      const auto& e = run.energy_end;
      const auto& e0 = run.energy_start;
      const double h = sc.h, v = sc.v;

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
      j.set("iec_frequency_band_low_hz", iso.band.f_min);
      j.set("iec_frequency_band_high_hz", iso.band.f_max);
      j.set("iso_croasdale_n", cr.H);
      j.set("iso_croasdale_breaking_n", cr.H_B);
      j.set("iso_ralston_n", ra.H);
      j.set("iso_ralston_breaking_n", ra.H_B);
      j.set("mean_peak_over_croasdale", cr.H > 0 ? sx.mean_peak / cr.H : 0.0);
      j.set("mean_peak_over_ralston", ra.H > 0 ? sx.mean_peak / ra.H : 0.0);
      j.set("mean_peak_per_sigma_f_h2", sx.mean_peak / (sc.sigma_f * h * h));
      j.set("broken_pieces", pieces.count);
      j.set("mean_piece_size_m", pieces.mean_size_m);
      j.set("max_particle_speed_m_s", run.vmax);
      j.set("max_speed_over_drift", run.vmax / v);
      j.set("energy_balance_error", run.energy_balance_error);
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
      j.set("particles", static_cast<long long>(sim->particles().size()));
      j.set("bonds", static_cast<long long>(sim->bonds().size()));
      j.set("bonds_broken", static_cast<long long>(sim->cracks().size()));
      j.set("bonds_broken_tensile", sim->cracks().tensile());
      j.set("bonds_broken_shear", sim->cracks().shear());
      j.set("steps", static_cast<long long>(plan.steps));
      j.set("timestep_s", plan.dt);
      j.set("statistics_from_s", t_settled);
      j.set("simulated_s", sim->time());
      j.set("wall_s", run.wall_s);
      j.set("ns_per_particle_step",
            run.wall_s * 1e9 /
                (static_cast<double>(plan.steps) * static_cast<double>(sim->particles().size())));
      j.set("state_hash", scene::hex64(sim->state_hash()));
      j.set("cone_angle_deg", sc.cone.alpha_deg);
      j.set("waterline_diameter_m", sc.cone.D);
      j.set("neck_diameter_m", sc.cone.DT);
      j.set("ice_thickness_m", h);
      j.set("ice_speed_m_s", v);
      j.set("particle_diameter_m", sc.d);
      j.set("sheet_length_m", Ls);
      j.set("sheet_width_m", W);
      j.set("flexural_strength_pa", sc.sigma_f);
      j.set("bond_tensile_strength_pa", sc.mc.tensile_strength);
      j.set("bond_shear_strength_pa", sc.mc.shear_strength);
      j.set("threads", max_threads());
      j.set("contact_coordination", sc.so.contact_coordination);
      j.set("damping", sc.damping);
      j.set("params_file", sc.params_file);
      if (!sc.no_plot)
        cli::plot(fs::path(ICEDEM_EXAMPLE_DIR) / "plot.py",
                  {(sc.out / "loads.csv").string(), (sc.out / "cone_ice.png").string(),
                   cli::Json::num(cr.H), cli::Json::num(ra.H), cli::Json::num(sx.mean_peak),
                   cli::Json::num(t_settled)},
                  sc.quiet);
      if (!sc.quiet) {
        std::cerr << "cone_ice: mean peak F_x " << sx.mean_peak / 1e3 << " kN over "
                  << sx.peaks.size() << " events, max " << sx.max / 1e3 << " kN, mean "
                  << sx.mean / 1e3 << " kN; ISO Croasdale " << cr.H / 1e3 << " kN, Ralston "
                  << ra.H / 1e3 << " kN; breaking "
                  << (sx.frequency_peaks > 0 ? sx.frequency_peaks : sx.frequency_spectrum)
                  << " Hz (IEC band " << iso.band.f_min << " - " << iso.band.f_max << " Hz)\n";
      }
      cli::finish(j, sc.out);
      return 0;
    });
  });
}
