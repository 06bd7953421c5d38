// Unit tests of icedem::pack (include/icedem/packing.hpp): lattice counts, geometry,
// coordination, the bonded-pair finder against a brute-force twin, seeding and input checks.
//
// Tolerances:
// - Lattice sites are sums r + i * step of O(1) numbers, so positions and centre distances carry
//   round-off of a few 1e-16 m; with d = 0.1 m a relative 1e-12 on distances (and 1e-9 d on the
//   box faces, the slack the generator itself allows) is far above round-off and far below any
//   lattice feature (the next neighbour shell of SC, FCC and HCP is at sqrt(2) d).
// - Coordination uses rel_gap = 1e-6: 1e10 times the round-off, 4e5 times below the sqrt(2) - 1
//   gap to the second shell.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/packing.hpp>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace pack = icedem::pack;
using icedem::index_t;
using pack::Lattice;
using V3 = icedem::Vec3<double>;
using Pairs = std::vector<std::pair<index_t, index_t>>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Lattice kAllLattices[] = {Lattice::simple_cubic, Lattice::fcc, Lattice::hcp};

template <class E, class F>
std::string packing_message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "<nothing thrown>";
}

pack::BoxSpec spec_of(Lattice l, V3 size, double d, V3 origin = V3::Zero()) {
  pack::BoxSpec s;
  s.origin = origin;
  s.size = size;
  s.diameter = d;
  s.lattice = l;
  return s;
}

template <class S>
icedem::Mat3X<S> columns(const pack::Packing<S>& p) {
  icedem::Mat3X<S> x(3, p.size());
  for (index_t i = 0; i < p.size(); ++i) x.col(i) = p.positions[static_cast<std::size_t>(i)];
  return x;
}
template <class S>
icedem::ArrayX<S> radii(const pack::Packing<S>& p) {
  icedem::ArrayX<S> r(p.size());
  for (index_t i = 0; i < p.size(); ++i) r[i] = p.radii[static_cast<std::size_t>(i)];
  return r;
}

// O(N^2) twin of pack::bonded_pairs: the documented criterion, written with the same expression.
template <class S>
Pairs brute_bonded_pairs(const pack::Packing<S>& p, double rel_gap) {
  const auto x = columns(p);
  const auto r = radii(p);
  Pairs out;
  for (index_t i = 0; i < p.size(); ++i)
    for (index_t j = i + 1; j < p.size(); ++j) {
      const double lim = static_cast<double>(r[i] + r[j]) * (1.0 + rel_gap);
      if ((x.col(j) - x.col(i)).template cast<double>().norm() <= lim) out.emplace_back(i, j);
    }
  return out;
}

double dist(const pack::Packing<double>& p, index_t i, index_t j) {
  return (p.positions[static_cast<std::size_t>(i)] - p.positions[static_cast<std::size_t>(j)])
      .norm();
}

}  // namespace

TEST_CASE("pack::box simple cubic count for a 1.0 x 0.5 x 0.2 box", "[unit][packing]") {
  // d = 0.1: 1.0 / 0.1 = 10 spheres along x, 0.5 / 0.1 = 5 along y, 0.2 / 0.1 = 2 along z
  const auto p = pack::box(spec_of(Lattice::simple_cubic, V3(1.0, 0.5, 0.2), 0.1));
  CHECK(p.size() == 10 * 5 * 2);
  CHECK(p.radii.size() == p.positions.size());
  for (double r : p.radii) CHECK(r == 0.05);

  // beam() is the same box with its corner at the origin
  const auto b = pack::beam(1.0, 0.5, 0.2, 0.1);
  REQUIRE(b.size() == p.size());
  for (std::size_t i = 0; i < b.positions.size(); ++i) CHECK(b.positions[i] == p.positions[i]);

  // a box a little short of an extra layer keeps the count; a box of exactly d holds one sphere
  CHECK(pack::box(spec_of(Lattice::simple_cubic, V3(1.09, 0.59, 0.29), 0.1)).size() == 100);
  for (Lattice l : kAllLattices) CHECK(pack::box(spec_of(l, V3(0.1, 0.1, 0.1), 0.1)).size() == 1);
}

