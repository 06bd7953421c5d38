// Closest-point queries of the lab-test shapes against hand-computed values.
#include <catch2/catch.hpp>
#include <icedem/geometry.hpp>

using namespace icedem;
using V = Vec3<double>;

namespace {
// the defining identity of every query: p = point + distance * normal, |normal| = 1
template <class G>
void check_identity(const G& g, const V& p) {
  const auto sp = g.closest(p);
  CHECK(sp.normal.norm() == Approx(1.0).epsilon(1e-12));
  CHECK((sp.point + sp.distance * sp.normal - p).norm() < 1e-12);
}
}  // namespace

TEST_CASE("plane: signed distance along the (normalised) normal", "[unit][geometry]") {
  const geom::Plane<double> pl{{0, 0, 1}, {0, 0, 2}};
  const auto sp = pl.closest({3, 4, 1.5});
  CHECK(sp.distance == Approx(0.5));
  CHECK(sp.point.isApprox(V(3, 4, 1)));
  CHECK(pl.closest({0, 0, 0}).distance == Approx(-1.0));
  check_identity(pl, {1, 2, 3});
}

TEST_CASE("box: faces, edges, corners and the inside", "[unit][geometry]") {
  const geom::Box<double> b{{0, 0, 0}, {1, 2, 3}};
  CHECK(b.closest({0.5, 1, 3.2}).distance == Approx(0.2));  // face
  CHECK(b.closest({1.3, 2.4, 1}).distance == Approx(0.5));  // edge: 3-4-5
  CHECK(b.closest({-1, -2, -2}).distance == Approx(3.0));   // corner: 1-2-2
  CHECK(b.closest({-1, -2, -2}).point.isApprox(V(0, 0, 0)));
  const auto in = b.closest({0.9, 1, 1.5});  // inside, near x = 1
  CHECK(in.distance == Approx(-0.1));
  CHECK(in.normal.isApprox(V(1, 0, 0)));
  for (const V& p :
       {V(0.5, 1, 3.2), V(1.3, 2.4, 1), V(-1, -2, -2), V(0.9, 1, 1.5), V(0.5, 0.1, 1.5)})
    check_identity(b, p);
}

TEST_CASE("cylinder: mantle, caps, rim and the axis", "[unit][geometry]") {
  const geom::Cylinder<double> c{{0, 0, 0}, {0, 1, 0}, 0.5, 1.0};
  CHECK(c.closest({0.8, 0.2, 0}).distance == Approx(0.3));        // mantle
  CHECK(c.closest({0.1, 1.4, 0.1}).distance == Approx(0.4));      // cap
  CHECK(c.closest({0.5 + 0.3, 1.4, 0}).distance == Approx(0.5));  // rim: 3-4-5
  CHECK(c.closest({0, 0, 0.2}).distance == Approx(-0.3));         // inside, mantle nearer
  CHECK(c.closest({0, 0.9, 0}).distance == Approx(-0.1));         // on the axis, cap nearer
  CHECK(c.closest({0, 0, 0}).distance == Approx(-0.5));           // exactly on the axis
  const geom::Cylinder<double> inf{{0, 0, 0}, {0, 1, 0}, 0.5};    // infinite roller
  CHECK(inf.closest({0, 100, 0.7}).distance == Approx(0.2));
  for (const V& p :
       {V(0.8, 0.2, 0), V(0.1, 1.4, 0.1), V(0.8, 1.4, 0), V(0, 0, 0.2), V(0, 0.9, 0), V(0, 0, 0)})
    check_identity(c, p);
}

TEST_CASE("shapes reject non-physical parameters, naming the field", "[unit][geometry]") {
  REQUIRE_THROWS_WITH((geom::Box<double>{{0, 0, 0}, {1, -1, 1}}.validate()),
                      Catch::Contains("box extent"));
  REQUIRE_THROWS_WITH((geom::Cylinder<double>{{0, 0, 0}, {0, 1, 0}, -0.5}.validate()),
                      Catch::Contains("cylinder radius"));
  REQUIRE_THROWS_WITH((geom::Plane<double>{{0, 0, 0}, {0, 0, 0}}.validate()),
                      Catch::Contains("plane normal"));
}
