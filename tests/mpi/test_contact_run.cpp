// Distributed runs with contacts and a structure (mpi/bonded_run.hpp), with mpirun -np 2 and
// -np 4 (1 and 3 by hand), against the same run on one rank (MPI_COMM_SELF, on every rank):
//   - the benchmark plate (shared/reference/benchmark_plate.md) at 24 x 16 spheres, its
//     indenter at 5 m/s: bonds break into frictional, damped contacts, Cundall damping, fixed
//     and driven spheres; on one rank it is also the plain Simulation (by-bond and by-pair
//     sums), whose rebuild schedule does not enter the plate's physics;
//   - a floating cone scene: a level-ice sheet (cell buoyancy and cell drag, which reads the
//     bonds' directions at the neighbour-list builds), 10 % bond-strength scatter, drifting at
//     0.8 m/s into the upward cone of cone_ice's default geometry, the cone's load each step.
// The state hash and the hash of the cone's load history (what cone_ice's load CSV is written
// from) must equal the one-rank run's bit for bit, on 1 and 2 threads per rank; a checkpoint
// written half way restarts on 1 rank and on the other ranks and continues bit for bit.
//   - the floating cone scene with open boundaries (mpi/open_boundaries.hpp): a lattice period
//     enters upstream early in the run and the sheet's outer rows leave its lane at once
//     (BondedRun::reshape): the same bits as the one-rank run, the spheres that entered and
//     left the same.
#include <cstdio>
#include <cstring>
#include <icedem/mpi/bonded_run.hpp>
#include <icedem/mpi/open_boundaries.hpp>
#include <icedem/scene/level_ice.hpp>
#include <icedem/scene/plate.hpp>
#include <icedem/simulation.hpp>
#include <string>

#include "collective_check.hpp"
#include "plate_scene.hpp"

using namespace icedem;
using mpi_check::expect, mpi_check::me, mpi_check::nranks;

namespace {

std::uint64_t fnv(const void* data, std::size_t n, std::uint64_t h) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
  return h;
}

/// A run's outcome: the state hash, the hash of the structures' load history.
struct Outcome {
  std::uint64_t state = 0, loads = 1469598103934665603ull;
  index_t intact = -1;       ///< intact bonds (a one-rank run's)
  std::uint64_t cracks = 0;  ///< the hash of the crack log (on rank 0)
  std::size_t breaks = 0;    ///< its events (on rank 0)
  EnergyLedger energy;       ///< the whole run's ledger at the end
  double peak = 0;           ///< the largest |F_x| on the first structure [N]
};

/// The hash of a crack log's events, field by field.
std::uint64_t crack_hash(const CrackLog& log) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& e : log.events()) {
    h = fnv(&e.time, sizeof e.time, h);
    h = fnv(&e.step, sizeof e.step, h);
    h = fnv(&e.id_a, sizeof e.id_a, h);
    h = fnv(&e.id_b, sizeof e.id_b, h);
    h = fnv(e.position.data(), 3 * sizeof(double), h);
    h = fnv(&e.mode, sizeof e.mode, h);
    h = fnv(&e.term, sizeof e.term, h);
    h = fnv(&e.ratio, sizeof e.ratio, h);
    h = fnv(&e.energy, sizeof e.energy, h);
  }
  return h;
}

/// Steps the run n times one step, folding each step's structure loads into o.loads.
template <class Run>
void advance(Run& run, int n, double dt, Outcome& o) {
  for (int k = 0; k < n; ++k) {
    run.run(1, dt);
    for (const auto& s : run.local().structures()) {
      o.loads = fnv(s.force.data(), 3 * sizeof(double), o.loads);
      o.loads = fnv(s.moment.data(), 3 * sizeof(double), o.loads);
      o.peak = std::max(o.peak, std::abs(s.force.x()));
    }
  }
}

/// The whole scene's run on `comm` (every rank built the scene whole: p, bonds), stepped in
/// two halves with a checkpoint between (path: written, unless empty), then its outcome.
template <class Sim, class Make>
Outcome distributed(const ParticleStore<double>& p, const typename Sim::bond_type::store_type& all,
                    Make make, const domain::HaloNeeds& needs, int steps, double dt, MPI_Comm comm,
                    const std::string& path = {}) {
  const int n = mpi::size_of(comm), r = mpi::rank_of(comm);
  const auto d = domain::Decomposition::rcb(p.x, n);
  std::vector<index_t> mine;
  for (index_t i = 0; i < p.size(); ++i)
    if (i % n == r) mine.push_back(i);
  mpi::BondedRun<Sim> run(mpi_check::share(p, mine), mpi::own_bonds(all, p, d, r), make, d,
                          needs.width(), needs, 50, comm);
  Outcome o;
  advance(run, steps / 2, dt, o);
  if (!path.empty()) run.save_checkpoint(path);
  advance(run, steps - steps / 2, dt, o);
  o.state = run.state_hash();
  if (n == 1) o.intact = run.local().bonds().count_intact();
  const CrackLog log = run.cracks();
  o.cracks = crack_hash(log), o.breaks = log.size();
  o.energy = run.energy();
  return o;
}

