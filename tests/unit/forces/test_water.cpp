// Water (physics.md 6): buoyancy of the submerged cap and its exact potential, quadratic drag on
// the submerged part, floating equilibria; a floating sphere settles, a sinking one reaches its
// terminal velocity; bad input is refused with the field named.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/simulation.hpp>
#include <icedem/water.hpp>
#include <limits>
#include <vector>

using namespace icedem;

namespace {
using WaterSim =
    Simulation<double, NoContact<double>, NoBonds, NoBroadphase,
               BodyForces<double, Gravity<double>, Buoyancy<double>, WaterDrag<double>>>;

BodyState<double> at(double z, double R, double mass = 1, Vec3<double> v = Vec3<double>::Zero(),
                     Vec3<double> w = Vec3<double>::Zero()) {
  return {Vec3<double>(0.3, -0.2, z), v, w, R, mass, 0};
}
double full_volume(double R) { return 4.0 / 3.0 * pi * R * R * R; }
}  // namespace

TEST_CASE("buoyancy: full, none, half (physics.md 6)", "[unit][water]") {
  const Buoyancy<double> b;
  const double R = 0.1, rho = 1025, g = standard_gravity;
  Vec3<double> f = Vec3<double>::Zero(), t = Vec3<double>::Zero();
  b.apply(at(-0.5, R), f, t);
  // the cap formula at h = 2R reduces to 4/3 pi R^3 with a few roundings: 1e-14 relative
  CHECK(f.z() == Approx(rho * g * full_volume(R)).epsilon(1e-14));
  CHECK(f.x() == 0);
  CHECK(f.y() == 0);
  CHECK(t.isZero(0));  // the buoyancy line of action passes through the centre
  // exactly at the immersion limit z = -R, and just above water
  CHECK(b.force(R, -R) == Approx(rho * g * full_volume(R)).epsilon(1e-14));  // roundings only
  CHECK(b.force(R, R) == 0);
  CHECK(b.force(R, 3 * R) == 0);
  // centre on the surface: half the sphere (a hemisphere cap, h = R); roundings only
  CHECK(b.force(R, 0) == Approx(0.5 * rho * g * full_volume(R)).epsilon(1e-14));
  // the water level shifts everything
  const Buoyancy<double> high({rho, g, 2.0});
  CHECK(high.force(R, 2.0) == Approx(0.5 * rho * g * full_volume(R)).epsilon(1e-14));  // roundings
  CHECK(high.force(R, 2.0 + R) == 0);
  // monotone in depth: deeper never floats less
  double prev = -1;
  for (int k = 0; k <= 100; ++k) {
    const double F = b.force(R, R - 2 * R * k / 100.0);
    CHECK(F >= prev);
    prev = F;
  }
}

TEST_CASE("buoyancy potential: closed form against numerical integration and -dU/dz = F_z",
          "[unit][water]") {
  const double R = 0.1, level = 0.25;
  const Buoyancy<double> b({1025, standard_gravity, level});
  const double Ffull = b.force(R, level - 2 * R);
  // U(z) = int_z^{z_top} F(z') dz' by composite Simpson, split at the kink z_b = level - R where
  // the integrand stops being a cubic; Simpson is exact for cubics, so only roundings remain
  auto simpson = [&](double a, double c) {
    const int n = 200;
    const double h = (c - a) / n;
    double s = b.force(R, a) + b.force(R, c);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4 : 2) * b.force(R, a + k * h);
    return s * h / 3;
  };
  const double zb = level - R, ztop = level + R;
  for (int k = 0; k <= 60; ++k) {
    const double z = level - 4 * R + 6 * R * k / 60.0;  // from two radii under to two above
    double U = 0;
    if (z < ztop) U = z < zb ? simpson(z, zb) + simpson(zb, ztop) : simpson(z, ztop);
    INFO("z = " << z);
    // roundings of a 200-term sum of terms ~Ffull R: 1e-12 of Ffull R
    CHECK(b.potential(at(z, R)) == Approx(U).margin(1e-12 * Ffull * R));
  }
  // fully emerged: zero; fully submerged: rho g V (level - z), the linear continuation
  CHECK(b.potential(at(ztop + 0.01, R)) == 0);
  // at z = level + R itself the sum level + R may round, leaving h_s ~ 1e-17 and U ~ h_s^3
  CHECK(std::abs(b.potential(at(ztop, R))) < 1e-40);
  CHECK(Buoyancy<double>().potential(at(R, R)) == 0);  // level 0: exact
  CHECK(b.potential(at(level - 3 * R, R)) == Approx(Ffull * 3 * R).epsilon(1e-14));  // roundings
  // -dU/dz = F_z by central differences (step 1e-6 R: truncation ~ (1e-6 R)^2 U''' and rounding
  // ~ eps U / step, both below 1e-8 Ffull; the margin 1e-7 Ffull covers the kinks at h = 0, 2R
  // where U is only C^2)
  const double hstep = 1e-6 * R;
  for (int k = 0; k <= 80; ++k) {
    const double z = level - 2.5 * R + 5 * R * k / 80.0;
    const double dU = (b.potential(at(z + hstep, R)) - b.potential(at(z - hstep, R))) / (2 * hstep);
    INFO("z = " << z);
    CHECK(-dU == Approx(b.force(R, z)).margin(1e-7 * Ffull));
  }
}

