// benchmark_plate: the standard bonded plate of shared/reference/benchmark_plate.md, the scene
// peer DEM codes run too. Builds the plate (the library's scene/plate.hpp), takes --steps steps
// of 1e-5 s with the indenter strip driven into the free edge, and reports the cost per
// particle-step of the stepping loop alone.
//
// The clock covers exactly the --steps calls of step(). Set-up is outside it: the lattice, the
// bonding, and what the first step would otherwise do once (the time-step guard, the bond
// colouring, the first broadphase and the loads at t = 0: check_timestep() and initialize(),
// the same calls step() makes on its first call, so the trajectory is unchanged).
//
// stdout: the JSON summary (last line), also written to <out>/summary.json.
// stderr: progress (unless --quiet). Bad input: exit status 2 and one line on stderr.
//
// Under mpirun -np N (built where icedem::mpi exists) the same command runs the plate
// distributed (mpi/bonded_run.hpp, docs/distributed.md): every rank builds the lattice, keeps
// its share of a recursive bisection, and the run is bitwise the same on any N (the state hash
// says so); rank 0 writes the summary, with the ranks, the ghosts and the halo traffic.
// --checkpoint-every and --restart work across rank counts (a restart on another N goes on
// bit for bit). A failure after MPI started stops every rank (MPI_Abort: status 2 for bad
// input, 1 otherwise).
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <icedem/scene/plate.hpp>
#include <iostream>
#include <string>

#include "common/checkpointing.hpp"
#include "common/cli.hpp"
#ifdef ICEDEM_EXAMPLE_MPI
#include <icedem/mpi/bonded_run.hpp>
#endif

namespace {

using icedem::cli::Json;
using icedem::cli::Options;

/// Resident memory now [MiB] (Linux /proc/self/statm; -1 elsewhere).
double current_rss_mib() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return -1;
  long pages_total = 0, pages_resident = 0;
  const int got = std::fscanf(f, "%ld %ld", &pages_total, &pages_resident);
  std::fclose(f);
  if (got != 2) return -1;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
         (1024.0 * 1024.0);
}

