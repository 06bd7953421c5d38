// The numerical laboratory (scene/lab.hpp): the contact stiffness matched to an intact bond,
// K_n = pi E_b lambda^2 R / 2 with R = d / 2 (and the bond the simulation builds has it), the
// bond gap tolerance from jitter and radius scatter, make_lab_simulation bonding exactly the
// 3 n^3 - 3 n^2 lattice neighbours of an n^3 simple cubic cube (also jittered), refusing a
// specimen of fewer than two spheres or without a touching pair, unbreakable strengths,
// rising_fit on exact linear data, ramp_factor and extents.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/scene/lab.hpp>
#include <limits>

using namespace icedem;
using namespace icedem::scene;

namespace {

LabMaterial material() {
  LabMaterial m;
  m.diameter = 0.05;
  m.bond_modulus = 2e9;
  m.stiffness_ratio = 2.0;
  m.bond_radius = 0.8;
  return m;
}

}  // namespace

TEST_CASE("LabMaterial: contact k_n = pi E_b lambda^2 R / 2 for R = d / 2, k_s = k_n / kappa",
          "[unit][scene][lab]") {
  const auto m = material();
  const double R = 0.025, kn = pi * 2e9 * 0.64 * R / 2;
  CHECK(m.contact_kn() == Approx(kn).epsilon(1e-15));
  CHECK(m.contact_ks() == Approx(kn / 2.0).epsilon(1e-15));
  // the bond the simulation builds between two nominal spheres has exactly that axial
  // stiffness, k_n_bar A = E_b / (2 R) * pi (lambda R)^2 (physics.md 1)
  auto sim = make_lab_simulation(m, lab_packing(m, {0.1, 0.05, 0.05}));
  REQUIRE(sim.bonds().size() == 1);
  const auto s = sim.bond_model().stiffness(sim.bonds(), 0);
  CHECK(s.kn == Approx(m.contact_kn()).epsilon(1e-14));
  CHECK(s.ks == Approx(m.contact_ks()).epsilon(1e-14));
  // and the contact law carries it
  CHECK(sim.contact_law().p.kn == m.contact_kn());
  CHECK(sim.contact_law().p.ks == m.contact_ks());
  CHECK(sim.contact_law().p.friction == m.friction);
}

TEST_CASE("LabMaterial: bond gap tolerance 0.01 + 2.2 jitter + rs / (1 - rs), at most 0.49",
          "[unit][scene][lab]") {
  LabMaterial m;
  CHECK(m.bond_gap_tolerance() == Approx(0.01).epsilon(1e-15));
  m.jitter = 0.05;
  m.radius_scatter = 0.1;
  CHECK(m.bond_gap_tolerance() == Approx(0.01 + 0.11 + 0.1 / 0.9).epsilon(1e-14));
  CHECK(m.bond_params().bond_gap_tolerance == m.bond_gap_tolerance());
  m.jitter = 0.3;
  CHECK(m.bond_gap_tolerance() == 0.49);
}

TEST_CASE("make_lab_simulation bonds every lattice neighbour of a simple cubic cube",
          "[unit][scene][lab]") {
  for (const int n : {2, 3, 4}) {
    for (const double jitter : {0.0, 0.02}) {
      auto m = material();
      // jitter j brings neighbours together by up to 2 j d: j <= 0.025 stays within the 5 %
      // max_bond_overlap the bonds accept (docs/stability.md)
      m.jitter = jitter;
      const double L = n * m.diameter;
      const auto pk = lab_packing(m, {L, L, L});
      REQUIRE(pk.size() == n * n * n);
      auto sim = make_lab_simulation(m, pk);
      // pairs along x: (n - 1) n^2, the same along y and z
      INFO("n = " << n << ", jitter = " << jitter);
      CHECK(sim.bonds().size() == 3 * n * n * n - 3 * n * n);
      // only nearest neighbours: every bond joins spheres about one diameter apart (a face
      // diagonal, sqrt 2 d, is never bonded: the tolerance is 0.01 + 2.2 jitter < 0.41)
      const auto& b = sim.bonds();
      for (index_t k = 0; k < b.size(); ++k) {
        const double L0 = (sim.particles().x.col(b.b[static_cast<std::size_t>(k)]) -
                           sim.particles().x.col(b.a[static_cast<std::size_t>(k)]))
                              .norm();
        CHECK(L0 <= m.diameter * (1 + m.bond_gap_tolerance()));
        CHECK(L0 >= m.diameter * (1 - 2 * jitter) - 1e-12);
      }
    }
  }
}

