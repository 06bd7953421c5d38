// Body forces (forces/body_forces.hpp): gravity's force m g and potential -m g.x; point loads
// that add up on one particle, stay sorted by index and act only on their own particle; the
// BodyForces composition, whose apply is the sum of its members, whose apply_nonconservative
// keeps only the members without a potential, whose potential is the sum of the members' and
// which is conservative only when every member is.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/forces/body_forces.hpp>

using namespace icedem;

namespace {

using V = Vec3<double>;

BodyState<double> body(const V& x, const V& v, double m, index_t i) {
  return BodyState<double>{x, v, V::Zero(), 0.05, m, i};
}

/// A linear drag -c v: non-conservative, no potential.
struct LinearDrag {
  double c = 2.0;
  static constexpr bool conservative = false;
  void apply(const BodyState<double>& b, V& f, V&) const { f -= c * b.v; }
  [[nodiscard]] double potential(const BodyState<double>&) const { return 0; }
};

/// A linear spring -k x towards the origin with its potential k x^2 / 2: conservative.
struct Spring {
  double k = 10.0;
  static constexpr bool conservative = true;
  void apply(const BodyState<double>& b, V& f, V&) const { f -= k * b.x; }
  [[nodiscard]] double potential(const BodyState<double>& b) const {
    return 0.5 * k * b.x.squaredNorm();
  }
};

}  // namespace

TEST_CASE("Gravity: force m g, potential -m g.x", "[unit][forces][body]") {
  const Gravity<double> grav;
  CHECK(grav.g == V(0, 0, -standard_gravity));
  const auto b = body(V(0.3, -0.2, 1.5), V(1, 0, 0), 0.48, 0);
  V f(1, 2, 3), t(4, 5, 6);
  grav.apply(b, f, t);
  // f += m g: one product and one sum per component, exact to the last bit
  CHECK(f == V(1, 2, 3 - 0.48 * standard_gravity));
  CHECK(t == V(4, 5, 6));  // no moment
  CHECK(grav.potential(b) == Approx(0.48 * standard_gravity * 1.5).epsilon(1e-15));
  // a tilted g: the potential is -m g.x and its gradient is -m g (the force)
  Gravity<double> tilted;
  tilted.g = V(1.0, -2.0, -9.0);
  const double m = 2.0, h = 1e-3;
  const V x0(0.1, 0.2, 0.3);
  CHECK(tilted.potential(body(x0, V::Zero(), m, 0)) ==
        Approx(-m * (0.1 - 0.4 - 2.7)).epsilon(1e-14));
  for (int k = 0; k < 3; ++k) {
    V xp = x0, xm = x0;
    xp[k] += h, xm[k] -= h;
    const double grad = (tilted.potential(body(xp, V::Zero(), m, 0)) -
                         tilted.potential(body(xm, V::Zero(), m, 0))) /
                        (2 * h);
    // a linear potential: the central difference is exact up to round-off of ~1e-12
    CHECK(grad == Approx(-m * tilted.g[k]).epsilon(1e-10));
  }
  STATIC_REQUIRE(Gravity<double>::conservative);
}

TEST_CASE("PointLoads: add() sums loads on one index and keeps the list sorted",
          "[unit][forces][body]") {
  PointLoads<double> pl;
  pl.add(7, V(1, 0, 0));
  pl.add(2, V(0, 1, 0), V(0, 0, 3));
  pl.add(7, V(0.5, 0, -1), V(1, 0, 0));
  pl.add(4, V(0, 0, 2));
  REQUIRE(pl.loads.size() == 3);
  CHECK(pl.loads[0].index == 2);
  CHECK(pl.loads[1].index == 4);
  CHECK(pl.loads[2].index == 7);
  CHECK(pl.loads[2].force == V(1.5, 0, -1));
  CHECK(pl.loads[2].moment == V(1, 0, 0));
  CHECK(pl.loads[0].moment == V(0, 0, 3));
  // apply acts only on its own index; the others see nothing
  for (index_t i = 0; i < 9; ++i) {
    V f = V::Zero(), t = V::Zero();
    pl.apply(body(V::Zero(), V::Zero(), 1, i), f, t);
    const V fe = i == 2 ? V(0, 1, 0) : i == 4 ? V(0, 0, 2) : i == 7 ? V(1.5, 0, -1) : V::Zero();
    const V te = i == 2 ? V(0, 0, 3) : i == 7 ? V(1, 0, 0) : V::Zero();
    INFO("index " << i);
    CHECK(f == fe);
    CHECK(t == te);
  }
  CHECK(pl.potential(body(V(1, 1, 1), V::Zero(), 1, 7)) == 0);
  STATIC_REQUIRE(!PointLoads<double>::conservative);
  // an empty list applies nothing; a non-finite load is refused naming the field
  PointLoads<double> none;
  V f(1, 1, 1), t = V::Zero();
  none.apply(body(V::Zero(), V::Zero(), 1, 0), f, t);
  CHECK(f == V(1, 1, 1));
  CHECK_THROWS_WITH(none.add(0, V(0, std::nan(""), 0)), Catch::Contains("point load force"));
  CHECK_THROWS_WITH(none.add(0, V::Zero(), V(INFINITY, 0, 0)),
                    Catch::Contains("point load moment"));
  CHECK(none.loads.empty());
}

