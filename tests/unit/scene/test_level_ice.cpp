// The level-ice scene (scene/level_ice.hpp): floating_sheet() puts a small sheet of cells in
// floating equilibrium (the cells' buoyancy, summed independently, equals their weight; the
// draft is the plate's), with its downstream edge at x_front and centred on y_centre, drifting
// at v, the upstream column guided and counted; ConeGeometry::contact_radius is the cone profile's
// radius at the sheet's draft; settled_time and sample_interval are their closed forms; iso_numbers
// is iso::croasdale / iso::ralston / the IEC band called directly with the same inputs.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/scene/level_ice.hpp>

using namespace icedem;
using namespace icedem::scene;

namespace {

LevelIce small_ice() {
  LevelIce s;
  s.h = 0.2;
  s.d = 0.1;
  s.v = 0.5;
  return s;
}

}  // namespace

TEST_CASE(
    "floating_sheet: cells' buoyancy = weight, plate draft, edges placed, drifting, "
    "upstream column guided",
    "[unit][scene][level_ice]") {
  const auto s = small_ice();
  index_t driven = -1;
  const double x_front = 2.0, y_centre = -0.7, length = 0.5, width = 0.3;
  const auto ps = floating_sheet(s, x_front, y_centre, length, width, &driven);
  // a simple cubic sheet of 5 x 3 x 2 spheres of d = 0.1 m
  REQUIRE(ps.size() == 30);
  // each sphere has its cell's mass: d^2 x h / 2 of ice (physics.md 6), so the sheet has the
  // mass of a plate of its plan area, 0.5 x 0.3 x 0.2 m of ice (a product of three roundings)
  const auto c = s.cell();
  CHECK(c.plan_area == Approx(s.d * s.d).epsilon(1e-15));
  CHECK(c.height == Approx(s.h / 2).epsilon(1e-15));
  double mass = 0;
  for (index_t i = 0; i < ps.size(); ++i) {
    CHECK(ps.mass[i] == Approx(s.rho_i * s.d * s.d * s.h / 2).epsilon(1e-15));
    mass += ps.mass[i];
  }
  CHECK(mass == Approx(s.rho_i * length * width * s.h).epsilon(1e-14));
  // floating equilibrium: the cells' buoyancy (prisms, CellBuoyancy) against their weight. The
  // bisection runs 100 halvings of a 0.6 m bracket: the offset is exact to round-off, and the
  // sums of 30 terms carry ~1e-15 each, so 1e-9 relative is generous
  const CellBuoyancy<double> b({s.rho_w, standard_gravity, 0.0, c.plan_area, c.height});
  double weight = 0, lift = 0;
  for (index_t i = 0; i < ps.size(); ++i) {
    weight += static_cast<double>(ps.mass[i]) * standard_gravity;
    lift += b.force(ps.x(2, i));
  }
  CHECK(lift == Approx(weight).epsilon(1e-9));
  // the cells tile the column, so the sheet floats as a plate: its underside (the bottom cells'
  // lower faces) at the draft h rho_i / rho_w below the surface, to the bisection's round-off
  const double bottom_cells = ps.x.row(2).minCoeff() - 0.5 * c.height;
  CHECK(bottom_cells == Approx(-s.h * s.rho_i / s.rho_w).epsilon(1e-9));
  // the spheres keep the thickness h
  const double top = (ps.x.row(2).array() + ps.radius.transpose()).maxCoeff();
  const double bottom = (ps.x.row(2).array() - ps.radius.transpose()).minCoeff();
  CHECK(top - bottom == Approx(s.h).epsilon(1e-12));
  // the downstream edge at x_front, the upstream one a length behind, centred on y_centre
  const double xmax = (ps.x.row(0).array() + ps.radius.transpose()).maxCoeff();
  const double xmin_edge = (ps.x.row(0).array() - ps.radius.transpose()).minCoeff();
  CHECK(xmax == Approx(x_front).epsilon(1e-12));
  CHECK(xmin_edge == Approx(x_front - length).epsilon(1e-12));
  CHECK(ps.x.row(1).mean() == Approx(y_centre).epsilon(1e-12));
  // the drift and the guided column (x < xmin + d / 2, the 3 x 2 spheres of the first column):
  // pushed at v horizontally, with mass and inertia for the heave and pitch it is free to make
  const double xmin = ps.x.row(0).minCoeff();
  index_t n = 0;
  for (index_t i = 0; i < ps.size(); ++i) {
    const auto m = ps.motion[static_cast<std::size_t>(i)];
    CHECK(ps.v(0, i) == s.v);
    CHECK(ps.v(1, i) == 0);
    CHECK(ps.v(2, i) == 0);
    const bool upstream = ps.x(0, i) < xmin + 0.5 * s.d;
    CHECK((m == Motion::guided) == upstream);
    if (!upstream) CHECK(m == Motion::free);
    CHECK(ps.inv_mass[i] == Approx(1 / ps.mass[i]).epsilon(1e-15));
    if (upstream) ++n;
  }
  CHECK(n == 6);
  CHECK(driven == n);
  // the pointer is optional
  CHECK(floating_sheet(s, x_front, y_centre, length, width).size() == 30);
}