TEST_CASE("make_lab_simulation refuses fewer than two spheres and a packing without bonds",
          "[unit][scene][lab]") {
  const auto m = material();
  const auto one = lab_packing(m, {0.05, 0.05, 0.05});
  REQUIRE(one.size() == 1);
  CHECK_THROWS_AS(make_lab_simulation(m, one), InputError);
  CHECK_THROWS_WITH(make_lab_simulation(m, one), Catch::Contains("fewer than 2"));
  CHECK_THROWS_AS(make_lab_simulation(m, pack::Packing<double>{}), InputError);
  pack::Packing<double> apart;
  apart.positions = {Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0)};
  apart.radii = {0.025, 0.025};
  CHECK_THROWS_WITH(make_lab_simulation(m, apart), Catch::Contains("no touching pairs"));
}

TEST_CASE("unbreakable sets both strengths to the largest double", "[unit][scene][lab]") {
  auto m = material();
  const auto pk = lab_packing(m, {0.1, 0.05, 0.05});
  const auto normal = make_lab_simulation(m, pk);
  CHECK(normal.bond_model().breakage.p.tensile_strength == m.tensile_strength);
  CHECK(normal.bond_model().breakage.p.shear_strength == m.shear_strength);
  CHECK(normal.bond_model().breakage.p.friction == m.bond_friction);
  m.unbreakable = true;
  const auto never = make_lab_simulation(m, pk);
  CHECK(never.bond_model().breakage.p.tensile_strength == std::numeric_limits<double>::max());
  CHECK(never.bond_model().breakage.p.shear_strength == std::numeric_limits<double>::max());
  CHECK(never.damping().alpha == m.damping);
}

TEST_CASE("rising_fit recovers the line of exact linear data, NaN with fewer than 3 samples",
          "[unit][scene][lab]") {
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) {
    x.push_back(0.01 * i);
    y.push_back(3.0 * 0.01 * i + 0.05);  // peak 3.05 at i = 100
  }
  const auto f = rising_fit(x, y, 100);
  // the window: from the first y >= 0.2 peak (0.61: i = 19) to the first y > 0.5 peak (1.525:
  // i = 50, excluded): 31 samples
  CHECK(f.samples == 31);
  // least squares on exact linear data: round-off of sums of 31 terms, 1e-12
  CHECK(f.slope == Approx(3.0).epsilon(1e-12));
  CHECK(f.intercept == Approx(0.05).epsilon(1e-10));
  CHECK(f.r2 == Approx(1.0).epsilon(1e-12));
  // another window
  const auto g = rising_fit(x, y, 100, 0.5, 0.9);
  CHECK(g.slope == Approx(3.0).epsilon(1e-12));
  // a jump straight to the peak: fewer than 3 samples in the window
  const auto h = rising_fit({0, 1, 2}, {0, 1, 10}, 2);
  CHECK(std::isnan(h.slope));
  CHECK(std::isnan(h.intercept));
  CHECK(h.samples == 0);
  CHECK(std::isnan(rising_fit({}, {}, 0).slope));
  CHECK(std::isnan(rising_fit(x, y, 101).slope));  // peak index past the end
}

TEST_CASE("ramp_factor and extents", "[unit][scene][lab]") {
  CHECK(ramp_factor(0.0, 2.0) == 0);
  CHECK(ramp_factor(0.5, 2.0) == 0.25);
  CHECK(ramp_factor(2.0, 2.0) == 1);
  CHECK(ramp_factor(5.0, 2.0) == 1);
  CHECK(ramp_factor(0.1, 0.0) == 1);
  // a 0.2 x 0.1 x 0.15 simple cubic box of d = 0.05 at origin o: its surfaces fill the box
  const auto m = material();
  const Vec3<double> o(1.0, -2.0, 0.5), size(0.2, 0.1, 0.15);
  const auto pk = lab_packing(m, size, o);
  const auto e = extents(pk);
  CHECK((e.lo - o).norm() <= 1e-12);
  CHECK((e.size() - size).norm() <= 1e-12);
  CHECK((e.center() - (o + 0.5 * size)).norm() <= 1e-12);
  auto sim = make_lab_simulation(m, pk);
  const auto es = extents(sim.particles());
  CHECK(es.lo == e.lo);
  CHECK(es.hi == e.hi);
  // the empty extents are inverted (lo = +inf), so the first add sets them
  Extents z;
  z.add({1, 2, 3}, 0.5);
  CHECK(z.lo == Vec3<double>(0.5, 1.5, 2.5));
  CHECK(z.hi == Vec3<double>(1.5, 2.5, 3.5));
}