TEST_CASE("water: gravity + buoyancy potential is the potential of the net vertical force",
          "[unit][water]") {
  const auto w = make_water<double>({1025, standard_gravity, 0.0, 0.8, 0.1, Vec3<double>::Zero()});
  const double R = 0.05, m = 900 * full_volume(R);
  const double hstep = 1e-7;
  for (int k = 0; k <= 20; ++k) {
    const double z = -2 * R + 4 * R * k / 20.0;
    Vec3<double> f = Vec3<double>::Zero(), t = Vec3<double>::Zero();
    w.apply(at(z, R, m), f, t);  // at rest: no drag
    const double dU =
        (w.potential(at(z + hstep, R, m)) - w.potential(at(z - hstep, R, m))) / (2 * hstep);
    // central difference of a C^2 quartic; rounding eps U / step ~ 1e-9 N against forces ~ 5 N
    CHECK(-dU == Approx(f.z()).margin(1e-6));
  }
  STATIC_REQUIRE(!Water<double>::conservative);  // drag: its work is external work
  STATIC_REQUIRE(Buoyancy<double>::conservative);
}

TEST_CASE("drag: submerged projected areas and the quadratic law", "[unit][water]") {
  const double R = 0.1, rho = 1025, Cd = 0.8;
  const WaterDrag<double> d;
  const double A = pi * R * R;
  // fully submerged: isotropic -1/2 rho Cd pi R^2 |u| u
  const Vec3<double> u(0.3, -0.4, 1.2);
  const Vec3<double> F = d.force(R, -1.0, u);
  const Vec3<double> expect = -0.5 * rho * Cd * A * u.norm() * u;
  CHECK((F - expect).norm() <= 1e-13 * expect.norm());  // roundings of a few products
  // dry: nothing
  CHECK(d.force(R, R, u).isZero(0));
  CHECK(d.force(R, 5 * R, u).isZero(0));
  // centre on the surface: horizontal area is the lower half disc, vertical the full disc
  CHECK(water::segment_area(R, R) == Approx(A / 2).epsilon(1e-15));  // roundings only
  CHECK(water::plan_area(R, R) == Approx(A).epsilon(1e-15));
  const Vec3<double> ux(0.5, 0, 0), uz(0, 0, -0.5);
  CHECK(d.force(R, 0, ux).x() == Approx(-0.5 * rho * Cd * (A / 2) * 0.25).epsilon(1e-14));
  CHECK(d.force(R, 0, uz).z() == Approx(0.5 * rho * Cd * A * 0.25).epsilon(1e-14));
  // shallow cap: the waterline disc pi h (2R - h); the segment against a quadrature of its chords
  const double h = 0.3 * R;
  CHECK(water::plan_area(R, h) == Approx(pi * h * (2 * R - h)).epsilon(1e-15));
  double seg = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {  // midpoint rule over the height: chord 2 sqrt(R^2 - s^2)
    const double s = -R + h * (k + 0.5) / n;
    seg += 2 * std::sqrt(R * R - s * s) * h / n;
  }
  // the midpoint rule's error ~ h^2/n^2 times the chord's curvature, with the sqrt endpoint
  // singularity of the bottom chord: ~1e-8 relative at n = 2e5
  CHECK(water::segment_area(R, h) == Approx(seg).epsilon(1e-7));
  // relative to the current: a sphere at rest in a current is pushed along it
  const WaterDrag<double> cur({rho, Cd, 0.1, Vec3<double>(0.4, 0, 0), 0});
  const Vec3<double> Fc = cur.force(R, -1.0, Vec3<double>::Zero());
  CHECK(Fc.x() == Approx(0.5 * rho * Cd * A * 0.16).epsilon(1e-14));  // roundings only
  CHECK(cur.force(R, -1.0, Vec3<double>(0.4, 0, 0)).isZero(0));       // moving with the water
  // always dissipative relative to the water, at every immersion
  for (int k = 0; k <= 40; ++k) {
    const double z = -1.5 * R + 3 * R * k / 40.0;
    const Vec3<double> v(std::sin(k), std::cos(3 * k), std::sin(7 * k + 1));
    CHECK(d.force(R, z, v).dot(v) <= 0);
  }
  // rotational drag: -1/2 rho Cr R^5 (V_sub/V) |w| w; half at the surface
  const Vec3<double> w(0, 2, 1);
  const Vec3<double> T = d.torque(R, -1.0, w);
  const Vec3<double> Te = -0.5 * rho * 0.1 * std::pow(R, 5) * w.norm() * w;
  CHECK((T - Te).norm() <= 1e-13 * Te.norm());                        // roundings only
  CHECK((d.torque(R, 0, w) - 0.5 * Te).norm() <= 1e-13 * Te.norm());  // roundings only
  CHECK(d.torque(R, R, w).isZero(0));
  // through apply: force and torque accumulate, dry spheres are left alone
  Vec3<double> f = Vec3<double>::Ones(), t = Vec3<double>::Ones();
  d.apply(at(2 * R, R, 1, u, w), f, t);
  CHECK(f == Vec3<double>::Ones());
  CHECK(t == Vec3<double>::Ones());
}

