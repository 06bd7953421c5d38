// three_point_bending: the numerical three-point bending test of Di et al. 2017 (Ocean
// Engineering), used with uniaxial_compression to calibrate the bond strengths.
//
// A bonded beam of span --span (L, support distance) plus --overhang beyond each support, width
// --width (b, along y) and depth --depth (h, along z) rests on two rigid rollers (geom::Cylinder,
// axis along the width) and is loaded at mid-span by a third roller moving down at
// --loading-speed, reached after a linear ramp over --ramp-time (a sudden start rings the beam's
// bending modes, which Cundall's local damping removes only slowly). Each roller is placed so
// that it just touches the nearest sphere (zero overlap, zero load at the start). The run stops
// once the load has fallen below --stop-fraction of the peak after the peak, or at
// --max-deflection.
//
// Reported:
// - peak_force_n, flexural_strength_pa = 3 F L / (2 b h^2) (b, h: the beam's actual extents);
// - the elastic slope k of load against mid-span deflection, fitted over 20-50 % of the peak on
//   the rising branch. The deflection is the beam's own: the mean downward displacement of the
//   bottom-layer spheres at mid-span minus that of the bottom-layer spheres over the supports
//   (the contact indentation at the rollers is left out; the load-roller travel is in the CSV
//   too). From k:
//     effective_modulus_euler_bernoulli_pa = k L^3 / (48 I),  I = b h^3 / 12,
//     effective_modulus_pa (Timoshenko, shear corrected): delta = F L^3 / (48 E I) + F L / (4
//     kappa_s G A)
//       with kappa_s = 5/6, A = b h and G = E / (2 (1 + nu)), nu = --poisson-ratio (0.3, an
//       assumption: the lattice's own shear modulus is set by k_s), so
//       E = k [L^3 / (48 I) + L (1 + nu) / (2 kappa_s A)];
// - the first crack (position, mode) from the crack log, with its distance from mid-span.
//
// Default beam: L = 1.5 m, b = h = 0.25 m, overhang 0.1 m (33 x 5 x 5 spheres of d = 0.05 m, the
// particle size of the cone simulations: calibrated strengths hold for the particle size they
// were calibrated at; the depth holds 5 particles, where the size effect on sigma_f levels off).
// L / h = 6 keeps the shear correction of the modulus small (8 %); at L / h = 4 sigma_f is the
// same within 0.5 %. Simple cubic packing (the level-ice sheets' default). Model choices common
// to both tests: examples/common/specimen.hpp.
//
// Output in --out: force_deflection.csv, force_deflection.png (plot.py), VTK frames when
// --vtk-every > 0 (particles.pvd, bonds.pvd, vtk/), summary.json; the summary is also the last
// stdout line.
#include <algorithm>
#include <cmath>
#include <limits>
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

template <class S>
int run_as(Options& o);

