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
#include <memory>
#include <string>

#include "common/checkpointing.hpp"
#include "common/lab_options.hpp"

namespace {

using namespace icedem;
using cli::Json;

template <class S, class State>
int run_as(cli::Options& o) {
  const cli::LabRun s = cli::read_lab(o);
  const scene::BendingSpec b = cli::read_bending(o, s);
  set_threads(s.threads);
  cli::Progress progress("three_point_bending", s.quiet);
  cli::Stopwatch wall;
  const auto test_ptr = [&] {
    try {
      return std::make_unique<scene::ThreePointBending<S, State>>(s.m, b);
    } catch (const InputError& e) {  // "overhang = ...": the beam does not reach its supports
      const std::string m = e.what();
      if (m.rfind("overhang", 0) == 0) throw cli::UsageError("--" + m);
      throw;
    }
  }();
  auto& test = *test_ptr;
  auto& sim = test.sim();
  const TimestepChoice dt = cli::lab_timestep(sim, s);
  if (!test.supports_under_spheres())
    progress.say(
        "note: the supports fall between columns of spheres; the beam pivots on the "
        "inner ones, which shortens the effective span by up to one diameter (a span "
        "that is a multiple of the lattice spacing along x avoids it)");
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
  // --checkpoint-every / --restart: the checkpoint carries the configuration, the history and
  // the CSV rows so far; a restarted run goes on from its step and reports the whole test
  const std::int64_t start = cli::lab_checkpointing(o, test, sim, s, csv, {"max-deflection"});
  io::FrameSeries<scene::LabSim<S, State>> vtk(s.out, s.vtk_every, sim, start > 0);
  const auto& c = sim.cracks();
  const std::string stop_reason = cli::run_lab(
      test, sim, dt.dt, test.max_steps(dt.dt), start > 0, s, csv, vtk, progress, "max_deflection",
      [&]() -> std::vector<double> {
        return {sim.time(),
                test.travel.back(),
                test.deflection.back(),
                test.force.back(),
                test.support.back(),
                test.force.back() * test.stress_per_newton(),
                static_cast<double>(c.size()),
                static_cast<double>(c.tensile()),
                static_cast<double>(c.shear())};
      },
      [&] {
        return "step " + std::to_string(sim.steps()) + "  t " + Json::num(sim.time()) +
               " s  deflection " + Json::num(test.deflection.back()) + " m  force " +
               Json::num(test.force.back()) + " N  peak " + Json::num(test.peak) + " N  broken " +
               std::to_string(c.size());
      });

  const auto fit = test.slope(), tfit = test.load_point_slope();
  const double k = fit.slope, E_eb = test.modulus_euler_bernoulli(k);
  const double E_t = test.modulus_timoshenko(k), peak = test.peak;
  const std::size_t ip = test.ipeak;
  const double sigma_f = peak * test.stress_per_newton(), wall_s = wall.seconds();
  const double defl_peak = test.deflection.empty() ? 0.0 : test.deflection[ip];
  Json j;
  j.set("program", "three_point_bending");
  j.set("scalar", cli::scalar_name<S, State>());
  j.set("peak_force_n", peak);
  j.set("flexural_strength_pa", sigma_f);
  j.set("deflection_at_peak_m", defl_peak);
  j.set("load_displacement_at_peak_m", test.travel.empty() ? 0.0 : test.travel[ip]);
  j.set_or_na("elastic_slope_n_m", k);
  j.set_or_na("elastic_slope_fit_r2", fit.r2);
  j.set_or_na("load_point_slope_n_m", tfit.slope);
  j.set_or_na("effective_modulus_pa", E_t);
  j.set_or_na("effective_modulus_euler_bernoulli_pa", E_eb);
  j.set("modulus_method",
        "Timoshenko: delta = F L^3/(48 E I) + F L/(4 kappa_s G A), kappa_s = 5/6, G = E/(2(1+nu))");
  j.set("poisson_ratio_assumed", b.poisson_ratio);
  j.set("modulus_fit_window", "20-50 % of the peak force, rising branch");
  cli::put_cracks(j, c, test.extents_m().lo.z());
  j.set("stop_reason", stop_reason);
  j.set("support_to_load_ratio_at_peak",
        test.support.empty() || peak <= 0 ? 0.0 : test.support[ip] / peak);
  j.set("particles", static_cast<long long>(sim.particles().size()));
  j.set("bonds", static_cast<long long>(sim.bonds().size()));
  j.set("steps", static_cast<long long>(sim.steps()));
  j.set("restart_step", static_cast<long long>(start));
  j.set("state_hash", cli::hex64(sim.state_hash()));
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
  cli::finish(j, s.out);
  return 0;
}

int run(int argc, char** argv) {
  cli::Options o(
      "three_point_bending",
      "numerical three-point bending test of a bonded ice beam on two rollers (Di et al. 2017)");
  cli::add_common(o, "out/three_point_bending");
  cli::add_lab_options(o);
  cli::add_bending_options(o);
  cli::add_scalar_option(o);
  cli::add_checkpoint_options(o);
  if (!o.parse(argc, argv)) return 0;
  return cli::with_scalar(o, [&]<class S, class State>() { return run_as<S, State>(o); });
}

}  // namespace

int main(int argc, char** argv) {
  return icedem::cli::guarded_main("three_point_bending", [&] { return run(argc, argv); });
}