TEST_CASE("floating_sheet: plate draft also for a lighter and a thicker sheet",
          "[unit][scene][level_ice]") {
  for (const auto& [rho_i, h] : {std::pair{500.0, 0.2}, std::pair{920.0, 0.3}}) {
    auto s = small_ice();
    s.rho_i = rho_i;
    s.h = h;
    const auto ps = floating_sheet(s, 0.0, 0.0, 0.4, 0.2);
    const auto c = s.cell();
    const CellBuoyancy<double> b({s.rho_w, standard_gravity, 0.0, c.plan_area, c.height});
    double weight = 0, lift = 0;
    for (index_t i = 0; i < ps.size(); ++i) {
      weight += static_cast<double>(ps.mass[i]) * standard_gravity;
      lift += b.force(ps.x(2, i));
    }
    INFO("rho_i = " << rho_i << ", h = " << h);
    CHECK(lift == Approx(weight).epsilon(1e-9));
    CHECK(ps.x.row(2).minCoeff() - 0.5 * c.height == Approx(-h * rho_i / s.rho_w).epsilon(1e-9));
  }
}

TEST_CASE("ConeGeometry::contact_radius is the profile's radius at the sheet's draft",
          "[unit][scene][level_ice]") {
  ConeGeometry c;
  c.alpha_deg = 55;
  c.D = 1.2;
  c.DT = 0.4;
  c.depth = 0.5;
  c.leg = 1.0;
  const double h = 0.2, rho_i = 920, rho_w = 1025, draft = h * rho_i / rho_w;
  const double r = c.contact_radius(h, rho_i, rho_w);
  CHECK(r == Approx(0.5 * c.D + draft / std::tan(55 * pi / 180)).epsilon(1e-14));
  // independently: interpolate the cone's meridian (bottom corner to neck) at z = -draft
  const auto prof = c.at(3.0, 1.0);
  CHECK(prof.axis_point.x() == 3.0);
  const auto& p = prof.points;
  REQUIRE(p.size() == 5);
  const auto lo = p[1], hi = p[2];  // (R_b, -depth) and (R_t, z_neck)
  REQUIRE(lo.y() < -draft);
  REQUIRE(hi.y() > -draft);
  const double ri = lo.x() + (hi.x() - lo.x()) * (-draft - lo.y()) / (hi.y() - lo.y());
  CHECK(r == Approx(ri).epsilon(1e-12));
  // through LevelIce, with its own densities
  LevelIce s;
  s.h = h;
  CHECK(s.contact_radius(c) == c.contact_radius(h, s.rho_i, s.rho_w));
}

TEST_CASE("settled_time and sample_interval", "[unit][scene][level_ice]") {
  const auto s = small_ice();  // h = 0.2, v = 0.5
  // (gap + travel) / v + 2 h / v
  CHECK(settled_time(s, 0.3) == Approx(0.6 + 0.8).epsilon(1e-15));
  CHECK(settled_time(s, 0.3, 1.0) == Approx(2.6 + 0.8).epsilon(1e-15));
  // the requested count, else the steps that make 1 ms (at least one)
  CHECK(sample_interval(1e-5, 7) == 7);
  CHECK(sample_interval(1e-5, 0) == 100);
  CHECK(sample_interval(2.5e-4, 0) == 4);
  CHECK(sample_interval(3e-3, 0) == 1);
  CHECK(sample_interval(1e-5, -1) == 100);
}

TEST_CASE("iso_numbers = croasdale / ralston / the IEC band with the same inputs",
          "[unit][scene][level_ice]") {
  LevelIce s = small_ice();
  s.ice_steel.friction = 0.1;
  s.ice_ice.friction = 0.2;
  ConeGeometry c;
  const double sigma_f = 0.6e6, E = 2e9;
  const auto got = iso_numbers(s, c, sigma_f, E);
  iso::ConeIceInput in;
  in.h = s.h;
  in.D = c.D;
  in.D_T = c.DT;
  in.alpha = c.alpha_deg;
  in.mu = 0.1;
  in.mu_i = 0.2;
  in.sigma_f = sigma_f;
  in.E = E;
  in.rho_i = s.rho_i;
  in.rho_w = s.rho_w;
  in.h_r = s.h;
  in.e = 0;
  iso::CroasdaleOptions co;
  co.pushing = false;
  co.lifting = false;
  const auto cr = iso::croasdale(in, co);
  const auto ra = iso::ralston(in, {});
  // the same function on the same inputs: bitwise
  CHECK(got.croasdale.H == cr.H);
  CHECK(got.croasdale.H_B == cr.H_B);
  CHECK(got.croasdale.H_R == cr.H_R);
  CHECK(got.croasdale.H_T == cr.H_T);
  CHECK(got.croasdale.V_B == cr.V_B);
  CHECK(got.croasdale.H_P == 0);  // no rubble to push through ...
  CHECK(got.croasdale.H_L == 0);  // ... or lift
  CHECK(got.ralston.H == ra.H);
  CHECK(got.ralston.H_B == ra.H_B);
  CHECK(got.ralston.W == ra.W);
  // one closed form from the inputs: Ralston's ride-up weight rho_i g h (D^2 - D_T^2)/(4 cos a)
  const double a = c.alpha_deg * pi / 180;
  CHECK(got.ralston.W ==
        Approx(s.rho_i * standard_gravity * s.h * (c.D * c.D - c.DT * c.DT) / (4 * std::cos(a)))
            .epsilon(1e-13));
  // IEC: v / (7 h) .. v / (4 h)
  CHECK(got.band.f_min == Approx(0.5 / 1.4).epsilon(1e-15));
  CHECK(got.band.f_max == Approx(0.5 / 0.8).epsilon(1e-15));
}