TEST_CASE("pack::box counts for SC, FCC and HCP in a 0.4 x 0.3 x 0.25 box", "[unit][packing]") {
  const V3 L(0.4, 0.3, 0.25);
  const double d = 0.1;
  // Centres must lie in [r, L - r], i.e. a usable length L - d = (0.3, 0.2, 0.15).
  //
  // SC (step d): floor(0.3/0.1)+1 = 4, floor(0.2/0.1)+1 = 3, floor(0.15/0.1)+1 = 2 -> 24.
  //
  // FCC: cubic cell a = sqrt(2) d, i.e. a grid of step h = a/2 = d/sqrt(2) = 0.070711 on which
  // the sites are the nodes (i, j, k) with i + j + k even. Nodes per axis: floor(0.3/h)+1 = 5
  // (0.3/h = 4.24), floor(0.2/h)+1 = 3 (2.83), floor(0.15/h)+1 = 3 (2.12). For each of the 3 x 3
  // (j, k): j + k even (5 of them: 00 02 11 20 22) takes i in {0, 2, 4} = 3 sites, j + k odd
  // (4 of them) takes i in {1, 3} = 2 sites -> 5 * 3 + 4 * 2 = 23.
  //
  // HCP: layers dz = d sqrt(2/3) = 0.08165 apart: floor(0.15/dz)+1 = 2 layers (1.84).
  //   Layer A (z = r): rows dy = d sqrt(3)/2 = 0.0866 apart: floor(0.2/dy)+1 = 3 rows (2.31);
  //     rows alternate x offsets 0, d/2, 0: 4, floor(0.25/0.1)+1 = 3, 4 spheres -> 11.
  //   Layer B: shifted by (d/2, d sqrt(3)/6 = 0.02887): floor((0.2-0.02887)/dy)+1 = 2 rows
  //     (1.98); x offsets d/2 (3 spheres) and d = 0 mod d (4 spheres) -> 7.
  //   Total 18.
  CHECK(pack::box(spec_of(Lattice::simple_cubic, L, d)).size() == 24);
  CHECK(pack::box(spec_of(Lattice::fcc, L, d)).size() == 23);
  CHECK(pack::box(spec_of(Lattice::hcp, L, d)).size() == 18);
  // the float instantiation fills the same sites
  for (Lattice l : kAllLattices)
    CHECK(pack::box<float>(spec_of(l, L, d)).size() == pack::box(spec_of(l, L, d)).size());
}

TEST_CASE("pack::box keeps every sphere inside the box", "[unit][packing]") {
  const V3 origin(-0.3, 1.2, -2.0), L(0.63, 0.41, 0.37);
  const double d = 0.1;
  for (Lattice l : kAllLattices) {
    INFO("lattice " << pack::to_string(l));
    const auto p = pack::box(spec_of(l, L, d, origin));
    REQUIRE(p.size() > 10);
    const double tol = 1e-9 * d;  // the generator's own round-off slack (see file comment)
    V3 lo = V3::Constant(1e9), hi = V3::Constant(-1e9);
    for (index_t i = 0; i < p.size(); ++i) {
      const V3& x = p.positions[static_cast<std::size_t>(i)];
      const double r = p.radii[static_cast<std::size_t>(i)];
      for (int k = 0; k < 3; ++k) {
        CHECK(x[k] - r >= origin[k] - tol);
        CHECK(x[k] + r <= origin[k] + L[k] + tol);
        lo[k] = std::min(lo[k], x[k] - r);
        hi[k] = std::max(hi[k], x[k] + r);
      }
    }
    // the packing starts at the lower corner (the first sphere touches three faces)
    for (int k = 0; k < 3; ++k) CHECK(lo[k] == Approx(origin[k]).margin(tol));
    // and is not shy of the upper faces: the gap is below one lattice step along each axis
    for (int k = 0; k < 3; ++k) CHECK(origin[k] + L[k] - hi[k] < d);
  }
}

