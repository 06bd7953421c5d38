// Multi-leg layouts (scene/jacket.hpp): jacket_legs places inline legs along x at the spacing,
// side legs along y, a square of side `spacing` and an equilateral triangle of side `spacing`
// with a vertex upstream, all centred on their centroid; a drift angle turns the layout rigidly
// by -angle (pairwise distances kept); travel is measured from the most upstream leg;
// upstream_leg_index breaks ties to the first; IceFloe's sheltering factor (NaN for 2 legs, 0
// downstream within +-60 deg for 3 legs and +-67.5 deg for 4); parse_layout and its errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/scene/jacket.hpp>

using namespace icedem;
using namespace icedem::scene;

namespace {

/// Positions are sums and products of a few numbers of size `spacing`: round-off ~1e-15 s.
constexpr double tol = 1e-12;

double dist(const Leg& a, const Leg& b) { return std::hypot(a.x - b.x, a.y - b.y); }

void check_centroid(const std::vector<Leg>& legs, double spacing) {
  double cx = 0, cy = 0;
  for (const auto& l : legs) cx += l.x, cy += l.y;
  CHECK(std::abs(cx) / static_cast<double>(legs.size()) <= tol * spacing);
  CHECK(std::abs(cy) / static_cast<double>(legs.size()) <= tol * spacing);
}

}  // namespace

TEST_CASE("jacket_legs: inline along x, side along y, at the spacing, centred",
          "[unit][scene][jacket]") {
  const double s = 3.0;
  for (const int n : {2, 3, 4}) {
    const auto in = jacket_legs(Layout::inline_, n, s, 0);
    const auto sd = jacket_legs(Layout::side, n, s, 0);
    REQUIRE(in.size() == static_cast<std::size_t>(n));
    REQUIRE(sd.size() == static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const auto u = static_cast<std::size_t>(k);
      const double c = (k - 0.5 * (n - 1)) * s;
      CHECK(in[u].x == Approx(c).margin(tol * s));
      CHECK(in[u].y == 0);
      CHECK(in[u].travel == Approx(k * s).margin(tol * s));  // the first leg is upstream
      CHECK(sd[u].x == 0);
      CHECK(sd[u].y == Approx(c).margin(tol * s));
      CHECK(sd[u].travel == 0);  // all abreast
      CHECK(in[u].name == "leg" + std::to_string(k + 1));
    }
    check_centroid(in, s);
    check_centroid(sd, s);
    CHECK(upstream_leg_index(sd, s) == 0);  // a tie: the first
  }
  // angle from the drift: downstream legs at 0 deg, upstream ones at 180 deg, a leg on the
  // centroid (the middle of three) 0 by convention
  const auto in3 = jacket_legs(Layout::inline_, 3, s, 0);
  CHECK(in3[0].angle_from_drift_deg == Approx(180));
  CHECK(in3[1].angle_from_drift_deg == 0);
  CHECK(in3[2].angle_from_drift_deg == 0);
  CHECK_THROWS_AS(jacket_legs(Layout::inline_, 2, 0.0, 0), InputError);
  CHECK_THROWS_WITH(jacket_legs(Layout::side, 2, -1.0, 0), Catch::Contains("jacket spacing"));
}

