// uniaxial_compression: the numerical uniaxial compression test of Di et al. 2017 (Ocean
// Engineering), used with three_point_bending to calibrate the bond strengths.
//
// A bonded prism --width (x) by --depth (y) by --height (z) stands between two rigid platens
// (geom::Box); the bottom one is fixed, the top one moves down at --loading-speed (strain
// controlled, reached after a linear ramp over --ramp-time). Stress = top-platen force /
// cross-section, strain = platen displacement / height (both from the specimen's actual extents,
// which the lattice makes slightly different from the nominal box). The run stops once the
// stress has fallen below --stop-fraction of the peak after the peak, or at --max-strain.
//
// Reported: compressive_strength_pa (peak stress), peak_strain, youngs_modulus_pa (linear fit of
// stress against platen strain over 20-50 % of the peak on the rising branch), and
// youngs_modulus_specimen_pa (the same fit against the specimen's own strain, from the mean
// height of its top and bottom particle layers: it leaves out the compliance of the two platen
// contacts, as a strain gauge on the specimen would).
//
// Default specimen: 0.3 x 0.3 x 0.6 m (aspect 2, the usual for ice) of d = 0.05 m spheres, the
// particle size the cone simulations use, since the calibrated strengths hold for the particle
// size they were calibrated at. A simple cubic lattice compressed along its axis carries no
// shear and no lateral tension, so it never fails; this test therefore defaults to an hcp
// packing (close-packed layers stacked along the load, 12 bonds per inner sphere) without
// jitter. (pack::box's jitter lets neighbours overlap by up to ~4 jitter d; a bond between
// overlapping spheres that breaks in compression hands over to a contact force k_n (r_a + r_b
// - L) far above the bond's, an explosive release: keep --jitter 0 here, or use
// --radius-scatter, which only opens gaps.) Model choices common to both tests:
// examples/common/specimen.hpp.
//
// Output in --out: stress_strain.csv, stress_strain.png (plot.py), VTK frames when --vtk-every
// > 0 (particles.pvd, bonds.pvd, vtk/), summary.json; the summary is also the last stdout line.
#include <cmath>
#include <string>
#include <vector>

#include "common/checkpointing.hpp"
#include "common/cli.hpp"
#include "common/specimen.hpp"

