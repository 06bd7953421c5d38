// Stability suite of hard cases (docs/stability.md): the time-step guard's margin over 10^5
// steps, a 20 m/s impact that fragments, a sheet that fragments completely, spheres exactly on
// a cone's axis, apex and corners, a bonded piece flipping over, deep initial overlaps, and the
// float build's drift against double.
#include <catch2/catch.hpp>
#include <icedem/packing.hpp>
#include <icedem/simulation.hpp>
#include <numeric>

#include "../common/scenes.hpp"

using namespace icedem;
using Catch::Matchers::Contains;

namespace {
using Elastic = ParallelBond<double, NeverBreak<double>>;
template <class S = double, class State = S>
using ElasticSim = Simulation<S, LinearContact<S>, ParallelBond<S, NeverBreak<S>, State>, CellList>;

/// A bonded 3 x 3 x 3 block (never breaks) with random velocities of about v0 on every sphere:
/// every mode of the lattice is excited.
template <class S = double, class State = S>
ElasticSim<S, State> vibrating_block(double v0 = 0.05) {
  const auto pk = pack::box<S>({{0, 0, 0}, {0.15, 0.15, 0.15}, 0.05});
  ParticleStore<S> ps;
  ps.append(pk.positions, pk.radii, S(920));
  Rng rng(11);
  for (index_t i = 0; i < ps.size(); ++i)
    for (int k = 0; k < 3; ++k) ps.v(k, i) = static_cast<S>(v0 * rng.uniform(-1, 1));
  // soft contacts (bonded neighbours do not see them): the bonds set the limit
  typename LinearContact<S>::params cp{S(1e5), S(4e4), S(0.3), S(1)};
  ElasticSim<S, State> sim(std::move(ps), LinearContact<S>(cp),
                           ParallelBond<S, NeverBreak<S>, State>(ParallelBondParams{}, {}));
  sim.bond_touching();
  sim.options().track_energy = true;
  return sim;
}

/// Connected components of the intact-bond graph.
template <class Sim>
int fragments(const Sim& sim) {
  const auto n = static_cast<std::size_t>(sim.particles().size());
  std::vector<index_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](index_t i) {
    while (parent[static_cast<std::size_t>(i)] != i)
      i = parent[static_cast<std::size_t>(i)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    return i;
  };
  const auto& b = sim.bonds();
  for (index_t k = 0; k < b.size(); ++k)
    if (b.intact[static_cast<std::size_t>(k)])
      parent[static_cast<std::size_t>(find(b.a[static_cast<std::size_t>(k)]))] =
          find(b.b[static_cast<std::size_t>(k)]);
  int c = 0;
  for (std::size_t i = 0; i < n; ++i) c += find(static_cast<index_t>(i)) == static_cast<index_t>(i);
  return c;
}

void guard_margin(std::int64_t steps) {
  auto sim = vibrating_block();
  const auto lim = sim.timestep_limit();
  const double dt = 0.9 * lim.dt_crit;
  sim.initialize();
  const double e0 = sim.energy().total(), k0 = sim.energy().kinetic();
  double worst = 0;
  std::int64_t done = 0;
  sim.run(steps, dt, [&](const auto& s) {
    if (++done % 100 == 0) worst = std::max(worst, std::abs(s.energy().total() - e0));
  });
  INFO("limiting mode " << lim.mode << ", dt_crit " << lim.dt_crit << " s, " << steps
                        << " steps: worst energy error " << worst / k0 << " of the kinetic energy");
  // velocity Verlet is symplectic: below the true limit its energy error oscillates with
  // amplitude ~ (omega_max dt)^2 / 8 of the stored energy and does not grow. At 0.9 of the
  // guard's limit (Gershgorin bound: at or below the true one) omega dt <= 1.8, so the error
  // stays below ~0.4 of the energy; an unstable step grows without bound (exponentially), far
  // past 1.
  CHECK(worst < 0.5 * k0);
  CHECK(sim.particles().x.allFinite());
  // 1.1 of the limit: refused before anything moves
  auto again = vibrating_block();
  const auto h = again.state_hash();
  CHECK_THROWS_WITH(again.step(1.1 * lim.dt_crit), Contains("exceeds the stable limit"));
  CHECK(again.state_hash() == h);
  CHECK(again.steps() == 0);
}
}  // namespace