/// Whether two ledgers agree to rounding: every term within 1e-9 of the turnover (the sum of
/// every term's magnitude). The same terms summed in other orders (other ranks, other
/// re-assemblies): n eps of the turnover for n <= 1e6 terms is 1e-10.
bool ledgers_agree(const EnergyLedger& a, const EnergyLedger& b, std::string& why) {
  const double ta[] = {a.kinetic(),          a.potential,          a.bond_elastic,
                       a.contact_elastic,    a.work_driven,        a.work_body,
                       a.dissipated_damping, a.dissipated_viscous, a.dissipated_friction,
                       a.released_by_breaks};
  const double tb[] = {b.kinetic(),          b.potential,          b.bond_elastic,
                       b.contact_elastic,    b.work_driven,        b.work_body,
                       b.dissipated_damping, b.dissipated_viscous, b.dissipated_friction,
                       b.released_by_breaks};
  double turnover = 0, worst = 0;
  for (int k = 0; k < 10; ++k) turnover += std::abs(ta[k]);
  int at = -1;
  for (int k = 0; k < 10; ++k)
    if (std::abs(ta[k] - tb[k]) > worst) worst = std::abs(ta[k] - tb[k]), at = k;
  char line[160];
  std::snprintf(line, sizeof line, "largest difference %.3g J (term %d) of a turnover of %.6g J",
                worst, at, turnover);
  why = line;
  return turnover > 0 && worst <= 1e-9 * turnover;
}

/// The restart of path on comm, its remaining steps, its outcome (loads: from the half way hash).
template <class Sim, class Make>
Outcome restarted(const ParticleStore<double>& p, Make make, const domain::HaloNeeds& needs,
                  int steps, double dt, const std::string& path, std::uint64_t loads_half,
                  MPI_Comm comm) {
  auto run = mpi::BondedRun<Sim>::from_checkpoint(
      path, make, domain::Decomposition::rcb(p.x, mpi::size_of(comm)), needs.width(), needs, 50,
      comm);
  Outcome o;
  o.loads = loads_half;
  advance(*run, steps - steps / 2, dt, o);
  o.state = run->state_hash();
  const CrackLog log = run->cracks();
  o.cracks = crack_hash(log), o.breaks = log.size();
  o.energy = run->energy();
  return o;
}