TEST_CASE("jacket_legs: a square and an equilateral triangle of side `spacing`",
          "[unit][scene][jacket]") {
  const double s = 2.5;
  const auto sq = jacket_legs(Layout::square, 4, s, 0);
  REQUIRE(sq.size() == 4);
  check_centroid(sq, s);
  for (const auto& l : sq) {
    CHECK(std::abs(l.x) == Approx(s / 2).epsilon(1e-15));
    CHECK(std::abs(l.y) == Approx(s / 2).epsilon(1e-15));
  }
  // the sides: legs 1-2, 1-3, 2-4, 3-4 one spacing apart, the diagonals sqrt 2 spacing
  CHECK(dist(sq[0], sq[1]) == Approx(s).epsilon(1e-15));
  CHECK(dist(sq[0], sq[2]) == Approx(s).epsilon(1e-15));
  CHECK(dist(sq[1], sq[3]) == Approx(s).epsilon(1e-15));
  CHECK(dist(sq[2], sq[3]) == Approx(s).epsilon(1e-15));
  CHECK(dist(sq[0], sq[3]) == Approx(std::sqrt(2.0) * s).epsilon(1e-15));
  // upstream pair 1, 2 (a tie: the first), downstream pair one spacing behind
  CHECK(upstream_leg_index(sq, s) == 0);
  CHECK(sq[0].travel == 0);
  CHECK(sq[1].travel == 0);
  CHECK(sq[2].travel == Approx(s).epsilon(1e-15));
  CHECK(sq[3].travel == Approx(s).epsilon(1e-15));

  const auto tr = jacket_legs(Layout::triangle, 3, s, 0);
  REQUIRE(tr.size() == 3);
  check_centroid(tr, s);
  CHECK(dist(tr[0], tr[1]) == Approx(s).epsilon(1e-14));
  CHECK(dist(tr[1], tr[2]) == Approx(s).epsilon(1e-14));
  CHECK(dist(tr[2], tr[0]) == Approx(s).epsilon(1e-14));
  // one vertex into the drift (on -x), the other two at +-60 deg downstream: their travel is
  // the triangle's height sqrt(3)/2 s
  CHECK(tr[0].y == 0);
  CHECK(tr[0].x < 0);
  CHECK(upstream_leg_index(tr, s) == 0);
  CHECK(tr[1].travel == Approx(std::sqrt(3.0) / 2 * s).epsilon(1e-14));
  CHECK(tr[2].travel == Approx(std::sqrt(3.0) / 2 * s).epsilon(1e-14));
  CHECK(tr[1].angle_from_drift_deg == Approx(60).epsilon(1e-13));
  CHECK(tr[2].angle_from_drift_deg == Approx(-60).epsilon(1e-13));
}

TEST_CASE("jacket_legs: the drift angle turns the layout rigidly by -angle",
          "[unit][scene][jacket]") {
  const double s = 3.0;
  for (const auto layout : {Layout::inline_, Layout::side, Layout::square, Layout::triangle}) {
    const int n = layout_legs(layout) > 0 ? layout_legs(layout) : 3;
    const auto base = jacket_legs(layout, n, s, 0);
    for (const double th : {30.0, -45.0, 90.0, 137.0}) {
      const auto rot = jacket_legs(layout, n, s, th);
      const double a = -th * pi / 180;
      INFO("layout " << static_cast<int>(layout) << ", drift angle " << th);
      for (std::size_t k = 0; k < base.size(); ++k) {
        // the base position turned by -theta, by hand
        const double x = std::cos(a) * base[k].x - std::sin(a) * base[k].y;
        const double y = std::sin(a) * base[k].x + std::cos(a) * base[k].y;
        CHECK(rot[k].x == Approx(x).margin(tol * s));
        CHECK(rot[k].y == Approx(y).margin(tol * s));
        for (std::size_t j = 0; j < k; ++j)
          CHECK(dist(rot[k], rot[j]) == Approx(dist(base[k], base[j])).epsilon(1e-13));
      }
      check_centroid(rot, s);
      // travel from the most upstream leg (smallest x)
      const std::size_t up = upstream_leg_index(rot, s);
      for (const auto& l : rot) {
        CHECK(l.x >= rot[up].x - 1e-9 * s);
        CHECK(l.travel == Approx(l.x - rot[up].x).margin(tol * s));
      }
    }
  }
  // inline at 90 deg: the line of legs lies across the drift, leg 1 at +y
  const auto across = jacket_legs(Layout::inline_, 2, s, 90);
  CHECK(across[0].x == 0);  // |x| < 1e-12 is set to exactly 0
  CHECK(across[0].y == Approx(1.5).epsilon(1e-15));
  CHECK(across[1].travel == 0);
}

TEST_CASE("upstream_leg_index: the smallest x, ties (within 1e-9 spacing) to the first",
          "[unit][scene][jacket]") {
  std::vector<Leg> legs(3);
  legs[0].x = 1.0;
  legs[1].x = -2.0;
  legs[2].x = -2.0 - 1e-10;  // closer than 1e-9 x spacing (1): a tie, the first (1) wins
  CHECK(upstream_leg_index(legs, 1.0) == 1);
  legs[2].x = -2.0 - 1e-8;  // clearly further upstream
  CHECK(upstream_leg_index(legs, 1.0) == 2);
  CHECK(upstream_leg_index(std::vector<Leg>(1), 1.0) == 0);
}