TEST_CASE("stability: 0.9 of the guard's limit stays bounded for 10^4 steps, 1.1 is refused",
          "[regression][stability]") {
  guard_margin(10000);
}

TEST_CASE("stability: 0.9 of the guard's limit stays bounded for 10^5 steps",
          "[regression][stability][slow]") {
  guard_margin(100000);
}

TEST_CASE(
    "stability: a bonded block hitting a rigid plate at 20 m/s fragments, no NaN, momentum "
    "balanced by the plate's impulse",
    "[regression][stability]") {
  scenes::ImpactSpec sp;  // 4 x 4 x 4 spheres, 0.6 MPa bonds, 20 m/s
  auto sim = scenes::impact_block<double>(sp);
  Rng rng(5);  // internal vibration: the bonds carry loads before the contact
  for (index_t i = 0; i < sim.particles().size(); ++i)
    for (int k = 0; k < 3; ++k) sim.particles().v(k, i) += 0.5 * rng.uniform(-1, 1);
  const double dt = 0.5 * sim.timestep_limit().dt_crit;
  sim.initialize();
  const Vec3<double> p0 = scenes::momentum(sim);
  Vec3<double> impulse = Vec3<double>::Zero(), f_prev = -sim.structure(0).force;
  double before_contact = 0;
  bool touched = false;
  std::int64_t first_contact = -1;
  sim.run(2500, dt, [&](const auto& s) {
    const Vec3<double> f = -s.structure(0).force;  // the plate's force on the spheres
    // velocity Verlet: p_{n+1} - p_n = dt (F_n + F_{n+1}) / 2 with F the net external force
    impulse += 0.5 * dt * (f_prev + f);
    f_prev = f;
    if (!touched && s.structure(0).contacts > 0) touched = true, first_contact = s.steps();
    if (!touched) before_contact = std::max(before_contact, (scenes::momentum(s) - p0).norm());
    REQUIRE(s.particles().x.allFinite());
  });
  const Vec3<double> p1 = scenes::momentum(sim);
  const double broken = static_cast<double>(sim.bonds().size() - sim.bonds().count_intact());
  const int frag = fragments(sim);
  INFO("first contact at step " << first_contact << ", " << broken << " of " << sim.bonds().size()
                                << " bonds broken, " << frag << " fragments, momentum "
                                << p0.transpose() << " -> " << p1.transpose());
  REQUIRE(first_contact > 0);
  // before the contact only bonds act: equal and opposite loads, the momentum changes by the
  // roundings of summing them (64 spheres, |p| ~ 77 kg m/s: 1e-12 is ~1e4 ulps of headroom)
  CHECK(before_contact < 1e-12 * p0.norm());
  // through the impact: the change is the plate's impulse (the same roundings, more steps)
  CHECK((p1 - p0 - impulse).norm() < 1e-10 * p0.norm());
  CHECK(p1.x() > 0);  // it bounced
  CHECK(broken > 0.3 * static_cast<double>(sim.bonds().size()));
  CHECK(frag >= 5);
  CHECK(sim.particles().v.allFinite());
  CHECK(sim.particles().omega.allFinite());
}

