// Recursive coordinate bisection (domain/decomposition.hpp): every point has one owner, the
// shares are balanced, the cuts do not depend on the order of the points, within() agrees with
// a brute-force scan of the boxes, degenerate sets (all points in one place, no points) give
// ranks with no particles, and the halo check names its numbers.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/core/random.hpp>
#include <icedem/domain/decomposition.hpp>
#include <numeric>

using namespace icedem;
using domain::Decomposition;

namespace {
Mat3X<double> cloud(int n, std::uint64_t seed) {
  Rng rng(seed);
  Mat3X<double> x(3, n);
  for (int i = 0; i < n; ++i) {
    x(0, i) = rng.uniform(0.0, 8.0);  // a sheet: long in x, wide in y, thin in z
    x(1, i) = rng.uniform(-2.0, 2.0);
    x(2, i) = rng.uniform(-0.1, 0.1);
  }
  return x;
}
}  // namespace

TEST_CASE("rcb: one owner per point, balanced shares", "[unit][domain]") {
  const auto x = cloud(1000, 7);
  for (int p = 1; p <= 7; ++p) {
    const auto d = Decomposition::rcb(x, p);
    REQUIRE(d.ranks() == p);
    std::vector<int> count(static_cast<std::size_t>(p), 0);
    for (int i = 0; i < 1000; ++i) {
      const int o = d.owner(x.col(i));
      REQUIRE(o >= 0);
      REQUIRE(o < p);
      ++count[static_cast<std::size_t>(o)];
      int holders = 0;
      for (int r = 0; r < p; ++r) holders += d.box(r).contains(x.col(i));
      CHECK(holders == 1);
      CHECK(d.box(o).contains(x.col(i)));
    }
    // each level of the bisection rounds a share down by less than one point, so the shares
    // differ by at most the depth, ceil(log2 p)
    const auto [mn, mx] = std::minmax_element(count.begin(), count.end());
    const int depth = static_cast<int>(std::ceil(std::log2(p)));
    INFO("p = " << p << ": " << *mn << " .. " << *mx);
    CHECK(*mx - *mn <= depth);
    CHECK(std::accumulate(count.begin(), count.end(), 0) == 1000);
  }
  // the first cut of a sheet 8 m long and 4 m wide is across its length
  CHECK(Decomposition::rcb(x, 2).cuts().front().first == 0);
}

TEST_CASE("rcb: the cuts depend on the points, not on their order", "[unit][domain]") {
  const auto x = cloud(500, 3);
  Mat3X<double> y(3, 500);
  Rng rng(9);
  std::vector<int> perm(500);
  std::iota(perm.begin(), perm.end(), 0);
  for (int i = 499; i > 0; --i)
    std::swap(perm[static_cast<std::size_t>(i)],
              perm[static_cast<std::size_t>(rng.uniform(0.0, i + 1.0)) % (i + 1)]);
  for (int i = 0; i < 500; ++i) y.col(i) = x.col(perm[static_cast<std::size_t>(i)]);
  CHECK(Decomposition::rcb(x, 5).cuts() == Decomposition::rcb(y, 5).cuts());
}

TEST_CASE("rcb: within() = the boxes within the distance, by brute force", "[unit][domain]") {
  const auto x = cloud(400, 11);
  const auto d = Decomposition::rcb(x, 6);
  Rng rng(2);
  for (int t = 0; t < 2000; ++t) {
    const Vec3<double> q(rng.uniform(-1.0, 9.0), rng.uniform(-3.0, 3.0), rng.uniform(-1.0, 1.0));
    const double h = rng.uniform(0.0, 1.5);
    std::vector<int> got, want;
    d.within(q, h, got);
    for (int r = 0; r < 6; ++r)
      if (d.box(r).distance(q) <= h) want.push_back(r);
    REQUIRE(got == want);
    REQUIRE(std::find(got.begin(), got.end(), d.owner(q)) != got.end());
  }
  // a point exactly on a cut face belongs to the upper side and lies within 0 of both
  const auto [axis, cut] = d.cuts().front();
  Vec3<double> on = x.col(0);
  on[axis] = cut;
  std::vector<int> both;
  d.within(on, 0.0, both);
  CHECK(both.size() >= 2);
  CHECK(d.box(d.owner(on)).lo[axis] <= cut);
}

TEST_CASE("rcb: degenerate point sets give ranks that own empty space", "[unit][domain]") {
  SECTION("all points in one place") {
    Mat3X<double> x = Mat3X<double>::Zero(3, 50);
    const auto d = Decomposition::rcb(x, 4);
    std::vector<int> count(4, 0);
    for (int i = 0; i < 50; ++i) ++count[static_cast<std::size_t>(d.owner(x.col(i)))];
    CHECK(std::count(count.begin(), count.end(), 50) == 1);  // equal coordinates stay together
    CHECK(std::count(count.begin(), count.end(), 0) == 3);
  }
  SECTION("no points") {
    const auto d = Decomposition::rcb(Mat3X<double>(3, 0), 3);
    CHECK(d.ranks() == 3);
    int owned = 0;
    for (int r = 0; r < 3; ++r) owned += d.box(r).contains(Vec3<double>(0.3, -2, 7));
    CHECK(owned == 1);
  }
  SECTION("fewer points than ranks") {
    Mat3X<double> x(3, 2);
    x << 0, 1, 0, 0, 0, 0;
    const auto d = Decomposition::rcb(x, 5);
    CHECK(d.owner(x.col(0)) != d.owner(x.col(1)));
  }
}

TEST_CASE("rcb and the halo check refuse bad input by name", "[unit][domain][validation]") {
  CHECK_THROWS_WITH(Decomposition::rcb(cloud(10, 1), 0), Catch::Contains("ranks = 0"));
  auto x = cloud(10, 1);
  x(1, 4) = std::nan("");
  CHECK_THROWS_WITH(Decomposition::rcb(x, 2), Catch::Contains("point 4 is not finite"));
  const domain::HaloNeeds needs{0.101, 0.1, 0.01};
  CHECK_NOTHROW(domain::check_halo(needs.width(), needs));
  CHECK_THROWS_WITH(domain::check_halo(0.15, needs),
                    Catch::Contains("halo 0.15 m is thinner than the longest bond 0.101 m") &&
                        Catch::Contains("= 0.211 m"));
  CHECK_THROWS_WITH(domain::check_halo(1.0, {-1, 0.1, 0.0}), Catch::Contains("longest bond -1"));
}
