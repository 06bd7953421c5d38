// Axisymmetric profile bodies (cones, double cone, cylinder): the closest-point query against the
// analytic distance to a cone, in the vertex regions, on the axis, against brute force over a
// dense discretisation (meridian and full 3D), continuity; the factories' geometry and input
// checks; and a sphere resting on a frictionless cone feels a force normal to its surface.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/simulation.hpp>
#include <limits>
#include <random>

using namespace icedem;
using V = Vec3<double>;
using P2 = geom::Profile<double>::Vec2;

namespace {
constexpr double deg = pi / 180;

// D_waterline 3, 60 degrees, neck 1, 1 below the waterline, leg 1 above the neck; axis (0.7, -0.4)
struct Cone {
  double Dw = 3, alpha = 60, Dt = 1, below = 1, leg = 1, ax = 0.7, ay = -0.4;
  geom::Profile<double> g = geom::upward_cone(Dw, alpha, Dt, below, leg, ax, ay);
  double ta = std::tan(alpha * deg), sa = std::sin(alpha * deg), ca = std::cos(alpha * deg);
  double Rw = Dw / 2, Rt = Dt / 2, zn = (Rw - Rt) * ta, zb = -below, Rb = Rw + below / ta,
         zt = zn + leg;
  // world point from meridian coordinates at azimuth phi
  [[nodiscard]] V world(double rho, double z, double phi) const {
    return {ax + rho * std::cos(phi), ay + rho * std::sin(phi), z};
  }
  // independent inside test of the solid: below the face line, inside the leg, between the flats
  [[nodiscard]] bool inside(double rho, double z) const {
    if (z <= zb || z >= zt) return false;
    return z < zn ? rho < Rb - (z - zb) / ta : rho < Rt;
  }
};

// the defining identities of a query: |normal| = 1, p = point + distance * normal, and the
// point lies on the surface; roundings of O(1) coordinates only: 1e-12
template <class G>
void check_identity(const G& g, const V& p) {
  const auto sp = g.closest(p);
  INFO("p = " << p.transpose() << " d = " << sp.distance);
  CHECK(std::abs(sp.normal.norm() - 1) < 1e-12);
  CHECK((sp.point + sp.distance * sp.normal - p).norm() < 1e-12);
  CHECK(std::abs(g.closest(sp.point).distance) < 1e-12);
}

// brute-force distance from q = (rho, z) to a dense discretisation of the polyline (spacing <= h)
double brute_meridian(const geom::Profile<double>& g, const P2& q, double h) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < g.points.size(); ++k) {
    const P2 a = g.points[k], e = g.points[k + 1] - a;
    const int n = static_cast<int>(std::ceil(e.norm() / h));
    for (int i = 0; i <= n; ++i) best = std::min(best, (q - (a + (double(i) / n) * e)).norm());
  }
  return best;
}
}  // namespace

TEST_CASE("profile: distance to the conical face matches the analytic cone distance",
          "[unit][geometry]") {
  const Cone c;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  const P2 base(c.Rb, c.zb), gen(-c.ca, c.sa), n(c.sa, c.ca);  // generator (up the face) and normal
  const double L = (P2(c.Rt, c.zn) - base).norm();
  for (int k = 0; k < 400; ++k) {
    // a foot on the middle of the face, off it by up to 0.3 outside or 0.2 inside, any azimuth
    const double s = (0.2 + 0.6 * U(rng)) * L,
                 off = k % 2 ? 0.3 * U(rng) + 1e-3 : -(0.2 * U(rng) + 1e-3);
    const P2 q = base + s * gen + off * n;
    const double phi = 2 * pi * U(rng);
    const V p = c.world(q.x(), q.y(), phi);
    const auto sp = c.g.closest(p);
    // signed distance to the cone rho sin(a) + z cos(a) = Rw sin(a) (the face's supporting cone)
    const double exact = (q.x() - c.Rw) * c.sa + q.y() * c.ca;
    INFO("rho = " << q.x() << " z = " << q.y() << " phi = " << phi);
    CHECK(sp.distance == Approx(exact).margin(1e-13));  // roundings of O(1) terms
    // the normal is the face's: (sin a u, cos a), u the radial direction of p
    const V nexp(c.sa * std::cos(phi), c.sa * std::sin(phi), c.ca);
    CHECK((sp.normal - nexp).norm() < 1e-13);  // exact formula, roundings only
    CHECK((sp.point - (p - exact * nexp)).norm() < 1e-12);
    check_identity(c.g, p);
  }
}

