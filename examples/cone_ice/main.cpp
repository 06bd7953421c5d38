// cone_ice: level ice drifting against a narrow upward-breaking cone (Di et al. 2017, section 4).
//
// The sheet floats (gravity, buoyancy of each sphere's submerged cap, quadratic drag), starts in
// floating equilibrium a short gap upstream of the cone, and is pushed at the drift speed by its
// upstream edge (the last column of spheres is velocity-driven: the far ice field). The lateral
// edges are free. The ice rides up the cone, fails in bending, and the broken pieces slide up
// and off. The load of the ice on the cone is recorded every step group, analysed (mean,
// maximum, breaking-event peaks, breaking frequency, broken-piece sizes) and set beside
// ISO 19906 (Croasdale and Ralston) for the same inputs. The scene is the library's
// (scene/level_ice.hpp); this program reads the options, runs it and reports.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include "common/checkpointing.hpp"
#include "common/ice_options.hpp"

using namespace icedem;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  return cli::guarded_main("cone_ice", [&]() -> int {
    cli::Options o(
        "cone_ice",
        "level ice against a narrow upward-breaking cone; load history, ISO 19906 comparison");
    cli::add_ice_options(o, "out/cone_ice");
    cli::add_checkpoint_options(o);
    if (!o.parse(argc, argv)) return 0;
    const cli::IceScene sc = cli::read_ice_scene(o);
    if (!(sc.duration > 0))
      throw cli::UsageError("--duration = " + o.str("duration") + ": must be > 0");
    const double Ls = sc.sheet_length > 0 ? sc.sheet_length : sc.v * sc.duration + 1.5 * sc.cone.D;
    const double W = sc.sheet_width > 0 ? sc.sheet_width : 2.5 * sc.cone.D;
    return scene::with_damping(sc.damping, [&](auto damping) -> int {
      // the gap is measured from the widest part of the cone the sheet can touch
      auto sim = scene::make_ice_sim(
          sc, scene::floating_sheet(sc, -sc.r_contact() - sc.gap, 0, Ls, W), damping);
      using Sim = std::decay_t<decltype(*sim)>;
      const auto shape = sc.cone.at(0, 0);
      const std::size_t cone =
          sim->add_structure(shape, LinearContact<double>(sc.ice_steel), "cone");
      const auto plan = cli::plan_steps(sc, *sim, sc.duration);
      // --checkpoint-every / --restart (docs/checkpoint.md)
      const std::int64_t start = cli::apply_checkpointing(o, *sim, sc.out);
      if (!sc.quiet)
        std::cerr << sc.note << "cone_ice: " << sim->particles().size() << " particles, "
                  << sim->bonds().size() << " bonds, dt = " << plan.dt.dt << " s ("
                  << plan.dt.limit.mode << " limit " << plan.dt.limit.dt_crit << " s), "
                  << plan.steps << " steps"
                  << (start > 0 ? ", restarted at step " + std::to_string(start) : std::string())
                  << "\n";
      load::LoadRecorder rec({cone}, {sc.out / "loads.csv"});
      io::FrameSeries<Sim> frames(sc.out, sc.vtk_every, *sim, start > 0);
      if (sc.vtk_every > 0) io::profile_surface(shape, 0, 0).write(sc.out / "cone.vtp");
      const auto run = scene::run_recorded(*sim, plan.steps, plan.dt.dt, plan.every, rec, &frames,
                                           cli::ice_progress<Sim>(sc, plan, "cone", cone));

      // the statistics leave out the first impact of the square-cut edge (the sheet's first
      // 2 h of travel): it is an artefact of the start, not a breaking cycle
      const double t_settled = scene::settled_time(sc, sc.gap);
      const auto sx = load::analyse_breaking(rec.time(), rec.series(0).fx, t_settled, sc.h, sc.v);
      // vertical load as a magnitude: the ice pushes an upward-breaking cone down
      const auto sz =
          load::analyse_breaking(rec.time(), rec.series(0).fz, t_settled, sc.h, sc.v, true);
      const auto& b = sim->bonds();
      const auto pieces = load::broken_pieces(sim->particles().size(), b.a, b.b, b.intact,
                                              std::floor(sc.h / sc.d + 1e-9), sc.d);
      const auto iso = scene::iso_numbers(sc, sc.cone, sc.sigma_f, sc.E_ice);
      const auto& cr = iso.croasdale;
      const auto& ra = iso.ralston;
      const double f_break = sx.frequency_peaks > 0 ? sx.frequency_peaks : sx.frequency_spectrum;

      cli::Json j;
      j.set("peak_force_x_n", sx.max);
      j.set("mean_force_x_n", sx.mean);
      j.set("mean_peak_force_x_n", sx.mean_peak);
      j.set("peak_events", static_cast<std::size_t>(sx.peaks.size()));
      j.set("peak_force_z_n", sz.max);   // |F_z|
      j.set("mean_force_z_n", sz.mean);  // mean |F_z|
      j.set("mean_peak_force_z_n", sz.mean_peak);
      j.set("breaking_frequency_hz", f_break);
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
      j.set("mean_peak_per_sigma_f_h2", sx.mean_peak / (sc.sigma_f * sc.h * sc.h));
      j.set("broken_pieces", pieces.count);
      j.set("mean_piece_size_m", pieces.mean_size_m);
      j.set("max_particle_speed_m_s", run.vmax);
      j.set("max_speed_over_drift", run.vmax / sc.v);
      cli::put_energy(j, run.energy_end, run.energy_start, run.energy_balance_error);
      j.set("particles", static_cast<long long>(sim->particles().size()));
      j.set("bonds", static_cast<long long>(b.size()));
      j.set("bonds_broken", static_cast<long long>(sim->cracks().size()));
      j.set("bonds_broken_tensile", sim->cracks().tensile());
      j.set("bonds_broken_shear", sim->cracks().shear());
      j.set("steps", static_cast<long long>(plan.steps));
      j.set("timestep_s", plan.dt.dt);
      j.set("statistics_from_s", t_settled);
      j.set("simulated_s", sim->time());
      j.set("wall_s", run.wall_s);
      j.set("ns_per_particle_step",
            run.wall_s * 1e9 /
                (static_cast<double>(plan.steps) * static_cast<double>(sim->particles().size())));
      j.set("state_hash", cli::hex64(sim->state_hash()));
      j.set("cone_angle_deg", sc.cone.alpha_deg);
      j.set("waterline_diameter_m", sc.cone.D);
      j.set("neck_diameter_m", sc.cone.DT);
      j.set("ice_thickness_m", sc.h);
      j.set("ice_speed_m_s", sc.v);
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
      if (!sc.quiet)
        std::cerr << "cone_ice: mean peak F_x " << sx.mean_peak / 1e3 << " kN over "
                  << sx.peaks.size() << " events, max " << sx.max / 1e3 << " kN, mean "
                  << sx.mean / 1e3 << " kN; ISO Croasdale " << cr.H / 1e3 << " kN, Ralston "
                  << ra.H / 1e3 << " kN; breaking " << f_break << " Hz (IEC band " << iso.band.f_min
                  << " - " << iso.band.f_max << " Hz)\n";
      cli::finish(j, sc.out);
      return 0;
    });
  });
}
