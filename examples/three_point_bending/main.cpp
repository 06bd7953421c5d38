// three_point_bending: the numerical three-point bending test of Di et al. 2017 (Ocean
// Engineering), used with uniaxial_compression to calibrate the bond strengths. The test is the
// library's (scene/three_point_bending.hpp: the beam on two rollers, the gauges, sigma_f, the
// slope and the moduli); this program reads the options, runs it and reports.
//
// Default beam: L = 1.5 m, b = h = 0.25 m, overhang 0.1 m (33 x 5 x 5 spheres of d = 0.05 m, the
// particle size of the cone simulations: calibrated strengths hold for the particle size they
// were calibrated at; the depth holds 5 particles, where the size effect on sigma_f levels off).
// L / h = 6 keeps the shear correction of the modulus small (8 %).
//
// Output in --out: force_deflection.csv, force_deflection.png (plot.py), VTK frames when
// --vtk-every > 0 (particles.pvd, bonds.pvd, vtk/), summary.json (also the last stdout line).
#include <cmath>
#include <icedem/scene/three_point_bending.hpp>
#include <string>

#include "common/checkpointing.hpp"
#include "common/lab_options.hpp"

namespace {

using namespace icedem;
using cli::Json;

template <class S>
int run_as(cli::Options& o) {
  const cli::LabRun s = cli::read_lab(o);
  scene::BendingSpec b;
  b.span = o.positive("span");
  b.width = cli::dimension(o, "width", s.m.diameter);
  b.depth = cli::dimension(o, "depth", s.m.diameter);
  b.overhang = o.non_negative("overhang");
  b.roller_radius = o.positive("roller-radius");
  b.speed = o.positive("loading-speed");
  b.ramp_time = o.non_negative("ramp-time");
  b.max_deflection = o.positive("max-deflection");
  b.poisson_ratio = o.in_range("poisson-ratio", 0, 0.5, false, true);
  b.stop_fraction = s.stop_fraction;
  if (b.span < 2 * s.m.diameter)
    throw cli::UsageError("--span = " + o.str("span") + ": must be >= 2 particle diameters (" +
                          Json::num(2 * s.m.diameter) + " m)");
  set_threads(s.threads);
  cli::Progress progress("three_point_bending", s.quiet);
  cli::Stopwatch wall;
  scene::ThreePointBending<S> test(s.m, b);
  auto& sim = test.sim();
  const TimestepChoice dt = cli::lab_timestep(sim, s);
  if (!test.supports_under_spheres())
    progress.say(
        "note: the supports fall between columns of spheres; the beam pivots on the "
        "inner ones, which shortens the effective span by up to one diameter (a span "
        "that is a multiple of the lattice spacing along x avoids it)");
  // --restart: the state of a checkpoint written by the same options; the loop goes on from it
  const std::int64_t start = cli::apply_checkpointing(o, sim, s.out);
  progress.say(std::to_string(sim.particles().size()) + " particles, " +
               std::to_string(sim.bonds().size()) + " bonds, beam " + Json::num(test.length()) +
               " x " + Json::num(test.width()) + " x " + Json::num(test.depth()) + " m on span " +
               Json::num(b.span) + " m, dt = " + Json::num(dt.dt) + " s (" + dt.limit.mode +
               " limits at " + Json::num(dt.limit.dt_crit) + " s)");
  const auto csv_path = s.out / "force_deflection.csv";
  io::CsvWriter csv(csv_path, {{"time", "s"},
                               {"load_displacement", "m"},
                               {"deflection", "m"},
                               {"force", "N"},
                               {"support_force", "N"},
                               {"flexural_stress", "Pa"},
                               {"bonds_broken", "-"},
                               {"bonds_broken_tensile", "-"},
                               {"bonds_broken_shear", "-"}});
  io::FrameSeries<scene::LabSim<S>> vtk(s.out, s.vtk_every, sim, start > 0);
  vtk.maybe(sim, true);
  std::string stop_reason = "max_deflection";
  const auto max_steps = test.max_steps(dt.dt);
  const auto& c = sim.cracks();
  for (std::int64_t k = start; k < max_steps; ++k) {
    const bool dropped = test.step(dt.dt);
    if (sim.steps() % s.csv_every == 0 || dropped || k + 1 == max_steps)
      csv.row({sim.time(), test.travel.back(), test.deflection.back(), test.force.back(),
               test.support.back(), test.force.back() * test.stress_per_newton(),
               static_cast<double>(c.size()), static_cast<double>(c.tensile()),
               static_cast<double>(c.shear())});
    vtk.maybe(sim);
    progress.tick([&] {
      return "step " + std::to_string(sim.steps()) + "  t " + Json::num(sim.time()) +
             " s  deflection " + Json::num(test.deflection.back()) + " m  force " +
             Json::num(test.force.back()) + " N  peak " + Json::num(test.peak) + " N  broken " +
             std::to_string(c.size());
    });
    if (dropped) {
      stop_reason = "post_peak_drop";
      break;
    }
  }
  vtk.maybe(sim, true);
  csv.close();

  const auto fit = test.slope(), tfit = test.load_point_slope();
  const double k = fit.slope, E_eb = test.modulus_euler_bernoulli(k);
  const double E_t = test.modulus_timoshenko(k), peak = test.peak;
  const std::size_t ip = test.ipeak;
  const double sigma_f = peak * test.stress_per_newton(), wall_s = wall.seconds();
  const double defl_peak = test.deflection.empty() ? 0.0 : test.deflection[ip];
  Json j;
  j.set("program", "three_point_bending");
  j.set("scalar", sizeof(S) == 4 ? "float" : "double");
  j.set("peak_force_n", peak);
  j.set("flexural_strength_pa", sigma_f);
  j.set("deflection_at_peak_m", defl_peak);
  j.set("load_displacement_at_peak_m", test.travel.empty() ? 0.0 : test.travel[ip]);
  j.set("elastic_slope_n_m", k);
  j.set("elastic_slope_fit_r2", fit.r2);
  j.set("load_point_slope_n_m", tfit.slope);
  j.set("effective_modulus_pa", E_t);
  j.set("effective_modulus_euler_bernoulli_pa", E_eb);
  j.set("modulus_method",
        "Timoshenko: delta = F L^3/(48 E I) + F L/(4 kappa_s G A), kappa_s = 5/6, G = E/(2(1+nu))");
  j.set("poisson_ratio_assumed", b.poisson_ratio);
  j.set("modulus_fit_window", "20-50 % of the peak force, rising branch");
  if (c.size() > 0) {
    const auto& c0 = c.events().front();
    j.set_raw("first_crack_position_m", cli::json_vec(c0.position));
    j.set("first_crack_distance_from_midspan_m", std::abs(c0.position.x()));
    j.set("first_crack_height_m", c0.position.z() - test.extents_m().lo.z());
    j.set("first_crack_mode", to_string(c0.mode));
    j.set("first_crack_term", to_string(c0.term));
    j.set("first_crack_time_s", c0.time);
  } else {
    j.set_raw("first_crack_position_m", "null");
  }
  j.set("bonds_broken", c.size());
  j.set("bonds_broken_tensile", c.tensile());
  j.set("bonds_broken_shear", c.shear());
  j.set("stop_reason", stop_reason);
  j.set("support_to_load_ratio_at_peak",
        test.support.empty() || peak <= 0 ? 0.0 : test.support[ip] / peak);
  j.set("particles", static_cast<long long>(sim.particles().size()));
  j.set("bonds", static_cast<long long>(sim.bonds().size()));
  j.set("steps", static_cast<long long>(sim.steps()));
  j.set("wall_s", wall_s);
  j.set("span_m", b.span);
  j.set("width_m", test.width());
  j.set("depth_m", test.depth());
  j.set("length_m", test.length());
  j.set("nominal_width_m", b.width);
  j.set("nominal_depth_m", b.depth);
  j.set("overhang_m", b.overhang);
  j.set("supports_under_spheres", test.supports_under_spheres());
  j.set("roller_radius_m", b.roller_radius);
  j.set("second_moment_m4", test.second_moment());
  j.set("loading_speed_m_s", b.speed);
  j.set("ramp_time_s", b.ramp_time);
  j.set("max_deflection_m", b.max_deflection);
  j.set("stop_fraction", s.stop_fraction);
  cli::put_lab_settings(j, s, dt);
  j.set("csv", csv_path.string());
  j.set("vtk_frames", vtk.frames());
  cli::plot_into(j, s, ICEDEM_EXAMPLE_DIR, "force_deflection.png",
                 {csv_path.string(), Json::num(peak), Json::num(defl_peak), Json::num(fit.slope),
                  Json::num(fit.intercept), Json::num(sigma_f), Json::num(E_t)});
  progress.say("peak force " + Json::num(peak) + " N, flexural strength " +
               Json::num(sigma_f / 1e6) + " MPa, E = " + Json::num(E_t / 1e9) +
               " GPa (Euler-Bernoulli " + Json::num(E_eb / 1e9) + " GPa), " +
               std::to_string(c.size()) + " bonds broken, " + Json::num(wall_s) + " s");
  if (stop_reason != "post_peak_drop")
    progress.say(
        "note: no post-peak drop before --max-deflection: the peak is the largest load "
        "reached, not a failure");
  cli::finish(j, s.out);
  return 0;
}

int run(int argc, char** argv) {
  cli::Options o(
      "three_point_bending",
      "numerical three-point bending test of a bonded ice beam on two rollers (Di et al. 2017)");
  cli::add_common(o, "out/three_point_bending");
  cli::add_lab_options(o);
  o.add("span", "1.5", "support distance L [m]");
  o.add("width", "0.25", "beam width b, along y and the roller axes [m]");
  o.add("depth", "0.25", "beam depth h, along z (the load direction) [m]");
  o.add("overhang", "0.1",
        "beam length beyond each support [m] (the lattice may shorten it by up to d / 2)");
  o.add("roller-radius", "0.05", "radius of the three rollers [m]");
  o.add("loading-speed", "0.01", "speed of the loading roller [m/s]");
  o.add("ramp-time", "0.01",
        "the roller speed rises linearly from 0 over this time [s] (0: a sudden start)");
  o.add("max-deflection", "0.005",
        "stop at this load-roller travel if the post-peak drop has not come [m]");
  o.add("poisson-ratio", "0.3",
        "nu for the Timoshenko shear correction, G = E / (2 (1 + nu)), in [0, 0.5)");
  cli::add_scalar_option(o);
  cli::add_checkpoint_options(o);
  if (!o.parse(argc, argv)) return 0;
  return cli::with_scalar(o, [&]<class S>() { return run_as<S>(o); });
}

}  // namespace

int main(int argc, char** argv) {
  return icedem::cli::guarded_main("three_point_bending", [&] { return run(argc, argv); });
}