TEST_CASE("profile: the upward cone's face has the requested slope", "[unit][geometry]") {
  for (double a : {15.0, 45.0, 60.0, 75.0, 89.0}) {
    const auto g = geom::upward_cone(3.0, a, 1.0, 1.0, 1.0);
    REQUIRE(g.points.size() == 5);  // base centre, base rim, neck, leg top, lid centre
    const P2 d = g.points[2] - g.points[1];
    // atan2 of the generator and acos of the face normal: roundings of tan/atan, 1e-12 rad
    CHECK(std::atan2(d.y(), -d.x()) == Approx(a * deg).margin(1e-12));
    const auto sp = g.closest(V(2.0, 0.3, 0.1));  // a point off the face, in front of it
    CHECK(std::acos(sp.normal.z()) == Approx(a * deg).margin(1e-12));
    // the waterline radius is D_waterline / 2: the face crosses z = 0 at rho = 1.5
    const double rho0 = g.points[1].x() - g.points[1].y() * d.x() / d.y();
    CHECK(rho0 == Approx(1.5).margin(1e-12));                               // roundings only
    CHECK(g.points[2].x() == 0.5);                                          // the neck
    CHECK(g.points[3].y() - g.points[2].y() == Approx(1.0).margin(1e-12));  // the leg's length
  }
  // the downward cone is its mirror image in the waterline, the apex cone ends on the axis
  const auto dn = geom::downward_cone(3.0, 60, 1.0, 1.0, 1.0);
  const auto up = geom::upward_cone(3.0, 60, 1.0, 1.0, 1.0);
  REQUIRE(dn.points.size() == up.points.size());
  for (std::size_t k = 0; k < up.points.size(); ++k) {
    CHECK(dn.points[k].x() == up.points[up.points.size() - 1 - k].x());
    CHECK(dn.points[k].y() == -up.points[up.points.size() - 1 - k].y());
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int k = 0; k < 200; ++k) {
    const V p(U(rng), U(rng), U(rng));
    const auto a = up.closest(p), b = dn.closest(V(p.x(), p.y(), -p.z()));
    CHECK(a.distance ==
          Approx(b.distance).margin(1e-13));  // mirror: identical arithmetic up to sign
    CHECK(a.normal.z() == Approx(-b.normal.z()).margin(1e-13));
  }
  const auto apex = geom::upward_cone(2.0, 45, 0.0, 0.5, 0.0);
  REQUIRE(apex.points.size() == 3);
  CHECK(apex.points.back().x() == 0);
  CHECK(apex.points.back().y() == Approx(1.0).margin(1e-15));  // tan 45 deg rounds: one radius up
}