std::string hex(std::uint64_t h) {
  char b[24];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

/// The checks of one scene: the one-rank run on every rank, then the whole communicator on 1
/// and 2 threads, a checkpoint and its restarts.
template <class Sim, class Make>
void scene_checks(const char* name, const ParticleStore<double>& p,
                  const typename Sim::bond_type::store_type& bonds, Make make,
                  const domain::HaloNeeds& needs, int steps, double dt) {
  const MPI_Comm comm = MPI_COMM_WORLD;
  set_threads(1);
  const Outcome ref = distributed<Sim>(p, bonds, make, needs, steps, dt, MPI_COMM_SELF);
  Outcome half;  // the load hash half way, for the restarts
  {
    mpi::BondedRun<Sim> one(p, mpi::own_bonds(bonds, p, domain::Decomposition{}, 0), make,
                            domain::Decomposition{}, needs.width(), needs, 50, MPI_COMM_SELF);
    advance(one, steps / 2, dt, half);
  }
  for (const int threads : {1, 2}) {
    set_threads(threads);
    const std::string path = threads == 1 ? std::string(ICEDEM_TEST_OUTPUT_DIR) + "/" + name +
                                                "_np" + std::to_string(nranks) + ".ickp"
                                          : std::string{};
    const Outcome o = distributed<Sim>(p, bonds, make, needs, steps, dt, comm, path);
    const std::string line = std::string(name) + ": " + std::to_string(nranks) + " ranks x " +
                             std::to_string(threads) + " threads: state " + hex(o.state) +
                             ", loads " + hex(o.loads) + "; one rank " + hex(ref.state) + ", " +
                             hex(ref.loads);
    expect(o.state == ref.state, line + " (state)");
    expect(o.loads == ref.loads, line + " (structure loads)");
    std::string why;
    expect(ledgers_agree(o.energy, ref.energy, why), line + " (energy ledger: " + why + ")");
    if (me == 0 && threads == 1) std::printf("  energy ledgers agree: %s\n", why.c_str());
    expect(me != 0 || (o.cracks == ref.cracks && o.breaks == ref.breaks),
           line + " (crack log: " + std::to_string(o.breaks) + " events, one rank " +
               std::to_string(ref.breaks) + ")");
    if (me == 0) std::printf("%s\n", line.c_str());
    if (!path.empty()) {
      // the checkpoint restarts on rank 0 alone and on the others, and continues bit for bit
      MPI_Comm part;
      MPI_Comm_split(comm, me == 0 ? 0 : 1, me, &part);
      for (const bool alone : {true, false}) {
        if (alone != (me == 0) && nranks > 1) continue;
        if (!alone && nranks == 1) continue;
        const Outcome a = restarted<Sim>(p, make, needs, steps, dt, path, half.loads, part);
        const std::string l2 = std::string(name) + ": restart of a " + std::to_string(nranks) +
                               "-rank checkpoint on " + std::to_string(mpi::size_of(part)) +
                               " ranks: state " + hex(a.state) + ", loads " + hex(a.loads);
        expect(a.state == ref.state, l2 + " (state)");
        expect(a.loads == ref.loads, l2 + " (structure loads)");
        expect(mpi::rank_of(part) != 0 || a.cracks == ref.cracks, l2 + " (crack log)");
        std::string why2;
        expect(ledgers_agree(a.energy, ref.energy, why2), l2 + " (energy ledger: " + why2 + ")");
        if (mpi::rank_of(part) == 0) std::printf("%s\n", l2.c_str());
      }
      MPI_Comm_free(&part);
    }
  }
  set_threads(max_threads());
}

// ---------------------------------------------------------------- the plate
using mpi_scenes::make_plate, mpi_scenes::plate_spec, mpi_scenes::PlateSim;

void plate_checks() {
  const auto spec = plate_spec();
  const auto p = scene::plate::particles(spec);
  auto setup = make_plate(p);
  setup.bond_touching();
  const auto ids = mpi::own_bonds(setup.bonds(), p, domain::Decomposition{}, 0);
  const int steps = 1200;
  const double dt = spec.dt;
  // the plain Simulation (the by-bond and by-pair sums), one rank: the same bits
  auto plain = make_plate(p);
  plain.bonds() = ids.store;
  plain.invalidate();
  plain.options().bond_sum_order = BondSumOrder::by_bond;
  plain.options().contact_sum_order = ContactSumOrder::by_pair;
  set_threads(1);
  index_t most = 0;
  for (int k = 0; k < steps; ++k) {
    plain.step(dt);
    most = std::max(most, plain.active_contacts());
  }
  const index_t intact = plain.bonds().count_intact();
  expect(intact < ids.store.size() - 20, "plate: " + std::to_string(intact) + " of " +
                                             std::to_string(ids.store.size()) +
                                             " bonds intact; want breaks");
  expect(most > 10, "plate: at most " + std::to_string(most) + " contacts; want contacts");
  const domain::HaloNeeds needs{0.101, 0.1, 0.01};
  const Outcome one =
      distributed<PlateSim>(p, ids.store, make_plate, needs, steps, dt, MPI_COMM_SELF);
  expect(one.state == plain.state_hash(),
         "plate: one rank " + hex(one.state) + ", the plain Simulation " + hex(plain.state_hash()));
  std::string why;
  expect(ledgers_agree(one.energy, plain.energy(), why),
         "plate: the one-rank ledger is not the plain Simulation's: " + why);
  if (me == 0)
    std::printf(
        "plate: one-rank ledger against the plain Simulation's: %s; balance error %.3g "
        "J of %.4g J in\n",
        why.c_str(), plain.energy().total(), plain.energy().work_in());
  expect(one.cracks == crack_hash(plain.cracks()) && one.breaks == plain.cracks().size(),
         "plate: the one-rank crack log (" + std::to_string(one.breaks) +
             " events) is not the plain Simulation's (" + std::to_string(plain.cracks().size()) +
             ")");
  if (me == 0)
    std::printf(
        "plate: %d of %d bonds intact after %d steps, up to %d contacts; plain "
        "Simulation %s\n",
        static_cast<int>(intact), static_cast<int>(ids.store.size()), steps, static_cast<int>(most),
        hex(plain.state_hash()).c_str());
  scene_checks<PlateSim>("plate", p, ids.store, make_plate, needs, steps, dt);
}

// ---------------------------------------------------------------- the floating cone
using ConeSim = scene::IceSim<NoDamping>;
scene::LevelIce ice() {
  scene::LevelIce s;
  s.mc.tensile_strength = s.mc.shear_strength = 0.2e6;  // weak: it breaks within 4 cm of travel
  s.bp.scatter.kind = StrengthScatter::Kind::normal;
  s.bp.scatter.spread = 0.1;
  return s;
}
ConeSim make_cone(ParticleStore<double> p) {
  const auto s = ice();
  auto so = s.so;
  so.track_energy = true;
  ConeSim sim(std::move(p), LinearContact<double>(s.ice_ice),
              scene::IceBond(s.bp, MohrCoulomb<double>(s.mc)), CellList{}, s.water(), NoDamping{},
              VelocityVerlet{}, so);
  sim.add_structure(scene::ConeGeometry{}.at(0, 0), LinearContact<double>(s.ice_steel), "cone");
  return sim;
}

void cone_checks() {
  const auto s = ice();
  // the front spheres just clear of the cone at the start (their centres d / 2 behind the edge)
  const double front = -s.contact_radius(scene::ConeGeometry{}) + 0.02;
  const auto p = scene::floating_sheet(s, front, 0, 1.6, 1.2);
  auto setup = make_cone(p);
  setup.bond_touching();
  setup.initialize();  // draws the strength scatter (bond fields: they travel with the bonds)
  const auto ids = mpi::own_bonds(setup.bonds(), p, domain::Decomposition{}, 0);
  const double dt = 0.05 * scene::contact_times(s).shortest();
  const int steps = 4000;
  const domain::HaloNeeds needs{0.101, 0.1, 0.01};
  set_threads(1);
  Outcome one = distributed<ConeSim>(p, ids.store, make_cone, needs, steps, dt, MPI_COMM_SELF);
  if (me == 0)
    std::printf(
        "cone: %d spheres, %d bonds (%d intact at the end), dt %.3g s, %d steps, peak "
        "|Fx| %.4g N\n",
        static_cast<int>(p.size()), static_cast<int>(ids.store.size()),
        static_cast<int>(one.intact), dt, steps, one.peak);
  expect(one.peak > 100, "cone: the peak load " + std::to_string(one.peak) + " N; want contact");
  scene_checks<ConeSim>("cone", p, ids.store, make_cone, needs, steps, dt);

  // open boundaries: the inflow's edge set 0.99 of a period behind the guided column (a period
  // enters after 1 mm of drift, ~100 steps), the outflow's lane 0.5 m either side of the centre
  // line (the sheet is 1.2 m wide: its outer rows leave at the first step)
  auto in = scene::SheetInflow::of(setup, s.sheet.lattice, s.d, s.v);
  in.x_in -= 0.99 * in.period;
  const scene::SheetOutflow out{10.0, 0.0, 0.5};
  auto open_run = [&](MPI_Comm comm, long long& moved, std::size_t& n_end) {
    const int n = mpi::size_of(comm), r = mpi::rank_of(comm);
    const auto d = domain::Decomposition::rcb(p.x, n);
    mpi::BondedRun<ConeSim> run(mpi::share_of(p, ids.store, d, r).particles,
                                mpi::own_bonds(ids.store, p, d, r), make_cone, d, needs.width(),
                                needs, 50, comm);
    Outcome o;
    moved = 0;
    for (int k = 0; k < steps / 2; ++k) {
      advance(run, 1, dt, o);
      moved += mpi::apply_open_boundaries(run, in, out);
    }
    o.state = run.state_hash();
    n_end = static_cast<std::size_t>(run.gathered().size());
    o.energy = run.energy();
    return o;
  };
  long long moved_one = 0, moved = 0;
  std::size_t n_one = 0, n_all = 0;
  const Outcome ref = open_run(MPI_COMM_SELF, moved_one, n_one);
  const Outcome all = open_run(MPI_COMM_WORLD, moved, n_all);
  const std::string line = "cone, open boundaries: " + std::to_string(nranks) + " ranks: state " +
                           hex(all.state) + ", loads " + hex(all.loads) + ", " +
                           std::to_string(moved) + " spheres in and out; one rank " +
                           hex(ref.state) + ", " + hex(ref.loads) + ", " +
                           std::to_string(moved_one);
  expect(all.state == ref.state && all.loads == ref.loads && moved == moved_one, line);
  // a period entered (a sheet row of 12 spheres x 2 layers) and the outer rows left
  expect(me != 0 || (moved_one > 24 && n_one != static_cast<std::size_t>(p.size())),
         line + ": want ice in and out (" + std::to_string(n_one) + " spheres at the end, " +
             std::to_string(p.size()) + " at the start)");
  std::string why;
  expect(ledgers_agree(all.energy, ref.energy, why), line + " (energy ledger: " + why + ")");
  expect(all.energy.carried_in != 0, line + ": nothing carried in or out in the ledger");
  if (me == 0) std::printf("%s; %zu spheres at the end\n", line.c_str(), n_one);
}
}  // namespace

int main(int argc, char** argv) {
  mpi_check::start(argc, argv);
  try {
    plate_checks();
    cone_checks();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: exception: %s\n", me, e.what());
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
  return mpi_check::finish();
}