TEST_CASE("pack::box nearest-neighbour distance is d for every lattice", "[unit][packing]") {
  for (double d : {0.1, 0.07}) {
    for (Lattice l : kAllLattices) {
      INFO("lattice " << pack::to_string(l) << ", d = " << d);
      const auto p = pack::box(spec_of(l, V3(0.5, 0.45, 0.4), d));
      REQUIRE(p.size() > 20);
      double global_min = 1e9;
      for (index_t i = 0; i < p.size(); ++i) {
        double m = 1e9;
        for (index_t j = 0; j < p.size(); ++j)
          if (j != i) m = std::min(m, dist(p, i, j));
        // every sphere touches at least one other at exactly d (relative 1e-12, see top)
        CHECK(m == Approx(d).epsilon(1e-12));
        global_min = std::min(global_min, m);
      }
      CHECK(global_min >= d * (1.0 - 1e-12));  // no overlaps anywhere
    }
  }
}

TEST_CASE("pack::bonded_pairs coordination of interior particles: SC 6, FCC 12, HCP 12",
          "[unit][packing]") {
  const double d = 0.1;
  const V3 L(0.7, 0.65, 0.6);
  const std::pair<Lattice, int> cases[] = {
      {Lattice::simple_cubic, 6}, {Lattice::fcc, 12}, {Lattice::hcp, 12}};
  for (const auto& [l, z] : cases) {
    INFO("lattice " << pack::to_string(l));
    const auto p = pack::box(spec_of(l, L, d));
    const Pairs pairs = pack::bonded_pairs(p, 1e-6);
    std::vector<int> degree(static_cast<std::size_t>(p.size()), 0);
    for (const auto& [i, j] : pairs) {
      ++degree[static_cast<std::size_t>(i)];
      ++degree[static_cast<std::size_t>(j)];
      // every bond joins touching spheres, none reaches the second shell
      CHECK(dist(p, i, j) == Approx(d).epsilon(1e-12));
    }
    int interior = 0;
    for (index_t i = 0; i < p.size(); ++i) {
      const V3& x = p.positions[static_cast<std::size_t>(i)];
      bool inside = true;
      for (int k = 0; k < 3; ++k) inside = inside && x[k] >= 1.5 * d && L[k] - x[k] >= 1.5 * d;
      if (!inside) continue;
      ++interior;
      CHECK(degree[static_cast<std::size_t>(i)] == z);
    }
    CHECK(interior >= 8);  // enough interior particles for the check to mean something
    // boundary particles have fewer neighbours, never more
    CHECK(*std::max_element(degree.begin(), degree.end()) == z);
  }
}

TEST_CASE("pack::bonded_pairs output is canonical, sorted and duplicate-free", "[unit][packing]") {
  for (Lattice l : kAllLattices) {
    INFO("lattice " << pack::to_string(l));
    auto s = spec_of(l, V3(0.6, 0.5, 0.4), 0.1);
    s.jitter = 0.1;
    s.radius_scatter = 0.2;
    s.seed = 7;
    const auto p = pack::box(s);
    const Pairs pairs = pack::bonded_pairs(p, 0.1);
    REQUIRE(pairs.size() > static_cast<std::size_t>(p.size()));
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      CHECK(pairs[k].first < pairs[k].second);  // canonical: lower index first, no self pair
      CHECK(pairs[k].first >= 0);
      CHECK(pairs[k].second < p.size());
      if (k) CHECK(pairs[k - 1] < pairs[k]);  // strictly increasing: sorted, no duplicate
    }
  }
}