TEST_CASE("profile: vertex regions at the base rim, the neck and the lid rim", "[unit][geometry]") {
  const Cone c;
  const P2 rim(c.Rb, c.zb), neck(c.Rt, c.zn), lid(c.Rt, c.zt);
  const double phi = 1.1;
  auto meridian_of = [&](const V& p) { return P2(std::hypot(p.x() - c.ax, p.y() - c.ay), p.z()); };
  for (int k = 1; k < 20; ++k) {
    const double r = 0.05 + 0.01 * k;
    // base rim (convex): outside, between the base normal (-90 deg) and the face normal (30 deg)
    {
      const double th = (-90 + 120.0 * k / 20) * deg;
      const P2 q = rim + r * P2(std::cos(th), std::sin(th));
      const auto sp = c.g.closest(c.world(q.x(), q.y(), phi));
      CHECK(sp.distance == Approx(r).margin(1e-13));  // roundings
      CHECK((meridian_of(sp.point) - rim).norm() < 1e-13);
      check_identity(c.g, c.world(q.x(), q.y(), phi));
    }
    // lid rim (convex): outside, between the leg normal (0) and the lid normal (90 deg)
    {
      const double th = (90.0 * k / 20) * deg;
      const P2 q = lid + r * P2(std::cos(th), std::sin(th));
      const auto sp = c.g.closest(c.world(q.x(), q.y(), phi));
      CHECK(sp.distance == Approx(r).margin(1e-13));
      CHECK((meridian_of(sp.point) - lid).norm() < 1e-13);
    }
    // neck (concave seen from outside): the vertex region is inside, between the inward
    // normals of the leg (180 deg) and of the face (210 deg)
    {
      const double th = (180 + 30.0 * k / 20) * deg;
      const P2 q = neck + r * 0.5 * P2(std::cos(th), std::sin(th));
      const auto sp = c.g.closest(c.world(q.x(), q.y(), phi));
      CHECK(sp.distance == Approx(-0.5 * r).margin(1e-13));
      CHECK((meridian_of(sp.point) - neck).norm() < 1e-13);
      check_identity(c.g, c.world(q.x(), q.y(), phi));
    }
    // outside the neck: the exterior wedge runs from the face (-60 deg) to the leg (90 deg);
    // the nearer of the face and the leg, split by the bisector of their normals (15 deg)
    {
      const double th = (-50 + 130.0 * k / 20) * deg;
      const P2 q = neck + r * P2(std::cos(th), std::sin(th));
      const double inf = std::numeric_limits<double>::infinity();
      // face: the foot is on the face while th <= 30 deg; leg: while q is above the neck
      const double d_face = th <= 30 * deg ? (q.x() - c.Rw) * c.sa + q.y() * c.ca : inf;
      const double d_leg = th >= 0 ? q.x() - c.Rt : inf;
      const auto sp = c.g.closest(c.world(q.x(), q.y(), phi));
      INFO("theta = " << th / deg);
      CHECK(sp.distance == Approx(std::min(d_face, d_leg)).margin(1e-13));  // roundings
      CHECK(sp.distance < r);  // never the vertex itself: it is a concave corner
      check_identity(c.g, c.world(q.x(), q.y(), phi));
    }
  }
  // on a vertex: the bisector of the adjacent normals (roundings only)
  const auto on_rim = c.g.closest(c.world(rim.x(), rim.y(), 0));
  CHECK(on_rim.distance == 0);
  const V bis = V(c.sa, 0, c.ca - 1).normalized();  // (face normal + base normal) / |.|
  CHECK((on_rim.normal - bis).norm() < 1e-12);
}

