// The three-point bending scene (scene/three_point_bending.hpp) as built, before any step: a
// beam symmetric about mid-span with a column of spheres over each support, three rollers that
// each just touch the beam (zero gap), the flexural stress factor 3 L / (2 b h^2) and I = b h^3 /
// 12 of the beam's actual extents, the moduli inverted exactly from their formulas, and the
// refusals (a beam that does not reach past its supports, a run of over 1e9 steps).
// Tolerances: 1e-12 of a diameter for positions (a few roundings of coordinates of order 1 m);
// 1e-14 relative for formulas evaluated two ways.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/scene/three_point_bending.hpp>

using namespace icedem;
using namespace icedem::scene;

namespace {
// the default material (d = 0.05 m, simple cubic) on a beam of 10 x 2 x 2 spheres between the
// supports
const LabMaterial material{};
BendingSpec small_beam() {
  BendingSpec b;
  b.span = 0.5, b.width = 0.1, b.depth = 0.1, b.overhang = 0.05, b.roller_radius = 0.03;
  return b;
}
// smallest gap between the spheres and structure k: |closest| - radius
double gap(const LabSim<double>& sim, std::size_t k) {
  const auto& p = sim.particles();
  double g = 1e300;
  for (index_t i = 0; i < p.size(); ++i)
    g = std::min(g, sim.structure(k).closest(p.x.col(i)).distance - p.radius[i]);
  return g;
}
}  // namespace

TEST_CASE("three-point bending: symmetric beam, columns over the supports, rollers touching",
          "[unit][scene][lab]") {
  const auto& m = material;
  const auto b = small_beam();
  ThreePointBending<double> t(m, b);
  const double d = m.diameter;
  const auto& ex = t.extents_m();
  CHECK(ex.hi.x() == Approx(-ex.lo.x()).margin(1e-12 * d));
  CHECK(ex.hi.x() >= 0.5 * b.span + 0.25 * d);
  CHECK(t.supports_under_spheres());
  CHECK(t.sim().structures().size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("structure " << t.sim().structure(k).name);
    CHECK(std::abs(gap(t.sim(), k)) <= 1e-12 * d);
  }
  CHECK(t.sim().structure(t.load_roller()).velocity.z() == -b.speed);
  // the beam's actual extents feed the formulas
  const double w = t.width(), h = t.depth();
  CHECK(w == Approx(ex.size().y()).epsilon(1e-15));
  CHECK(t.second_moment() == Approx(w * h * h * h / 12).epsilon(1e-14));
  CHECK(t.stress_per_newton() == Approx(3 * b.span / (2 * w * h * h)).epsilon(1e-14));
  // E_EB = k L^3 / (48 I) inverted; Timoshenko adds k L (1 + nu) / (2 kappa_s A), kappa_s = 5/6
  const double E = 3e9, k = 48 * E * t.second_moment() / std::pow(b.span, 3);
  CHECK(t.modulus_euler_bernoulli(k) == Approx(E).epsilon(1e-14));
  CHECK(t.modulus_timoshenko(k) - t.modulus_euler_bernoulli(k) ==
        Approx(k * b.span * (1 + b.poisson_ratio) / (2 * (5.0 / 6.0) * w * h)).epsilon(1e-9));
  // max_deflection / speed + ramp / 2 over dt, rounded up, plus the sample at the start
  const double dt = 1e-5;
  CHECK(t.max_steps(dt) == static_cast<std::int64_t>(
                               std::ceil((b.max_deflection / b.speed + 0.5 * b.ramp_time) / dt)) +
                               1);
  CHECK_THROWS_AS(t.max_steps(1e-12), InputError);
}

TEST_CASE("three-point bending refuses a beam that ends at its supports", "[unit][scene][lab]") {
  auto b = small_beam();
  b.overhang = 0.0;
  b.span = 0.52;  // the trimmed beam ends short of the supports +-0.26 m
  CHECK_THROWS_AS(ThreePointBending<double>(material, b), InputError);
}
