// uniaxial_compression: the numerical uniaxial compression test of Di et al. 2017 (Ocean
// Engineering), used with three_point_bending to calibrate the bond strengths. The test is the
// library's (scene/uniaxial_compression.hpp: the prism between two platens, the gauge layers,
// sigma_c and the modulus); this program reads the options, runs it and reports.
//
// Default specimen: 0.3 x 0.3 x 0.6 m of d = 0.05 m spheres in hcp packing (sc carries no shear
// along its axis and never fails), loaded at 0.05 m/s (strain rate 0.083 1/s).
//
// Output in --out: stress_strain.csv, stress_strain.png (plot.py), VTK frames when
// --vtk-every > 0, summary.json (also the last stdout line).
#include <icedem/scene/uniaxial_compression.hpp>
#include <string>

#include "common/checkpointing.hpp"
#include "common/lab_options.hpp"

namespace {

using namespace icedem;
using cli::Json;

int run(int argc, char** argv) {
  cli::Options o("uniaxial_compression",
                 "numerical uniaxial compression test of a bonded ice prism between two platens "
                 "(Di et al. 2017)");
  cli::add_common(o, "out/uniaxial_compression");
  o.add("packing", "hcp",
        "lattice: sc, fcc or hcp (this test: hcp; sc carries no shear along its axis and never "
        "fails)");
  o.add("loading-axis", "z",
        "the lattice axis along the load: z (across fcc / hcp layers, the default), x (along hcp "
        "rows: a level-ice sheet's in-plane direction) or y");
  cli::add_lab_options(o);
  o.add("width", "0.3", "specimen width along x [m]", cli::positive_up_to(100));
  o.add("depth", "0.3", "specimen depth along y [m]", cli::positive_up_to(100));
  o.add("height", "0.6", "specimen height along z, the loading axis [m]", cli::positive_up_to(100));
  o.add("loading-speed", "0.05", "speed of the top platen [m/s] (strain rate = speed / height)",
        cli::positive_up_to(10));
  o.add("ramp-time", "0.002",
        "the platen speed rises linearly from 0 over this time [s] (0: a sudden start)",
        cli::within(0, 100));
  o.add("max-strain", "0.01", "stop at this platen strain if the post-peak drop has not come [-]",
        cli::positive_up_to(0.5));
  cli::add_checkpoint_options(o);
  if (!o.parse(argc, argv)) return 0;

  const cli::LabRun s = cli::read_lab(o);
  scene::CompressionSpec cs;
  cs.width = cli::dimension(o, "width", s.m.diameter);
  cs.depth = cli::dimension(o, "depth", s.m.diameter);
  cs.height = cli::dimension(o, "height", s.m.diameter);
  cs.speed = o.positive("loading-speed");
  cs.ramp_time = o.non_negative("ramp-time");
  cs.max_strain = o.in_range("max-strain", 0, 0.5, true, false);
  cs.stop_fraction = s.stop_fraction;
  const std::string axis = o.str("loading-axis");
  if (axis != "x" && axis != "y" && axis != "z")
    throw cli::UsageError("--loading-axis = " + axis + ": must be x, y or z");
  cs.axis = axis[0] - 'x';
  cli::check_specimen(s.m, {cs.width, cs.depth, cs.height},
                      "--width = " + o.str("width") + ", --depth = " + o.str("depth") +
                          ", --height = " + o.str("height"));
  set_threads(s.threads);
  cli::Progress progress("uniaxial_compression", s.quiet);
  cli::Stopwatch wall;
  scene::UniaxialCompression test(s.m, cs);
  auto& sim = test.sim();
  const TimestepChoice dt = cli::lab_timestep(sim, s);
  const auto& ex = test.extents_m();
  progress.say(std::to_string(sim.particles().size()) + " particles, " +
               std::to_string(sim.bonds().size()) + " bonds, specimen " + Json::num(ex.size().x()) +
               " x " + Json::num(ex.size().y()) + " x " + Json::num(ex.size().z()) +
               " m, dt = " + Json::num(dt.dt) + " s (" + dt.limit.mode + " limits at " +
               Json::num(dt.limit.dt_crit) + " s), strain rate " +
               Json::num(cs.speed / test.height()) + " 1/s");
  const auto csv_path = s.out / "stress_strain.csv";
  io::CsvWriter csv(csv_path, {{"time", "s"},
                               {"platen_displacement", "m"},
                               {"strain", "-"},
                               {"specimen_strain", "-"},
                               {"stress", "Pa"},
                               {"top_platen_force", "N"},
                               {"bottom_platen_force", "N"},
                               {"bonds_broken", "-"},
                               {"bonds_broken_tensile", "-"},
                               {"bonds_broken_shear", "-"}});
  // --checkpoint-every / --restart: the checkpoint carries the configuration, the history and
  // the CSV rows so far; a restarted run goes on from its step and reports the whole test
  const std::int64_t start = cli::lab_checkpointing(o, test, sim, s, csv, {"max-strain"});
  io::FrameSeries<scene::LabSim<double>> vtk(s.out, s.vtk_every, sim, start > 0);
  const auto& c = sim.cracks();
  const auto& top = sim.structure(test.top_platen());
  const std::string stop_reason = cli::run_lab(
      test, sim, dt.dt, test.max_steps(dt.dt), start > 0, s, csv, vtk, progress, "max_strain",
      [&]() -> std::vector<double> {
        return {sim.time(),
                -top.displacement.z(),
                test.strain.back(),
                test.specimen_strain.back(),
                test.stress.back(),
                top.force.z(),
                -sim.structure(test.bottom_platen()).force.z(),
                static_cast<double>(c.size()),
                static_cast<double>(c.tensile()),
                static_cast<double>(c.shear())};
      },
      [&] {
        return "step " + std::to_string(sim.steps()) + "  t " + Json::num(sim.time()) +
               " s  strain " + Json::num(test.strain.back()) + "  stress " +
               Json::num(test.stress.back() / 1e6) + " MPa  peak " + Json::num(test.peak / 1e6) +
               " MPa  broken " + std::to_string(c.size());
      });

  const auto fit = test.modulus(), gfit = test.specimen_modulus();
  const double peak = test.peak, wall_s = wall.seconds();
  const std::size_t ip = test.ipeak;
  const auto nbonds = sim.bonds().size();
  const double e_peak = test.strain.empty() ? 0.0 : test.strain[ip];
  Json j;
  j.set("program", "uniaxial_compression");
  j.set("compressive_strength_pa", peak);
  j.set("peak_strain", e_peak);
  j.set("peak_force_n", peak * test.area());
  j.set_or_na("youngs_modulus_pa", fit.slope);
  j.set_or_na("youngs_modulus_fit_r2", fit.r2);
  j.set_or_na("youngs_modulus_specimen_pa", gfit.slope);
  j.set("modulus_fit_window", "20-50 % of the peak stress, rising branch");
  j.set("bonds_broken", c.size());
  j.set("bonds_broken_tensile", c.tensile());
  j.set("bonds_broken_shear", c.shear());
  j.set("bonds_broken_at_peak", test.broken.empty() ? 0.0 : test.broken[ip]);
  j.set("bonds_broken_fraction",
        nbonds > 0 ? static_cast<double>(c.size()) / static_cast<double>(nbonds) : 0.0);
  j.set("stop_reason", stop_reason);
  j.set("final_strain", test.strain.empty() ? 0.0 : test.strain.back());
  j.set("particles", static_cast<long long>(sim.particles().size()));
  j.set("bonds", static_cast<long long>(nbonds));
  j.set("steps", static_cast<long long>(sim.steps()));
  j.set("restart_step", static_cast<long long>(start));
  j.set("state_hash", cli::hex64(sim.state_hash()));
  j.set("wall_s", wall_s);
  j.set("width_m", ex.size().x());
  j.set("depth_m", ex.size().y());
  j.set("height_m", ex.size().z());
  j.set("nominal_width_m", cs.width);
  j.set("nominal_depth_m", cs.depth);
  j.set("nominal_height_m", cs.height);
  j.set("cross_section_m2", test.area());
  j.set("loading_speed_m_s", cs.speed);
  j.set("strain_rate_1_s", cs.speed / test.height());
  j.set("ramp_time_s", cs.ramp_time);
  j.set("max_strain", cs.max_strain);
  j.set("loading_axis", axis);
  j.set("stop_fraction", s.stop_fraction);
  cli::put_lab_settings(j, s, dt);
  j.set("csv", csv_path.string());
  j.set("vtk_frames", vtk.frames());
  cli::plot_into(j, s, ICEDEM_EXAMPLE_DIR, "stress_strain.png",
                 {csv_path.string(), Json::num(peak), Json::num(e_peak), Json::num(fit.slope),
                  Json::num(fit.intercept), Json::num(gfit.slope)});
  progress.say("compressive strength " + Json::num(peak / 1e6) + " MPa at strain " +
               Json::num(e_peak) + ", E = " + Json::num(fit.slope / 1e9) +
               " GPa (specimen strain: " + Json::num(gfit.slope / 1e9) + " GPa), " +
               std::to_string(c.size()) + " bonds broken, " + Json::num(wall_s) + " s");
  cli::finish(j, s.out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return icedem::cli::guarded_main("uniaxial_compression", [&] { return run(argc, argv); });
}
