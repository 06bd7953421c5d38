#pragma once
// Level ice afloat against structures (Di et al. 2017, section 4): the scene the cone and
// multi-leg programs share, as library calls.
//
// - LevelIce: the ice, the water, the bonds, the contacts and the numerics of a floating sheet;
// - floating_sheet(): a level-ice sheet of cells (mass, buoyancy and drag of the lattice cell
//   each sphere stands for) in floating equilibrium, drifting at v, its upstream column guided
//   (pushed at v, free to heave and pitch: the far ice field);
// - IceSim / make_ice_sim(): the simulation (ParallelBond + MohrCoulomb, LinearContact, CellList,
//   CellWater, VelocityVerlet) with every touching pair bonded; with_damping() picks the null
//   damping policy unless local damping is asked for, with_bond_state() the bonds' load type
//   (double, or float: mixed precision);
// - ConeGeometry: an upward-breaking cone and the radius a floating sheet meets;
// - settled_time(), iso_numbers(): when a structure's statistics start, and ISO 19906 for the
//   same inputs;
// - run_recorded(): the time loop with the load recorder and an optional frame series.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "../analysis/ice_load.hpp"
#include "../analysis/iso19906.hpp"
#include "../analysis/load_recorder.hpp"
#include "../bond/parallel_bond.hpp"
#include "../broadphase/cell_list.hpp"
#include "../contact/linear.hpp"
#include "../forces/damping.hpp"
#include "../forces/water.hpp"
#include "../geometry/profile.hpp"
#include "../io/frame_series.hpp"
#include "../particles/packing.hpp"
#include "../sim/simulation.hpp"
#include "../sim/timestep_pick.hpp"

