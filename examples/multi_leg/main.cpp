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
#include <functional>
#include <icedem/scene/inflow.hpp>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/checkpointing.hpp"
#include "common/ice_options.hpp"
#include "common/jacket_options.hpp"
#include "common/ranks.hpp"
#ifdef ICEDEM_EXAMPLE_MPI
#include "common/distributed.hpp"
#endif

using namespace icedem;
namespace fs = std::filesystem;

namespace {

#ifdef ICEDEM_EXAMPLE_MPI
/// A distributed rank's Simulation of the scene with cones at `legs` on the mounts of `like`
/// (their parameters and legs; for the factory of cli::run_distributed); configuration: what a
/// checkpoint must be restarted with.
template <class Sim, class Damping>
auto leg_factory(const cli::IceScene& sc, const std::vector<scene::Leg>& legs, const Sim& like,
                 Damping damping, std::string configuration) {
  return [&sc, legs, mounts = like.mounts(), damping, configuration](ParticleStore<double> p) {
    auto s = scene::ice_sim(sc, std::move(p), damping);
    for (const auto& l : legs)
      s.add_structure(sc.cone.at(l.x, l.y), LinearContact<double>(sc.ice_steel), l.name);
    for (const auto& m : mounts) s.add_mount(m.params, m.structures);
    s.options().configuration = configuration;
    return s;
  };
}
#endif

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
    cli::add_jacket_options(o);
    cli::add_checkpoint_options(o);
    o.add("structure-mount", "deck",
          "with --structure-frequency: deck (one mount carries every leg: the jacket's sway, two "
          "degrees of freedom) or legs (each leg on its own mount)");
    if (!o.parse(argc, argv)) return 0;
    auto sc = cli::read_ice_scene(o);
    const std::string mount_kind = o.str("structure-mount");
    if (mount_kind != "deck" && mount_kind != "legs")
      throw cli::UsageError("--structure-mount = " + mount_kind + ": must be deck or legs");
    const double D = sc.cone.D;
    sc.wp.current = Vec3<double>(o.num("current"), 0, 0);