TEST_CASE("floating equilibria: sheet draft and sphere height", "[unit][water]") {
  CHECK(floating_draft(0.3, 900.0, 1025.0) ==
        Approx(0.3 * 900 / 1025).epsilon(1e-15));  // one product
  const double R = 0.2;
  // half density: the centre sits on the surface (bisection to the resolution of double)
  CHECK(std::abs(sphere_floating_height(R, 512.5, 1025.0)) <= 1e-15);
  for (double rho_s : {100.0, 500.0, 900.0, 917.0, 1000.0}) {
    const double zc = sphere_floating_height(R, rho_s, 1025.0);
    const double V = water::cap_volume(R, water::cap_height(R, zc, 0.0));
    INFO("rho_s = " << rho_s);
    // the bisection converges to the last bit of h_s; V' <= pi R^2 bounds the volume error
    CHECK(V == Approx(rho_s / 1025 * full_volume(R)).epsilon(1e-13));
    CHECK(zc > -R);
    CHECK(zc < R);
  }
  // denser floats lower
  CHECK(sphere_floating_height(R, 900.0, 1025.0) < sphere_floating_height(R, 800.0, 1025.0));
  CHECK(std::is_same_v<decltype(sphere_floating_height(0.1f, 900.f, 1025.f)), float>);
}

TEST_CASE("a light sphere released at the surface settles at its floating height",
          "[unit][water]") {
  // rho 900 in 1025, released at rest with its centre on the surface (0.56 R above the
  // equilibrium). The drag is quadratic, so the heave amplitude decays only like 1/t: about
  // 0.9 A^2 / R per cycle, A_n ~ R / (0.9 n); 1200 s of a 1 cm sphere is ~4600 cycles
  const double R = 0.01, rho_s = 900;
  ParticleStore<double> ps;
  ps.add({0.0, 0.0, 0.0}, R, rho_s);
  WaterSim sim(std::move(ps), {}, {}, {}, make_water<double>());
  const double zeq = sphere_floating_height(R, rho_s, 1025.0);
  const double dt = 2e-3;  // heave omega ~ 24 rad/s: omega dt ~ 0.05
  const std::int64_t n = 600000;
  double zmax = -1, tail = 0;  // tail: largest |z - z_eq| over the last 1000 steps (~8 cycles)
  sim.run(n, dt, [&](const WaterSim& s) {
    const double z = s.particles().x(2, 0);
    zmax = std::max(zmax, z);
    if (s.steps() > n - 1000) tail = std::max(tail, std::abs(z - zeq));
  });
  const auto& p = sim.particles();
  INFO("z = " << p.x(2, 0) << " z_eq = " << zeq << " tail amplitude / R = " << tail / R);
  CHECK(zmax < R);  // it never jumps out of the water
  // the brief's 1e-3 R, held by the whole last stretch, not one instant (expected ~2.5e-4 R)
  CHECK(tail < 1e-3 * R);
  CHECK(std::abs(p.x(0, 0)) + std::abs(p.x(1, 0)) == 0);  // no horizontal load on a still sphere
}

