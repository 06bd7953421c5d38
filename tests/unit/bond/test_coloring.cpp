// Colourings for the parallel scatter of pair loads (bond/coloring.hpp), on random pair lists
// drawn with a fixed seed: a colour class of color_pairs touches each particle at most once, and
// no two chunks of one colour of color_chunks share a particle; `order` lists every pair (chunk)
// exactly once, grouped by colour as `offset` says; the result is deterministic, is the greedy
// colouring recomputed by brute force, uses at most 2 max_degree - 1 colours, and a particle with
// more than 256 partners is refused (color_pairs throws, color_chunks returns false).
#include <algorithm>
#include <catch2/catch.hpp>
#include <icedem/bond/coloring.hpp>
#include <icedem/core/random.hpp>
#include <set>
#include <vector>

using namespace icedem;

namespace {

struct Pairs {
  index_t nvert = 0;
  std::vector<index_t> u, v;
};

/// m random pairs (u != v) among n particles.
Pairs random_pairs(index_t n, std::size_t m, std::uint64_t seed) {
  Rng rng(seed);
  Pairs p;
  p.nvert = n;
  while (p.u.size() < m) {
    const auto a = static_cast<index_t>(rng.next() % static_cast<std::uint64_t>(n));
    const auto b = static_cast<index_t>(rng.next() % static_cast<std::uint64_t>(n));
    if (a == b) continue;
    p.u.push_back(a);
    p.v.push_back(b);
  }
  return p;
}

/// Bonds of a 3D simple cubic lattice of n^3 particles in index order (spatially ordered list).
Pairs lattice(index_t n) {
  Pairs p;
  p.nvert = n * n * n;
  const auto id = [n](index_t i, index_t j, index_t k) { return (k * n + j) * n + i; };
  for (index_t k = 0; k < n; ++k)
    for (index_t j = 0; j < n; ++j)
      for (index_t i = 0; i < n; ++i) {
        if (i + 1 < n) p.u.push_back(id(i, j, k)), p.v.push_back(id(i + 1, j, k));
        if (j + 1 < n) p.u.push_back(id(i, j, k)), p.v.push_back(id(i, j + 1, k));
        if (k + 1 < n) p.u.push_back(id(i, j, k)), p.v.push_back(id(i, j, k + 1));
      }
  return p;
}

int max_degree(const Pairs& p) {
  std::vector<int> deg(static_cast<std::size_t>(p.nvert), 0);
  for (std::size_t e = 0; e < p.u.size(); ++e)
    ++deg[static_cast<std::size_t>(p.u[e])], ++deg[static_cast<std::size_t>(p.v[e])];
  return *std::max_element(deg.begin(), deg.end());
}

/// offset starts at 0, ends at `total`, never decreases; order is a permutation of 0..total-1.
void check_layout(const std::vector<index_t>& offset, const std::vector<index_t>& order,
                  std::size_t total) {
  REQUIRE(!offset.empty());
  CHECK(offset.front() == 0);
  CHECK(static_cast<std::size_t>(offset.back()) == total);
  // the greedy rule only opens a colour when every lower one is blocked: no class is empty
  for (std::size_t c = 0; c + 1 < offset.size(); ++c) CHECK(offset[c] < offset[c + 1]);
  REQUIRE(order.size() == total);
  std::vector<index_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < total; ++k) CHECK(sorted[k] == static_cast<index_t>(k));
}

struct PairColoring {
  std::vector<index_t> offset, order;
};

PairColoring run_pairs(const Pairs& p) {
  PairColoring r;
  std::vector<std::uint64_t> mask;
  std::vector<std::uint8_t> col;
  color_pairs(p.nvert, p.u, p.v, r.offset, r.order, mask, col);
  return r;
}

bool run_chunks(const Pairs& p, index_t size, PairColoring& r) {
  std::vector<std::uint64_t> mask;
  std::vector<std::uint8_t> col;
  return color_chunks(p.nvert, p.u, p.v, size, r.offset, r.order, mask, col);
}

}  // namespace

TEST_CASE("color_pairs: a colour class touches each particle at most once",
          "[unit][bond][coloring]") {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const auto p = random_pairs(200, 1500, seed);
    const auto r = run_pairs(p);
    check_layout(r.offset, r.order, p.u.size());
    for (std::size_t c = 0; c + 1 < r.offset.size(); ++c) {
      std::set<index_t> seen;
      for (index_t k = r.offset[c]; k < r.offset[c + 1]; ++k) {
        const auto e = static_cast<std::size_t>(r.order[static_cast<std::size_t>(k)]);
        CHECK(seen.insert(p.u[e]).second);
        CHECK(seen.insert(p.v[e]).second);
      }
      // inside a class the pairs keep their input order (a stable counting sort)
      CHECK(std::is_sorted(r.order.begin() + r.offset[c], r.order.begin() + r.offset[c + 1]));
    }
    // Vizing-type greedy bound: an edge sees at most 2 (maxdeg - 1) blocked colours
    const auto ncolor = static_cast<int>(r.offset.size()) - 1;
    INFO("seed " << seed << ": " << ncolor << " colours, max degree " << max_degree(p));
    CHECK(ncolor <= 2 * max_degree(p) - 1);
    CHECK(ncolor >= max_degree(p));  // no colouring can do with fewer
  }
}