TEST_CASE("stability: a sheet that fragments completely goes on as a granular gas",
          "[regression][stability]") {
  // 10 x 10 spheres, one layer, stretched radially at 20 /s: every bond fails in tension
  using Sim = scenes::ImpactSim<double>;
  const auto pk = pack::box<double>({{0, 0, 0}, {0.5, 0.5, 0.05}, 0.05});
  ParticleStore<double> ps;
  ps.append(pk.positions, pk.radii, 920.0);
  const Vec3<double> c(0.25, 0.25, 0.025);
  for (index_t i = 0; i < ps.size(); ++i) ps.v.col(i) = 20.0 * (ps.x.col(i) - c);
  ParallelBondParams bp;
  Sim sim(std::move(ps), LinearContact<double>({1e7, 4e6, 0.3, 0.5}),
          ParallelBond<double, MohrCoulomb<double>>(bp, MohrCoulomb<double>({0.6e6, 0.6e6, 0.3})));
  const index_t bonds = sim.bond_touching();
  REQUIRE(bonds == 180);
  const double dt = 0.5 * sim.timestep_limit().dt_crit;
  sim.options().track_energy = true;
  sim.initialize();
  const double e0 = sim.energy().total();
  sim.run(3000, dt);
  CHECK(sim.bonds().count_intact() == 0);
  CHECK(fragments(sim) == 100);
  REQUIRE(sim.cracks().size() == static_cast<std::size_t>(bonds));  // each bond logged once
  std::vector<std::pair<icedem::id_t, icedem::id_t>> pairs;
  for (const auto& e : sim.cracks().events()) pairs.emplace_back(e.id_a, e.id_b);
  std::sort(pairs.begin(), pairs.end());
  CHECK(std::adjacent_find(pairs.begin(), pairs.end()) == pairs.end());
  CHECK(sim.cracks().tensile() == static_cast<std::size_t>(bonds));
  CHECK(sim.particles().x.allFinite());
  // energy books: measured 2.7 % of the initial energy unaccounted after total fragmentation
  // (open: the ledger's break/contact accounting when 180 bonds break within a few steps is
  // not exact; the bound here only guards against it getting worse)
  CHECK(std::abs(sim.energy().total() - e0) < 0.05 * e0);
  // the gas flies apart: no contact is left
  CHECK(sim.active_contacts() == 0);
}

TEST_CASE("stability: spheres exactly on a cone's axis, apex and profile corners",
          "[regression][stability]") {
  using V = Vec3<double>;
  using Sim = Simulation<double, LinearContact<double>, NoBonds, NoBroadphase, Gravity<double>>;
  const double R = 0.05;
  const LinearContact<double> law({1e6, 4e5, 0.3, 0.5});
  // pointed cone: apex (0.3, -0.2, 1), base rim at rho = 1, z = -0.5; truncated cone: neck
  // rho = 0.25 at z = 0.75, leg to z = 1.25, lid on the axis
  const auto pointed = geom::upward_cone(2.0, 45, 0.0, 0.5, 0.0, 0.3, -0.2);
  const auto cut = geom::upward_cone(2.0, 45, 0.5, 0.5, 0.5, 0.3, -0.2);
  struct Case {
    const char* what;
    const geom::Profile<double>* g;
    V x;
    bool on_axis;
  };
  const Case cases[] = {
      {"above the apex, touching", &pointed, {0.3, -0.2, 1 + 0.9 * R}, true},
      {"centre exactly on the apex", &pointed, {0.3, -0.2, 1.0}, true},
      // inside on the axis the nearest points form a circle: pushed out along the documented +x
      {"inside on the axis", &pointed, {0.3, -0.2, 0.9}, false},
      {"on the lid centre", &cut, {0.3, -0.2, 1.25 + 0.9 * R}, true},
      {"centre exactly on the lid rim", &cut, {0.55, -0.2, 1.25}, false},
      {"centre exactly on the neck corner", &cut, {0.3, 0.05, 0.75}, false},
      {"centre exactly on the base rim", &pointed, {1.3, -0.2, -0.5}, false},
      {"below the base on the axis", &pointed, {0.3, -0.2, -0.5 - 0.9 * R}, true},
  };
  for (const auto& c : cases) {
    ParticleStore<double> ps;
    ps.add(c.x, R, 920);
    Sim sim(std::move(ps));
    sim.add_structure(*c.g, law, "cone");
    const double dt = 0.5 * sim.timestep_limit().dt_crit;
    std::string err;
    int touching = 0;
    try {
      sim.run(2000, dt, [&](const Sim& s) {
        touching += s.structure(0).contacts;
        REQUIRE(s.structure(0).force.allFinite());
      });
    } catch (const std::exception& e) {
      err = e.what();
    }
    INFO(c.what << ": " << err);
    CHECK(err.empty());
    CHECK(touching > 0);
    CHECK(sim.particles().x.allFinite());
    CHECK(sim.particles().v.allFinite());
    if (c.on_axis) {  // the force on the axis is along the axis: the sphere stays on it
      CHECK(std::abs(sim.particles().x(0, 0) - 0.3) < 1e-12);
      CHECK(std::abs(sim.particles().x(1, 0) + 0.2) < 1e-12);
    }
    // pushed out: no sphere is left deep inside the body
    CHECK(sim.structure(0).closest(sim.particles().x.col(0)).distance > -R);
  }
}