TEST_CASE("pack::bonded_pairs equals a brute-force O(N^2) recomputation", "[unit][packing]") {
  SECTION("irregular packings, several gap tolerances") {
    for (Lattice l : kAllLattices)
      for (double gap : {0.0, 0.02, 0.1, 0.5}) {
        INFO("lattice " << pack::to_string(l) << ", rel_gap " << gap);
        auto s = spec_of(l, V3(0.5, 0.4, 0.4), 0.08, V3(3.0, -1.0, 0.5));
        s.jitter = 0.15;
        s.radius_scatter = 0.3;
        s.seed = 11;
        const auto p = pack::box(s);
        const Pairs expect = brute_bonded_pairs(p, gap);
        if (gap > 0) REQUIRE_FALSE(expect.empty());
        CHECK(pack::bonded_pairs(p, gap) == expect);
      }
  }
  SECTION("exactly touching lattice spheres with rel_gap = 0") {
    // Half of the lattice pairs sit at exactly r_i + r_j after round-off: the "<=" criterion
    // keeps them, so the broadphase cut-off must not drop them either.
    for (Lattice l : kAllLattices)
      for (double d : {0.1, 0.07, 0.03}) {
        INFO("lattice " << pack::to_string(l) << ", d " << d);
        const auto p = pack::box(spec_of(l, V3(0.4, 0.4, 0.4), d));
        const Pairs expect = brute_bonded_pairs(p, 0.0);
        REQUIRE_FALSE(expect.empty());
        CHECK(pack::bonded_pairs(p, 0.0) == expect);
      }
  }
  SECTION("float packing") {
    auto s = spec_of(Lattice::fcc, V3(0.5, 0.4, 0.4), 0.08);
    s.jitter = 0.05;
    s.seed = 3;
    const auto p = pack::box<float>(s);
    for (double gap : {0.0, 1e-6, 0.05}) {
      INFO("rel_gap " << gap);
      CHECK(pack::bonded_pairs(p, gap) == brute_bonded_pairs(p, gap));
    }
  }
  SECTION("degenerate inputs") {
    pack::Packing<double> empty;
    CHECK(pack::bonded_pairs(empty, 0.1).empty());
    pack::Packing<double> one;
    one.positions.push_back(V3::Zero());
    one.radii.push_back(0.1);
    CHECK(pack::bonded_pairs(one, 0.1).empty());
    one.positions.push_back(V3(0.2, 0, 0));  // exactly touching pair
    one.radii.push_back(0.1);
    CHECK(pack::bonded_pairs(one, 0.0) == Pairs{{0, 1}});
  }
}

TEST_CASE("pack::bonded_pairs rejects a gap tolerance outside 0 <= tol < 1", "[unit][packing]") {
  const auto p = pack::box(spec_of(Lattice::simple_cubic, V3(0.3, 0.3, 0.3), 0.1));
  for (double gap : {-0.01, 1.0, 2.0, kNaN}) {
    INFO("rel_gap " << gap);
    CHECK_THAT(packing_message_of<icedem::InputError>([&] { (void)pack::bonded_pairs(p, gap); }),
               Catch::Contains("bond gap tolerance"));
  }
}

TEST_CASE("pack::box irregularity is reproducible from the seed", "[unit][packing]") {
  auto s = spec_of(Lattice::hcp, V3(0.5, 0.4, 0.3), 0.1);
  const auto regular = pack::box(s);
  s.jitter = 0.1;
  s.radius_scatter = 0.2;
  s.seed = 42;
  const auto a = pack::box(s), b = pack::box(s);
  REQUIRE(a.size() == regular.size());  // irregularity moves sites, never adds or drops them
  REQUIRE(b.size() == a.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    CHECK(a.positions[i] == b.positions[i]);  // bitwise: same seed, same packing
    CHECK(a.radii[i] == b.radii[i]);
  }

  s.seed = 43;
  const auto c = pack::box(s);
  REQUIRE(c.size() == a.size());
  std::size_t moved = 0, resized = 0;
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    moved += a.positions[i] != c.positions[i];
    resized += a.radii[i] != c.radii[i];
  }
  // independent uniform draws coincide with probability 0: every sphere differs
  CHECK(moved == a.positions.size());
  CHECK(resized == a.radii.size());

  // jitter alone changes positions only, scatter alone changes radii only
  s.radius_scatter = 0.0;
  const auto j = pack::box(s);
  s.jitter = 0.0;
  s.radius_scatter = 0.2;
  const auto r = pack::box(s);
  for (std::size_t i = 0; i < regular.positions.size(); ++i) {
    CHECK(j.radii[i] == regular.radii[i]);
    CHECK(j.positions[i] != regular.positions[i]);
    CHECK(r.positions[i] == regular.positions[i]);
    CHECK(r.radii[i] != regular.radii[i]);
  }
}

