// The uniaxial compression scene (scene/uniaxial_compression.hpp) as built: platens flush with
// the specimen's top and bottom faces (zero gap), wider than the specimen, the top one moving
// down at the loading speed; the area and height of the actual extents; the step count and its
// refusal beyond 1e9 steps. Tolerances: 1e-12 of a diameter for positions.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/scene/uniaxial_compression.hpp>
#include <icedem/sim/timestep_pick.hpp>

using namespace icedem;
using namespace icedem::scene;

TEST_CASE("uniaxial compression: platens flush with the specimen, area and steps",
          "[unit][scene][lab]") {
  const LabMaterial m;  // d = 0.05 m, simple cubic: a 3 x 2 x 4 block
  CompressionSpec c;
  c.width = 0.15, c.depth = 0.1, c.height = 0.2;
  UniaxialCompression u(m, c);
  const auto& sim = u.sim();
  const auto& p = sim.particles();
  const auto& ex = u.extents_m();
  const double d = m.diameter;
  CHECK(u.area() == Approx(ex.size().x() * ex.size().y()).epsilon(1e-15));
  CHECK(u.height() == Approx(ex.size().z()).epsilon(1e-15));
  for (const std::size_t k : {u.top_platen(), u.bottom_platen()}) {
    INFO("structure " << sim.structure(k).name);
    double g = 1e300;
    for (index_t i = 0; i < p.size(); ++i)
      g = std::min(g, sim.structure(k).closest(p.x.col(i)).distance - p.radius[i]);
    CHECK(std::abs(g) <= 1e-12 * d);
    // every sphere of the top (bottom) layer touches the platen: the platen covers the face
    index_t touching = 0, layer = 0;
    for (index_t i = 0; i < p.size(); ++i) {
      const bool top = k == u.top_platen();
      const bool in_layer = top ? p.x(2, i) + p.radius[i] >= ex.hi.z() - 1e-12 * d
                                : p.x(2, i) - p.radius[i] <= ex.lo.z() + 1e-12 * d;
      layer += in_layer;
      touching +=
          in_layer && sim.structure(k).closest(p.x.col(i)).distance - p.radius[i] <= 1e-12 * d;
    }
    CHECK(layer > 0);
    CHECK(touching == layer);
  }
  CHECK(sim.structure(u.top_platen()).velocity.z() == -c.speed);
  CHECK(sim.structure(u.bottom_platen()).velocity.norm() == 0.0);
  const double dt = 1e-5;
  CHECK(u.max_steps(dt) == static_cast<std::int64_t>(std::ceil(
                               (c.max_strain * u.height() / c.speed + 0.5 * c.ramp_time) / dt)) +
                               1);
  CHECK_THROWS_AS(u.max_steps(1e-15), InputError);
}

namespace {
// The modulus of a small block loaded along the lattice axis `axis` to 0.2 % strain.
double modulus_along(const LabMaterial& m, int axis, std::size_t* bonds) {
  CompressionSpec c;
  c.width = 0.15, c.depth = 0.15, c.height = 0.3;
  c.max_strain = 0.002;
  c.axis = axis;
  UniaxialCompression u(m, c);
  *bonds = u.sim().bonds().size();
  const double dt = pick_timestep(u.sim(), 0, 0.2).dt;
  const auto n = u.max_steps(dt);
  for (std::int64_t k = 0; k < n; ++k)
    if (u.step(dt)) break;
  return u.modulus().slope;
}
}  // namespace

TEST_CASE("uniaxial compression: the lattice axis along the load is a rotation of the lattice",
          "[unit][scene][lab]") {
  const double d = 0.05;
  SECTION("hcp along x: the box's lattice, laid out with its height along x and rotated") {
    LabMaterial m;
    m.lattice = pack::Lattice::hcp;
    CompressionSpec c;
    c.width = 0.2, c.depth = 0.25, c.height = 0.4;
    c.axis = 0;
    const auto pk = compression_packing(m, c);
    const auto ref = lab_packing(m, {c.height, c.width, c.depth});
    REQUIRE(pk.size() == ref.size());
    for (std::size_t i = 0; i < pk.positions.size(); ++i) {
      // (x, y, z) -> (y, z, x): exact, the same doubles
      CHECK(pk.positions[i].x() == ref.positions[i].y());
      CHECK(pk.positions[i].y() == ref.positions[i].z());
      CHECK(pk.positions[i].z() == ref.positions[i].x());
    }
    // the prism stands on its height: z spans the height, x the width (within one diameter,
    // the lattice's own trim)
    const auto ex = extents(pk);
    CHECK(ex.size().z() <= c.height + 1e-12);
    CHECK(ex.size().z() >= c.height - d);
    CHECK(ex.size().x() <= c.width + 1e-12);
    CHECK(ex.size().x() >= c.width - d);
    c.axis = 3;
    CHECK_THROWS_AS(compression_packing(m, c), InputError);
  }
  SECTION("simple cubic: the same modulus along x, y and z (cubic symmetry)") {
    // The three blocks hold the same spheres in another order; only the summation order of the
    // platen force differs, so the moduli agree to round-off (1e-9 relative allows ~1e7 ulp).
    LabMaterial m;
    std::size_t bz = 0, bx = 0, by = 0;
    const double ez = modulus_along(m, 2, &bz);
    const double ex = modulus_along(m, 0, &bx);
    const double ey = modulus_along(m, 1, &by);
    CHECK(bx == bz);
    CHECK(by == bz);
    CHECK(ez > 0.1 * m.bond_modulus);  // a modulus, not a rattle: pi/4 E_b for sc
    CHECK(ex == Approx(ez).epsilon(1e-9));
    CHECK(ey == Approx(ez).epsilon(1e-9));
  }
}