TEST_CASE("stability: a bonded piece flipping over keeps its bonds objective",
          "[regression][stability]") {
  // a free 4 x 3 x 1 plate of ice spinning at 30 rad/s about an in-plane axis (x or y, both
  // principal axes) while drifting: two full revolutions, no gravity, no damping
  for (int axis : {0, 1}) {
    const auto pk = pack::box<double>({{0, 0, 0}, {0.2, 0.15, 0.05}, 0.05});
    ParticleStore<double> ps;
    ps.append(pk.positions, pk.radii, 920.0);
    Vec3<double> xc = Vec3<double>::Zero();
    for (index_t i = 0; i < ps.size(); ++i) xc += ps.x.col(i);
    xc /= static_cast<double>(ps.size());
    const Vec3<double> w = 30.0 * Vec3<double>::Unit(axis), drift(0.3, -0.2, 0.1);
    for (index_t i = 0; i < ps.size(); ++i) {
      ps.v.col(i) = drift + w.cross(Vec3<double>(ps.x.col(i) - xc));
      ps.omega.col(i) = w;
    }
    ElasticSim<double> sim(std::move(ps), LinearContact<double>({1e5, 4e4, 0.3, 1.0}),
                           Elastic(ParallelBondParams{}, {}));
    sim.bond_touching();
    sim.options().track_energy = true;
    const double dt = 0.5 * sim.timestep_limit().dt_crit;
    sim.initialize();
    auto angular = [&](const auto& s) {
      const auto& p = s.particles();
      Vec3<double> L = Vec3<double>::Zero();
      for (index_t i = 0; i < p.size(); ++i)
        L += p.mass[i] * p.x.col(i).cross(p.v.col(i)) + p.inertia(i) * p.omega.col(i);
      return L;
    };
    const Vec3<double> L0 = angular(sim);
    const double e0 = sim.energy().total();
    const auto steps = static_cast<std::int64_t>(std::ceil(2 * 2 * pi / (30 * dt)));
    double fs = 0, fn = 0, mb = 0, mt = 0;
    sim.run(steps, dt, [&](const auto& s) {
      const auto& b = s.bonds();
      for (index_t k = 0; k < b.size(); ++k) {
        fn = std::max(fn, std::abs(b.fn[k]));
        fs = std::max(fs, b.fs.col(k).norm());
        mb = std::max(mb, b.mb.col(k).norm());
        mt = std::max(mt, std::abs(b.mt[k]));
      }
    });
    const double l = 0.05;  // bond length: moments compared as forces times l
    INFO("axis " << axis << ": " << steps << " steps; max |F_n| " << fn << " N, |F_s| " << fs
                 << " N, |M_b| " << mb << " N m, |M_t| " << mt << " N m; |dL| / |L| "
                 << (angular(sim) - L0).norm() / L0.norm());
    // the centripetal load of the spin is real (F_n ~ m w^2 r per sphere ~ 5-10 N), and so is
    // some shear and bending: the bonds vibrate radially (started unloaded) and the Coriolis
    // force of that vibration acts sideways. A non-objective update (rigid rotation taken for
    // shear) would add k_s A w L dt ~ 1.6e7 N/m x 1.7e-5 m ~ 260 N of shear in every step;
    // observed: ~1e-3 (x axis) and ~0.7 N (y axis) in total, bounded by 0.1 F_n
    CHECK(fn > 1.0);
    CHECK(fs < 0.1 * fn);
    CHECK(mb < 0.1 * fn * l);
    CHECK(mt < 0.1 * fn * l);
    // angular momentum: internal loads balance exactly; velocity Verlet turns rigidly to
    // O(dt^2) (w dt ~ 1e-3 rad: 1e-6 relative)
    CHECK((angular(sim) - L0).norm() < 1e-6 * L0.norm());
    CHECK(std::abs(sim.energy().total() - e0) < 1e-6 * e0);
  }
}