namespace icedem::scene {

/// An upward-breaking cone (geom::upward_cone); lengths in metres, the angle in degrees.
struct ConeGeometry {
  double alpha_deg = 60, D = 1, DT = 0.4, depth = 0.5, leg = 1.5;
  [[nodiscard]] geom::Profile<double> at(double x, double y) const {
    return geom::upward_cone<double>(D, alpha_deg, DT, depth, leg, x, y);
  }
  /// The cone's radius at the sheet's draft h rho_i / rho_w (an upward cone widens downward):
  /// the widest part of the cone a floating sheet of thickness h can touch.
  [[nodiscard]] double contact_radius(double h, double rho_i, double rho_w) const {
    return 0.5 * D + h * rho_i / rho_w / std::tan(alpha_deg * pi / 180.0);
  }
};

/// A floating level-ice sheet's physics and numerics (SI units).
struct LevelIce {
  double h = 0.2;         ///< ice thickness [m]
  double d = 0.1;         ///< particle diameter [m]
  double v = 0.8;         ///< drift speed along +x [m/s]
  double rho_i = 920;     ///< ice density [kg/m^3]
  double rho_w = 1025;    ///< water density [kg/m^3]
  pack::SheetSpec sheet;  ///< lattice, jitter, radius scatter, seed (size: floating_sheet)
  ParallelBondParams bp;  ///< bonds
  MohrCoulomb<double>::params mc{};
  LinearContact<double>::params ice_ice{}, ice_steel{};  ///< sphere-sphere, sphere-structure
  WaterParams<double> wp;                                ///< water (density, drag, current)
  double damping = 0;            ///< Cundall local damping alpha (0: the null policy)
  bool mixed_precision = false;  ///< bond loads kept in float between steps (IceSim<D, float>)
  SimulationOptions so;          ///< numerics (skin, energy ledger, guard's coordination)
  /// The widest radius of a cone the sheet meets.
  [[nodiscard]] double contact_radius(const ConeGeometry& c) const {
    return c.contact_radius(h, rho_i, rho_w);
  }
  /// The cell each sphere of the sheet stands for (physics.md 6): its mass rho_i A_c H_c, its
  /// buoyancy and its drag are the cell's.
  [[nodiscard]] pack::LatticeCell cell() const { return pack::sheet_cell(sheet.lattice, d, h); }
  /// The mass of one sphere of the sheet: its cell's [kg].
  [[nodiscard]] double particle_mass() const { return rho_i * cell().volume(); }
  /// The water's gravity, cell buoyancy and cell drag for this sheet.
  [[nodiscard]] CellWater<double> water() const {
    const auto c = cell();
    return make_cell_water(wp, c.plan_area, c.height, c.face_x, c.face_y);
  }
};

template <class State = double>
using IceBondOf = ParallelBond<double, MohrCoulomb<double>, State>;
using IceBond = IceBondOf<double>;
template <class Damping, class State = double>
using IceSim = Simulation<double, LinearContact<double>, IceBondOf<State>, CellList,
                          CellWater<double>, Damping, VelocityVerlet>;

/// The sheet: level ice of length x width, its downstream edge at x_front, centred on y_centre,
/// each sphere with its cell's mass (LevelIce::cell()), in floating equilibrium (bisection on
/// the vertical offset until the cells' buoyancy equals their weight: exact for the discrete
/// sheet), drifting at v along +x. Its upstream column (x < x_min + d / 2) is guided: held at
/// the drift speed horizontally, free to heave and pitch (the far ice field pushes, it does not
/// clamp). *driven receives that column's size.
inline ParticleStore<double> floating_sheet(const LevelIce& s, double x_front, double y_centre,
                                            double length, double width,
                                            index_t* driven = nullptr) {
  pack::SheetSpec sp = s.sheet;
  sp.thickness = s.h;
  sp.diameter = s.d;
  sp.length = length;
  sp.width = width;
  sp.x0 = x_front - length;
  auto pk = pack::level_ice<double>(sp);
  ParticleStore<double> ps;
  ps.append(pk.positions, pk.radii, s.rho_i);
  ps.x.row(1).array() += y_centre;
  const double m = s.particle_mass();
  for (index_t i = 0; i < ps.size(); ++i) ps.set_mass(i, m);
  {
    const auto w = s.water();
    const auto& b = std::get<CellBuoyancy<double>>(w.forces);
    const double weight = m * static_cast<double>(ps.size()) * s.wp.g;
    auto lift = [&](double dz) {
      double f = 0;
      for (index_t i = 0; i < ps.size(); ++i) f += b.force(ps.x(2, i) + dz);
      return f - weight;
    };
    double lo = -s.h - s.d, hi = s.h + s.d;
    for (int it = 0; it < 100; ++it) ((lift(0.5 * (lo + hi)) > 0) ? lo : hi) = 0.5 * (lo + hi);
    ps.x.row(2).array() += 0.5 * (lo + hi);
  }
  const double xmin = ps.x.row(0).minCoeff();
  index_t n = 0;
  for (index_t i = 0; i < ps.size(); ++i) {
    ps.v(0, i) = s.v;  // the whole sheet drifts
    if (ps.x(0, i) < xmin + 0.5 * s.d) {
      ps.set_guided(i, s.v, 0);
      ++n;
    }
  }
  if (driven) *driven = n;
  return ps;
}

/// The durations of the scene's contacts (physics.md 7): sphere on sphere (effective mass
/// m / 2) and sphere on a rigid structure (m), with the cell's mass m.
struct ContactTimes {
  double ice_ice = 0, ice_structure = 0;
  [[nodiscard]] double shortest() const { return std::min(ice_ice, ice_structure); }
  [[nodiscard]] const char* shortest_mode() const {
    return ice_structure <= ice_ice ? "ice-structure contact" : "ice-ice contact";
  }
};
inline ContactTimes contact_times(const LevelIce& s) {
  const double m = s.particle_mass();
  return {LinearContact<double>(s.ice_ice).contact_time(0.5 * m),
          LinearContact<double>(s.ice_steel).contact_time(m)};
}

/// The scene's simulation of the particles ps, with no bonds yet (a distributed run's rank, whose
/// bonds come with its particles: mpi::BondedRun's factory); add the structures to it.
template <class Damping, class State = double>
IceSim<Damping, State> ice_sim(const LevelIce& s, ParticleStore<double> ps, Damping damping) {
  return IceSim<Damping, State>(std::move(ps), LinearContact<double>(s.ice_ice),
                                IceBondOf<State>(s.bp, MohrCoulomb<double>(s.mc)), CellList{},
                                s.water(), damping, VelocityVerlet{}, s.so);
}

/// The simulation of a sheet (every touching pair bonded); add the structures to it.
/// State: the type the bonds keep their loads in (double, or float: mixed precision).
template <class Damping, class State = double>
std::unique_ptr<IceSim<Damping, State>> make_ice_sim(const LevelIce& s, ParticleStore<double> ps,
                                                     Damping damping) {
  auto sim =
      std::make_unique<IceSim<Damping, State>>(ice_sim<Damping, State>(s, std::move(ps), damping));
  sim->bond_touching();
  return sim;
}

/// Calls f(NoDamping{}) or f(LocalDamping(alpha)): no damping policy at all unless asked for
/// (a null policy costs nothing).
template <class F>
auto with_damping(double alpha, F&& f) {
  if (alpha > 0) return f(LocalDamping(alpha));
  return f(NoDamping{});
}
/// Calls f(std::type_identity<float>{}) when the bonds keep their loads in float (mixed
/// precision), f(std::type_identity<double>{}) otherwise.
template <class F>
auto with_bond_state(bool mixed, F&& f) {
  if (mixed) return f(std::type_identity<float>{});
  return f(std::type_identity<double>{});
}
/// Calls f(damping, state) with the scene's damping policy and bond-state tag (both above).
template <class F>
auto with_ice_policies(const LevelIce& s, F&& f) {
  return with_bond_state(s.mixed_precision, [&](auto state) {
    return with_damping(s.damping, [&](auto damping) { return f(damping, state); });
  });
}

/// When a structure's statistics start: the sheet edge reaches it (gap / v after the start,
/// plus travel / v for a structure that far downstream of the first one), and the first impact
/// of the square-cut edge (the sheet's first 2 h of travel) has passed: it is an artefact of
/// the start, not a breaking cycle.
inline double settled_time(const LevelIce& s, double gap, double travel = 0) {
  return (gap + travel) / s.v + 2 * s.h / s.v;
}

/// ISO 19906 (Croasdale, Ralston) and the IEC breaking-frequency band for the same inputs, one
/// cone in level ice (narrow cone, D / h < 30: the broken ice clears, no rubble to push or lift).
struct IsoNumbers {
  iso::CroasdaleTerms croasdale;
  iso::RalstonTerms ralston;
  iso::FrequencyBand band;
};
inline IsoNumbers iso_numbers(const LevelIce& s, const ConeGeometry& cone, double sigma_f,
                              double E) {
  iso::ConeIceInput in;
  in.h = s.h;
  in.D = cone.D;
  in.D_T = cone.DT;
  in.alpha = cone.alpha_deg;
  in.mu = s.ice_steel.friction;
  in.mu_i = s.ice_ice.friction;
  in.sigma_f = sigma_f;
  in.E = E;
  in.rho_i = s.rho_i;
  in.rho_w = s.rho_w;
  in.h_r = s.h;  // ride-up thickness = the level ice thickness (narrow cone: no rubble pile)
  in.e = 0.0;
  // the rubble terms are off, so the rubble slope angle enters only the input check (theta <=
  // alpha): keep the default 40 deg where the cone allows it
  in.theta = std::min(in.theta, cone.alpha_deg);
  iso::CroasdaleOptions co;
  co.pushing = false;
  co.lifting = false;
  return {iso::croasdale(in, co), iso::ralston(in, {}), iso::breaking_frequency_band(s.v, s.h)};
}

/// Steps per load sample: `requested`, or as many as make 1 ms when 0.
inline std::int64_t sample_interval(double dt, std::int64_t requested) {
  if (requested > 0) return requested;
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(1e-3 / dt)));
}