int run(int argc, char** argv) {
  Options o(
      "three_point_bending",
      "numerical three-point bending test of a bonded ice beam on two rollers (Di et al. 2017)");
  cli::add_common(o, "out/three_point_bending");
  lab::add_lab_options(o);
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

template <class S>
int run_as(Options& o) {
  const lab::Settings s = lab::read_settings(o);
  const double L = o.positive("span");
  const double B = lab::dimension(o, "width", s.diameter);
  const double Hn = lab::dimension(o, "depth", s.diameter);
  const double over = o.non_negative("overhang");
  const double rr = o.positive("roller-radius");
  const double v = o.positive("loading-speed");
  const double ramp = o.non_negative("ramp-time");
  const double max_defl = o.positive("max-deflection");
  const double nu = o.in_range("poisson-ratio", 0, 0.5, false, true);
  if (L < 2 * s.diameter)
    throw UsageError("--span = " + o.str("span") + ": must be >= 2 particle diameters (" +
                     Json::num(2 * s.diameter) + " m)");
  set_threads(s.threads);
  lab::Progress progress("three_point_bending", s.quiet);
  cli::Stopwatch wall;

  // beam: centred on y = 0, bottom at z = 0; along x shifted (by less than one spacing) so that
  // a column of bottom-layer spheres sits right over the right support at x = L / 2, then trimmed
  // to be symmetric about x = 0. When L is a multiple of the lattice spacing along x the left
  // support sits under a column too; a support between two columns would let the beam pivot on
  // the inner one as it bends and shorten the effective span by up to one diameter. (Whether the
  // load roller meets one column or two then follows from L: one when L / d is even, two when
  // it is odd.)
  // (generated one diameter longer at each end so that the shift and the trim leave the overhang)
  pack::Packing<double> pk = lab::packing(s, {L + 2 * over + 2 * s.diameter, B, Hn});
  {
    auto bbox = [&] {
      lab::Extents e{Vec3<double>::Constant(1e300), Vec3<double>::Constant(-1e300)};
      for (std::size_t i = 0; i < pk.positions.size(); ++i) {
        e.lo = e.lo.cwiseMin(Vec3<double>(pk.positions[i].array() - pk.radii[i]));
        e.hi = e.hi.cwiseMax(Vec3<double>(pk.positions[i].array() + pk.radii[i]));
      }
      return e;
    };
    const lab::Extents e0 = bbox();
    const double xr = e0.center().x() + 0.5 * L;  // where the right support would be
    double zb = 1e300;
    for (const auto& q : pk.positions) zb = std::min(zb, q.z());
    double xs = xr, best = 1e300;
    for (const auto& q : pk.positions)
      if (q.z() <= zb + 0.25 * s.diameter && std::abs(q.x() - xr) < best)
        best = std::abs(q.x() - xr), xs = q.x();
    const double xc = xs - 0.5 * L;  // the new x = 0
    const Vec3<double> shift(-xc, -e0.center().y(), -e0.lo.z());
    for (auto& q : pk.positions) q += shift;
    const double halfx =
        std::min({-(e0.lo.x() - xc), e0.hi.x() - xc, 0.5 * L + over}) + 1e-9 * s.diameter;
    pack::Packing<double> kept;
    for (std::size_t i = 0; i < pk.positions.size(); ++i)
      if (std::abs(pk.positions[i].x()) + pk.radii[i] <= halfx) {
        kept.positions.push_back(pk.positions[i]);
        kept.radii.push_back(pk.radii[i]);
      }
    pk = std::move(kept);
  }
  lab::SimOf<S> sim = lab::make_simulation<S>(s, pk);
  const lab::Extents ex = lab::extents(sim.particles());
  const double b = ex.size().y(), h = ex.size().z(), length = ex.size().x();
  if (!(ex.hi.x() >= 0.5 * L + 0.25 * s.diameter && -ex.lo.x() >= 0.5 * L + 0.25 * s.diameter))
    throw UsageError("--overhang = " + o.str("overhang") +
                     ": the beam must reach past the supports (at least half a "
                     "particle diameter, " +
                     Json::num(0.5 * s.diameter) + " m)");

  // rollers: a support touches the lowest sphere above it, the load roller the highest below it
  // (positions read in double whatever S is: the geometry is set up once)
  const auto& p0 = sim.particles();
  auto X = [&](int c, index_t i) { return static_cast<double>(p0.x(c, i)); };
  auto touch_z = [&](double xc, bool below) {
    double best = below ? 1e300 : -1e300;
    for (index_t i = 0; i < p0.size(); ++i) {
      const double dx = X(0, i) - xc, c = static_cast<double>(p0.radius[i]) + rr;
      if (std::abs(dx) >= c) continue;
      const double dz = std::sqrt(c * c - dx * dx);
      best = below ? std::min(best, X(2, i) - dz) : std::max(best, X(2, i) + dz);
    }
    return best;
  };
  const double half = 0.5 * b + s.diameter;
  const auto law = lab::structure_contact<S>(s);
  auto roller = [&](double xc, double zc) {
    return geom::Cylinder<S>{Vec3<double>(xc, 0, zc).template cast<S>(), Vec3<S>::UnitY(),
                             static_cast<S>(rr), static_cast<S>(half)};
  };
  const std::size_t il =
      sim.add_structure(roller(-0.5 * L, touch_z(-0.5 * L, true)), law, "left_support");
  const std::size_t ir =
      sim.add_structure(roller(0.5 * L, touch_z(0.5 * L, true)), law, "right_support");
  const std::size_t ip = sim.add_structure(roller(0, touch_z(0, false)), law, "load_roller",
                                           Vec3<S>(0, 0, static_cast<S>(-v)));
  const lab::StepChoice dt = lab::choose_timestep(sim, s);

  // deflection gauges: the bottom-layer spheres nearest mid-span and nearest the supports (the
  // column right above a support, or the two columns beside it)
  std::vector<index_t> bottom_layer;
  for (index_t i = 0; i < p0.size(); ++i)
    if (X(2, i) <= ex.lo.z() + 0.75 * s.diameter) bottom_layer.push_back(i);
  auto gauge = [&](auto&& dist) {
    double dmin = std::numeric_limits<double>::infinity();
    for (index_t i : bottom_layer) dmin = std::min(dmin, dist(X(0, i)));
    std::vector<index_t> g;
    for (index_t i : bottom_layer)
      if (dist(X(0, i)) <= dmin + 0.25 * s.diameter) g.push_back(i);
    return g;
  };
  const std::vector<index_t> gmid = gauge([](double x) { return std::abs(x); });
  const std::vector<index_t> gsup =
      gauge([&](double x) { return std::abs(std::abs(x) - 0.5 * L); });
  auto mean_z = [&](const std::vector<index_t>& g) {
    double z = 0;
    for (index_t i : g) z += static_cast<double>(sim.particles().x(2, i));
    return z / static_cast<double>(g.size());
  };
  const double zmid0 = mean_z(gmid), zsup0 = mean_z(gsup);
  bool supports_under_spheres = true;
  for (const double xs : {-0.5 * L, 0.5 * L}) {
    double dmin = 1e300;
    for (index_t i : bottom_layer) dmin = std::min(dmin, std::abs(X(0, i) - xs));
    supports_under_spheres = supports_under_spheres && dmin <= 0.05 * s.diameter;
  }
  if (!supports_under_spheres)
    progress.say(
        "note: the supports fall between columns of spheres; the beam pivots on the inner ones, "
        "which "
        "shortens the effective span by up to one diameter (a span that is a multiple of the "
        "lattice "
        "spacing along x avoids it)");

  // --restart: the state of a checkpoint written by the same options (after the gauges, which
  // refer to the initial positions); the loop goes on from its step
  const std::int64_t start = cli::apply_checkpointing(o, sim, s.out);
  const index_t nparticles = sim.particles().size(), nbonds = sim.bonds().size();
  const double I = b * h * h * h / 12, A = b * h, kappa_s = 5.0 / 6.0;
  const double stress_per_n = 3 * L / (2 * b * h * h);
  progress.say(std::to_string(nparticles) + " particles, " + std::to_string(nbonds) +
               " bonds, beam " + Json::num(length) + " x " + Json::num(b) + " x " + Json::num(h) +
               " m on span " + Json::num(L) + " m, dt = " + Json::num(dt.dt) + " s (" +
               dt.limit.mode + " limits at " + Json::num(dt.limit.dt_crit) + " s)");

  const fs::path csv_path = s.out / "force_deflection.csv";
  io::CsvWriter csv(csv_path, {{"time", "s"},
                               {"load_displacement", "m"},
                               {"deflection", "m"},
                               {"force", "N"},
                               {"support_force", "N"},
                               {"flexural_stress", "Pa"},
                               {"bonds_broken", "-"},
                               {"bonds_broken_tensile", "-"},
                               {"bonds_broken_shear", "-"}});
  lab::VtkFrames vtk(s.out, s.vtk_every, sim);
  vtk.maybe(sim, true);

  std::vector<double> defl, force, travel, support;
  double peak = 0;
  std::size_t ipeak = 0;
  std::string stop_reason = "max_deflection";
  const auto max_steps =
      static_cast<std::int64_t>(std::ceil((max_defl / v + 0.5 * ramp) / dt.dt)) + 1;
  for (std::int64_t k = start; k < max_steps; ++k) {
    sim.structure(ip).velocity =
        Vec3<S>(0, 0, static_cast<S>(-v * lab::ramp_factor(sim.time() + 0.5 * dt.dt, ramp)));
    sim.step(static_cast<S>(dt.dt));
    const auto u = -static_cast<double>(sim.structure(ip).displacement.z());
    const auto F = static_cast<double>(sim.structure(ip).force.z());
    const auto R = -static_cast<double>(sim.structure(il).force.z() + sim.structure(ir).force.z());
    const double dlt = (mean_z(gsup) - zsup0) - (mean_z(gmid) - zmid0);
    travel.push_back(u);
    defl.push_back(dlt);
    force.push_back(F);
    support.push_back(R);
    if (F > peak) peak = F, ipeak = force.size() - 1;
    const bool dropped =
        peak > 0 && sim.cracks().size() > 0 && u > travel[ipeak] && F < s.stop_fraction * peak;
    const bool last = dropped || k + 1 == max_steps;
    if (sim.steps() % s.csv_every == 0 || last)
      csv.row({sim.time(), u, dlt, F, R, F * stress_per_n, static_cast<double>(sim.cracks().size()),
               static_cast<double>(sim.cracks().tensile()),
               static_cast<double>(sim.cracks().shear())});
    vtk.maybe(sim);
    progress.tick([&] {
      return "step " + std::to_string(sim.steps()) + "  t " + Json::num(sim.time()) +
             " s  deflection " + Json::num(dlt) + " m  force " + Json::num(F) + " N  peak " +
             Json::num(peak) + " N  broken " + std::to_string(sim.cracks().size());
    });
    if (dropped) {
      stop_reason = "post_peak_drop";
      break;
    }
  }
  vtk.maybe(sim, true);
  csv.close();

  const lab::LineFit fit = lab::rising_fit(defl, force, ipeak);
  const lab::LineFit tfit = lab::rising_fit(travel, force, ipeak);
  const double k = fit.slope;
  const double E_eb = k * L * L * L / (48 * I);
  const double E_t = k * (L * L * L / (48 * I) + L * (1 + nu) / (2 * kappa_s * A));
  const double wall_s = wall.seconds();

  Json j;
  j.set("program", "three_point_bending");
  j.set("scalar", sizeof(S) == 4 ? "float" : "double");
  j.set("peak_force_n", peak);
  j.set("flexural_strength_pa", peak * stress_per_n);
  j.set("deflection_at_peak_m", defl.empty() ? 0.0 : defl[ipeak]);
  j.set("load_displacement_at_peak_m", travel.empty() ? 0.0 : travel[ipeak]);
  j.set("elastic_slope_n_m", k);
  j.set("elastic_slope_fit_r2", fit.r2);
  j.set("load_point_slope_n_m", tfit.slope);
  j.set("effective_modulus_pa", E_t);
  j.set("effective_modulus_euler_bernoulli_pa", E_eb);
  j.set("modulus_method",
        "Timoshenko: delta = F L^3/(48 E I) + F L/(4 kappa_s G A), kappa_s = 5/6, G = E/(2(1+nu))");
  j.set("poisson_ratio_assumed", nu);
  j.set("modulus_fit_window", "20-50 % of the peak force, rising branch");
  if (sim.cracks().size() > 0) {
    const auto& c0 = sim.cracks().events().front();
    j.set_raw("first_crack_position_m", lab::json_vec(c0.position));
    j.set("first_crack_distance_from_midspan_m", std::abs(c0.position.x()));
    j.set("first_crack_height_m", c0.position.z() - ex.lo.z());
    j.set("first_crack_mode", to_string(c0.mode));
    j.set("first_crack_term", to_string(c0.term));
    j.set("first_crack_time_s", c0.time);
  } else {
    j.set_raw("first_crack_position_m", "null");
  }
  j.set("bonds_broken", sim.cracks().size());
  j.set("bonds_broken_tensile", sim.cracks().tensile());
  j.set("bonds_broken_shear", sim.cracks().shear());
  j.set("stop_reason", stop_reason);
  j.set("support_to_load_ratio_at_peak",
        support.empty() || peak <= 0 ? 0.0 : support[ipeak] / peak);
  j.set("particles", static_cast<long long>(nparticles));
  j.set("bonds", static_cast<long long>(nbonds));
  j.set("steps", static_cast<long long>(sim.steps()));
  j.set("wall_s", wall_s);
  j.set("span_m", L);
  j.set("width_m", b);
  j.set("depth_m", h);
  j.set("length_m", length);
  j.set("nominal_width_m", B);
  j.set("nominal_depth_m", Hn);
  j.set("overhang_m", over);
  j.set("supports_under_spheres", supports_under_spheres);
  j.set("roller_radius_m", rr);
  j.set("second_moment_m4", I);
  j.set("loading_speed_m_s", v);
  j.set("ramp_time_s", ramp);
  j.set("max_deflection_m", max_defl);
  j.set("stop_fraction", s.stop_fraction);
  lab::put_settings(j, s, dt);
  j.set("csv", csv_path.string());
  j.set("vtk_frames", vtk.frames());
  lab::plot_into(j, s, ICEDEM_EXAMPLE_DIR, "force_deflection.png",
                 {csv_path.string(), Json::num(peak), Json::num(defl.empty() ? 0.0 : defl[ipeak]),
                  Json::num(fit.slope), Json::num(fit.intercept), Json::num(peak * stress_per_n),
                  Json::num(E_t)});
  progress.say("peak force " + Json::num(peak) + " N, flexural strength " +
               Json::num(peak * stress_per_n / 1e6) + " MPa, E = " + Json::num(E_t / 1e9) +
               " GPa (Euler-Bernoulli " + Json::num(E_eb / 1e9) + " GPa), " +
               std::to_string(sim.cracks().size()) + " bonds broken, " + Json::num(wall_s) + " s");
  if (stop_reason != "post_peak_drop")
    progress.say(
        "note: no post-peak drop before --max-deflection: the peak is the largest load reached, "
        "not a failure");
  cli::finish(j, s.out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return icedem::cli::guarded_main("three_point_bending", [&] { return run(argc, argv); });
}