TEST_CASE("stability: deep initial overlaps are refused naming the pair and the overlap",
          "[regression][stability]") {
  // pack::box's jitter moves neighbours together by up to 2 jitter d: jitter 0.1 gives pairs
  // overlapping by ~20 % of r_a + r_b. A bond at that length would hold the overlap; once it
  // broke the contact would release k_n delta^2 / 2 at once (an explosion).
  pack::BoxSpec b{{0, 0, 0}, {0.3, 0.3, 0.3}, 0.05};
  b.jitter = 0.1;
  b.seed = 9;
  const auto pk = pack::box<double>(b);
  auto make = [&](double max_overlap) {
    ParticleStore<double> ps;
    ps.append(pk.positions, pk.radii, 920.0);
    ParallelBondParams bp;
    bp.bond_gap_tolerance = 0.3;  // reach the jittered neighbours
    bp.max_bond_overlap = max_overlap;
    return scenes::ImpactSim<double>(std::move(ps), LinearContact<double>({1e7, 4e6, 0.3, 0.5}),
                                     ParallelBond<double, MohrCoulomb<double>>(
                                         bp, MohrCoulomb<double>(MohrCoulomb<double>::params{})));
  };
  auto sim = make(ParallelBondParams{}.max_bond_overlap);
  std::string msg;
  try {
    sim.bond_touching();
  } catch (const InputError& e) {
    msg = e.what();
  }
  INFO(msg);
  CHECK_THAT(msg, Contains("bond between particles"));
  CHECK_THAT(msg, Contains("overlap"));
  CHECK_THAT(msg, Contains("max_bond_overlap"));
  CHECK(sim.bonds().size() == 0);  // nothing half-added
  // the documented way out: accept the overlap explicitly (here up to 0.5)
  auto wide = make(0.5);
  CHECK(wide.bond_touching() > 0);
  // and without jitter nothing overlaps
  ParticleStore<double> ps;
  const auto reg = pack::box<double>({{0, 0, 0}, {0.3, 0.3, 0.3}, 0.05});
  ps.append(reg.positions, reg.radii, 920.0);
  scenes::ImpactSim<double> ok(std::move(ps), LinearContact<double>({1e7, 4e6, 0.3, 0.5}),
                               ParallelBond<double, MohrCoulomb<double>>(
                                   {}, MohrCoulomb<double>(MohrCoulomb<double>::params{})));
  CHECK(ok.bond_touching() == 3 * 6 * 6 * 5);
  // an explicit overlapping add_bond is refused too
  ParticleStore<double> two;
  two.add({0, 0, 0}, 0.05, 920);
  two.add({0.08, 0, 0}, 0.05, 920);  // overlap 0.02 m = 20 % of r_a + r_b
  scenes::ImpactSim<double> pair(std::move(two));
  CHECK_THROWS_WITH(pair.add_bond(0, 1), Contains("overlap 0.02 m"));
}