/// What run_recorded measured. vmax and energy_start span the whole run: a checkpoint carries
/// them (state() / restore()) so that a restarted run reports what an uninterrupted one would.
struct RunResult {
  double wall_s = 0;  ///< of this process's part of the run
  double vmax = 0;    ///< fastest free particle at the samples [m/s]
  double energy_balance_error = 0;
  EnergyLedger energy_start, energy_end;  ///< the ledger before the first and after the last step
  /// The books at the end: the ledger e, and how far its total drifted from the start's, over
  /// the turnover (what was dissipated, worked in and carried in).
  void close_books(const EnergyLedger& e) {
    energy_end = e;
    const double turnover = e.dissipated() + std::abs(e.work_in()) + std::abs(e.carried_in);
    energy_balance_error =
        turnover > 0 ? std::abs(e.total() - energy_start.total()) / turnover : 0.0;
  }
  [[nodiscard]] std::string state() const {
    std::string b(sizeof vmax + sizeof energy_start, '\0');
    std::memcpy(b.data(), &vmax, sizeof vmax);
    std::memcpy(b.data() + sizeof vmax, &energy_start, sizeof energy_start);
    return b;
  }
  void restore(const std::string& b) {
    // a record written before the ledger had carried_in (its last member) is one double short
    const std::size_t full = sizeof vmax + sizeof energy_start, old = full - sizeof(double);
    if (b.size() != full && b.size() != old)
      throw InputError("run record: " + std::to_string(b.size()) + " bytes, expected " +
                       std::to_string(full));
    energy_start = EnergyLedger{};
    std::memcpy(&vmax, b.data(), sizeof vmax);
    std::memcpy(&energy_start, b.data() + sizeof vmax, b.size() - sizeof vmax);
  }
};