TEST_CASE("BodyForces: apply sums the members, apply_nonconservative keeps the non-conservative",
          "[unit][forces][body]") {
  PointLoads<double> pl;
  pl.add(3, V(0, 0, 5), V(1, 2, 3));
  using All = BodyForces<double, Gravity<double>, LinearDrag, Spring, PointLoads<double>>;
  const All bf(Gravity<double>{}, LinearDrag{}, Spring{}, pl);
  STATIC_REQUIRE(!All::conservative);
  STATIC_REQUIRE(BodyForces<double, Gravity<double>, Spring>::conservative);
  STATIC_REQUIRE(BodyForcePolicy<All, double>);
  const double m = 0.5;
  const V x(0.1, -0.2, 0.4), v(1.0, 0.5, -2.0);
  for (const index_t i : {index_t(0), index_t(3)}) {
    const auto b = body(x, v, m, i);
    // each member by itself, summed by hand
    V fsum = V::Zero(), tsum = V::Zero(), fnc = V::Zero(), tnc = V::Zero();
    Gravity<double>{}.apply(b, fsum, tsum);
    LinearDrag{}.apply(b, fsum, tsum);
    Spring{}.apply(b, fsum, tsum);
    pl.apply(b, fsum, tsum);
    LinearDrag{}.apply(b, fnc, tnc);
    pl.apply(b, fnc, tnc);
    V f = V::Zero(), t = V::Zero();
    bf.apply(b, f, t);
    // the same additions in the same order: bitwise equal
    CHECK(f == fsum);
    CHECK(t == tsum);
    V g = V::Zero(), u = V::Zero();
    bf.apply_nonconservative(b, g, u);
    CHECK(g == fnc);
    CHECK(u == tnc);
    // the potential: gravity's -m g.x plus the spring's k x^2 / 2 (the others have none)
    CHECK(bf.potential(b) ==
          Approx(m * standard_gravity * x.z() + 0.5 * 10.0 * x.squaredNorm()).epsilon(1e-14));
  }
  // the closed form of one case: index 3, f = m g - c v - k x + (0, 0, 5)
  V f = V::Zero(), t = V::Zero();
  bf.apply(body(x, v, m, 3), f, t);
  const V fe = m * V(0, 0, -standard_gravity) - 2.0 * v - 10.0 * x + V(0, 0, 5);
  CHECK((f - fe).norm() <= 1e-14 * fe.norm());
  CHECK(t == V(1, 2, 3));
}

TEST_CASE("BodyForces of conservative members only: apply_nonconservative does nothing",
          "[unit][forces][body]") {
  const BodyForces<double, Gravity<double>, Spring> bf;
  V f(1, 2, 3), t(4, 5, 6);
  bf.apply_nonconservative(body(V(1, 1, 1), V(1, 1, 1), 1, 0), f, t);
  CHECK(f == V(1, 2, 3));
  CHECK(t == V(4, 5, 6));
  const NoBodyForce<double> none;
  none.apply(body(V(1, 1, 1), V(1, 1, 1), 1, 0), f, t);
  CHECK(f == V(1, 2, 3));
  CHECK(none.potential(body(V(1, 1, 1), V::Zero(), 1, 0)) == 0);
  STATIC_REQUIRE(is_null_body_force<NoBodyForce<double>>);
  STATIC_REQUIRE(!is_null_body_force<Gravity<double>>);
  STATIC_REQUIRE(!BodyForcePolicy<int, double>);
}