TEST_CASE("profile: points exactly on the axis", "[unit][geometry]") {
  const Cone c;
  // above the lid and below the base: the nearest point is on the axis, the normal vertical
  for (double h : {0.0, 1e-9, 0.1, 2.0}) {
    const auto up = c.g.closest(V(c.ax, c.ay, c.zt + h));
    CHECK(up.distance == Approx(h).margin(1e-15));  // one subtraction
    CHECK((up.point - V(c.ax, c.ay, c.zt)).norm() < 1e-15);
    CHECK((up.normal - V(0, 0, 1)).norm() < 1e-15);
    const auto dn = c.g.closest(V(c.ax, c.ay, c.zb - h));
    CHECK(dn.distance == Approx(h).margin(1e-15));
    CHECK((dn.normal - V(0, 0, -1)).norm() < 1e-15);
  }
  // inside, on the axis in the leg: the mantle (0.5 away) is nearer than the lid (0.8) and the
  // neck rim (0.54); the answer is one point of the whole nearest circle, at +x by convention
  {
    const V p(c.ax, c.ay, c.zn + 0.2);
    const auto sp = c.g.closest(p);
    CHECK(sp.distance == Approx(-0.5).margin(1e-13));  // roundings
    CHECK((sp.point - V(c.ax + 0.5, c.ay, p.z())).norm() < 1e-13);
    CHECK((sp.normal - V(1, 0, 0)).norm() < 1e-13);
    check_identity(c.g, p);
  }
  {  // nearer the lid than the mantle
    const V p(c.ax, c.ay, c.zt - 0.1);
    const auto sp = c.g.closest(p);
    CHECK(sp.distance == Approx(-0.1).margin(1e-13));
    CHECK((sp.normal - V(0, 0, 1)).norm() < 1e-13);
    check_identity(c.g, p);
  }
  {  // a long leg: the mantle is nearest from the axis; any point of the circle at radius 0.5
    const auto g = geom::upward_cone(3.0, 60, 1.0, 1.0, 5.0, 0.7, -0.4);
    const V p(0.7, -0.4, c.zn + 2.5);
    const auto sp = g.closest(p);
    CHECK(sp.distance == Approx(-0.5).margin(1e-13));
    CHECK(std::hypot(sp.point.x() - 0.7, sp.point.y() + 0.4) == Approx(0.5).margin(1e-13));
    CHECK(sp.point.z() == Approx(p.z()).margin(1e-13));
    CHECK((sp.normal - V(1, 0, 0)).norm() < 1e-13);  // the documented fixed radial direction
    check_identity(g, p);
  }
  {  // a pointed apex on the axis: above it, the apex itself; the base below
    const auto g = geom::upward_cone(2.0, 45, 0.0, 0.5, 0.0, -1.0, 2.0);
    for (double h : {0.0, 0.3, 1.0}) {
      const auto sp = g.closest(V(-1, 2, 1 + h));
      CHECK(sp.distance == Approx(h).margin(1e-15));
      CHECK((sp.point - V(-1, 2, 1)).norm() < 1e-15);
      CHECK((sp.normal - V(0, 0, 1)).norm() < 1e-15);  // also on the apex: the mirror bisector
    }
    // inside on the axis below the apex (45 deg): the face is nearer than the apex
    const auto in = g.closest(V(-1, 2, 0.5));
    CHECK(in.distance == Approx(-0.5 * std::sqrt(0.5)).margin(1e-13));
  }
}

TEST_CASE("profile: exact against brute force, sign against an independent inside test",
          "[unit][geometry]") {
  const Cone c;
  const double h = 1e-3;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> R(0, 2.6), Z(-1.6, 3.3), A(0, 2 * pi);
  for (int k = 0; k < 3000; ++k) {
    const double rho = k < 100 ? 0.0 : R(rng), z = Z(rng), phi = A(rng);  // some on the axis
    const V p = c.world(rho, z, phi);
    const auto sp = c.g.closest(p);
    const double brute = brute_meridian(c.g, P2(rho, z), h);
    INFO("rho = " << rho << " z = " << z);
    // the dense points lie on the polyline, so brute >= |exact|; the nearest of them is within
    // half a spacing of the exact nearest point, so brute <= |exact| + h/2 (roundings: 1e-12)
    CHECK(brute >= std::abs(sp.distance) - 1e-12);
    CHECK(brute <= std::abs(sp.distance) + h / 2 + 1e-12);
    if (std::abs(sp.distance) > 1e-9)
      CHECK((sp.distance < 0) == c.inside(rho, z));  // off the surface
    check_identity(c.g, p);
  }
}

TEST_CASE("profile: full 3D brute force over the revolved surface", "[unit][geometry]") {
  // independent of the meridian reduction: the nearest of a grid on the revolved surface
  const Cone c;
  const double hm = 2e-3;
  const int M = 720;
  std::vector<V> grid;
  for (std::size_t k = 0; k + 1 < c.g.points.size(); ++k) {
    const P2 a = c.g.points[k], e = c.g.points[k + 1] - a;
    const int n = static_cast<int>(std::ceil(e.norm() / hm));
    for (int i = 0; i <= n; ++i) {
      const P2 q = a + (double(i) / n) * e;
      for (int j = 0; j < M; ++j) grid.push_back(c.world(q.x(), q.y(), 2 * pi * j / M));
    }
  }
  // cell half diagonal: half the meridian spacing and half the widest azimuthal chord
  const double tol = std::hypot(hm / 2, pi * c.Rb / M);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> X(-2.2, 3.6), Y(-2.8, 2.0), Z(-1.5, 3.2);
  for (int k = 0; k < 12; ++k) {
    const V p(X(rng), Y(rng), Z(rng));
    double best = std::numeric_limits<double>::infinity();
    for (const V& g : grid) best = std::min(best, (g - p).squaredNorm());
    best = std::sqrt(best);
    const auto sp = c.g.closest(p);
    INFO("p = " << p.transpose());
    CHECK(best >= std::abs(sp.distance) - 1e-12);  // grid points are on the surface
    CHECK(best <= std::abs(sp.distance) + tol);
  }
}

