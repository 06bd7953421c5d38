// multi_leg: level ice drifting against a jacket of 2-4 upward-breaking cones (Di et al. 2017,
// the multi-leg study): legs behind other legs meet broken ice instead of level ice (shadowing).
//
// The scene is cone_ice's (the library's scene/level_ice.hpp) with the legs of
// scene/jacket.hpp: --layout inline (one behind the other along the drift), side (side by side
// across it), square (4 legs on a square of side --spacing), triangle (3 legs, one vertex into
// the drift), turned by --drift-angle (the simulation keeps the drift along +x). The sheet is
// sized so that every leg meets level ice: its edge starts --gap upstream of the most upstream
// leg, the run lasts until the ice has reached the most downstream leg and then --window
// longer, and the lateral edges stay --edge-clearance diameters clear of the outermost legs.
//
// Each leg's load history is recorded (one CSV per leg) and analysed as cone_ice does; the
// shadow factor of a leg is its mean (and mean-peak) horizontal load over its own settled window
// divided by that of an isolated single cone under the same ice: the same sheet with one cone at
// the position of the most upstream leg, run in process after the jacket (or read from a
// previous run's summary.json with --isolated-from; --no-isolated skips it).
#include <cmath>
#include <filesystem>
#include <icedem/scene/jacket.hpp>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/ice_options.hpp"

using namespace icedem;
namespace fs = std::filesystem;

namespace {
/// The isolated cone's statistics (computed, or read back).
struct Isolated {
  bool have = false;
  double mean = NAN, mean_peak = NAN, max = NAN, t_from = NAN, wall_s = 0;
  std::size_t events = 0;
  std::string source = "none";
};
}  // namespace