TEST_CASE("a dense sphere sinks at the closed-form terminal velocity", "[unit][water]") {
  const double R = 0.05, rho_s = 2500, rho_w = 1025, Cd = 0.8, g = standard_gravity;
  ParticleStore<double> ps;
  ps.add({0.0, 0.0, -1.0}, R, rho_s);
  const double m = ps.mass[0];
  WaterSim sim(std::move(ps), {}, {}, {},
               make_water<double>({rho_w, g, 0.0, Cd, 0.1, Vec3<double>::Zero()}));
  sim.run(5000, 1e-3);  // 5 s; the approach time v_t / g' ~ 0.2 s
  const auto& p = sim.particles();
  REQUIRE(p.x(2, 0) < -R);  // still fully submerged: the closed form applies
  const double vt = std::sqrt(2 * (m - rho_w * full_volume(R)) * g / (rho_w * Cd * pi * R * R));
  // the brief's 1 %: at terminal speed the acceleration vanishes, so the scheme's half-step lag
  // vanishes too and the residual transient is ~exp(-25); the match is far tighter than 1 %
  CHECK(-p.v(2, 0) == Approx(vt).epsilon(0.01));
  CHECK(-p.v(2, 0) == Approx(vt).epsilon(1e-6));  // the actual accuracy: roundings, no transient
}

TEST_CASE("water: bad input is refused with the field named", "[unit][water]") {
  using Catch::Contains;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(Buoyancy<double>({-1025, standard_gravity, 0}), InputError);
  CHECK_THROWS_WITH(Buoyancy<double>({-1025, standard_gravity, 0}),
                    Contains("buoyancy water_density"));
  CHECK_THROWS_WITH(Buoyancy<double>({1025, standard_gravity, nan}), Contains("buoyancy level"));
  CHECK_THROWS_WITH(Buoyancy<double>({1025, -1, 0}), Contains("buoyancy g"));
  CHECK_THROWS_AS(WaterDrag<double>({1025, 0.8, 0.1, Vec3<double>::Zero(), nan}), InputError);
  CHECK_THROWS_WITH(WaterDrag<double>({1025, 0.8, 0.1, Vec3<double>::Zero(), nan}),
                    Contains("water drag level"));
  CHECK_THROWS_WITH(WaterDrag<double>({-1, 0.8, 0.1, Vec3<double>::Zero(), 0}),
                    Contains("water drag water_density"));
  CHECK_THROWS_WITH(WaterDrag<double>({1025, -0.8, 0.1, Vec3<double>::Zero(), 0}),
                    Contains("water drag drag_coefficient"));
  CHECK_THROWS_WITH(WaterDrag<double>({1025, 0.8, -0.1, Vec3<double>::Zero(), 0}),
                    Contains("water drag rotational_drag_coefficient"));
  CHECK_THROWS_WITH(WaterDrag<double>({1025, 0.8, 0.1, Vec3<double>(nan, 0, 0), 0}),
                    Contains("water drag current"));
  CHECK_THROWS_WITH(
      make_water<double>({-1025, standard_gravity, 0, 0.8, 0.1, Vec3<double>::Zero()}),
      Contains("water_density"));
  CHECK_THROWS_WITH(
      make_water<double>({1025, standard_gravity, nan, 0.8, 0.1, Vec3<double>::Zero()}),
      Contains("level"));
  CHECK_THROWS_WITH(floating_draft(0.3, -900.0, 1025.0), Contains("floating_draft rho_i"));
  CHECK_THROWS_WITH(floating_draft(0.3, 1100.0, 1025.0), Contains("floating_draft rho_i"));
  CHECK_THROWS_WITH(floating_draft(-0.3, 900.0, 1025.0), Contains("floating_draft thickness"));
  CHECK_THROWS_WITH(floating_draft(0.3, 900.0, nan), Contains("floating_draft rho_w"));
  CHECK_THROWS_WITH(sphere_floating_height(0.1, -900.0, 1025.0),
                    Contains("sphere_floating_height rho_s"));
  CHECK_THROWS_WITH(sphere_floating_height(0.1, 2000.0, 1025.0),
                    Contains("sphere_floating_height rho_s"));
  CHECK_THROWS_WITH(sphere_floating_height(0.0, 900.0, 1025.0),
                    Contains("sphere_floating_height radius"));
}

