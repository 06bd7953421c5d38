// CellDrag (forces/water.hpp, physics.md 6 "Drag"): the drag of the water on the cells of a
// floating sheet. Closed forms for one cell; the exposed faces a bond list leaves; the drag of an
// intact drifting sheet against the plate formula (skin friction on the plan area plus form drag
// on the submerged front) at two particle sizes and for every lattice, where the drag of the
// spheres alone is a hundred times too large; and a free floating piece coasting the distance
// the plate's quadratic drag gives it.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/core/random.hpp>
#include <icedem/forces/water.hpp>
#include <icedem/particles/packing.hpp>
#include <icedem/scene/level_ice.hpp>

using namespace icedem;

namespace {

using Drag = CellDrag<double>;

Drag::params cell_params() {
  Drag::params p;
  p.water_density = 1025;
  p.skin_friction_coefficient = 0.004;
  p.drag_coefficient = 0.8;
  p.plan_area = 0.01;
  p.height = 0.1;
  p.face_x = 0.1;
  p.face_y = 0.08;
  return p;
}

/// Bonds as the view a body force reads.
struct Bonds {
  std::vector<index_t> a, b;
  std::vector<std::uint8_t> intact;
  explicit Bonds(const std::vector<std::pair<index_t, index_t>>& pairs) {
    for (const auto& [i, j] : pairs) a.push_back(i), b.push_back(j), intact.push_back(1);
  }
  [[nodiscard]] BondListView view() const { return {a.data(), b.data(), intact.data(), a.size()}; }
};

/// The plate formula for an intact sheet of plan L x W drifting at v along x in still water:
/// skin friction 1/2 rho_w C_w L W v^2 on the underside plus form drag 1/2 rho_w C_d (draft W) v^2
/// on the front.
double plate_drag(double L, double W, double draft, double v, const WaterParams<double>& w) {
  return 0.5 * w.water_density *
         (w.skin_friction_coefficient * L * W + w.drag_coefficient * draft * W) * v * v;
}

}  // namespace