TEST_CASE("pack::box jitter moves each centre by at most jitter * d per axis", "[unit][packing]") {
  const double d = 0.1, jitter = 0.2;
  auto s = spec_of(Lattice::simple_cubic, V3(0.8, 0.6, 0.5), d);
  const auto regular = pack::box(s);
  s.jitter = jitter;
  s.seed = 5;
  const auto p = pack::box(s);
  REQUIRE(p.size() == regular.size());
  double largest = 0;
  V3 mean = V3::Zero();
  for (std::size_t i = 0; i < p.positions.size(); ++i) {
    const V3 delta = p.positions[i] - regular.positions[i];
    for (int k = 0; k < 3; ++k) {
      CHECK(std::abs(delta[k]) <= jitter * d * (1 + 1e-12));
      largest = std::max(largest, std::abs(delta[k]));
    }
    mean += delta;
  }
  mean /= static_cast<double>(p.size());
  // uniform on [-jd, jd]: with 3 * 240 draws the largest is within 1% of jd unless the draws are
  // not uniform (probability (0.99)^720 < 1e-3 for a true uniform, and the seed is fixed)
  CHECK(largest > 0.99 * jitter * d);
  // the mean offset per axis has standard deviation jd / sqrt(3 * 240) = 7.5e-4 m; 5 sigma
  for (int k = 0; k < 3; ++k) CHECK(std::abs(mean[k]) < 5 * jitter * d / std::sqrt(3.0 * 240.0));
}

TEST_CASE("pack::box radius scatter only shrinks radii", "[unit][packing]") {
  const double d = 0.1, r0 = 0.05, scatter = 0.3;
  for (Lattice l : kAllLattices) {
    INFO("lattice " << pack::to_string(l));
    auto s = spec_of(l, V3(0.6, 0.5, 0.4), d);
    s.radius_scatter = scatter;
    s.seed = 9;
    const auto p = pack::box(s);
    REQUIRE(p.size() > 50);
    double rmin = 1, rmax = 0;
    for (double r : p.radii) {
      CHECK(r <= r0);
      CHECK(r >= (1 - scatter) * r0 * (1 - 1e-15));
      rmin = std::min(rmin, r);
      rmax = std::max(rmax, r);
    }
    // the factors span [1 - scatter, 1]: with > 50 uniform draws both ends are reached within
    // 10% of the range (a miss has probability 0.9^50 = 5e-3 per end; the seed is fixed)
    CHECK(rmin < (1 - 0.9 * scatter) * r0);
    CHECK(rmax > (1 - 0.1 * scatter) * r0);
    // shrinking opens gaps: no two spheres overlap
    for (index_t i = 0; i < p.size(); ++i)
      for (index_t j = i + 1; j < p.size(); ++j)
        CHECK(dist(p, i, j) >=
              (p.radii[static_cast<std::size_t>(i)] + p.radii[static_cast<std::size_t>(j)]) *
                  (1 - 1e-12));
  }
}