TEST_CASE("water: float build", "[unit][water]") {
  const auto w = make_water<float>();
  const BodyState<float> b{
      Vec3<float>(0, 0, -1), Vec3<float>(0.1f, 0, -0.2f), Vec3<float>(0, 0, 1), 0.1f, 3.7f, 0};
  Vec3<float> f = Vec3<float>::Zero(), t = Vec3<float>::Zero();
  w.apply(b, f, t);
  const double V = 4.0 / 3.0 * pi * 1e-3;
  // weight + full buoyancy + drag upward on the sinking sphere; float roundings ~1e-7 relative
  const double drag_z = 0.5 * 1025 * 0.8 * pi * 0.01 * std::hypot(0.1, 0.2) * 0.2;
  CHECK(f.z() ==
        Approx(-3.7 * standard_gravity + 1025 * standard_gravity * V + drag_z).epsilon(1e-5));
  CHECK(t.z() < 0);  // the spin is damped
  CHECK(sphere_floating_height(0.1f, 512.5f, 1025.f) ==
        Approx(0).margin(1e-6));  // float resolution of R
}

// ---- a sphere stands for its cell (physics.md 6)

namespace {
// A floating sheet of ice thickness h: the lattice's layers (box() fills the box with whole
// layers; the cell height is h / layers so that the cells fill the ice), masses rho_i A_c H_c,
// and its rigid floating equilibrium under gravity and cell buoyancy, found by bisection on a
// vertical shift to the resolution of double.
struct FloatingSheet {
  std::vector<double> z, mass;
  double plan_area = 0;  ///< the area the sheet's cells cover: columns x A_c [m^2]
  double cell_height = 0, cell_area = 0, bottom = 0;  ///< bottom: lowest cell face at rest [m]
};
FloatingSheet floating_sheet(pack::Lattice lattice, double d, double h, double rho_i,
                             const CellBuoyancy<double>::params& water_base) {
  // a sheet cut to whole cells: its layers (offset from each other in hcp and fcc) all hold
  // the same number of spheres, so that they cover the same plan area; the first such size
  // from about 1.2 x 0.9 m up, in steps of d / 8
  pack::Packing<double> pk;
  std::vector<double> levels;
  bool equal = false;
  for (int k = 0; k < 64 && !equal; ++k) {
    pack::BoxSpec spec;
    spec.size = {1.2 + k * d / 8, 0.9 + k * d / 8, h};
    spec.diameter = d;
    spec.lattice = lattice;
    pk = pack::box<double>(spec);
    levels.clear();
    for (const auto& q : pk.positions) levels.push_back(q.z());
    std::sort(levels.begin(), levels.end());
    std::vector<int> count;
    for (std::size_t i = 0; i < levels.size(); ++i) {
      if (i == 0 || levels[i] - levels[i - 1] > 1e-9 * d) count.push_back(0);
      ++count.back();
    }
    equal = std::adjacent_find(count.begin(), count.end(), std::not_equal_to<>()) == count.end();
  }
  REQUIRE(equal);
  levels.erase(std::unique(levels.begin(), levels.end(),
                           [&](double a, double b) { return std::abs(a - b) < 1e-9 * d; }),
               levels.end());
  const auto layers = static_cast<double>(levels.size());
  const pack::LatticeCell c = pack::cell(lattice, d);
  FloatingSheet s;
  s.cell_area = c.plan_area;
  s.cell_height = h / layers;
  s.plan_area = static_cast<double>(pk.positions.size()) / layers * c.plan_area;
  auto water = water_base;
  water.plan_area = s.cell_area, water.height = s.cell_height;
  const CellBuoyancy<double> b(water);
  // the layers, re-spaced to the cell height (a sheet of thickness h exactly)
  for (const auto& q : pk.positions) {
    const auto k =
        std::lower_bound(levels.begin(), levels.end(), q.z() - 1e-9 * d) - levels.begin();
    s.z.push_back((static_cast<double>(k) + 0.5) * s.cell_height);
    s.mass.push_back(rho_i * s.cell_area * s.cell_height);
  }
  double weight = 0;
  for (double m : s.mass) weight += m * water.g;
  auto net = [&](double shift) {
    double f = -weight;
    for (double zi : s.z) f += b.force(zi + shift);
    return f;  // increasing as the sheet goes down (shift decreasing): monotone in shift
  };
  double lo = -2 * h, hi = h;  // net(lo) > 0 (fully submerged, rho_i < rho_w), net(hi) < 0
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (net(mid) > 0 ? lo : hi) = mid;
  }
  for (double& zi : s.z) zi += 0.5 * (lo + hi);
  s.bottom = 0.5 * (lo + hi);
  return s;
}
}  // namespace