TEST_CASE("profile: the distance is continuous (1-Lipschitz) across region boundaries",
          "[unit][geometry]") {
  const Cone c;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int line = 0; line < 200; ++line) {
    // random segments through the neighbourhood of the body, many crossing several regions
    const V a(c.ax + 2.5 * U(rng), c.ay + 2.5 * U(rng), 1 + 2.2 * U(rng));
    const V b(c.ax + 2.5 * U(rng), c.ay + 2.5 * U(rng), 1 + 2.2 * U(rng));
    double prev = c.g.closest(a).distance;
    const int n = 400;
    for (int i = 1; i <= n; ++i) {
      const V p = a + (b - a) * (double(i) / n);
      const double d = c.g.closest(p).distance;
      // |d(p) - d(q)| <= |p - q| for a signed distance; roundings 1e-12
      CHECK(std::abs(d - prev) <= (b - a).norm() / n + 1e-12);
      prev = d;
    }
  }
}

TEST_CASE("profile: cylinder and double cone", "[unit][geometry]") {
  // the profile cylinder against the independent geom::Cylinder (axis z, same extent)
  const auto pc = geom::cylinder(1.2, -0.5, 1.5, 0.3, 0.2);
  const geom::Cylinder<double> ref{{0.3, 0.2, 0.5}, {0, 0, 1}, 0.6, 1.0};
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> U(-1.5, 2.0);
  for (int k = 0; k < 500; ++k) {
    const V p(U(rng), U(rng), U(rng));
    const auto a = pc.closest(p), b = ref.closest(p);
    CHECK(a.distance == Approx(b.distance).margin(1e-12));  // two exact methods: roundings only
    if (std::abs(a.distance) > 1e-9 && std::hypot(p.x() - 0.3, p.y() - 0.2) > 1e-9)
      CHECK((a.point - b.point).norm() < 1e-9);  // a unique nearest point off the axis
    check_identity(pc, p);
  }
  // double cone: edge D 4 at z = -0.5, 45 deg, necks 1; upper face up-breaking, lower down
  const auto dc = geom::double_cone(4.0, 45, 1.0, 0.5, 0.5, -0.5);
  REQUIRE(dc.points.size() == 7);
  CHECK(dc.points[3] == P2(2.0, -0.5));                         // the edge
  CHECK(dc.points[4].y() == Approx(-0.5 + 1.5).margin(1e-12));  // upper neck (R_e - R_n) tan 45
  const auto upper = dc.closest(V(1.5, 0, 0.5));                // in front of the upper face
  const auto lower = dc.closest(V(1.5, 0, -1.5));               // in front of the lower face
  CHECK(upper.normal.isApprox(V(1, 0, 1).normalized(), 1e-12));
  CHECK(lower.normal.isApprox(V(1, 0, -1).normalized(), 1e-12));
  CHECK(dc.bbox_lo().isApprox(V(-2, -2, -2.5)));
  CHECK(dc.bbox_hi().isApprox(V(2, 2, 1.5)));
}

