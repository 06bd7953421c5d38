// The parallel bond's section (bond radius, per-area stiffnesses) is one for all bonds of a
// monodisperse packing and per bond otherwise (bond/store.hpp); either way each bond's is the
// one its radii give, a refused batch of bonds changes nothing, and a checkpoint restarts both
// bitwise.
#include <catch2/catch.hpp>
#include <string>

#include "../../common/scenes.hpp"

using namespace icedem;

namespace {

using Sim = scenes::ImpactSim<double>;

/// A 4 x 4 x 4 simple-cubic block of d = 0.05 m flying at the plate; radii shrunk by up to
/// `shrink` (a fraction, within the 1 % gap a bond accepts), sphere k by shrink * (k % 7) / 6.
Sim block(double shrink) {
  pack::BoxSpec b;
  b.origin = {0.002, 0, 0};  // 2 mm from the plate: the impact comes within the run
  b.size = {0.2, 0.2, 0.2};
  b.diameter = 0.05;
  const auto pk = pack::box<double>(b);
  ParticleStore<double> ps;
  for (std::size_t k = 0; k < pk.positions.size(); ++k) {
    const double r = pk.radii[k] * (1 - shrink * static_cast<double>(k % 7) / 6);
    const index_t i = ps.add(pk.positions[k], r, 920);
    ps.v.col(i) = Vec3<double>(-20, 0, 0);
  }
  ParallelBondParams bp;
  bp.bond_modulus = 1e9;
  bp.stiffness_ratio = 2.5;
  MohrCoulomb<double>::params mc{0.6e6, 0.6e6, 0.3};
  LinearContact<double>::params cp{1e7, 4e6, 0.3, 0.5};
  Sim sim(std::move(ps), LinearContact<double>(cp),
          ParallelBond<double, MohrCoulomb<double>>(bp, MohrCoulomb<double>(mc)));
  sim.bond_touching();
  sim.add_structure(geom::Plane<double>{Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0)},
                    LinearContact<double>(cp), "plate");
  return sim;
}

/// Every bond's section is the one its two radii give (ParallelBond::init's formulas).
void check_sections(const Sim& sim) {
  const auto& st = sim.bonds();
  const auto& r = sim.particles().radius;
  for (index_t k = 0; k < st.size(); ++k) {
    const double ra = r[st.a[static_cast<std::size_t>(k)]],
                 rb = r[st.b[static_cast<std::size_t>(k)]];
    const double kn = 1e9 / (ra + rb);
    INFO("bond " << k);
    REQUIRE(st.rbar_of(k) == std::min(ra, rb));  // exact: the same operations
    REQUIRE(st.knbar_of(k) == kn);
    REQUIRE(st.ksbar_of(k) == kn / 2.5);
  }
}

}  // namespace

TEST_CASE("bond section: shared in a monodisperse block, per bond in a polydisperse one",
          "[unit][bond]") {
  auto mono = block(0);
  auto poly = block(0.005);
  REQUIRE(mono.bonds().size() == 144);  // 3 * 4 * 4 * 3 lattice neighbours
  REQUIRE(poly.bonds().size() == 144);  // the shrunk radii still touch within the gap tolerance
  CHECK(!mono.bonds().per_bond_section());
  CHECK(poly.bonds().per_bond_section());
  check_sections(mono);
  check_sections(poly);
  // 24 B per bond less when shared
  CHECK(poly.bonds().bytes() - mono.bonds().bytes() == 144 * 3 * sizeof(double));
}

TEST_CASE("bond section: a refused batch leaves the section as it was", "[unit][bond]") {
  auto sim = block(0);
  const auto shared = sim.bonds().shared;
  // a small sphere touching the block's corner sphere, and one far away: the batch is refused
  // at the second, so the first (whose section differs) must not have turned the store per bond
  const auto& x = sim.particles().x;
  index_t c = 0;  // the corner sphere of lowest x + y + z: nothing beside it at lower x
  for (index_t i = 1; i < sim.particles().size(); ++i)
    if (x.col(i).sum() < x.col(c).sum()) c = i;
  const Vec3<double> at = x.col(c) - Vec3<double>(sim.particles().radius[c] + 0.01, 0, 0);
  ParticleStore<double> more;
  more.add(at, 0.01, 920);
  more.add(Vec3<double>(3, 3, 3), 0.01, 920);
  const index_t n = sim.particles().size();
  CHECK_THROWS_AS(sim.add_particles(more, {{c, n}, {c, n + 1}}), InputError);
  CHECK(!sim.bonds().per_bond_section());
  CHECK(sim.bonds().shared == shared);
  CHECK(sim.bonds().size() == 144);
  // accepted alone, it turns the store per bond with every earlier bond's section kept
  ParticleStore<double> one;
  one.add(at, 0.01, 920);
  sim.add_particles(one, {{c, n}});
  CHECK(sim.bonds().per_bond_section());
  check_sections(sim);
}

TEST_CASE("bond section: both forms restart bitwise from a checkpoint",
          "[unit][bond][checkpoint]") {
  for (const double shrink : {0.0, 0.005}) {
    INFO("radius shrink " << shrink);
    auto sim = block(shrink);
    const double dt = 0.5 * sim.timestep_limit().dt_crit;
    sim.run(300, dt);
    const std::string ck = sim.checkpoint_bytes();
    auto twin = block(shrink);
    twin.restore_checkpoint(ck, "section");
    CHECK(twin.bonds().per_bond_section() == sim.bonds().per_bond_section());
    sim.run(200, dt);
    twin.run(200, dt);
    CHECK(twin.state_hash() == sim.state_hash());
    CHECK(sim.cracks().size() > 0);  // the impact broke bonds: the sections were used
  }
}