TEST_CASE("stability: a float build of the same scene reports its drift against double",
          "[regression][stability][float]") {
  auto d = vibrating_block<double>();
  auto f = vibrating_block<float>();
  const double dt = 0.5 * d.timestep_limit().dt_crit;
  const int steps = 5000;
  d.run(steps, dt);
  f.run(steps, static_cast<float>(dt));
  const auto& pd = d.particles();
  const auto& pf = f.particles();
  double dx = 0, size = 0.15;
  for (index_t i = 0; i < pd.size(); ++i)
    dx = std::max(dx, (pd.x.col(i) - pf.x.col(i).cast<double>()).norm());
  const double kd = d.energy().kinetic(), kf = f.energy().kinetic();
  const double bd = d.energy().bond_elastic, bf = f.energy().bond_elastic;
  const double ed = d.energy().total(), ef = f.energy().total();
  double fnd = 0, fnf = 0;
  for (index_t k = 0; k < d.bonds().size(); ++k) {
    fnd = std::max(fnd, std::abs(d.bonds().fn[k]));
    fnf = std::max(fnf, std::abs(static_cast<double>(f.bonds().fn[k])));
  }
  const double rx = dx / size, rk = std::abs(kf - kd) / kd, rb = std::abs(bf - bd) / bd,
               re = std::abs(ef - ed) / ed, rf = std::abs(fnf - fnd) / fnd;
  WARN("float vs double after " << steps << " steps of " << dt << " s (27 bonded spheres): "
                                << "max position drift " << rx << " of the block size, "
                                << "kinetic energy " << rk << ", bond energy " << rb
                                << ", total energy " << re << ", max |F_n| " << rf
                                << " (relative)");
  // float rounds at 6e-8; the displacements the bonds see are ~1e-6 of the positions, so each
  // bond increment carries ~6e-8 / 1e-6 ~ 6 % noise that a stable, energy-conserving lattice
  // does not amplify but random-walks: the positions agree to ~1e-6 of the size, the loads and
  // energies to ~10 %
  CHECK(rx < 1e-5);
  CHECK(re < 0.2);
  CHECK(rk < 0.2);
  CHECK(rf < 0.2);
  CHECK(pf.x.allFinite());
}

TEST_CASE("stability: mixed precision (float bond loads, double positions) tracks double",
          "[regression][stability][float]") {
  // the float build's scene (above), with only the bonds' loads and normals stored in float
  auto d = vibrating_block<double>();
  auto m = vibrating_block<double, float>();
  const double dt = 0.5 * d.timestep_limit().dt_crit;
  const int steps = 5000;
  const Mat3X<double> x0 = d.particles().x;
  d.run(steps, dt);
  m.run(steps, dt);
  const auto& pd = d.particles();
  const auto& pm = m.particles();
  double dx = 0, u = 0;
  for (index_t i = 0; i < pd.size(); ++i) {
    dx = std::max(dx, (pd.x.col(i) - pm.x.col(i)).norm());
    u = std::max(u, (pd.x.col(i) - x0.col(i)).norm());
  }
  double fnd = 0, dfn = 0, dfs = 0, fsd = 0;
  for (index_t k = 0; k < d.bonds().size(); ++k) {
    fnd = std::max(fnd, std::abs(d.bonds().fn[k]));
    fsd = std::max(fsd, d.bonds().fs.col(k).norm());
    dfn = std::max(dfn, std::abs(d.bonds().fn[k] - static_cast<double>(m.bonds().fn[k])));
    dfs = std::max(dfs, (d.bonds().fs.col(k) - m.bonds().fs.col(k).cast<double>()).norm());
  }
  const double ed = d.energy().total(), em = m.energy().total();
  const double rx = dx / u, rn = dfn / fnd, rs = dfs / fsd, re = std::abs(em - ed) / ed;
  WARN("mixed vs double after " << steps << " steps: max position difference " << rx
                                << " of the largest displacement, max |dF_n| " << rn
                                << ", max |dF_s| " << rs << " (of the largest), total energy "
                                << re);
  // positions stay double, F_n is total (from the double positions), so the only rounding is
  // the stored loads' own, 2^-24 = 6e-8 relative per step; carried incrementally it
  // random-walks to ~sqrt(5000) * 6e-8 = 4e-6 of the loads and of the motion they drive. The
  // bounds allow 25x that (a lattice that amplified the rounding would exceed them at once;
  // the float build, above, is off by ~10 %)
  CHECK(rx < 1e-4);
  CHECK(rn < 1e-4);
  CHECK(rs < 1e-4);
  CHECK(re < 1e-4);
}