TEST_CASE("color_pairs is the greedy colouring, and deterministic", "[unit][bond][coloring]") {
  const auto p = random_pairs(50, 400, 42);
  // brute force: each pair in input order takes the smallest colour its ends do not have yet
  std::vector<std::set<int>> at(static_cast<std::size_t>(p.nvert));
  std::vector<int> colour(p.u.size());
  for (std::size_t e = 0; e < p.u.size(); ++e) {
    auto& a = at[static_cast<std::size_t>(p.u[e])];
    auto& b = at[static_cast<std::size_t>(p.v[e])];
    int c = 0;
    while (a.count(c) || b.count(c)) ++c;
    colour[e] = c;
    a.insert(c);
    b.insert(c);
  }
  const auto r = run_pairs(p);
  for (std::size_t c = 0; c + 1 < r.offset.size(); ++c)
    for (index_t k = r.offset[c]; k < r.offset[c + 1]; ++k)
      CHECK(colour[static_cast<std::size_t>(r.order[static_cast<std::size_t>(k)])] ==
            static_cast<int>(c));
  const auto again = run_pairs(p);
  CHECK(again.offset == r.offset);
  CHECK(again.order == r.order);
  // an empty list: one offset, no colour
  const auto none = run_pairs(Pairs{10, {}, {}});
  CHECK(none.offset == std::vector<index_t>{0});
  CHECK(none.order.empty());
}

TEST_CASE("color_pairs: more than 256 partners of one particle is refused",
          "[unit][bond][coloring]") {
  // a star: particle 0 bonded to k others needs exactly k colours
  const auto star = [](index_t k) {
    Pairs p;
    p.nvert = k + 1;
    for (index_t i = 1; i <= k; ++i) p.u.push_back(0), p.v.push_back(i);
    return p;
  };
  const auto r = run_pairs(star(256));
  CHECK(r.offset.size() == 257);  // 256 colours, one pair each
  CHECK_THROWS_AS(run_pairs(star(257)), SimulationError);
  PairColoring c;
  CHECK(run_chunks(star(256), 1, c));
  CHECK_FALSE(run_chunks(star(257), 1, c));
}

TEST_CASE("color_chunks: no two chunks of one colour share a particle", "[unit][bond][coloring]") {
  for (const index_t size : {index_t(1), index_t(4), index_t(16), index_t(64)}) {
    const auto p = lattice(8);  // 1344 bonds in spatial order
    PairColoring r;
    REQUIRE(run_chunks(p, size, r));
    const std::size_t m = p.u.size(), cs = static_cast<std::size_t>(size);
    const std::size_t nch = (m + cs - 1) / cs;
    check_layout(r.offset, r.order, nch);
    for (std::size_t c = 0; c + 1 < r.offset.size(); ++c) {
      std::set<index_t> seen;
      for (index_t k = r.offset[c]; k < r.offset[c + 1]; ++k) {
        const auto ch = static_cast<std::size_t>(r.order[static_cast<std::size_t>(k)]);
        std::set<index_t> mine;  // a chunk may touch a particle several times itself
        for (std::size_t e = ch * cs; e < std::min(m, ch * cs + cs); ++e) {
          mine.insert(p.u[e]);
          mine.insert(p.v[e]);
        }
        for (const index_t q : mine) CHECK(seen.insert(q).second);
      }
    }
    PairColoring again;
    REQUIRE(run_chunks(p, size, again));
    CHECK(again.offset == r.offset);
    CHECK(again.order == r.order);
  }
}

TEST_CASE("color_chunks of size 1 is color_pairs", "[unit][bond][coloring]") {
  const auto p = random_pairs(120, 900, 7);
  const auto a = run_pairs(p);
  PairColoring b;
  REQUIRE(run_chunks(p, 1, b));
  CHECK(a.offset == b.offset);
  CHECK(a.order == b.order);
}

TEST_CASE("color_chunks returns false when more than 256 colours would be needed",
          "[unit][bond][coloring]") {
  // chunks of 4 bonds whose first bond touches particle 0 and the other three are random: every
  // two chunks share particle 0, so k chunks need exactly k colours (greedy: chunk k gets
  // colour k, the lower ones all being at particle 0)
  const auto hub = [](index_t k) {
    Rng rng(5);
    Pairs p;
    p.nvert = 1000;
    for (index_t c = 0; c < k; ++c) {
      p.u.push_back(0), p.v.push_back(1 + c);
      for (int e = 0; e < 3; ++e) {
        p.u.push_back(static_cast<index_t>(1 + rng.next() % 999));
        p.v.push_back(static_cast<index_t>(1 + rng.next() % 999));
      }
    }
    return p;
  };
  PairColoring r;
  REQUIRE(run_chunks(hub(256), 4, r));
  CHECK(r.offset.size() == 257);
  for (std::size_t c = 0; c < 256; ++c) CHECK(r.order[c] == static_cast<index_t>(c));
  CHECK_FALSE(run_chunks(hub(257), 4, r));
}