/// The time loop up to step `steps`: steps of dt, loads accumulated every step and sampled
/// every `every` steps, frames when the series is given, progress(sim) after every step, then
/// between(sim) when given (open boundaries: particles added or removed between steps). A run
/// restored from a checkpoint (resumed: r and rec restored from its payload) first completes
/// the step the checkpoint was written in (the checkpoint is taken inside the step, before the
/// records of it and before between), then goes on: the records, the frames and r come out as
/// an uninterrupted run's.
template <class Sim, class Progress>
void run_recorded(Sim& sim, std::int64_t steps, double dt, std::int64_t every,
                  load::LoadRecorder& rec, io::FrameSeries<Sim>* frames, Progress&& progress,
                  RunResult& r, bool resumed = false,
                  const std::function<void(Sim&)>& between = {}) {
  // a simulation restored from a checkpoint is initialized already and goes on from the step
  // it holds: initializing it again would rebuild its neighbour lists
  if (!sim.initialized()) sim.initialize();
  auto after_step = [&](std::int64_t st) {
    rec.accumulate(sim);
    if (st % every == 0) {
      rec.sample(sim);
      // the fastest free particle (stability: nothing may be flung off)
      const auto& p = sim.particles();
      for (index_t i = 0; i < p.size(); ++i)
        if (p.motion[static_cast<std::size_t>(i)] == Motion::free)
          r.vmax = std::max(r.vmax, p.v.col(i).norm());
    }
    if (frames) frames->maybe(sim);
  };
  if (resumed) {
    after_step(sim.steps());
    if (between) between(sim);
  } else {
    r.vmax = 0;
    r.energy_start = sim.energy();
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t st = sim.steps() + 1; st <= steps; ++st) {
    sim.step(dt);
    after_step(st);
    progress(sim);
    if (between) between(sim);
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rec.close();
  r.close_books(sim.energy());
}

}  // namespace icedem::scene