int main(int argc, char** argv) {
  return cli::guarded_main("multi_leg", [&]() -> int {
    cli::Options o("multi_leg",
                   "level ice against 2-4 cones (a jacket): per-leg loads and shadow factors "
                   "against an isolated cone under the same ice");
    cli::add_ice_options(o, "out/multi_leg");
    // one sphere through the default 0.2 m ice (cone_ice: two): the two scenes take ~1 min
    // (docs/multi_leg.md); --particle-diameter 0.1 restores cone_ice's resolution
    o.add("particle-diameter", "0.2",
          "particle diameter d [m] (h / d spheres through the thickness; cone_ice: 0.1)");
    o.add("legs", "2", "number of legs, 2-4 (square: 4, triangle: 3; given by the layout)");
    o.add("layout", "inline", "inline (along the drift), side (across it), square, triangle");
    o.add("spacing", "0", "centre-to-centre leg spacing [m], >= D; 0: 3 D");
    o.add("drift-angle", "0",
          "drift direction in the structure's frame [deg], in [-180, 180] (the layout turns by "
          "-angle)");
    o.add("duration", "0",
          "simulated time [s]; 0: until the ice reaches the most downstream leg, + --window");
    o.add("window", "3", "with --duration 0: time the last leg spends in the ice [s], > 0");
    o.add("sheet-length", "0", "sheet length along the drift [m]; 0: v * duration + 1.5 D");
    o.add("sheet-width", "0",
          "sheet width across the drift [m]; 0: the legs' lateral extent + D + 2 clearance");
    o.add("edge-clearance", "1",
          "with --sheet-width 0: clearance of the lateral edges from the outermost legs' "
          "waterline, in D, >= 0.5");
    o.add("isolated-from", "",
          "summary.json of a previous multi_leg run on the same sheet: its isolated-cone "
          "statistics (instead of running it here)");
    o.add("current", "0",
          "water current along the drift [m/s] (0: still water, as cone_ice; v: the water "
          "carries the broken ice at the drift speed)");
    o.flag("no-isolated", "skip the isolated reference cone (no shadow factors)");
    if (!o.parse(argc, argv)) return 0;
    auto sc = cli::read_ice_scene(o);
    const double D = sc.cone.D;
    sc.wp.current = Vec3<double>(o.num("current"), 0, 0);

    // ---------------------------------------------------------------- layout and sheet
    const std::string layout_name = o.str("layout");
    scene::Layout layout;
    try {
      layout = scene::parse_layout(layout_name);
    } catch (const InputError&) {
      throw cli::UsageError("--layout = " + layout_name +
                            ": must be inline, side, square or triangle");
    }
    int n = static_cast<int>(o.integer("legs", 2, 4));
    if (const int need = scene::layout_legs(layout); need > 0) {
      if (o.given("legs") && n != need)
        throw cli::UsageError("--legs = " + o.str("legs") + ": --layout " + layout_name + " has " +
                              std::to_string(need) + " legs");
      n = need;
    }
    double spacing = o.non_negative("spacing");
    if (spacing == 0) spacing = 3 * D;
    if (spacing < D)
      throw cli::UsageError("--spacing = " + o.str("spacing") +
                            ": the cones overlap (must be >= --waterline-diameter = " +
                            o.str("waterline-diameter") + ")");
    const double theta_deg = o.in_range("drift-angle", -180, 180);
    const double window = o.positive("window"), clearance = o.num("edge-clearance");
    if (!(clearance >= 0.5))
      throw cli::UsageError("--edge-clearance = " + o.str("edge-clearance") + ": must be >= 0.5");
    const std::string iso_from = o.str("isolated-from");
    const bool no_isolated = o.flag_value("no-isolated");
    if (no_isolated && !iso_from.empty())
      throw cli::UsageError("--isolated-from = " + iso_from + ": conflicts with --no-isolated");
    const auto legs = scene::jacket_legs(layout, n, spacing, theta_deg);
    const std::size_t up = scene::upstream_leg_index(legs, spacing);
    double travel_max = 0, ymin = legs[0].y, ymax = legs[0].y;
    for (const auto& l : legs)
      travel_max = std::max(travel_max, l.travel), ymin = std::min(ymin, l.y),
      ymax = std::max(ymax, l.y);
    const double T =
        sc.duration > 0 ? sc.duration : (sc.gap + travel_max) / sc.v + 2 * sc.h / sc.v + window;
    const double Ls = sc.sheet_length > 0 ? sc.sheet_length : sc.v * T + 1.5 * D;
    const double W = sc.sheet_width > 0 ? sc.sheet_width : (ymax - ymin) + D + 2 * clearance * D;
    if (W < (ymax - ymin) + D)
      throw cli::UsageError("--sheet-width = " + o.str("sheet-width") +
                            ": narrower than the legs' lateral extent + D = " +
                            cli::Json::num((ymax - ymin) + D) + " m");
    const double y_centre = 0.5 * (ymin + ymax), x_front = legs[up].x - sc.r_contact() - sc.gap;

    // the isolated run: what it depends on, to check a summary read back with --isolated-from
    std::ostringstream key;
    key.precision(12);
    key << "sheet " << Ls << "x" << W << " y_off " << (legs[up].y - y_centre) << " T " << T;
    for (const char* k : {"cone-angle",
                          "waterline-diameter",
                          "neck-diameter",
                          "cone-depth",
                          "leg-height",
                          "ice-thickness",
                          "ice-speed",
                          "gap",
                          "structure-friction",
                          "water-density",
                          "drag-coefficient",
                          "current",
                          "damping",
                          "sample-every",
                          "timestep-fraction",
                          "particle-diameter",
                          "packing",
                          "jitter",
                          "radius-scatter",
                          "density",
                          "bond-modulus",
                          "stiffness-ratio",
                          "bond-radius",
                          "bond-tensile-strength",
                          "bond-shear-strength",
                          "bond-friction",
                          "strength-cov",
                          "friction",
                          "restitution",
                          "timestep",
                          "seed"})
      key << " " << k << "=" << o.str(k);
    const std::string iso_key = cli::hex64(io::ckpt::fnv1a(key.str().data(), key.str().size()));
    Isolated iso;
    if (!iso_from.empty()) {
      const auto j = cli::read_summary(iso_from, "--isolated-from");
      const std::string src = "--isolated-from " + iso_from;
      if (cli::summary_string(j, "isolated_key", src) != iso_key)
        throw cli::UsageError("--isolated-from = " + iso_from +
                              ": its isolated run used another sheet or other parameters "
                              "(isolated_key differs)");
      iso = {true,
             cli::summary_number(j, "isolated_mean_force_x_n", src),
             cli::summary_number(j, "isolated_mean_peak_force_x_n", src),
             cli::summary_number(j, "isolated_peak_force_x_n", src),
             cli::summary_number(j, "isolated_statistics_from_s", src),
             0,
             static_cast<std::size_t>(cli::summary_number(j, "isolated_peak_events", src)),
             iso_from};
    }
    if (!sc.quiet)
      std::cerr << sc.note << "multi_leg: " << n << " legs, " << layout_name << ", spacing "
                << spacing << " m, drift angle " << theta_deg << " deg; sheet " << Ls << " x " << W
                << " m, " << T << " s\n";

    return scene::with_damping(sc.damping, [&](auto damping) -> int {
      // ---------------------------------------------------------------- the jacket
      index_t driven = 0;
      auto sim = scene::make_ice_sim(
          sc, scene::floating_sheet(sc, x_front, y_centre, Ls, W, &driven), damping);
      using Sim = std::decay_t<decltype(*sim)>;
      std::vector<std::size_t> ids;
      std::vector<fs::path> csvs;
      for (const auto& l : legs) {
        ids.push_back(
            sim->add_structure(sc.cone.at(l.x, l.y), LinearContact<double>(sc.ice_steel), l.name));
        csvs.push_back(sc.out / ("loads_" + l.name + ".csv"));
        if (sc.vtk_every > 0)
          io::profile_surface(sc.cone.at(0, 0), l.x, l.y).write(sc.out / (l.name + ".vtp"));
      }
      const auto plan = cli::plan_steps(sc, *sim, T);
      if (!sc.quiet)
        std::cerr << "multi_leg: " << sim->particles().size() << " particles, "
                  << sim->bonds().size() << " bonds, dt = " << plan.dt.dt << " s ("
                  << plan.dt.limit.mode << " limit " << plan.dt.limit.dt_crit << " s), "
                  << plan.steps << " steps\n";
      load::LoadRecorder rec(ids, csvs);
      io::FrameSeries<Sim> frames(sc.out, sc.vtk_every, *sim);
      const auto run = scene::run_recorded(*sim, plan.steps, plan.dt.dt, plan.every, rec, &frames,
                                           cli::ice_progress<Sim>(sc, plan, "jacket", ids[up]));

      // ---------------------------------------------------------------- the isolated cone
      if (!no_isolated && !iso.have) {
        auto isim =
            scene::make_ice_sim(sc, scene::floating_sheet(sc, x_front, y_centre, Ls, W), damping);
        const std::size_t c = isim->add_structure(sc.cone.at(legs[up].x, legs[up].y),
                                                  LinearContact<double>(sc.ice_steel), "isolated");
        const auto iplan = cli::plan_steps(sc, *isim, T);
        load::LoadRecorder irec({c}, {sc.out / "loads_isolated.csv"});
        const auto irun = scene::run_recorded(*isim, iplan.steps, iplan.dt.dt, iplan.every, irec,
                                              static_cast<io::FrameSeries<Sim>*>(nullptr),
                                              cli::ice_progress<Sim>(sc, iplan, "isolated", c));
        iso.t_from = scene::settled_time(sc, sc.gap);
        const auto st =
            load::analyse_breaking(irec.time(), irec.series(0).fx, iso.t_from, sc.h, sc.v);
        iso = {true,       st.mean,     st.mean_peak,    st.max,
               iso.t_from, irun.wall_s, st.peaks.size(), "computed"};
      }

      // ---------------------------------------------------------------- analysis
      cli::Json j;
      std::string legs_json = "[";
      const auto& t = rec.time();
      std::vector<double> total(t.size(), 0.0);
      double t_all = 0, sum_mean = 0, sum_mean_peak = 0;
      const double niso = static_cast<double>(n);
      auto ratio = [&](double a, double b) { return iso.have && b > 0 ? a / b : NAN; };
      std::ostringstream line;
      for (std::size_t k = 0; k < legs.size(); ++k) {
        const auto& l = legs[k];
        const auto& s = rec.series(k);
        for (std::size_t q = 0; q < t.size(); ++q) total[q] += s.fx[q];
        const double t_from = scene::settled_time(sc, sc.gap, l.travel);
        t_all = std::max(t_all, t_from);
        const auto sx = load::analyse_breaking(t, s.fx, t_from, sc.h, sc.v);
        sum_mean += sx.mean, sum_mean_peak += sx.mean_peak;
        const double sf = ratio(sx.mean, iso.mean), sfp = ratio(sx.mean_peak, iso.mean_peak);
        const std::string p = l.name + "_";
        j.set(p + "x_m", l.x);
        j.set(p + "y_m", l.y);
        j.set(p + "downstream_m", l.travel);
        j.set(p + "angle_from_drift_deg", l.angle_from_drift_deg);
        j.set(p + "mean_force_x_n", sx.mean);
        j.set(p + "mean_peak_force_x_n", sx.mean_peak);
        j.set(p + "peak_force_x_n", sx.max);
        j.set(p + "peak_events", sx.peaks.size());
        j.set(p + "statistics_from_s", t_from);
        j.set(p + "shadow_factor", sf);
        j.set(p + "shadow_factor_peak", sfp);
        j.set(p + "icefloe_factor", scene::icefloe_factor(l, n));
        legs_json += std::string(k ? ", " : "") + "{\"name\": " + cli::Json::quote(l.name) +
                     ", \"x_m\": " + cli::Json::num(l.x) + ", \"y_m\": " + cli::Json::num(l.y) +
                     ", \"mean_force_x_n\": " + cli::Json::num(sx.mean) +
                     ", \"mean_peak_force_x_n\": " + cli::Json::num(sx.mean_peak) +
                     ", \"shadow_factor\": " + cli::Json::num(sf) +
                     ", \"shadow_factor_peak\": " + cli::Json::num(sfp) + "}";
        line << l.name << " mean F_x " << sx.mean / 1e3 << " kN, shadow factor " << sf << "; ";
      }
      // the total load: the sum of the legs' histories, once every leg is in the ice
      const auto stot = load::analyse_breaking(t, total, t_all, sc.h, sc.v);
      j.set("legs", n);
      j.set("layout", layout_name);
      j.set("spacing_m", spacing);
      j.set("spacing_over_d", spacing / D);
      j.set("drift_angle_deg", theta_deg);
      j.set("upstream_leg", legs[up].name);
      j.set("total_mean_force_x_n", stot.mean);
      j.set("total_mean_peak_force_x_n", stot.mean_peak);
      j.set("total_peak_force_x_n", stot.max);
      j.set("total_statistics_from_s", t_all);
      j.set("sum_leg_mean_force_x_n", sum_mean);
      j.set("sum_leg_mean_peak_force_x_n", sum_mean_peak);
      j.set("isolated", iso.source);
      j.set("isolated_key", iso_key);
      j.set("isolated_mean_force_x_n", iso.mean);
      j.set("isolated_mean_peak_force_x_n", iso.mean_peak);
      j.set("isolated_peak_force_x_n", iso.max);
      j.set("isolated_peak_events", iso.events);
      j.set("isolated_statistics_from_s", iso.t_from);
      j.set("isolated_wall_s", iso.wall_s);
      j.set("sum_isolated_mean_force_x_n", niso * iso.mean);
      // the group factor: the jacket's mean load over the algebraic sum of isolated legs
      j.set("total_over_isolated_sum", ratio(stot.mean, niso * iso.mean));
      j.set("sum_mean_peak_over_isolated_sum", ratio(sum_mean_peak, niso * iso.mean_peak));
      j.set("total_mean_peak_over_isolated_sum", ratio(stot.mean_peak, niso * iso.mean_peak));
      j.set("jamming_prone_spacing", spacing < 4 * D);  // IceFloe's flag: spacing < 4 D
      j.set_raw("leg_table", legs_json + "]");
      j.set("state_hash", cli::hex64(sim->state_hash()));
      j.set("max_particle_speed_m_s", run.vmax);
      j.set("energy_balance_error", run.energy_balance_error);
      j.set("particles", static_cast<long long>(sim->particles().size()));
      j.set("driven_particles", static_cast<long long>(driven));
      j.set("bonds", static_cast<long long>(sim->bonds().size()));
      j.set("bonds_broken", static_cast<long long>(sim->cracks().size()));
      j.set("steps", static_cast<long long>(plan.steps));
      j.set("timestep_s", plan.dt.dt);
      j.set("duration_s", T);
      j.set("simulated_s", sim->time());
      j.set("sheet_length_m", Ls);
      j.set("sheet_width_m", W);
      j.set("wall_s", run.wall_s);
      j.set("ns_per_particle_step",
            run.wall_s * 1e9 /
                (static_cast<double>(plan.steps) * static_cast<double>(sim->particles().size())));
      j.set("cone_angle_deg", sc.cone.alpha_deg);
      j.set("waterline_diameter_m", D);
      j.set("neck_diameter_m", sc.cone.DT);
      j.set("ice_thickness_m", sc.h);
      j.set("ice_speed_m_s", sc.v);
      j.set("particle_diameter_m", sc.d);
      j.set("threads", max_threads());
      j.set("damping", sc.damping);
      j.set("current_m_s", sc.wp.current.x());
      if (!sc.no_plot) {
        std::vector<std::string> args = {(sc.out / "multi_leg.png").string(),
                                         cli::Json::num(iso.mean_peak)};
        for (const auto& c : csvs) args.push_back(c.string());
        if (iso.source == "computed") args.push_back((sc.out / "loads_isolated.csv").string());
        cli::plot(fs::path(ICEDEM_EXAMPLE_DIR) / "plot.py", args, sc.quiet);
      }
      if (!sc.quiet)
        std::cerr << "multi_leg: " << line.str() << "total mean " << stot.mean / 1e3 << " kN vs "
                  << niso << " x isolated " << iso.mean / 1e3 << " kN\n";
      cli::finish(j, sc.out);
      return 0;
    });
  });
}