    const cli::Jacket jk = cli::read_jacket(o, sc);
    const auto& legs = jk.legs;
    const auto& sheet = jk.sheet;
    const std::size_t up = jk.up;
    const int n = jk.n;
    const double T = sheet.duration, Ls = sheet.length, W = sheet.width;
    cli::check_particles(cli::sheet_particles(sc, Ls, W),
                         "--sheet-length, --sheet-width, --spacing, --edge-clearance (a sheet of " +
                             cli::Json::num(Ls) + " x " + cli::Json::num(W) + " m)");
    cli::Isolated iso;
    if (!jk.iso_from.empty()) iso = cli::read_isolated(jk);
    if (!sc.quiet)
      cli::info() << sc.note << "multi_leg: " << n << " legs, " << jk.layout_name << ", spacing "
                  << jk.spacing << " m, drift angle " << jk.drift_angle_deg << " deg; sheet " << Ls
                  << " x " << W << " m, " << T << " s\n";

#ifdef ICEDEM_EXAMPLE_MPI
    if (cli::distributed()) {
      // what the distributed run does not do yet, refused by name before MPI starts
      auto refuse = [](const std::string& what) {
        throw cli::UsageError(what + ": not under mpirun yet (docs/distributed.md)");
      };
      if (sc.damping > 0) refuse("--damping = " + o.str("damping"));
    }
#endif
    auto run_scene = [&]() -> int {
      return scene::with_damping(sc.damping, [&](auto damping) -> int {
        // ---------------------------------------------------------------- the jacket
        index_t driven = 0;
        auto sim = scene::make_ice_sim(
            sc, scene::floating_sheet(sc, sheet.x_front, sheet.y_centre, Ls, W, &driven), damping);
        using Sim = std::decay_t<decltype(*sim)>;
        // --inflow: level ice enters at the edge the sheet was built with (before any restart),
        // ice leaves past the most downstream leg or off the sheet's lane; both between steps
        using Boundaries = std::optional<std::pair<scene::SheetInflow, scene::SheetOutflow>>;
        auto boundaries_of = [&](const Sim& s) -> Boundaries {
          if (!sc.inflow) return std::nullopt;
          return std::pair{scene::SheetInflow::of(s, sc.sheet.lattice, sc.d, sc.v),
                           scene::SheetOutflow{jk.outflow_x, sheet.y_centre, jk.outflow_y}};
        };
        auto open_boundaries = [&](const Sim& s) -> std::function<void(Sim&)> {
          if (!sc.inflow) return {};
          return [b = *boundaries_of(s)](Sim& t) {
            b.first.apply(t);
            b.second.apply(t);
          };
        };
        const auto between = open_boundaries(*sim);
        std::vector<std::size_t> ids;
        std::vector<fs::path> csvs;
        for (const auto& l : legs) {
          ids.push_back(sim->add_structure(sc.cone.at(l.x, l.y),
                                           LinearContact<double>(sc.ice_steel), l.name));
          csvs.push_back(sc.out / ("loads_" + l.name + ".csv"));
          if (sc.vtk_every > 0 && cli::world_rank() == 0)
            io::profile_surface(sc.cone.at(0, 0), l.x, l.y).write(sc.out / (l.name + ".vtp"));
        }
        // a compliant jacket: one deck that carries every leg, or a mount per leg
        std::vector<std::unique_ptr<load::ResponseRecorder>> resp;
        std::vector<std::string> resp_names;
        if (sc.compliant()) {
          if (mount_kind == "deck") {
            sim->add_mount(sc.mount_params(), ids);
            resp_names.push_back("deck");
          } else {
            for (std::size_t k = 0; k < ids.size(); ++k) {
              sim->add_mount(sc.mount_params(), {ids[k]});
              resp_names.push_back(legs[k].name);
            }
          }
          for (std::size_t m = 0; m < resp_names.size(); ++m)
            resp.push_back(std::make_unique<load::ResponseRecorder>(
                m, cli::world_rank() == 0 ? sc.out / ("response_" + resp_names[m] + ".csv")
                                          : fs::path{}));
        }
        const auto plan = cli::plan_steps(sc, *sim, T);
        if (!sc.quiet)
          cli::info() << "multi_leg: " << sim->particles().size() << " particles, "
                      << sim->bonds().size() << " bonds, " << plan.describe() << "\n";
        // distributed: every rank records, rank 0 writes
        const bool writes = cli::world_rank() == 0;
        if (!writes)
          for (auto& c : csvs) c.clear();
        load::LoadRecorder rec(ids, csvs);
        scene::RunResult run;
        std::int64_t start = 0;
        bool report = true;  // this process reports (rank 0 of a distributed run)
        const std::string config =
            cli::ice_configuration(o, Ls, W, {"window", "isolated-from", "no-isolated"});
#ifdef ICEDEM_EXAMPLE_MPI
        if (cli::distributed()) {
          if constexpr (std::is_same_v<decltype(damping), NoDamping>) {
            sim->initialize();  // the strength scatter: bond fields, they travel with the bonds
            cli::start_log();
            cli::DistributedRecord how{"jacket", ids[up], true, true, {}};
            for (std::size_t m = 0; m < resp.size(); ++m)
              how.responses.emplace_back("response_" + resp_names[m], resp[m].get());
            report = cli::run_distributed(o, sc, sim, leg_factory(sc, legs, *sim, damping, config),
                                          plan, rec, run, start, how, boundaries_of(*sim));
            for (auto& r : resp) r->close();
          } else {
            throw cli::UsageError("--damping: not under mpirun yet");
          }
        }
#endif
        if (!cli::distributed()) {
          // --checkpoint-every / --restart: the jacket's run (the isolated cone is run afresh)
          start = cli::apply_checkpointing(o, *sim, sc.out, config, [&] {
            cli::Payload p;
            p.put("recorder", rec.state());
            p.put("run", run.state());
            for (std::size_t m = 0; m < resp.size(); ++m)
              p.put("response_" + resp_names[m], resp[m]->state());
            return p.str();
          });
          if (start > 0) {
            cli::restore_records(sim->restored_payload(), rec, run);
            for (std::size_t m = 0; m < resp.size(); ++m) {
              cli::restore_response(sim->restored_payload(), *resp[m], "response_" + resp_names[m]);
              if (start % plan.every == 0) resp[m]->sample(*sim);  // (see cone_ice)
            }
          }
          io::FrameSeries<Sim> frames(sc.out, sc.vtk_every, *sim, start > 0);
          cli::start_log();
          auto progress = cli::ice_progress<Sim>(sc, plan, "jacket", ids[up]);
          scene::run_recorded(
              *sim, plan.steps, plan.dt.dt, plan.every, rec, &frames,
              [&](const Sim& s) {
                if (s.steps() % plan.every == 0)
                  for (auto& r : resp) r->sample(s);
                progress(s);
              },
              run, start > 0, between);
          for (auto& r : resp) r->close();
        }

        // ---------------------------------------------------------------- the isolated cone
        if (!jk.no_isolated && !iso.have) {
          auto isim = scene::make_ice_sim(
              sc, scene::floating_sheet(sc, sheet.x_front, sheet.y_centre, Ls, W), damping);
          const std::size_t c = isim->add_structure(
              sc.cone.at(legs[up].x, legs[up].y), LinearContact<double>(sc.ice_steel), "isolated");
          // the isolated leg on its own mount of the same parameters (a compliant jacket's legs
          // are set beside a compliant single leg)
          if (sc.compliant()) isim->add_mount(sc.mount_params(), {c});
          const auto iplan = cli::plan_steps(sc, *isim, T);
          load::LoadRecorder irec({c}, {writes ? sc.out / "loads_isolated.csv" : fs::path{}});
          scene::RunResult irun;
#ifdef ICEDEM_EXAMPLE_MPI
          if (cli::distributed()) {
            if constexpr (std::is_same_v<decltype(damping), NoDamping>) {
              isim->initialize();
              scene::Leg alone = legs[up];
              alone.name = "isolated";
              std::int64_t istart = 0;
              cli::run_distributed(o, sc, isim, leg_factory(sc, {alone}, *isim, damping, config),
                                   iplan, irec, irun, istart, {"isolated", c, false, false, {}},
                                   boundaries_of(*isim));
            }
          }
#endif
          if (!cli::distributed())
            scene::run_recorded(*isim, iplan.steps, iplan.dt.dt, iplan.every, irec,
                                static_cast<io::FrameSeries<Sim>*>(nullptr),
                                cli::ice_progress<Sim>(sc, iplan, "isolated", c), irun, false,
                                open_boundaries(*isim));
          iso.t_from = scene::settled_time(sc, sc.gap);
          const auto st =
              load::analyse_breaking(irec.time(), irec.series(0).fx, iso.t_from, sc.h, sc.v);
          iso.have = true;
          iso.mean = st.mean, iso.mean_peak = st.mean_peak, iso.max = st.max;
          iso.wall_s = irun.wall_s, iso.events = st.peaks.size(), iso.source = "computed";
        }
        if (!report) return 0;  // distributed: rank 0 reports

        // ---------------------------------------------------------------- analysis
        const auto loads = scene::jacket_loads(sc, sc.gap, legs, rec, iso.mean, iso.mean_peak);
        cli::Json j;
        cli::put_legs(j, legs, loads);
        const auto& stot = loads.total;
        const double niso = static_cast<double>(n);
        auto ratio = [&](double a, double b) { return b > 0 ? a / b : NAN; };
        j.set("legs", n);
        j.set("layout", jk.layout_name);
        j.set("spacing_m", jk.spacing);
        j.set("spacing_over_d", jk.spacing / D);
        j.set("drift_angle_deg", jk.drift_angle_deg);
        j.set("upstream_leg", legs[up].name);
        j.set("total_mean_force_x_n", stot.mean);
        j.set("total_mean_peak_force_x_n", stot.mean_peak);
        j.set("total_peak_force_x_n", stot.max);
        j.set("total_statistics_from_s", loads.t_all);
        j.set("sum_leg_mean_force_x_n", loads.sum_mean);
        j.set("sum_leg_mean_peak_force_x_n", loads.sum_mean_peak);
        j.set("isolated", iso.source);
        j.set("isolated_key", jk.iso_key);
        j.set_or_na("isolated_mean_force_x_n", iso.mean);
        j.set_or_na("isolated_mean_peak_force_x_n", iso.mean_peak);
        j.set_or_na("isolated_peak_force_x_n", iso.max);
        j.set("isolated_peak_events", iso.events);
        j.set_or_na("isolated_statistics_from_s", iso.t_from);
        j.set("isolated_wall_s", iso.wall_s);
        j.set_or_na("sum_isolated_mean_force_x_n", niso * iso.mean);
        // the group factor: the jacket's mean load over the algebraic sum of isolated legs
        j.set_or_na("total_over_isolated_sum", ratio(stot.mean, niso * iso.mean));
        j.set_or_na("sum_mean_peak_over_isolated_sum",
                    ratio(loads.sum_mean_peak, niso * iso.mean_peak));
        j.set_or_na("total_mean_peak_over_isolated_sum",
                    ratio(stot.mean_peak, niso * iso.mean_peak));
        j.set("jamming_prone_spacing", jk.spacing < 4 * D);  // IceFloe's flag: spacing < 4 D
        cli::put_energy(j, run.energy_end, run.energy_start, run.energy_balance_error);
        j.set("driven_particles", static_cast<long long>(driven));
        j.set("duration_s", T);
        j.set("sheet_length_m", Ls);
        j.set("sheet_width_m", W);
        j.set("inflow", sc.inflow);
        j.set_or_na("outflow_x_m", sc.inflow ? jk.outflow_x : NAN);
        j.set_or_na("outflow_y_m", sc.inflow ? jk.outflow_y : NAN);
        j.set("current_m_s", sc.wp.current.x());
        cli::put_mount(j, sc);
        j.set("structure_mount", sc.compliant() ? mount_kind : std::string("rigid"));
        j.set("breaking_frequency_7h_hz", sc.v / (7 * sc.h));
        for (std::size_t m = 0; m < resp.size(); ++m) {
          // each mount's response after the first leg's first impact
          const double fmax_x = [&] {
            double f = 0;
            for (const std::size_t k : sim->mount(m).structures) f += loads.legs[k].x.max;
            return f;
          }();
          const double f_top = 5 * std::max(sc.mount_frequency, sc.v / (7 * sc.h));
          // (from the first leg's first impact on, as cone_ice)
          const auto rs = load::analyse_response(resp[m]->time(), resp[m]->displacement_x(),
                                                 scene::settled_time(sc, sc.gap),
                                                 sc.mount_params().x.stiffness, fmax_x, f_top);
          const std::string k = "response_" + resp_names[m] + "_";
          const bool ok = rs.samples >= 4;  // a record that ends before the first impact: null
          j.set_or_na(k + "max_displacement_x_m",
                      ok ? std::max(std::abs(rs.max), std::abs(rs.min)) : NAN);
          j.set_or_na(k + "amplitude_x_m", ok ? rs.amplitude : NAN);
          j.set_or_na(k + "dominant_frequency_hz", ok ? rs.dominant_frequency : NAN);
          // (k max|u| over the sum of the carried legs' maxima: a bound on the static response)
          j.set_or_na(k + "dynamic_amplification", ok ? rs.dynamic_amplification : NAN);
        }
        cli::put_ice_run(j, sc, *sim, plan, run, start);
#ifdef ICEDEM_EXAMPLE_MPI
        if (cli::distributed()) j.set("ranks", mpi::size_of(MPI_COMM_WORLD));
#endif
        if (!sc.no_plot) {
          std::vector<std::string> args = {
              (sc.out / "multi_leg.png").string(),
              resp.empty() ? std::string("none")
                           : (sc.out / ("response_" + resp_names[0] + ".csv")).string(),
              cli::Json::num(iso.mean_peak)};
          for (const auto& c : csvs) args.push_back(c.string());
          if (iso.source == "computed") args.push_back((sc.out / "loads_isolated.csv").string());
          cli::plot(fs::path(ICEDEM_EXAMPLE_DIR) / "plot.py", args, sc.quiet);
        }
        if (!sc.quiet) {
          std::cerr << "multi_leg: ";
          for (std::size_t k = 0; k < legs.size(); ++k)
            std::cerr << legs[k].name << " mean F_x " << loads.legs[k].x.mean / 1e3
                      << " kN, shadow factor " << loads.legs[k].shadow << "; ";
          std::cerr << "total mean " << stot.mean / 1e3 << " kN vs " << niso << " x isolated "
                    << iso.mean / 1e3 << " kN\n";
        }
        cli::finish(j, sc.out);
        return 0;
      });
    };
#ifdef ICEDEM_EXAMPLE_MPI
    if (cli::distributed())
      return cli::run_ranks("multi_leg", [&] {
        if (cli::world_rank() != 0) sc.quiet = true, sc.no_plot = true;
        return run_scene();
      });
#endif
    return run_scene();
  });
}