TEST_CASE("pack::level_ice sheet geometry", "[unit][packing]") {
  pack::SheetSpec s;
  s.length = 1.0;
  s.width = 0.6;
  s.thickness = 0.2;
  s.diameter = 0.05;
  s.x0 = 2.0;
  s.top = 0.03;
  const double tol = 1e-9 * s.diameter;  // generator slack, see file comment

  SECTION("simple cubic fills the sheet exactly") {
    // 1.0 / 0.05 = 20 along x, 0.6 / 0.05 = 12 along y, 0.2 / 0.05 = 4 layers
    const auto p = pack::level_ice(s);
    REQUIRE(p.size() == 20 * 12 * 4);
    V3 lo = V3::Constant(1e9), hi = V3::Constant(-1e9);
    double ysum = 0;
    for (std::size_t i = 0; i < p.positions.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p.positions[i][k] - p.radii[i]);
        hi[k] = std::max(hi[k], p.positions[i][k] + p.radii[i]);
      }
      ysum += p.positions[i][1];
    }
    CHECK(hi[2] == Approx(s.top).margin(tol));                    // top at `top`
    CHECK(hi[2] - lo[2] == Approx(s.thickness).margin(2 * tol));  // thickness
    CHECK(lo[1] == Approx(-0.5 * s.width).margin(tol));           // centred in y
    CHECK(hi[1] == Approx(0.5 * s.width).margin(tol));
    CHECK(ysum / static_cast<double>(p.size()) == Approx(0.0).margin(tol));
    CHECK(lo[0] == Approx(s.x0).margin(tol));  // upstream edge at x0
    CHECK(hi[0] == Approx(s.x0 + s.length).margin(tol));
  }
  SECTION("FCC and HCP stay within the sheet, starting at its lower corner") {
    for (Lattice l : {Lattice::fcc, Lattice::hcp}) {
      INFO("lattice " << pack::to_string(l));
      s.lattice = l;
      const auto p = pack::level_ice(s);
      REQUIRE(p.size() > 100);
      for (std::size_t i = 0; i < p.positions.size(); ++i) {
        const V3& x = p.positions[i];
        const double r = p.radii[i];
        CHECK(x[2] + r <= s.top + tol);
        CHECK(x[2] - r >= s.top - s.thickness - tol);
        CHECK(std::abs(x[1]) + r <= 0.5 * s.width + tol);
        CHECK(x[0] - r >= s.x0 - tol);
        CHECK(x[0] + r <= s.x0 + s.length + tol);
      }
      // the top layer is less than one layer spacing (< d) below the surface
      double top = -1e9;
      for (std::size_t i = 0; i < p.positions.size(); ++i)
        top = std::max(top, p.positions[i][2] + p.radii[i]);
      CHECK(top > s.top - s.diameter);
    }
  }
  SECTION("a sheet exactly one particle thick holds a single layer") {
    s.thickness = s.diameter;
    const auto p = pack::level_ice(s);
    REQUIRE(p.size() == 20 * 12);
    for (const auto& x : p.positions) CHECK(x[2] == Approx(s.top - 0.5 * s.diameter).margin(tol));
  }
}

TEST_CASE("pack::parse_lattice accepts sc, fcc, hcp and names a rejected value",
          "[unit][packing]") {
  CHECK(pack::parse_lattice("sc") == Lattice::simple_cubic);
  CHECK(pack::parse_lattice("simple_cubic") == Lattice::simple_cubic);
  CHECK(pack::parse_lattice("fcc") == Lattice::fcc);
  CHECK(pack::parse_lattice("hcp") == Lattice::hcp);
  for (Lattice l : kAllLattices) CHECK(pack::parse_lattice(pack::to_string(l)) == l);
  for (const char* bad : {"bcc", "FCC", "hex", "sc "}) {
    INFO("value '" << bad << "'");
    CHECK_THAT(packing_message_of<icedem::InputError>([&] { (void)pack::parse_lattice(bad); }),
               Catch::Contains(bad) && Catch::Contains("packing"));
  }
  CHECK_THROWS_AS(pack::parse_lattice(""), icedem::InputError);
}

