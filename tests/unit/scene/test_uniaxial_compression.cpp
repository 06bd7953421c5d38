// The uniaxial compression scene (scene/uniaxial_compression.hpp) as built: platens flush with
// the specimen's top and bottom faces (zero gap), wider than the specimen, the top one moving
// down at the loading speed; the area and height of the actual extents; the step count and its
// refusal beyond 1e9 steps. Tolerances: 1e-12 of a diameter for positions.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/scene/uniaxial_compression.hpp>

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