TEST_CASE("profile: bad geometry is refused with the field named", "[unit][geometry]") {
  using Catch::Contains;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(geom::upward_cone(3.0, 0, 1.0, 1.0, 1.0), InputError);
  CHECK_THROWS_WITH(geom::upward_cone(3.0, 0, 1.0, 1.0, 1.0), Contains("upward_cone angle_deg"));
  CHECK_THROWS_WITH(geom::upward_cone(3.0, 90, 1.0, 1.0, 1.0), Contains("upward_cone angle_deg"));
  CHECK_THROWS_WITH(geom::upward_cone(3.0, nan, 1.0, 1.0, 1.0), Contains("upward_cone angle_deg"));
  CHECK_THROWS_WITH(geom::upward_cone(3.0, 60, 3.0, 1.0, 1.0), Contains("upward_cone D_top"));
  CHECK_THROWS_WITH(geom::upward_cone(3.0, 60, 4.0, 1.0, 1.0), Contains("upward_cone D_top"));
  CHECK_THROWS_WITH(geom::upward_cone(-3.0, 60, 1.0, 1.0, 1.0),
                    Contains("upward_cone D_waterline"));
  CHECK_THROWS_WITH(geom::upward_cone(3.0, 60, 1.0, -1.0, 1.0),
                    Contains("upward_cone depth_below"));
  CHECK_THROWS_WITH(geom::upward_cone(3.0, 60, 1.0, 1.0, -1.0), Contains("upward_cone leg_height"));
  CHECK_THROWS_WITH(geom::upward_cone(3.0, 60, 0.0, 1.0, 1.0), Contains("upward_cone leg_height"));
  CHECK_THROWS_WITH(geom::upward_cone(3.0, 60, 1.0, 1.0, 1.0, nan), Contains("upward_cone x"));
  CHECK_THROWS_WITH(geom::downward_cone(3.0, 95, 1.0, 1.0, 1.0),
                    Contains("downward_cone angle_deg"));
  CHECK_THROWS_WITH(geom::downward_cone(3.0, 60, 3.5, 1.0, 1.0),
                    Contains("downward_cone D_bottom"));
  CHECK_THROWS_WITH(geom::downward_cone(3.0, 60, 1.0, -1.0, 1.0),
                    Contains("downward_cone height_above"));
  CHECK_THROWS_WITH(geom::downward_cone(3.0, 60, 1.0, 1.0, -1.0),
                    Contains("downward_cone leg_depth"));
  CHECK_THROWS_WITH(geom::double_cone(3.0, 60, 3.0, 1.0, 1.0), Contains("double_cone D_neck"));
  CHECK_THROWS_WITH(geom::double_cone(3.0, -60, 1.0, 1.0, 1.0), Contains("double_cone angle_deg"));
  CHECK_THROWS_WITH(geom::cylinder(1.0, 1.0, 0.5), Contains("cylinder z_top"));
  CHECK_THROWS_WITH(geom::cylinder(-1.0, 0.0, 0.5), Contains("cylinder D"));
  // the polyline's own rules
  using G = geom::Profile<double>;
  CHECK_THROWS_WITH((G{{P2(0, 0), P2(1, 1)}, P2(0, 0)}.validate()),
                    Contains("profile points (count)"));
  CHECK_THROWS_WITH((G{{P2(0.1, 0), P2(1, 0), P2(0, 1)}, P2(0, 0)}.validate()),
                    Contains("profile point 0 rho"));
  CHECK_THROWS_WITH((G{{P2(0, 0), P2(1, 0), P2(0.2, 1)}, P2(0, 0)}.validate()),
                    Contains("profile point 2 rho"));
  CHECK_THROWS_WITH((G{{P2(0, 0), P2(-1, 0), P2(0, 1)}, P2(0, 0)}.validate()),
                    Contains("profile point 1 rho"));
  CHECK_THROWS_WITH((G{{P2(0, 0), P2(1, nan), P2(0, 1)}, P2(0, 0)}.validate()),
                    Contains("profile point 1 z"));
  CHECK_THROWS_WITH((G{{P2(0, 1), P2(1, 0), P2(0, 0)}, P2(0, 0)}.validate()),
                    Contains("profile last point z"));
  CHECK_THROWS_WITH((G{{P2(0, 0), P2(1, 0), P2(1, 0), P2(0, 1)}, P2(0, 0)}.validate()),
                    Contains("profile segment 1 length"));
  CHECK_THROWS_WITH((G{{P2(0, 0), P2(1, 0), P2(0, 1)}, P2(nan, 0)}.validate()),
                    Contains("profile axis_point x"));
  // a polyline that crosses itself (a bow-tie): zero enclosed area. A simple polyline of the
  // required form is always counter-clockwise; the area check guards the crossing cases
  CHECK_THROWS_AS((G{{P2(0, 0), P2(1, 2), P2(1, 0), P2(0, 2)}, P2(0, 0)}.validate()), InputError);
  CHECK_THROWS_WITH(
      (G{{P2(0, 0), P2(2, 0), P2(2, 2), P2(0.5, 1), P2(3, 1), P2(3, 3), P2(0, 3)}, P2(0, 0)}
           .validate()),
      Contains("intersect"));
  CHECK_THROWS_WITH((G{{P2(0, 0), P2(2, 0), P2(1, 0), P2(1, 1), P2(0, 1)}, P2(0, 0)}.validate()),
                    Contains("folds back"));
  CHECK_NOTHROW((G{{P2(0, 0), P2(1, 0), P2(0, 1)}, P2(0, 0)}.validate()));  // the minimal triangle
}