TEST_CASE("icefloe_factor: NaN for 2 legs, 0 downstream within +-60 (3) / +-67.5 deg (4)",
          "[unit][scene][jacket]") {
  const double s = 3.0;
  const auto two = jacket_legs(Layout::inline_, 2, s, 0);
  CHECK(std::isnan(icefloe_factor(two[0], 2)));
  CHECK(std::isnan(icefloe_factor(two[1], 2)));
  // triangle at 0: the upstream vertex carries, the two at +-60 deg (the boundary) are sheltered
  const auto tr = jacket_legs(Layout::triangle, 3, s, 0);
  CHECK(icefloe_factor(tr[0], 3) == 1);
  CHECK(icefloe_factor(tr[1], 3) == 0);
  CHECK(icefloe_factor(tr[2], 3) == 0);
  // turned by 10 deg: the legs sit at 50 and -70 deg; only the first is within 60
  const auto tr10 = jacket_legs(Layout::triangle, 3, s, 10);
  CHECK(tr10[1].angle_from_drift_deg == Approx(50).epsilon(1e-13));
  CHECK(tr10[2].angle_from_drift_deg == Approx(-70).epsilon(1e-13));
  CHECK(icefloe_factor(tr10[1], 3) == 0);
  CHECK(icefloe_factor(tr10[2], 3) == 1);
  // square at 0: downstream legs at +-45 deg sheltered, upstream at +-135 deg not
  const auto sq = jacket_legs(Layout::square, 4, s, 0);
  CHECK(icefloe_factor(sq[0], 4) == 1);
  CHECK(icefloe_factor(sq[1], 4) == 1);
  CHECK(icefloe_factor(sq[2], 4) == 0);
  CHECK(icefloe_factor(sq[3], 4) == 0);
  // turned by 22.5 deg: legs at 22.5 and -67.5 deg (the 4-leg boundary, included) are
  // sheltered; at 30 deg leg 3 is at -75 deg and carries
  const auto sq22 = jacket_legs(Layout::square, 4, s, 22.5);
  CHECK(sq22[2].angle_from_drift_deg == Approx(-67.5).epsilon(1e-13));
  CHECK(icefloe_factor(sq22[2], 4) == 0);
  CHECK(icefloe_factor(sq22[3], 4) == 0);
  const auto sq30 = jacket_legs(Layout::square, 4, s, 30);
  CHECK(sq30[2].angle_from_drift_deg == Approx(-75).epsilon(1e-13));
  CHECK(icefloe_factor(sq30[2], 4) == 1);
  CHECK(icefloe_factor(sq30[3], 4) == 0);
  // the 3-leg limit is narrower: a leg at 65 deg is sheltered among 4 legs, not among 3
  Leg l;
  l.x = std::cos(65 * pi / 180);
  l.y = std::sin(65 * pi / 180);
  l.angle_from_drift_deg = 65;
  CHECK(icefloe_factor(l, 3) == 1);
  CHECK(icefloe_factor(l, 4) == 0);
  // a leg on the centroid is never sheltered
  CHECK(icefloe_factor(Leg{}, 3) == 1);
}

TEST_CASE("parse_layout and layout_legs", "[unit][scene][jacket]") {
  CHECK(parse_layout("inline") == Layout::inline_);
  CHECK(parse_layout("side") == Layout::side);
  CHECK(parse_layout("square") == Layout::square);
  CHECK(parse_layout("triangle") == Layout::triangle);
  CHECK_THROWS_AS(parse_layout("hexagon"), InputError);
  CHECK_THROWS_WITH(
      parse_layout("Square"),
      Catch::Contains("'Square'") && Catch::Contains("inline, side, square or triangle"));
  CHECK_THROWS_AS(parse_layout(""), InputError);
  CHECK(layout_legs(Layout::square) == 4);
  CHECK(layout_legs(Layout::triangle) == 3);
  CHECK(layout_legs(Layout::inline_) == 0);
  CHECK(layout_legs(Layout::side) == 0);
}

TEST_CASE("jacket_legs refuses a leg count its layout does not have", "[unit][scene][jacket]") {
  // a square has 4 legs and a triangle 3 (layout_legs), inline and side 2-4: anything else would
  // come back off its centroid or read past the corner tables
  CHECK_THROWS_AS(jacket_legs(Layout::square, 3, 3.0, 0), InputError);
  CHECK_THROWS_AS(jacket_legs(Layout::triangle, 2, 3.0, 0), InputError);
  CHECK_THROWS_AS(jacket_legs(Layout::inline_, 0, 3.0, 0), InputError);
  CHECK_THROWS_AS(jacket_legs(Layout::square, 5, 3.0, 0), InputError);
  CHECK_THROWS_AS(jacket_legs(Layout::triangle, 4, 3.0, 0), InputError);
  CHECK_THROWS_AS(jacket_legs(Layout::side, 5, 3.0, 0), InputError);
}
