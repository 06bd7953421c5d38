// The benchmark plate (scene/plate.hpp, shared/reference/benchmark_plate.md) on a small plate:
// nx ny nz spheres on the lattice sites, the fixed layer x = 0 and the driven indenter strip
// (10 columns, all z, at (-1, 0, 0) m/s), the simple cubic bond count
// (nx-1) ny nz + nx (ny-1) nz + nx ny (nz-1), each bond's K_n = kn_bar A = 1e8 N/m and
// K_s = K_n / 4, strengths 6000 N / (pi R^2) (a pure tension of 6000 N reaches them), and
// state_figures: zero before any step, after one step the strip's displacement and the closed-form
// push-back of its compressed and sheared bonds.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/scene/plate.hpp>

using namespace icedem;

namespace {

plate::Spec small_spec() {
  plate::Spec s;
  s.nx = 12;
  s.ny = 14;
  s.nz = 2;
  return s;
}

}  // namespace

TEST_CASE("plate: spheres on the lattice, the fixed layer and the driven strip",
          "[unit][scene][plate]") {
  const auto s = small_spec();
  CHECK(s.particles() == 12 * 14 * 2);
  CHECK(s.radius() == 0.05);
  const auto p = plate::particles(s);
  REQUIRE(p.size() == 336);
  long fixed = 0, driven = 0;
  for (long iz = 0; iz < s.nz; ++iz)
    for (long iy = 0; iy < s.ny; ++iy)
      for (long ix = 0; ix < s.nx; ++ix) {
        const index_t i = s.index(ix, iy, iz);
        // the site (ix, iy, iz) d: the same product the plate forms, so bitwise
        CHECK(Vec3<double>(p.x.col(i)) == Vec3<double>(static_cast<double>(ix) * 0.1,
                                                       static_cast<double>(iy) * 0.1,
                                                       static_cast<double>(iz) * 0.1));
        CHECK(p.radius[i] == 0.05);
        const auto m = p.motion[static_cast<std::size_t>(i)];
        // strip: ix = nx - 1 and ny/2 - 5 <= iy <= ny/2 + 4, i.e. iy = 2 .. 11
        const bool strip = ix == s.nx - 1 && iy >= 2 && iy <= 11;
        if (ix == 0) {
          CHECK(m == Motion::fixed);
          ++fixed;
        } else if (strip) {
          CHECK(m == Motion::driven);
          CHECK(Vec3<double>(p.v.col(i)) == Vec3<double>(-1, 0, 0));
          ++driven;
        } else {
          CHECK(m == Motion::free);
          CHECK(Vec3<double>(p.v.col(i)) == Vec3<double>::Zero());
        }
      }
  CHECK(fixed == s.ny * s.nz);
  CHECK(driven == 10 * s.nz);  // 10 columns, all z
  // the mass of a sphere of rho 920 (physics.md 4: m = 0.48171 kg at d = 0.1 m)
  CHECK(p.mass[1] == Approx(4.0 / 3.0 * pi * 0.05 * 0.05 * 0.05 * 920).epsilon(1e-15));
  CHECK(p.mass[1] == Approx(0.48171).epsilon(1e-5));
}

TEST_CASE("plate: every lattice neighbour bonded, K_n = 1e8 N/m, strengths 6000 N / (pi R^2)",
          "[unit][scene][plate]") {
  const auto s = small_spec();
  auto sim = plate::make(s);
  // pairs along x: (nx - 1) ny nz, along y: nx (ny - 1) nz, along z: nx ny (nz - 1)
  const long nb = (s.nx - 1) * s.ny * s.nz + s.nx * (s.ny - 1) * s.nz + s.nx * s.ny * (s.nz - 1);
  CHECK(nb == 3 * s.nx * s.ny * s.nz - (s.nx * s.ny + s.ny * s.nz + s.nz * s.nx));
  CHECK(sim.bonds().size() == nb);
  // every bond: K_n = kn_bar pi R^2 = 1e8 N/m, K_s = K_n / kappa = 2.5e7 (kn_bar = 1e8 / A and
  // back: 1e-15 relative)
  for (index_t k = 0; k < sim.bonds().size(); ++k) {
    const auto st = sim.bond_model().stiffness(sim.bonds(), k);
    CHECK(st.kn == Approx(1e8).epsilon(1e-14));
    CHECK(st.ks == Approx(2.5e7).epsilon(1e-14));
  }
  const double A = pi * 0.05 * 0.05;
  const auto& br = sim.bond_model().breakage.p;
  CHECK(br.tensile_strength == Approx(6000 / A).epsilon(1e-15));
  CHECK(br.shear_strength == Approx(6000 / A).epsilon(1e-15));
  CHECK(br.tensile_strength == Approx(0.764e6).epsilon(1e-3));  // the reference page's value
  // a pure tension of 6000 N is the breaking stress: sigma = F / A
  CHECK(br.tensile_strength * A == Approx(6000).epsilon(1e-14));
  // the contacts and the damping of the standard plate
  CHECK(sim.contact_law().p.kn == 1e8);
  CHECK(sim.contact_law().p.ks == 2.5e7);
  CHECK(sim.contact_law().p.friction == 0.5);
  CHECK(sim.contact_law().zeta == 0);  // restitution 1
  CHECK(sim.damping().alpha == 0.05);
}

TEST_CASE("plate::state_figures: zero before any step, one step in, the strip's closed form",
          "[unit][scene][plate]") {
  const auto s = small_spec();
  auto sim = plate::make(s);
  const auto f0 = plate::state_figures(sim, s);
  CHECK(f0.mean_displacement_m == 0);  // the sites are recomputed by the same products
  CHECK(f0.strip_force_x_n == 0);
  sim.step(s.dt);
  const auto f1 = plate::state_figures(sim, s);
  // after one step only the 20 strip spheres have moved, by v dt = 1e-5 m (the free ones had no
  // load in the first half kick: the loads start at zero)
  const double vdt = s.indenter_speed * s.dt;
  CHECK(f1.mean_displacement_m == Approx(20 * vdt / 336).epsilon(1e-9));
  // the strip's loads: each strip sphere's x bond is shortened by v dt, pushing back with
  // K_n v dt = 1000 N; the two edge columns (iy = 2 and 11, both z) are sheared against their
  // free neighbours by v dt, K_s v dt = 250 N each. The bonds along y tilt by 1e-4 rad, which
  // changes these by O(1e-8): 1e-6 relative
  const double expect = 20 * 1e8 * vdt + 2 * static_cast<double>(s.nz) * 2.5e7 * vdt;
  CHECK(f1.strip_force_x_n == Approx(expect).epsilon(1e-6));
}