namespace {

using namespace icedem;
namespace fs = std::filesystem;
using lab::Json;
using lab::Options;
using lab::UsageError;

int run(int argc, char** argv) {
  Options o("uniaxial_compression",
            "numerical uniaxial compression test of a bonded ice prism between two platens (Di et "
            "al. 2017)");
  cli::add_common(o, "out/uniaxial_compression");
  // re-defaulted common option (add() again replaces the default)
  o.add("packing", "hcp",
        "lattice: sc, fcc or hcp (this test: hcp; sc carries no shear along its axis and never "
        "fails)");
  lab::add_lab_options(o);
  o.add("width", "0.3", "specimen width along x [m]");
  o.add("depth", "0.3", "specimen depth along y [m]");
  o.add("height", "0.6", "specimen height along z, the loading axis [m]");
  o.add("loading-speed", "0.05", "speed of the top platen [m/s] (strain rate = speed / height)");
  o.add("ramp-time", "0.002",
        "the platen speed rises linearly from 0 over this time [s] (0: a sudden start)");
  o.add("max-strain", "0.01", "stop at this platen strain if the post-peak drop has not come [-]");
  cli::add_checkpoint_options(o);
  if (!o.parse(argc, argv)) return 0;

  const lab::Settings s = lab::read_settings(o);
  const double W = lab::dimension(o, "width", s.diameter);
  const double D = lab::dimension(o, "depth", s.diameter);
  const double H = lab::dimension(o, "height", s.diameter);
  const double v = o.positive("loading-speed");
  const double ramp = o.non_negative("ramp-time");
  const double max_strain = o.in_range("max-strain", 0, 0.5, true, false);
  set_threads(s.threads);
  lab::Progress progress("uniaxial_compression", s.quiet);
  cli::Stopwatch wall;

  // specimen and platens
  lab::Sim sim = lab::make_simulation(s, lab::packing(s, {W, D, H}));
  const lab::Extents ex = lab::extents(sim.particles());
  const double w = ex.size().x(), dp = ex.size().y(), h = ex.size().z();
  const double area = w * dp;
  const double margin = 0.5 * std::max(w, dp), t = std::max(s.diameter, 0.1 * h);
  const Vec3<double> lo = ex.lo, hi = ex.hi;
  geom::Box<double> bottom{{lo.x() - margin, lo.y() - margin, lo.z() - t},
                           {hi.x() + margin, hi.y() + margin, lo.z()}};
  geom::Box<double> top{{lo.x() - margin, lo.y() - margin, hi.z()},
                        {hi.x() + margin, hi.y() + margin, hi.z() + t}};
  const auto law = lab::structure_contact(s);
  const std::size_t ib = sim.add_structure(bottom, law, "bottom_platen");
  const std::size_t it = sim.add_structure(top, law, "top_platen", Vec3<double>(0, 0, -v));
  const lab::StepChoice dt = lab::choose_timestep(sim, s);

  // gauge layers: particles whose centre lies within 0.75 d of the top / bottom surface
  std::vector<index_t> gtop, gbot;
  const auto& p0 = sim.particles();
  for (index_t i = 0; i < p0.size(); ++i) {
    if (p0.x(2, i) >= hi.z() - 0.75 * s.diameter) gtop.push_back(i);
    if (p0.x(2, i) <= lo.z() + 0.75 * s.diameter) gbot.push_back(i);
  }
  auto mean_z = [&](const std::vector<index_t>& g) {
    double z = 0;
    for (index_t i : g) z += sim.particles().x(2, i);
    return z / static_cast<double>(g.size());
  };
  const double gauge0 = mean_z(gtop) - mean_z(gbot);

  // --restart: the state of a checkpoint written by the same options (after the gauges, which
  // refer to the initial positions); the loop goes on from its step
  const std::int64_t start = cli::apply_checkpointing(o, sim, s.out);
  const index_t nparticles = sim.particles().size(), nbonds = sim.bonds().size();
  progress.say(std::to_string(nparticles) + " particles, " + std::to_string(nbonds) +
               " bonds, specimen " + Json::num(w) + " x " + Json::num(dp) + " x " + Json::num(h) +
               " m, dt = " + Json::num(dt.dt) + " s (" + dt.limit.mode + " limits at " +
               Json::num(dt.limit.dt_crit) + " s), strain rate " + Json::num(v / h) + " 1/s");

  const fs::path csv_path = s.out / "stress_strain.csv";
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
  lab::VtkFrames vtk(s.out, s.vtk_every, sim);
  vtk.maybe(sim, true);

  std::vector<double> strain, gstrain, stress;
  std::vector<std::size_t> broken;
  double peak = 0;
  std::size_t ipeak = 0;
  std::string stop_reason = "max_strain";
  const auto max_steps =
      static_cast<std::int64_t>(std::ceil((max_strain * h / v + 0.5 * ramp) / dt.dt)) + 1;
  for (std::int64_t k = start; k < max_steps; ++k) {
    sim.structure(it).velocity =
        Vec3<double>(0, 0, -v * lab::ramp_factor(sim.time() + 0.5 * dt.dt, ramp));
    sim.step(dt.dt);
    const auto& top_s = sim.structure(it);
    const double u = -top_s.displacement.z();
    const double e = u / h;
    const double sig = top_s.force.z() / area;
    const double ge = 1.0 - (mean_z(gtop) - mean_z(gbot)) / gauge0;
    strain.push_back(e);
    gstrain.push_back(ge);
    stress.push_back(sig);
    broken.push_back(sim.cracks().size());
    if (sig > peak) peak = sig, ipeak = stress.size() - 1;
    const bool dropped =
        peak > 0 && sim.cracks().size() > 0 && e > strain[ipeak] && sig < s.stop_fraction * peak;
    const bool last = dropped || k + 1 == max_steps;
    if (sim.steps() % s.csv_every == 0 || last)
      csv.row({sim.time(), u, e, ge, sig, top_s.force.z(), -sim.structure(ib).force.z(),
               static_cast<double>(sim.cracks().size()),
               static_cast<double>(sim.cracks().tensile()),
               static_cast<double>(sim.cracks().shear())});
    vtk.maybe(sim);
    progress.tick([&] {
      return "step " + std::to_string(sim.steps()) + "  t " + Json::num(sim.time()) +
             " s  strain " + Json::num(e) + "  stress " + Json::num(sig / 1e6) + " MPa  peak " +
             Json::num(peak / 1e6) + " MPa  broken " + std::to_string(sim.cracks().size());
    });
    if (dropped) {
      stop_reason = "post_peak_drop";
      break;
    }
  }
  vtk.maybe(sim, true);
  csv.close();

  const lab::LineFit fit = lab::rising_fit(strain, stress, ipeak);
  const lab::LineFit gfit = lab::rising_fit(gstrain, stress, ipeak);
  const double wall_s = wall.seconds();

  Json j;
  j.set("program", "uniaxial_compression");
  j.set("compressive_strength_pa", peak);
  j.set("peak_strain", strain.empty() ? 0.0 : strain[ipeak]);
  j.set("peak_force_n", peak * area);
  j.set("youngs_modulus_pa", fit.slope);
  j.set("youngs_modulus_fit_r2", fit.r2);
  j.set("youngs_modulus_specimen_pa", gfit.slope);
  j.set("modulus_fit_window", "20-50 % of the peak stress, rising branch");
  j.set("bonds_broken", sim.cracks().size());
  j.set("bonds_broken_tensile", sim.cracks().tensile());
  j.set("bonds_broken_shear", sim.cracks().shear());
  j.set("bonds_broken_at_peak", broken.empty() ? std::size_t{0} : broken[ipeak]);
  j.set("bonds_broken_fraction",
        nbonds > 0 ? static_cast<double>(sim.cracks().size()) / static_cast<double>(nbonds) : 0.0);
  j.set("stop_reason", stop_reason);
  j.set("final_strain", strain.empty() ? 0.0 : strain.back());
  j.set("particles", static_cast<long long>(nparticles));
  j.set("bonds", static_cast<long long>(nbonds));
  j.set("steps", static_cast<long long>(sim.steps()));
  j.set("wall_s", wall_s);
  j.set("width_m", w);
  j.set("depth_m", dp);
  j.set("height_m", h);
  j.set("nominal_width_m", W);
  j.set("nominal_depth_m", D);
  j.set("nominal_height_m", H);
  j.set("cross_section_m2", area);
  j.set("loading_speed_m_s", v);
  j.set("strain_rate_1_s", v / h);
  j.set("ramp_time_s", ramp);
  j.set("max_strain", max_strain);
  j.set("stop_fraction", s.stop_fraction);
  lab::put_settings(j, s, dt);
  j.set("csv", csv_path.string());
  j.set("vtk_frames", vtk.frames());
  lab::plot_into(
      j, s, ICEDEM_EXAMPLE_DIR, "stress_strain.png",
      {csv_path.string(), Json::num(peak), Json::num(strain.empty() ? 0.0 : strain[ipeak]),
       Json::num(fit.slope), Json::num(fit.intercept), Json::num(gfit.slope)});
  progress.say("compressive strength " + Json::num(peak / 1e6) + " MPa at strain " +
               Json::num(strain.empty() ? 0.0 : strain[ipeak]) +
               ", E = " + Json::num(fit.slope / 1e9) +
               " GPa (specimen strain: " + Json::num(gfit.slope / 1e9) + " GPa), " +
               std::to_string(sim.cracks().size()) + " bonds broken, " + Json::num(wall_s) + " s");
  if (stop_reason != "post_peak_drop")
    progress.say(
        "note: no post-peak drop before --max-strain: the peak is the largest load reached, not a "
        "failure");
  cli::finish(j, s.out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return icedem::cli::guarded_main("uniaxial_compression", [&] { return run(argc, argv); });
}