double peak_rss_mib() {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return -1;
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

template <class S, class State>
int run_plate(const Options& o, const icedem::plate::Spec& spec, long long steps, bool quiet,
              const std::filesystem::path& out) {
  icedem::cli::Stopwatch setup_clock;
  auto sim = icedem::plate::make_standard<S, State>(spec);
  // --restart: the run continues from the checkpoint's step up to --steps in all (the plate's
  // size and scalar must be the checkpoint's; --steps and --threads may change)
  const long long start =
      icedem::cli::apply_checkpointing(o, sim, out, icedem::cli::configuration(o, {"steps"}));
  sim.check_timestep(static_cast<S>(spec.dt));  // SimulationError (exit 1) above the limit
  if (!sim.initialized()) sim.initialize();     // (a restored state is: a rebuild would change it)
  const double setup_s = setup_clock.seconds();
  const double rss_setup = current_rss_mib();
  const auto n = sim.particles().size();
  const auto bonds = sim.bonds().size();
  if (!quiet)
    icedem::cli::info() << "benchmark_plate: " << n << " particles, " << bonds << " bonds, "
                        << steps << " steps of " << spec.dt << " s, " << icedem::max_threads()
                        << " threads, " << icedem::cli::scalar_name<S, State>() << " (set-up "
                        << setup_s << " s)\n";

  const long long every = steps >= 10 ? steps / 10 : 1;
  icedem::cli::start_log();
  icedem::cli::Stopwatch clock;
  for (long long k = start; k < steps; ++k) {
    sim.step(static_cast<S>(spec.dt));
    if (!quiet && (k + 1) % every == 0)
      std::cerr << "  step " << (k + 1) << "/" << steps << ": " << clock.seconds() << " s, "
                << (bonds - sim.bonds().count_intact()) << " bonds broken, "
                << sim.active_contacts() << " contacts\n";
  }
  const double wall = clock.seconds();
  const auto broken = bonds - sim.bonds().count_intact();

  Json j;
  j.set("particles", static_cast<long long>(n));
  j.set("steps", steps);
  j.set("wall_s", wall);
  const double run_steps = static_cast<double>(std::max(1LL, steps - start));
  j.set("ns_per_particle_step", wall * 1e9 / (static_cast<double>(n) * run_steps));
  j.set("ns_per_bond_step", wall * 1e9 / (static_cast<double>(bonds) * run_steps));
  j.set("restart_step", start);
  j.set("bonds_broken", static_cast<long long>(broken));
  j.set("bonds", static_cast<long long>(bonds));
  j.set("contacts", static_cast<long long>(sim.active_contacts()));
  j.set("rebuilds", static_cast<long long>(sim.rebuilds()));
  j.set("threads", icedem::max_threads());
  j.set("scalar", icedem::cli::scalar_name<S, State>());
  j.set("simd", icedem::cpu::name(icedem::cpu::simd_level()));  // the bond update's clone
  j.set("dt", spec.dt);
  j.set("setup_s", setup_s);
  const auto fig = icedem::plate::state_figures(sim, spec);
  j.set("mean_displacement_m", fig.mean_displacement_m);
  j.set("strip_force_x_n", fig.strip_force_x_n);
  j.set("state_hash", icedem::cli::hex64(sim.state_hash()));
  j.set("rss_after_setup_mib", rss_setup);
  j.set("rss_end_mib", current_rss_mib());
  j.set("peak_rss_mib", peak_rss_mib());
  icedem::cli::finish(j, out);
  return 0;
}

#ifdef ICEDEM_EXAMPLE_MPI
/// The plate on every rank of MPI_COMM_WORLD (see the head of this file). Migrations every 200
/// steps: the halo (2.11 d) covers the bond and the contact range plus 2 x 0.055 d of motion in
/// between, 27 m/s at dt = 1e-5 s; BondedRun refuses a run that moves faster.
template <class S, class State>
int run_plate_mpi(const Options& o, const icedem::plate::Spec& spec, long long steps, bool quiet,
                  const std::filesystem::path& out) {
  namespace mpi = icedem::mpi;
  using Sim =
      icedem::plate::PlateSimulationOf<S, icedem::LocalDamping, icedem::NoBodyForce<S>, State>;
  const MPI_Comm comm = MPI_COMM_WORLD;
  const int me = mpi::rank_of(comm), np = mpi::size_of(comm);
  const std::int64_t migrate_every = 200;
  icedem::cli::Stopwatch setup_clock;
  const std::string config = icedem::cli::configuration(o, {"steps"});
  auto make = [&spec, config](icedem::ParticleStore<S> p) {
    Sim sim(std::move(p), icedem::plate::contact_law<S>(spec),
            icedem::plate::bond_policy<S, State>(spec), icedem::CellList{},
            icedem::NoBodyForce<S>{}, icedem::LocalDamping(spec.damping), icedem::VelocityVerlet{});
    sim.options().configuration = config;  // a restart with other options is refused
    return sim;
  };
  auto whole = icedem::plate::make_standard<S, State>(spec);  // the lattice and its bonds
  whole.check_timestep(static_cast<S>(spec.dt));  // SimulationError (exit 1) above the limit
  const Eigen::Matrix3Xd x = whole.particles().x.template cast<double>();
  const auto d = icedem::domain::Decomposition::rcb(x, np);
  const icedem::domain::HaloNeeds needs{1.01 * spec.diameter, spec.diameter, 0.1 * spec.diameter};
  std::unique_ptr<mpi::BondedRun<Sim>> run;
  const std::string file = o.str("restart");
  if (!file.empty()) {
    try {
      run = mpi::BondedRun<Sim>::from_checkpoint(file, make, d, needs.width(), needs, migrate_every,
                                                 comm);
    } catch (const icedem::FormatError& e) {
      throw icedem::cli::UsageError(std::string("--restart: ") + e.what());
    }
  } else {
    auto share = mpi::share_of(whole.particles(), whole.bonds(), d, me);
    run = std::make_unique<mpi::BondedRun<Sim>>(std::move(share.particles), std::move(share.bonds),
                                                make, d, needs.width(), needs, migrate_every, comm);
  }
  const long long start = run->steps();
  const auto every_ckpt = o.integer("checkpoint-every", 0, 1000000000000);
  const double setup_s = setup_clock.seconds();
  const auto n = whole.particles().size();
  const auto bonds = whole.bonds().size();
  if (!quiet && me == 0)
    icedem::cli::info() << "benchmark_plate: " << n << " particles, " << bonds << " bonds, "
                        << steps << " steps of " << spec.dt << " s, " << np << " ranks x "
                        << icedem::max_threads() << " threads, "
                        << icedem::cli::scalar_name<S, State>() << " (set-up " << setup_s
                        << " s)\n";
  if (me == 0) icedem::cli::start_log();
  const long long every = steps >= 10 ? steps / 10 : 1;
  mpi::check(MPI_Barrier(comm), "MPI_Barrier");
  icedem::cli::Stopwatch clock;
  for (long long k = start; k < steps; ++k) {
    run->run(1, static_cast<S>(spec.dt));
    if (every_ckpt > 0 && (k + 1) % every_ckpt == 0) {
      std::filesystem::create_directories(out);
      run->save_checkpoint(out / "checkpoint.ickp");
    }
    if (!quiet && (k + 1) % every == 0) {
      const long long intact = run->count_intact();
      if (me == 0)
        std::cerr << "  step " << (k + 1) << "/" << steps << ": " << clock.seconds() << " s, "
                  << (static_cast<long long>(bonds) - intact) << " bonds broken\n";
    }
  }
  mpi::check(MPI_Barrier(comm), "MPI_Barrier");
  const double wall = clock.seconds();
  const long long broken = static_cast<long long>(bonds) - run->count_intact();
  const auto hash = run->state_hash();
  long long mine[3] = {run->ghosts(), run->refresh_traffic().bytes_sent, run->owned()}, sum[3],
            most[3];
  mpi::check(MPI_Reduce(mine, sum, 3, MPI_LONG_LONG, MPI_SUM, 0, comm), "MPI_Reduce");
  mpi::check(MPI_Reduce(mine, most, 3, MPI_LONG_LONG, MPI_MAX, 0, comm), "MPI_Reduce");
  double rss[2] = {current_rss_mib(), peak_rss_mib()}, rss_most[2];
  mpi::check(MPI_Reduce(rss, rss_most, 2, MPI_DOUBLE, MPI_MAX, 0, comm), "MPI_Reduce");
  auto all = run->gathered();  // rank 0: every particle, in id order (= the lattice's)
  if (me != 0) return 0;
  struct Whole {
    icedem::ParticleStore<S> p;
    [[nodiscard]] const icedem::ParticleStore<S>& particles() const { return p; }
  } view{std::move(all)};
  Json j;
  const double run_steps = static_cast<double>(std::max(1LL, steps - start));
  j.set("particles", static_cast<long long>(n));
  j.set("steps", steps);
  j.set("wall_s", wall);
  j.set("ns_per_particle_step", wall * 1e9 / (static_cast<double>(n) * run_steps));
  j.set("ns_per_bond_step", wall * 1e9 / (static_cast<double>(bonds) * run_steps));
  j.set("restart_step", start);
  j.set("bonds_broken", broken);
  j.set("bonds", static_cast<long long>(bonds));
  j.set("rebuilds", static_cast<long long>(run->list_builds()));
  j.set("ranks", np);
  j.set("threads", icedem::max_threads());
  j.set("migrations", static_cast<long long>(run->assemblies()));
  j.set("ghosts", sum[0]);
  j.set("halo_bytes_per_step", static_cast<double>(sum[1]) / std::max(1.0, run_steps));
  j.set("imbalance", static_cast<double>(most[2]) * np / static_cast<double>(n));
  j.set("scalar", icedem::cli::scalar_name<S, State>());
  j.set("simd", icedem::cpu::name(icedem::cpu::simd_level()));
  j.set("dt", spec.dt);
  j.set("setup_s", setup_s);
  const auto fig = icedem::plate::state_figures(view, spec);
  j.set("mean_displacement_m", fig.mean_displacement_m);
  j.set("strip_force_x_n", fig.strip_force_x_n);
  j.set("state_hash", icedem::cli::hex64(hash));
  j.set("rss_end_mib", rss_most[0]);
  j.set("peak_rss_mib", rss_most[1]);
  icedem::cli::finish(j, out);
  return 0;
}
#endif

int run(int argc, char** argv) {
  Options o(
      "benchmark_plate",
      "the standard bonded plate (shared/reference/benchmark_plate.md): cost per particle-step");
  o.add("nx", "100", "spheres along x (layer 0 fixed, layer nx-1 holds the indenter strip)",
        icedem::cli::within(2, 1e5));
  o.add("ny", "100", "spheres along y", icedem::cli::within(1, 1e5));
  o.add("nz", "1", "spheres along z; 10 for the large plate", icedem::cli::within(1, 1e5));
  o.add("steps", "2000", "time steps of 1e-5 s", icedem::cli::within(1, 1e9));
  o.add("threads", "0", "OpenMP threads; 0: OpenMP's default", icedem::cli::within(0, 1024));
  o.add("out", "out/benchmark_plate", "output directory (summary.json)");
  icedem::cli::add_scalar_option(o);
  o.flag("quiet", "no progress on stderr");
  icedem::cli::add_checkpoint_options(o);
  if (!o.parse(argc, argv)) return 0;

  icedem::plate::Spec spec;
  spec.nx = static_cast<long>(o.integer("nx", 2, 100000));
  spec.ny = static_cast<long>(o.integer("ny", 1, 100000));
  spec.nz = static_cast<long>(o.integer("nz", 1, 100000));
  const long long steps = o.integer("steps", 1, 1000000000);
  const int threads = static_cast<int>(o.integer("threads", 0, 4096));
  const bool quiet = o.flag_value("quiet");
  icedem::cli::check_particles(
      static_cast<double>(spec.nx) * static_cast<double>(spec.ny) * static_cast<double>(spec.nz),
      "--nx = " + o.str("nx") + ", --ny = " + o.str("ny") + ", --nz = " + o.str("nz"));
  spec.validate();
  const std::filesystem::path out = icedem::cli::prepare_out(o);
  if (threads > 0) icedem::set_threads(threads);

#ifdef ICEDEM_EXAMPLE_MPI
  if (icedem::mpi::launched_size() > 0) {
    // double only under mpirun (each scalar would compile the distributed run once more)
    if (o.str("scalar") != "double")
      throw icedem::cli::UsageError("--scalar = " + o.str("scalar") +
                                    ": not under mpirun yet (double only; docs/distributed.md)");
    icedem::mpi::Session session;
    try {
      return run_plate_mpi<double, double>(o, spec, steps, quiet, out);
    } catch (const std::exception& e) {  // one rank's failure must not leave the others waiting
      const bool input = dynamic_cast<const icedem::cli::UsageError*>(&e) ||
                         dynamic_cast<const icedem::InputError*>(&e);
      std::cerr << "benchmark_plate: rank " << icedem::mpi::rank_of(MPI_COMM_WORLD) << ": "
                << e.what() << "\n";
      MPI_Abort(MPI_COMM_WORLD, input ? 2 : 1);
    }
  }
#endif
  return icedem::cli::with_scalar(
      o, [&]<class S, class State>() { return run_plate<S, State>(o, spec, steps, quiet, out); });
}

}  // namespace

int main(int argc, char** argv) {
  return icedem::cli::guarded_main("benchmark_plate", [&] { return run(argc, argv); });
}
