// The contact stage's neighbour list (sim/detail/contact_stage.hpp) holds only the pairs a
// contact can act on: the pairs in reach that no intact bond joins (all pairs in reach when
// contacts act beside bonds). A pair whose bond breaks between rebuilds gets a history of its
// own until the next rebuild puts it into the list; checkpoints carry those histories.
#include <catch2/catch.hpp>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "../../common/scenes.hpp"

using namespace icedem;

namespace {

using Pair = std::pair<index_t, index_t>;

std::set<Pair> pairs_of(const NeighborList& nl) {
  std::set<Pair> s;
  for (index_t i = 0; i < nl.rows(); ++i)
    for (index_t q = nl.offset[static_cast<std::size_t>(i)];
         q < nl.offset[static_cast<std::size_t>(i) + 1]; ++q)
      s.insert({i, nl.nbr[static_cast<std::size_t>(q)]});
  return s;
}
/// Every pair closer than r_i + r_j + skin (the brute-force twin of the broadphase).
template <class Sim>
std::set<Pair> in_reach(const Sim& sim, double skin) {
  NeighborList nl;
  BruteForce{}.build(sim.particles().x, sim.particles().radius, skin, nl);
  return pairs_of(nl);
}
template <class Sim>
std::set<Pair> listed(const Sim& sim) {
  return pairs_of(sim.neighbors());
}
/// The bonded pairs, those intact now and those that broke in the step just taken (they were
/// intact when the step rebuilt the list).
template <class Sim>
std::set<Pair> bonded_at_rebuild(const Sim& sim) {
  std::set<Pair> s;
  const auto& b = sim.bonds();
  for (index_t k = 0; k < b.size(); ++k)
    if (b.intact[static_cast<std::size_t>(k)])
      s.insert({b.a[static_cast<std::size_t>(k)], b.b[static_cast<std::size_t>(k)]});
  for (const auto& e : sim.cracks().events())
    if (e.step == sim.steps())  // the step just taken; ids are indices (no particle leaves)
      s.insert({static_cast<index_t>(std::min(e.id_a, e.id_b)),
                static_cast<index_t>(std::max(e.id_a, e.id_b))});
  return s;
}

/// Half the guard's limit of the fresh block (the plate contact sets it).
double half_limit(const scenes::ImpactSpec& sp) {
  return 0.5 * scenes::crushed_block<double>(sp).timestep_limit().dt_crit;
}

}  // namespace

TEST_CASE("neighbour list: the pairs in reach that no intact bond joins, as bonds break",
          "[unit][contacts]") {
  // skin 0: the list is rebuilt every step at the positions the loads see, so it must be the
  // brute-force pairs at the positions after the step, less the bonded ones, exactly
  scenes::ImpactSpec sp;
  sp.n = 3;
  sp.skin = 0;
  auto sim = scenes::crushed_block<double>(sp);
  const double dt = half_limit(sp);
  sim.initialize();
  CHECK(sim.neighbors().pairs() == 0);  // the intact block: every pair in reach is bonded
  int with_broken = 0;
  while (sim.steps() < 3000 && sim.cracks().size() < 20) {
    sim.step(dt);
    std::set<Pair> want;
    const auto bonded = bonded_at_rebuild(sim);
    for (const auto& pr : in_reach(sim, 0.0))
      if (!bonded.count(pr)) want.insert(pr);
    REQUIRE(listed(sim) == want);
    if (sim.bonds().count_intact() < sim.bonds().size()) ++with_broken;
  }
  REQUIRE(sim.cracks().size() >= 20);  // the check ran through the breaks
  CHECK(with_broken > 10);
}

TEST_CASE("neighbour list: with contacts beside bonds every pair in reach is listed",
          "[unit][contacts]") {
  scenes::ImpactSpec sp;
  sp.n = 3;
  sp.skin = 0;
  sp.compression_contact = true;
  auto sim = scenes::crushed_block<double>(sp);
  const double dt = half_limit(sp);
  sim.initialize();
  CHECK(listed(sim) == in_reach(sim, 0.0));
  CHECK(!listed(sim).empty());
  for (int k = 0; k < 200; ++k) sim.step(dt);
  CHECK(listed(sim) == in_reach(sim, 0.0));
}

TEST_CASE("checkpoints between rebuilds carry the histories of pairs whose bond broke",
          "[unit][contacts][checkpoint]") {
  // A checkpoint at every step of a window in which bonds break between rebuilds (default
  // skin): each restarts bitwise, so the broken pairs' own histories (written after the
  // entries' histories, format 5) come back where they were.
  scenes::ImpactSpec sp;
  sp.n = 3;
  auto sim = scenes::crushed_block<double>(sp);
  const double dt = half_limit(sp);
  while (sim.steps() < 3000 && sim.cracks().size() < 3) sim.step(dt);
  REQUIRE(sim.cracks().size() >= 3);
  const auto cracks0 = sim.cracks().size();
  const auto rebuilds0 = sim.rebuilds();
  constexpr int window = 120, ahead = 25;
  std::vector<std::uint64_t> twin_hash, own_hash;
  for (int k = 0; k < window + ahead; ++k) {
    if (k < window) {
      auto twin = scenes::crushed_block<double>(sp);
      twin.restore_checkpoint(sim.checkpoint_bytes(), "step " + std::to_string(sim.steps()));
      for (int q = 0; q < ahead; ++q) twin.step(dt);
      twin_hash.push_back(twin.state_hash());
    }
    sim.step(dt);
    if (k + 1 >= ahead && own_hash.size() < window) own_hash.push_back(sim.state_hash());
  }
  REQUIRE(own_hash.size() == twin_hash.size());
  for (std::size_t k = 0; k < twin_hash.size(); ++k) {
    INFO("checkpoint " << k << " of the window");
    REQUIRE(twin_hash[k] == own_hash[k]);
  }
  CHECK(sim.cracks().size() > cracks0 + 3);  // bonds broke in the window
  CHECK(sim.rebuilds() > rebuilds0);         // and the list was rebuilt in it
}