TEST_CASE("cell drag on one exposed cell: the closed forms, dissipative, dry cells feel none",
          "[unit][water][cell_drag]") {
  const Drag dr(cell_params());
  const auto& p = dr.p;
  const double q = 0.5 * p.water_density;
  const std::uint8_t all = Drag::all;
  // a fully wet cell (z = -H: its top at -H/2) moving at u along +x: skin friction on the plan
  // area plus form drag on the front face (face_x x H); single formulas, so 1e-14
  const double u = 0.7, z = -p.height;
  const Vec3<double> fx = dr.force(z, {u, 0, 0}, all);
  CHECK(fx.x() == Approx(-q *
                         (p.skin_friction_coefficient * p.plan_area +
                          p.drag_coefficient * p.face_x * p.height) *
                         u * u)
                      .epsilon(1e-14));
  CHECK(fx.y() == 0);
  CHECK(fx.z() == 0);
  // along -y: the y face's width
  const Vec3<double> fy = dr.force(z, {0, -u, 0}, all);
  CHECK(fy.y() == Approx(q *
                         (p.skin_friction_coefficient * p.plan_area +
                          p.drag_coefficient * p.face_y * p.height) *
                         u * u)
                      .epsilon(1e-14));
  // heave: the underside pushes water down, the top (under water) pushes it up
  CHECK(dr.force(z, {0, 0, -u}, all).z() ==
        Approx(q * p.drag_coefficient * p.plan_area * u * u).epsilon(1e-14));
  CHECK(dr.force(z, {0, 0, u}, all).z() ==
        Approx(-q * p.drag_coefficient * p.plan_area * u * u).epsilon(1e-14));
  // half submerged (centre at the surface): the vertical faces' wet part halves, the top is dry
  const Vec3<double> fh = dr.force(0.0, {u, 0, u}, all);
  CHECK(fh.x() == Approx(-q *
                         (p.skin_friction_coefficient * p.plan_area +  // |u_h| = u
                          p.drag_coefficient * p.face_x * 0.5 * p.height) *
                         u * u)
                      .epsilon(1e-14));
  CHECK(fh.z() == 0);
  // out of the water: nothing
  CHECK(dr.force(p.height, {u, u, u}, all).norm() == 0);
  // covered faces feel no form drag; a covered underside no skin friction
  CHECK(dr.force(z, {u, 0, 0}, static_cast<std::uint8_t>(all & ~Drag::px & ~Drag::bottom)).x() ==
        0);
  // dissipative for any relative velocity, exposure and depth (F . u <= 0)
  Rng rng(7);
  for (int k = 0; k < 2000; ++k) {
    const Vec3<double> v(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const auto ex = static_cast<std::uint8_t>(rng.uniform(0, 64));
    const double zz = rng.uniform(-0.2, 0.1);
    CHECK(dr.force(zz, v, ex).dot(v) <= 0);
  }
  // a current: the drag follows the relative velocity
  auto pc = cell_params();
  pc.current = {0.3, 0, 0};
  const Drag dc(pc);
  CHECK(dc.force(z, {0.3, 0, 0}, all).norm() == 0);
  // bad parameters name themselves
  auto bad = cell_params();
  bad.face_x = 0;
  CHECK_THROWS_WITH(Drag(bad), Catch::Contains("face_x"));
  bad = cell_params();
  bad.skin_friction_coefficient = -1;
  CHECK_THROWS_WITH(Drag(bad), Catch::Contains("skin_friction_coefficient"));
}

TEST_CASE("cell drag: the bonds cover the faces they point through, free faces stay exposed",
          "[unit][water][cell_drag]") {
  // a simple cubic block 3 x 3 x 2 of d = 0.1: every touching pair bonded
  pack::BoxSpec b;
  b.size = {0.3, 0.3, 0.2};
  b.diameter = 0.1;
  const auto pk = pack::box<double>(b);
  REQUIRE(pk.positions.size() == 18);
  Mat3X<double> x(3, 18);
  ArrayX<double> r(18);
  for (int i = 0; i < 18; ++i) x.col(i) = pk.positions[static_cast<std::size_t>(i)], r[i] = 0.05;
  const Bonds bonds(pack::bonded_pairs(x, r, 0.01));
  Drag dr(cell_params());
  // nothing known yet: all exposed
  CHECK(dr.exposed(5) == Drag::all);
  dr.topology(x, bonds.view());
  for (int i = 0; i < 18; ++i) {
    const int ix = i % 3, iy = (i / 3) % 3, iz = i / 9;
    std::uint8_t want = 0;
    if (ix == 2) want |= Drag::px;
    if (ix == 0) want |= Drag::mx;
    if (iy == 2) want |= Drag::py;
    if (iy == 0) want |= Drag::my;
    if (iz == 1) want |= Drag::top;
    if (iz == 0) want |= Drag::bottom;
    INFO("particle " << i);
    CHECK(static_cast<int>(dr.exposed(i)) == static_cast<int>(want));
  }
  // a broken bond exposes both faces of its crack
  Bonds cut = bonds;
  for (std::size_t k = 0; k < cut.a.size(); ++k)
    if (cut.a[k] == 4 && cut.b[k] == 5) cut.intact[k] = 0;
  dr.topology(x, cut.view());
  CHECK((dr.exposed(4) & Drag::px) != 0);
  CHECK((dr.exposed(5) & Drag::mx) != 0);
  CHECK((dr.exposed(3) & Drag::px) == 0);
}

TEST_CASE(
    "an intact drifting sheet feels the plate's drag at d and d/2 for every lattice, "
    "not the spheres'",
    "[unit][water][cell_drag]") {
  // A 4 x 3 m sheet of 0.2 m ice drifting at 0.8 m/s in still water. The plate formula (physics.md
  // 6) is skin friction on the plan area plus form drag on the submerged front (the draft). The
  // issue asks for 20 %; the lattice's discrete edges differ from the plate by a sphere at each
  // end of a row (d / L ~ 2.5 %) and the front's per-sphere width by the lattice's own geometry
  // (pack::cell's face widths): 5 % bounds both at d and at d / 2.
  const double L = 4.0, W = 3.0, v = 0.8;
  for (const auto lat : {pack::Lattice::simple_cubic, pack::Lattice::fcc, pack::Lattice::hcp}) {
    for (const double d : {0.1, 0.05}) {
      scene::LevelIce s;
      s.h = 0.2;
      s.d = d;
      s.v = v;
      s.sheet.lattice = lat;
      auto ps = scene::floating_sheet(s, 0.0, 0.0, L, W);
      const Bonds bonds(pack::bonded_pairs(ps.x, ps.radius, 0.01));
      auto water = s.water();
      water.topology(ps.x, bonds.view());
      Vec3<double> F = Vec3<double>::Zero(), Fs = Vec3<double>::Zero();
      const auto spheres = make_water(s.wp);
      for (index_t i = 0; i < ps.size(); ++i) {
        const BodyState<double> st{ps.x.col(i),  ps.v.col(i), ps.omega.col(i),
                                   ps.radius[i], ps.mass[i],  i};
        Vec3<double> t = Vec3<double>::Zero();
        std::get<CellDrag<double>>(water.forces).apply(st, F, t);
        std::get<WaterDrag<double>>(spheres.forces).apply(st, Fs, t);
      }
      const double draft = s.h * s.rho_i / s.rho_w;
      const double plate = plate_drag(L, W, draft, v, s.wp);
      INFO(pack::to_string(lat) << ", d = " << d << ": cells " << -F.x() << " N, plate " << plate
                                << " N, spheres " << -Fs.x() << " N");
      CHECK(-F.x() == Approx(plate).epsilon(0.05));
      CHECK(std::abs(F.y()) < 1e-9 * plate);  // symmetric sheet, flow along x
      CHECK(std::abs(F.z()) < 1e-9 * plate);  // no heave
      // the old per-sphere form drag (every submerged sphere a ball in the flow) is more than
      // ten times the plate's: the bug physics.md 6 describes
      CHECK(-Fs.x() > 10 * plate);
    }
  }
}

TEST_CASE("a free floating piece coasts the distance of the plate's quadratic drag",
          "[unit][water][cell_drag]") {
  // A bonded 1.0 x 0.5 m piece of 0.2 m ice (d = 0.1, simple cubic), released at u0 = 2 m/s
  // along x in still water. Quadratic drag m du/dt = -c u^2 with c = 1/2 rho_w (C_w A + C_d
  // draft W) gives u = u0 / (1 + u0 t / lambda), lambda = m / c, and the distance to half speed
  // lambda ln 2 (1.7 m here; the spheres' old drag stopped a piece in ~0.12 m). The issue asks
  // for a factor 2; the closed form holds for the discrete piece exactly but for the piece's
  // pitch under its front's drag (a few mm of the front's 0.18 m wet height, the skin's speed
  // shifted by the heave): 3 % bounds those (measured: 0.3 %).
  scene::LevelIce s;
  s.h = 0.2;
  s.d = 0.1;
  s.v = 2.0;
  const double Lp = 1.0, Wp = 0.5;
  auto ps = scene::floating_sheet(s, 0.0, 0.0, Lp, Wp);
  for (index_t i = 0; i < ps.size(); ++i) ps.set_free(i);  // no far field: a free piece
  auto sim = scene::make_ice_sim(s, std::move(ps), NoDamping{});
  const double m = s.rho_i * Lp * Wp * s.h;
  const double draft = s.h * s.rho_i / s.rho_w;
  const double c = 0.5 * s.rho_w *
                   (s.wp.skin_friction_coefficient * Lp * Wp + s.wp.drag_coefficient * draft * Wp);
  const double lambda = m / c;
  const double dt = 0.5 * sim->timestep_limit().dt_crit;
  auto mean = [&](int row) { return sim->particles().v.row(row).mean(); };
  auto centre = [&]() { return sim->particles().x.row(0).mean(); };
  const double x0 = centre();
  std::int64_t n = 0;
  while (mean(0) > 0.5 * s.v && n < 2'000'000) {
    sim->step(dt);
    ++n;
  }
  const double dist = centre() - x0;
  const double t = static_cast<double>(n) * dt;
  INFO("coasted " << dist << " m in " << t << " s; closed form " << lambda * std::log(2.0)
                  << " m in " << lambda / s.v << " s");
  CHECK(dist == Approx(lambda * std::log(2.0)).epsilon(0.03));
  CHECK(t == Approx(lambda / s.v).epsilon(0.03));
  // the piece stays afloat and level: no vertical drift beyond the heave it set off
  CHECK(std::abs(mean(2)) < 0.05 * s.v);
}