TEST_CASE("lattice cells: plan area x layer pitch = d^3 / solid fraction, as box() lays them out",
          "[unit][water]") {
  const double d = 0.05;
  // solid fractions pi / 6 and pi / (3 sqrt 2); the cell formulas are a few roundings: 1e-14
  CHECK(pack::cell(pack::Lattice::simple_cubic, d).volume() == Approx(d * d * d).epsilon(1e-14));
  for (auto l : {pack::Lattice::fcc, pack::Lattice::hcp})
    CHECK(pi / 6 * d * d * d / pack::cell(l, d).volume() ==
          Approx(pi / (3 * std::sqrt(2.0))).epsilon(1e-14));
  // in-layer pitches (along x, between rows along y) of box()'s layers
  struct Pitch {
    pack::Lattice l;
    double dx, dy;
  };
  for (const Pitch q : {Pitch{pack::Lattice::simple_cubic, d, d},
                        Pitch{pack::Lattice::fcc, std::sqrt(2.0) * d, d / std::sqrt(2.0)},
                        Pitch{pack::Lattice::hcp, d, d * std::sqrt(3.0) / 2}}) {
    const pack::LatticeCell c = pack::cell(q.l, d);
    CHECK(q.dx * q.dy == Approx(c.plan_area).epsilon(1e-14));
    pack::BoxSpec spec;
    spec.size = {1.0, 1.0, 0.3};
    spec.diameter = d;
    spec.lattice = q.l;
    const auto pk = pack::box<double>(spec);
    std::vector<double> z;
    for (const auto& p : pk.positions) z.push_back(p.z());
    std::sort(z.begin(), z.end());
    z.erase(std::unique(z.begin(), z.end(), [&](double a, double b) { return b - a < 1e-9 * d; }),
            z.end());
    INFO(pack::to_string(q.l));
    REQUIRE(z.size() >= 3);
    for (std::size_t k = 1; k < z.size(); ++k)
      CHECK(z[k] - z[k - 1] == Approx(c.height).epsilon(1e-12));  // the layer pitch
    // sites of one layer in a W x W window: W^2 / A_c, give or take a row and a column at the
    // window's edges: (W / dy -+ 1)(W / dx -+ 1)
    const double W = 0.6, x0 = 0.2;
    double n = 0;
    for (const auto& p : pk.positions)
      n += std::abs(p.z() - z[1]) < 1e-9 * d && p.x() >= x0 && p.x() < x0 + W && p.y() >= x0 &&
           p.y() < x0 + W;
    CHECK(n >= (W / q.dy - 1) * (W / q.dx - 1));
    CHECK(n <= (W / q.dy + 1) * (W / q.dx + 1));
  }
}

