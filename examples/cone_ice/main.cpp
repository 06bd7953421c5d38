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
//
// Under mpirun -np N (built where icedem::mpi exists) the same command runs the scene
// distributed (mpi/bonded_run.hpp, docs/distributed.md): every rank builds the sheet, keeps its
// share of a recursive bisection, and the run is bitwise the same on any N (the state hash and
// loads.csv say so); rank 0 writes the records, the frames (of the run gathered), the
// checkpoints (they restart on any rank count, or serially), the summary and the plot; a
// compliant cone's mount moves alike on every rank, --inflow's ice enters and leaves the run
// as a whole (mpi/open_boundaries.hpp). Not yet there: --scalar mixed, --damping (refused by
// name).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <icedem/analysis/response.hpp>
#include <icedem/analysis/statistics.hpp>
#include <icedem/scene/inflow.hpp>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "common/checkpointing.hpp"
#include "common/ice_options.hpp"
#include "common/ranks.hpp"
#ifdef ICEDEM_EXAMPLE_MPI
#include "common/distributed.hpp"
#endif

using namespace icedem;
namespace fs = std::filesystem;

namespace {

/// What one seed's run reports to the ensemble.
struct SeedResult {
  std::vector<double> peaks;  ///< the event peaks of F_x [N]
  double mean_fx = 0, max_fx = 0, mean_peak = 0;
  std::size_t event_tensile = 0, event_shear = 0;  ///< breaks at the events, by mode
  std::uint64_t seed = 0;
};

/// The tensile share of t tensile and s shear breaks (NaN when there are none).
double tensile_share(std::size_t t, std::size_t s) {
  return t + s > 0 ? static_cast<double>(t) / static_cast<double>(t + s) : std::nan("");
}

using cli::distributed;
using cli::world_rank;

/// One run of the scene: the simulation, its records, plot and summary in sc.out.
int run_seed(cli::Options& o, const cli::IceScene& sc, double Ls, double W, SeedResult& res) {
  return scene::with_ice_policies(sc, [&](auto damping, auto state) -> int {
    // the gap is measured from the widest part of the cone the sheet can touch
    auto sim = scene::make_ice_sim<decltype(damping), typename decltype(state)::type>(
        sc, scene::floating_sheet(sc, -sc.r_contact() - sc.gap, 0, Ls, W), damping);
    using Sim = std::decay_t<decltype(*sim)>;
    const auto shape = sc.cone.at(0, 0);
    const std::size_t cone = sim->add_structure(shape, LinearContact<double>(sc.ice_steel), "cone");
    // --inflow: the edge is where the sheet was built (before any restart), ice leaves past
    // outflow_x() or off the sheet's lane (outflow_y()); both act between steps
    std::optional<std::pair<scene::SheetInflow, scene::SheetOutflow>> open;
    std::function<void(Sim&)> between;
    if (sc.inflow) {
      open.emplace(scene::SheetInflow::of(*sim, sc.sheet.lattice, sc.d, sc.v),
                   scene::SheetOutflow{sc.outflow_x(), 0.0, sc.outflow_y(W)});
      between = [&open](Sim& s) {
        open->first.apply(s);
        open->second.apply(s);
      };
    }
    // a compliant cone: the leg on a linear oscillator in x and y (--structure-frequency)
    if (sc.compliant()) sim->add_mount(sc.mount_params(), {cone});
    const auto plan = cli::plan_steps(sc, *sim, sc.duration);
    // distributed: every rank records, rank 0 writes
    const bool writes = world_rank() == 0;
    load::LoadRecorder rec({cone}, {writes ? sc.out / "loads.csv" : fs::path{}});
    std::unique_ptr<load::ResponseRecorder> resp;
    if (sc.compliant())
      resp = std::make_unique<load::ResponseRecorder>(
          0, writes ? sc.out / "response.csv" : fs::path{});
    scene::RunResult run;
    std::int64_t start = 0;
#ifdef ICEDEM_EXAMPLE_MPI
    if (distributed()) {
      if (!sc.quiet)
        cli::info() << sc.note << "cone_ice: " << sim->particles().size() << " particles, "
                    << sim->bonds().size() << " bonds, " << plan.describe() << "\n";
      if constexpr (std::is_same_v<decltype(damping), NoDamping> &&
                    std::is_same_v<typename decltype(state)::type, double>) {
        sim->initialize();  // the strength scatter: bond fields, they travel with the bonds
        auto make = [&sc, shape, damping,
                     config = cli::ice_configuration(o, Ls, W)](ParticleStore<double> p) {
          auto s = scene::ice_sim(sc, std::move(p), damping);
          const auto c = s.add_structure(shape, LinearContact<double>(sc.ice_steel), "cone");
          if (sc.compliant()) s.add_mount(sc.mount_params(), {c});
          s.options().configuration = config;  // a restart with other options is refused
          return s;
        };
        if (writes && sc.vtk_every > 0) io::profile_surface(shape, 0, 0).write(sc.out / "cone.vtp");
        cli::start_log();
        cli::DistributedRecord how{"cone", cone, true, true, {}};
        if (resp) how.responses.emplace_back("response", resp.get());
        if (!cli::run_distributed(o, sc, sim, make, plan, rec, run, start, how, open)) return 0;
        if (resp) resp->close();
      } else {
        throw cli::UsageError("--scalar mixed or --damping: not under mpirun yet");
      }
    }
#endif
    if (!distributed()) {
      // --checkpoint-every / --restart (docs/checkpoint.md): the checkpoint carries the
      // configuration and the record so far, so a restarted run reports the whole run
      start = cli::apply_checkpointing(o, *sim, sc.out, cli::ice_configuration(o, Ls, W), [&] {
        cli::Payload p;
        p.put("recorder", rec.state());
        p.put("run", run.state());
        if (resp) p.put("response", resp->state());
        return p.str();
      });
      if (start > 0) {
        cli::restore_records(sim->restored_payload(), rec, run);
        if (resp) {
          cli::restore_response(sim->restored_payload(), *resp);
          // the checkpoint was written inside its step, before that step's records
          if (start % plan.every == 0) resp->sample(*sim);
        }
      }
      if (!sc.quiet)
        cli::info() << sc.note << "cone_ice: " << sim->particles().size() << " particles, "
                    << sim->bonds().size() << " bonds, " << plan.describe()
                    << (start > 0 ? ", restarted at step " + std::to_string(start) : std::string())
                    << "\n";
      io::FrameSeries<Sim> frames(sc.out, sc.vtk_every, *sim, start > 0);
      if (sc.vtk_every > 0) io::profile_surface(shape, 0, 0).write(sc.out / "cone.vtp");
      cli::start_log();
      auto progress = cli::ice_progress<Sim>(sc, plan, "cone", cone);
      scene::run_recorded(
          *sim, plan.steps, plan.dt.dt, plan.every, rec, &frames,
          [&](const Sim& s) {
            if (resp && s.steps() % plan.every == 0) resp->sample(s);
            progress(s);
          },
          run, start > 0, between);
      if (resp) resp->close();
    }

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
    const auto& iso = sc.iso;  // (checked before the run)
    const auto& cr = iso.croasdale;
    const auto& ra = iso.ralston;
    const double f_break = sx.frequency_peaks > 0 ? sx.frequency_peaks : sx.frequency_spectrum;

    cli::Json j;
    j.set("peak_force_x_n", sx.max);
    j.set("mean_force_x_n", sx.mean);
    j.set("mean_peak_force_x_n", sx.mean_peak);
    // 95 % intervals: the mean peak over the events (independent failures), the mean load by
    // batch means over blocks of one breaking period (its correlation time; 7 h / v, the
    // breaking length of the JZ20-2 cones, until the record has two events)
    std::vector<double> event_peaks;
    for (const auto& pk : sx.peaks) event_peaks.push_back(pk.value);
    const auto ci_peak = load::mean_ci95(event_peaks);
    const double period = sx.mean_period > 0 ? sx.mean_period : 7 * sc.h / sc.v;
    const auto ci_mean = load::record_mean_ci95(rec.time(), rec.series(0).fx, t_settled, period);
    j.set_or_na("mean_peak_force_x_ci95_n", ci_peak.half_width);
    j.set_or_na("mean_force_x_ci95_n", ci_mean.half_width);
    j.set("mean_force_x_blocks", ci_mean.n);
    {  // the event peaks themselves, so that runs of several processes pool their events
      std::string list = "[";
      for (std::size_t k = 0; k < event_peaks.size(); ++k)
        list += (k ? ", " : "") + cli::Json::num(event_peaks[k]);
      j.set_raw("event_peaks_x_n", list + "]");
    }
    j.set("peak_events", static_cast<std::size_t>(sx.peaks.size()));
    {  // how the events failed: the breaks within one smoothing width of each event's peak,
       // beyond the crushing zone at the waterline (D / 2 + h from the cone's axis)
      const auto em = load::event_failure_modes(sim->cracks().events(), sx.peaks,
                                                load::breaking_cycle_options(sc.h, sc.v).smooth_s,
                                                0.0, 0.0, 0.5 * sc.cone.D + sc.h);
      std::size_t nt = 0, ns = 0, dom = 0;
      for (const auto& m : em) nt += m.tensile, ns += m.shear, dom += m.tensile > m.shear ? 1 : 0;
      res.event_tensile = nt, res.event_shear = ns;
      j.set("event_breaks_tensile", nt);
      j.set("event_breaks_shear", ns);
      j.set_or_na("event_tensile_fraction", tensile_share(nt, ns));
      j.set("events_tensile_dominated", dom);
    }
    j.set("peak_force_z_n", sz.max);   // |F_z|
    j.set("mean_force_z_n", sz.mean);  // mean |F_z|
    j.set("mean_peak_force_z_n", sz.mean_peak);
    j.set("breaking_frequency_hz", f_break);
    j.set("breaking_frequency_spectrum_hz", sx.frequency_spectrum);
    j.set("breaking_period_s", sx.mean_period);
    if (sc.no_iso) {
      for (const char* k :
           {"iec_frequency_band_low_hz", "iec_frequency_band_high_hz", "iso_croasdale_n",
            "iso_croasdale_breaking_n", "iso_ralston_n", "iso_ralston_breaking_n",
            "mean_peak_over_croasdale", "mean_peak_over_ralston"})
        j.set_na(k);
    } else {
      j.set("iec_frequency_band_low_hz", iso.band.f_min);
      j.set("iec_frequency_band_high_hz", iso.band.f_max);
      j.set("iso_croasdale_n", cr.H);
      j.set("iso_croasdale_breaking_n", cr.H_B);
      j.set("iso_ralston_n", ra.H);
      j.set("iso_ralston_breaking_n", ra.H_B);
      j.set("mean_peak_over_croasdale", cr.H > 0 ? sx.mean_peak / cr.H : 0.0);
      j.set("mean_peak_over_ralston", ra.H > 0 ? sx.mean_peak / ra.H : 0.0);
    }
    j.set("mean_peak_per_sigma_f_h2", sx.mean_peak / (sc.sigma_f * sc.h * sc.h));
    j.set("broken_pieces", pieces.count);
    j.set("mean_piece_size_m", pieces.mean_size_m);
    cli::put_mount(j, sc);
    // the breaking frequency of a breaking length of 7 h (the JZ20-2 cones' observation)
    j.set("breaking_frequency_7h_hz", sc.v / (7 * sc.h));
    if (resp) {
      // the structure's response after the first impact: amplitude, dominant frequency (the
      // spectrum up to 5 times the highest of f_n and the breaking frequencies), amplification
      const double f_top = 5 * std::max({sc.mount_frequency, f_break, sc.v / (7 * sc.h)});
      const auto rs = load::analyse_response(resp->time(), resp->displacement_x(), t_settled,
                                             sc.mount_params().x.stiffness, sx.max, f_top);
      const auto ry = load::analyse_response(resp->time(), resp->channel(1), t_settled,
                                             sc.mount_params().y.stiffness, 0, f_top);
      const bool ok = rs.samples >= 4;  // a record that ends before the first impact: null
      auto put = [&](const char* key, double value) { j.set_or_na(key, ok ? value : NAN); };
      put("response_max_displacement_x_m", std::max(std::abs(rs.max), std::abs(rs.min)));
      put("response_amplitude_x_m", rs.amplitude);
      put("response_rms_displacement_x_m", rs.rms);
      put("response_max_displacement_y_m", std::max(std::abs(ry.max), std::abs(ry.min)));
      put("response_dominant_frequency_hz", rs.dominant_frequency);
      put("response_frequency_over_structure", rs.dominant_frequency / sc.mount_frequency);
      j.set("breaking_frequency_over_structure", f_break / sc.mount_frequency);
      put("dynamic_amplification", rs.dynamic_amplification);
      io::CsvWriter spec(sc.out / "response_spectrum.csv",
                         {{"frequency", "Hz"}, {"amplitude_x", "m"}});
      for (std::size_t k = 0; k < rs.frequency.size(); ++k)
        spec.row({rs.frequency[k], rs.spectrum[k]});
      spec.close();
    }
    cli::put_energy(j, run.energy_end, run.energy_start, run.energy_balance_error);
    j.set("statistics_from_s", t_settled);
    j.set("sheet_length_m", Ls);
    j.set("sheet_width_m", W);
    j.set("inflow", sc.inflow);
    j.set_or_na("outflow_x_m", sc.inflow ? sc.outflow_x() : NAN);
    j.set_or_na("outflow_y_m", sc.inflow ? sc.outflow_y(W) : NAN);
    j.set("characteristic_length_m", sc.characteristic_length());
    j.set("flexural_strength_pa", sc.sigma_f);
    j.set("bond_tensile_strength_pa", sc.mc.tensile_strength);
    j.set("bond_shear_strength_pa", sc.mc.shear_strength);
    cli::put_ice_run(j, sc, *sim, plan, run, start);
#ifdef ICEDEM_EXAMPLE_MPI
    if (distributed()) j.set("ranks", mpi::size_of(MPI_COMM_WORLD));
#endif
    if (!sc.no_plot)
      cli::plot(
          fs::path(ICEDEM_EXAMPLE_DIR) / "plot.py",
          {(sc.out / "loads.csv").string(), (sc.out / "cone_ice.png").string(),
           sc.no_iso ? "none" : cli::Json::num(cr.H), sc.no_iso ? "none" : cli::Json::num(ra.H),
           cli::Json::num(sx.mean_peak), cli::Json::num(t_settled),
           resp ? (sc.out / "response.csv").string() : std::string("none")},
          sc.quiet);
    if (!sc.quiet && !sc.no_iso)
      std::cerr << "cone_ice: mean peak F_x " << sx.mean_peak / 1e3 << " kN"
                << (ci_peak.has_interval()
                        ? " +- " + cli::Json::num(ci_peak.half_width / 1e3) + " (95 %)"
                        : std::string())
                << " over " << sx.peaks.size() << " events, max " << sx.max / 1e3 << " kN, mean "
                << sx.mean / 1e3 << " kN; ISO Croasdale " << cr.H / 1e3 << " kN, Ralston "
                << ra.H / 1e3 << " kN; breaking " << f_break << " Hz (IEC band " << iso.band.f_min
                << " - " << iso.band.f_max << " Hz)\n";
    cli::finish(j, sc.out);
    res.peaks = event_peaks;
    res.mean_fx = sx.mean;
    res.max_fx = sx.max;
    res.mean_peak = sx.mean_peak;
    res.seed = sc.sheet.seed;
    return 0;
  });
}

/// The run, or the ensemble of --seeds runs (each in <out>/seed_<k>/) and its summary.
int run_all(cli::Options& o, const cli::IceScene& sc, double Ls, double W, std::size_t seeds) {
  if (seeds == 1) {
    SeedResult r;
    return run_seed(o, sc, Ls, W, r);
  }
  // an ensemble: the seeds must make different runs, and each run is one process's part
  if (sc.bp.scatter.kind == StrengthScatter::Kind::none && sc.sheet.radius_scatter == 0 &&
      sc.sheet.jitter == 0)
    throw cli::UsageError("--seeds = " + o.str("seeds") +
                          ": every seed would run the same scene; give --strength-cov, "
                          "--radius-scatter or --jitter");
  if (!o.str("restart").empty() || o.integer("checkpoint-every", 0, 1LL << 40) > 0)
    throw cli::UsageError("--seeds = " + o.str("seeds") +
                          ": checkpoints hold one run; run each seed as its own process "
                          "(--seed k) to checkpoint it");
  std::vector<SeedResult> all;
  for (std::size_t k = 0; k < seeds; ++k) {
    cli::IceScene sk = sc;
    sk.sheet.seed = sc.sheet.seed + k;
    if (sk.bp.scatter.kind != StrengthScatter::Kind::none) sk.bp.scatter.seed = sk.sheet.seed + 17;
    sk.out = sc.out / ("seed_" + std::to_string(sk.sheet.seed));
    if (world_rank() == 0) fs::create_directories(sk.out);  // (only rank 0 writes)
    if (!sc.quiet)
      cli::info() << "cone_ice: seed " << sk.sheet.seed << " (" << k + 1 << " of " << seeds
                  << ")\n";
    SeedResult r;
    if (const int rc = run_seed(o, sk, Ls, W, r); rc != 0) return rc;
    all.push_back(std::move(r));
  }
  if (world_rank() != 0) return 0;  // distributed: the other ranks have no records
  // the loads over the ensemble: means over seeds, the mean peak over every event of every
  // seed (the events are independent failures), each with its 95 % interval
  std::vector<double> means, maxima, peaks, per_seed_peak;
  for (const auto& r : all) {
    means.push_back(r.mean_fx);
    maxima.push_back(r.max_fx);
    per_seed_peak.push_back(r.mean_peak);
    peaks.insert(peaks.end(), r.peaks.begin(), r.peaks.end());
  }
  const auto ci_mean = load::mean_ci95(means), ci_max = load::mean_ci95(maxima),
             ci_peak = load::mean_ci95(peaks);
  cli::Json j;
  j.set("seeds", seeds);
  j.set("first_seed", static_cast<long long>(sc.sheet.seed));
  j.set("mean_force_x_n", ci_mean.mean);
  j.set_or_na("mean_force_x_ci95_n", ci_mean.half_width);
  j.set("peak_force_x_n", ci_max.mean);
  j.set_or_na("peak_force_x_ci95_n", ci_max.half_width);
  j.set("mean_peak_force_x_n", ci_peak.mean);
  j.set_or_na("mean_peak_force_x_ci95_n", ci_peak.half_width);
  j.set("peak_events", peaks.size());
  std::size_t et = 0, es = 0;
  for (const auto& r : all) et += r.event_tensile, es += r.event_shear;
  j.set("event_breaks_tensile", et);
  j.set("event_breaks_shear", es);
  j.set_or_na("event_tensile_fraction", tensile_share(et, es));
  std::string per;
  for (std::size_t k = 0; k < all.size(); ++k)
    per += (k ? "," : "") + cli::Json::num(all[k].mean_fx) + ":" +
           cli::Json::num(all[k].mean_peak) + ":" + std::to_string(all[k].peaks.size());
  j.set("per_seed_mean_meanpeak_events", per);
  if (!sc.no_iso) {
    j.set("iso_croasdale_n", sc.iso.croasdale.H);
    j.set("iso_ralston_n", sc.iso.ralston.H);
  }
  if (!sc.quiet)
    std::cerr << "cone_ice: " << seeds << " seeds: mean peak F_x " << ci_peak.mean / 1e3 << " +- "
              << ci_peak.half_width / 1e3 << " kN over " << peaks.size() << " events, mean "
              << ci_mean.mean / 1e3 << " +- " << ci_mean.half_width / 1e3 << " kN (95 %)\n";
  cli::finish(j, sc.out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::guarded_main("cone_ice", [&]() -> int {
    cli::Options o(
        "cone_ice",
        "level ice against a narrow upward-breaking cone; load history, ISO 19906 comparison");
    cli::add_ice_options(o, "out/cone_ice");
    cli::add_checkpoint_options(o);
    o.add("seeds", "1",
          "run this many seeds (--seed, --seed + 1, ...), each in <out>/seed_<k>/, and report "
          "the loads over all of them with 95 % intervals; needs a source of randomness "
          "(--strength-cov, --radius-scatter or --jitter)",
          cli::within(1, 1000));
    o.add("scalar", "double",
          "double, or mixed: double with the bond loads stored in float between steps (44 B per "
          "bond less; docs/performance.md)");
    if (!o.parse(argc, argv)) return 0;
    const cli::IceScene sc = [&] {
      cli::IceScene s = cli::read_ice_scene(o);
      const std::string p = o.str("scalar");
      if (p != "double" && p != "mixed")
        throw cli::UsageError("--scalar = " + p +
                              ": must be double or mixed (the cone scene runs in double)");
      s.mixed_precision = p == "mixed";
      return s;
    }();
    if (!(sc.duration > 0))
      throw cli::UsageError("--duration = " + o.str("duration") + ": must be > 0");
    const double Ls = sc.sheet_length_or_default(), W = sc.sheet_width_or_default();
    cli::check_particles(cli::sheet_particles(sc, Ls, W),
                         "--sheet-length = " + cli::Json::num(Ls) +
                             " m, --sheet-width = " + cli::Json::num(W) + " m (the sheet)");
    const auto seeds = static_cast<std::size_t>(o.integer("seeds", 1, 1000));
#ifdef ICEDEM_EXAMPLE_MPI
    if (distributed()) {
      // what the distributed run does not do yet, refused by name before MPI starts
      auto refuse = [](const std::string& what) {
        throw cli::UsageError(what + ": not under mpirun yet (docs/distributed.md)");
      };
      // one policy set is compiled distributed: double bond loads, no numerical damping
      if (sc.mixed_precision) refuse("--scalar = mixed");
      if (sc.damping > 0) refuse("--damping = " + o.str("damping"));
      cli::IceScene mine = sc;
      return cli::run_ranks("cone_ice", [&] {
        if (world_rank() != 0) mine.quiet = true, mine.no_plot = true;
        return run_all(o, mine, Ls, W, seeds);
      });
    }
#endif
    return run_all(o, sc, Ls, W, seeds);
  });
}