TEST_CASE("pack::box rejects non-physical input naming the field", "[unit][packing]") {
  using icedem::InputError;
  const auto good = spec_of(Lattice::simple_cubic, V3(0.5, 0.4, 0.3), 0.1);
  REQUIRE_NOTHROW(pack::box(good));
  auto msg = [](const pack::BoxSpec& s) {
    return packing_message_of<InputError>([&] { (void)pack::box(s); });
  };

  for (double d : {0.0, -0.1, kNaN, std::numeric_limits<double>::infinity()}) {
    INFO("diameter " << d);
    auto s = good;
    s.diameter = d;
    CHECK_THAT(msg(s), Catch::Contains("diameter"));
  }
  for (int k = 0; k < 3; ++k)
    for (double v : {0.0, -0.5, kNaN}) {
      INFO("size[" << k << "] = " << v);
      auto s = good;
      s.size[k] = v;
      CHECK_THAT(msg(s), Catch::Contains("size"));
    }
  {
    auto s = good;
    s.size[2] = 0.05;  // thinner than one particle
    CHECK_THAT(msg(s), Catch::Contains("size z (thickness)") && Catch::Contains("diameter"));
    s = good;
    s.size[0] = 0.099;
    CHECK_THAT(msg(s), Catch::Contains("size x (length)"));
    s = good;
    s.size[1] = 0.02;
    CHECK_THAT(msg(s), Catch::Contains("size y (width)"));
  }
  for (int k = 0; k < 3; ++k) {
    auto s = good;
    s.origin[k] = kNaN;
    CHECK_THAT(msg(s), Catch::Contains("origin"));
  }
  for (double j : {-0.01, 0.21, 1.0, kNaN}) {
    INFO("jitter " << j);
    auto s = good;
    s.jitter = j;
    CHECK_THAT(msg(s), Catch::Contains("jitter"));
  }
  {
    auto s = good;
    s.jitter = 0.2;  // the upper end is allowed
    CHECK_NOTHROW(pack::box(s));
  }
  for (double rs : {-0.1, 0.5, 0.9, kNaN}) {
    INFO("radius_scatter " << rs);
    auto s = good;
    s.radius_scatter = rs;
    CHECK_THAT(msg(s), Catch::Contains("radius_scatter"));
  }
  CHECK_THAT(packing_message_of<InputError>([] { (void)pack::beam(0.0, 0.1, 0.1, 0.1); }),
             Catch::Contains("size"));
}

TEST_CASE("pack::level_ice rejects non-physical sheets naming the field", "[unit][packing]") {
  using icedem::InputError;
  pack::SheetSpec good;
  good.length = 1.0;
  good.width = 0.5;
  good.thickness = 0.2;
  good.diameter = 0.05;
  REQUIRE_NOTHROW(pack::level_ice(good));
  auto msg = [](const pack::SheetSpec& s) {
    return packing_message_of<InputError>([&] { (void)pack::level_ice(s); });
  };
  struct Case {
    double pack::SheetSpec::*field;
    double value;
    const char* names;
  };
  const Case cases[] = {
      {&pack::SheetSpec::length, 0.0, "sheet length"},
      {&pack::SheetSpec::length, kNaN, "sheet length"},
      {&pack::SheetSpec::width, -1.0, "sheet width"},
      {&pack::SheetSpec::width, kNaN, "sheet width"},
      {&pack::SheetSpec::thickness, 0.0, "ice thickness"},
      {&pack::SheetSpec::thickness, kNaN, "ice thickness"},
      {&pack::SheetSpec::thickness, 0.04, "ice thickness"},  // thinner than one particle
      {&pack::SheetSpec::diameter, 0.0, "particle diameter"},
      {&pack::SheetSpec::diameter, kNaN, "particle diameter"},
      {&pack::SheetSpec::x0, kNaN, "x0"},
      {&pack::SheetSpec::top, kNaN, "top"},
      {&pack::SheetSpec::jitter, 0.3, "jitter"},
      {&pack::SheetSpec::jitter, kNaN, "jitter"},
      {&pack::SheetSpec::radius_scatter, 0.5, "radius_scatter"},
      {&pack::SheetSpec::radius_scatter, kNaN, "radius_scatter"},
  };
  for (const auto& c : cases) {
    INFO("expect '" << c.names << "' for value " << c.value);
    auto s = good;
    s.*c.field = c.value;
    CHECK_THAT(msg(s), Catch::Contains(c.names));
  }
  // the thickness message also states the limit
  auto thin = good;
  thin.thickness = 0.04;
  CHECK_THAT(msg(thin), Catch::Contains("0.04") && Catch::Contains("diameter 0.05"));
}