TEST_CASE(
    "a sheet of cells floats like a plate: mass rho_i h, draft rho_i h / rho_w, "
    "stiffness rho_w g per area, for every packing and particle size",
    "[unit][water]") {
  const double h = 0.2, rho_i = 920, rho_w = 1025, g = standard_gravity;
  const CellBuoyancy<double>::params w{rho_w, g, 0.0, 1.0, 1.0};
  for (auto l : {pack::Lattice::simple_cubic, pack::Lattice::fcc, pack::Lattice::hcp})
    for (const double d : {0.1, 0.05, 0.04}) {
      INFO(pack::to_string(l) << ", d = " << d);
      const FloatingSheet s = floating_sheet(l, d, h, rho_i, w);
      double m = 0;
      for (double mi : s.mass) m += mi;
      // the cells tile the sheet exactly, so these hold to round-off; the issue asks 2 %, the
      // bisection and the sums are good to ~1e-12
      CHECK(m / s.plan_area == Approx(rho_i * h).epsilon(1e-12));
      CHECK(-s.bottom == Approx(rho_i * h / rho_w).epsilon(1e-9));
      auto p = w;
      p.plan_area = s.cell_area, p.height = s.cell_height;
      const CellBuoyancy<double> b(p);
      const double e = 1e-4 * h;  // inside one cell face: the force is linear there
      double up = 0, down = 0;
      for (double zi : s.z) up += b.force(zi + e), down += b.force(zi - e);
      CHECK((down - up) / (2 * e) / s.plan_area == Approx(rho_w * g).epsilon(1e-9));
    }
}

TEST_CASE("spheres with their own volume float too light and too soft (why cells)",
          "[unit][water]") {
  // a simple cubic sheet of spheres of density rho_i: mass per area pi / 6 of rho_i h, and a
  // waterline crossing spheres at their equators gives pi R^2 = pi / 4 of the cell area
  const double d = 0.1, R = 0.05, rho_i = 920, h = 0.2;
  const double sphere_mass = rho_i * 4.0 / 3.0 * pi * R * R * R;
  const double per_area = 2 * sphere_mass / (d * d);  // two layers per column
  CHECK(per_area / (rho_i * h) == Approx(pi / 6).epsilon(1e-14));
  const Buoyancy<double> sph;
  const double e = 1e-6;
  const double k = (sph.force(R, -e) - sph.force(R, e)) / (2 * e) / (d * d);
  // -dF/dz at the equator is rho_w g pi R^2 (to O(e^2)); per cell area pi / 4 of rho_w g
  CHECK(k / (1025 * standard_gravity) == Approx(pi / 4).epsilon(1e-6));
}

TEST_CASE("cell buoyancy: force, potential, time-step limit, refusals", "[unit][water]") {
  const CellBuoyancy<double> b({1000.0, 10.0, 0.5, 0.02, 0.1});  // level 0.5 m
  // prism [z - 0.05, z + 0.05]: out of the water, half in, fully in
  CHECK(b.force(0.56) == 0);
  CHECK(b.force(0.5) == Approx(1000 * 10 * 0.02 * 0.05).epsilon(1e-14));
  CHECK(b.force(0.3) == Approx(1000 * 10 * 0.02 * 0.1).epsilon(1e-14));
  // -dU/dz = F: centred differences of the exact potential, at a partly and a fully wet prism
  for (const double z : {0.48, 0.3}) {
    const double e = 1e-6;
    BodyState<double> a{Vec3<double>(0, 0, z - e), {}, {}, 0.05, 1.0, 0};
    BodyState<double> c{Vec3<double>(0, 0, z + e), {}, {}, 0.05, 1.0, 0};
    CHECK((b.potential(a) - b.potential(c)) / (2 * e) == Approx(b.force(z)).epsilon(1e-7));
  }
  BodyState<double> dry{Vec3<double>(0, 0, 0.7), {}, {}, 0.05, 1.0, 0};
  CHECK(b.potential(dry) == 0);
  // dt = 2 sqrt(m / (rho_w g A_c))
  CHECK(b.critical_step(dry, 0).dt == Approx(2 * std::sqrt(1.0 / (1000 * 10 * 0.02))));
  CHECK_THROWS_AS(CellBuoyancy<double>({1000.0, 10.0, 0.0, 0.0, 0.1}), InputError);
  CHECK_THROWS_AS(CellBuoyancy<double>({1000.0, 10.0, 0.0, 0.02, -1.0}), InputError);
}