TEST_CASE("profile: float build", "[unit][geometry]") {
  const auto g = geom::upward_cone<float>(3.0f, 60.0f, 1.0f, 1.0f, 1.0f);
  const auto sp = g.closest(Vec3<float>(2.0f, 0.0f, 0.3f));
  const float exact =
      (2.0f - 1.5f) * std::sin(60.0f * float(deg)) + 0.3f * std::cos(60.0f * float(deg));
  CHECK(sp.distance == Approx(exact).margin(1e-6));  // float roundings of O(1) terms
}

TEST_CASE("a sphere resting on a frictionless cone is pushed normal to the face",
          "[unit][geometry]") {
  // end to end: the profile as a structure, a single sphere under gravity on the 60 degree face
  const Cone c;
  const double R = 0.1, rho = 900, kn = 1e6, phi = 40 * deg;
  ParticleStore<double> ps;
  const double m = rho * 4.0 / 3.0 * pi * R * R * R;
  const double N = m * standard_gravity * c.ca;  // the normal load on a frictionless incline
  const P2 foot(c.Rw - 0.5 / c.ta, 0.5), n2(c.sa, c.ca);
  const P2 q = foot + (R - N / kn) * n2;  // at the static overlap N / kn
  ps.add(c.world(q.x(), q.y(), phi), R, rho);
  using Sim = Simulation<double, LinearContact<double>, NoBonds, NoBroadphase, Gravity<double>>;
  Sim sim(std::move(ps));
  // frictionless, damped normal spring (restitution 0.3) so that the normal load settles
  sim.add_structure(c.g, LinearContact<double>({kn, 0.4 * kn, 0.0, 0.3}), "cone");
  const V nface(c.sa * std::cos(phi), c.sa * std::sin(phi), c.ca);  // outward face normal at phi
  int steps = 0;
  sim.run(2000, 1e-4, [&](const Sim& s) {  // 0.2 s: it slides ~0.17 m down the 3.2 m face
    const auto& st = s.structure(0);
    REQUIRE(st.contacts == 1);
    const V F = -st.force;  // the force of the cone on the sphere
    // normal to the face: the angle from the vertical is the cone angle, the horizontal part
    // along the sphere's azimuth (frictionless: the force is fn * normal, roundings only)
    CHECK(std::atan2(std::hypot(F.x(), F.y()), F.z()) == Approx(c.alpha * deg).margin(1e-12));
    CHECK((F.normalized() - nface).norm() < 1e-12);
    ++steps;
  });
  CHECK(steps == 2000);
  // settled normal load: m g cos(alpha) (damping ratio ~0.36 at omega ~ 500 rad/s: the transient
  // is e^-36 after 0.2 s; the sphere's path along the generator is straight, so no curvature term)
  CHECK(sim.structure(0).force.norm() == Approx(N).epsilon(1e-6));
  // and it slides down along the generator with g sin(alpha): no spin, no azimuthal drift
  const V x = sim.particles().x.col(0);
  CHECK(std::atan2(x.y() - c.ay, x.x() - c.ax) == Approx(phi).margin(1e-12));
  CHECK(sim.particles().omega.col(0).norm() < 1e-12);
  CHECK(sim.particles().v.col(0).dot(nface) == Approx(0).margin(1e-6));  // stays on the face
}
