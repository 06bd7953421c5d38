// Hetényi's point load on an infinite floating plate (physics.md 6), on the whole floating chain
// of the level-ice sheet (the lattice's bending and twisting stiffness, the cells' hydrostatic
// foundation): a square simple-cubic sheet (two layers of d = 0.1 m through h = 0.2 m) floating
// at rest, loaded down at its centre, sinks under the load by w0 = P / (8 sqrt(k D)), k = rho_w g,
// D = E h^3 / (12 (1 - nu^2)).
//
// E and nu are the lattice's own, measured here on the same lattice rather than taken from a
// closed form: E from the tip deflection of a dry cantilever cut from the sheet (the bending test
// physics.md asks for: E I = P L^3 / (3 delta)), nu from the lateral strain of a dry sheet patch
// stretched along x. E_b is softened to 5e6 Pa (test_floating_strip.cpp softens it for the same
// reasons) so that the characteristic length l = (D / k)^(1/4) is 0.70 m: the plate, 5.8 m =
// 8.3 l wide (4.1 l from the load to each edge: physics.md's "radius >~ 4 l"), has 58 x 58
// columns (6728 spheres), and its settling (a few foundation periods of 0.86 s) takes ~11 000
// steps.
//
// What separates the DEM from the closed form, each measured or estimated:
// - the plate's finite size: at 8.3 l the plate sinks 0.15 % more than the formula, at 10.3 l
//   (7.2 m, run once) 1.1 % less; beyond ~3.9 l an infinite plate rises above the water line
//   (kei changes sign), which a finite one lacks;
// - the load is on the four middle columns, d / sqrt(2) from the centre, not at a point: by
//   Hetényi's kei over the four loads, the loaded spheres sink 1.4 % less than a point load;
// - shear deformation (h / l = 0.28) under a concentrated load adds ~3 %
//   (0.255 (h / l)^2 ln(l / a) for a patch of radius a ~ 0.11 m, Mindlin's plate);
// - the lattice's twisting stiffness is the bonds' shear stiffness: at k_s = k_n (the first case)
//   the plate is isotropic; at the library's default k_n / k_s = 2.5 it is soft in twisting
//   and sinks as an orthotropic plate (the second case).
// The issue asks for 10 %; the first case's second check holds it to 3 %, the size of the
// effects above.
//
// Cost: ~5 s each in an optimised build on 2 threads, ~4 min under the sanitizers: the cases
// are tagged [heavy] (label "heavy": the test and release presets run them, the asan preset
// leaves them out; the floating strip and the inflow tests run the same code paths there).
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/bond/parallel_bond.hpp>
#include <icedem/broadphase/cell_list.hpp>
#include <icedem/contact/linear.hpp>
#include <icedem/forces/damping.hpp>
#include <icedem/forces/water.hpp>
#include <icedem/scene/level_ice.hpp>
#include <icedem/sim/simulation.hpp>

using namespace icedem;

namespace {

using Bond = ParallelBond<double, MohrCoulomb<double>>;
using WetBody =
    BodyForces<double, Gravity<double>, CellBuoyancy<double>, CellDrag<double>, PointLoads<double>>;
using WetSim = Simulation<double, LinearContact<double>, Bond, CellList, WetBody, LocalDamping,
                          VelocityVerlet>;
using DrySim = Simulation<double, LinearContact<double>, Bond, CellList, PointLoads<double>,
                          LocalDamping, VelocityVerlet>;

constexpr double R = 0.05, h = 0.2;
constexpr double E_b = 5e6;

scene::LevelIce ice(double kappa) {
  scene::LevelIce s;
  s.h = h;
  s.d = 2 * R;
  s.v = 0;
  s.bp.bond_modulus = E_b;
  s.bp.stiffness_ratio = kappa;
  s.mc = {1e12, 1e12, 0.0};  // unbreakable: the oracle is elastic
  // contacts as stiff as the bonds (the scenes' choice): they do not set the step
  const MatchedStiffness ks = bond_matched_contact(s.bp, R);
  s.ice_ice.kn = ks.kn;
  s.ice_ice.ks = ks.ks;
  return s;
}

/// A sheet of the level-ice lattice, length x width, at rest, every sphere free.
ParticleStore<double> sheet(const scene::LevelIce& s, double length, double width) {
  auto ps = scene::floating_sheet(s, 0.5 * length, 0.0, length, width);
  for (index_t i = 0; i < ps.size(); ++i) ps.set_free(i);
  ps.v.setZero();
  return ps;
}

DrySim dry(const scene::LevelIce& s, ParticleStore<double> ps) {
  DrySim sim(std::move(ps), LinearContact<double>(s.ice_ice), Bond(s.bp, MohrCoulomb<double>(s.mc)),
             CellList{}, PointLoads<double>{}, LocalDamping(0.7), VelocityVerlet{});
  sim.bond_touching();
  return sim;
}

/// Runs until the fastest sphere is below v_stop (checked every 200 steps), at most t_max.
template <class Sim>
double settle(Sim& sim, double t_max, double v_stop) {
  const double dt = 0.5 * sim.timestep_limit().dt_crit;
  double t = 0, vmax = 0;
  while (t < t_max) {
    sim.run(200, dt);
    t += 200 * dt;
    vmax = 0;
    for (index_t i = 0; i < sim.particles().size(); ++i)
      vmax = std::max(vmax, sim.particles().v.col(i).norm());
    if (vmax < v_stop) break;
  }
  return vmax;
}

/// The lattice's flexural rigidity per unit width, E I / b, from a dry cantilever 21 spheres
/// long (L / h = 10: shear adds 0.5 %) and 2 wide: its first column held, its last loaded down by
/// P.
double measured_bending_rigidity(const scene::LevelIce& s) {
  const double length = 2.1, width = 0.2;
  auto ps = sheet(s, length, width);
  const double xmin = ps.x.row(0).minCoeff(), xmax = ps.x.row(0).maxCoeff();
  std::vector<index_t> tip;
  for (index_t i = 0; i < ps.size(); ++i) {
    if (ps.x(0, i) < xmin + R) ps.set_fixed(i);
    if (ps.x(0, i) > xmax - R) tip.push_back(i);
  }
  auto sim = dry(s, std::move(ps));
  const double L = xmax - xmin, P = 1.0;  // delta = 5.5 mm = 0.003 L: linear
  auto& pl = sim.body_forces();
  for (const index_t i : tip) pl.add(i, Vec3<double>(0, 0, -P / static_cast<double>(tip.size())));
  double z0 = 0;
  for (const index_t i : tip) z0 += sim.particles().x(2, i) / static_cast<double>(tip.size());
  const double vmax = settle(sim, 40.0, 1e-7);
  double z = 0;
  for (const index_t i : tip) z += sim.particles().x(2, i) / static_cast<double>(tip.size());
  const double delta = z0 - z, EI = P * L * L * L / (3 * delta);
  INFO("cantilever L = " << L << " m, tip deflection " << delta << " m, fastest sphere " << vmax);
  REQUIRE(vmax < 1e-7);  // at rest: 1e-7 m/s against a deflection of 5.5 mm
  return EI / width;
}

/// The lattice's Poisson ratio, from a dry patch 2 m x 1 m stretched along x by end loads.
double measured_poisson_ratio(const scene::LevelIce& s) {
  auto ps = sheet(s, 2.0, 1.0);
  const double xmin = ps.x.row(0).minCoeff(), xmax = ps.x.row(0).maxCoeff();
  const double ymin = ps.x.row(1).minCoeff(), ymax = ps.x.row(1).maxCoeff();
  std::vector<index_t> lo, hi;
  for (index_t i = 0; i < ps.size(); ++i) {
    if (ps.x(0, i) < xmin + R) lo.push_back(i);
    if (ps.x(0, i) > xmax - R) hi.push_back(i);
  }
  const ParticleStore<double> p0 = ps;
  auto sim = dry(s, std::move(ps));
  const double F = 10.0 / static_cast<double>(lo.size());  // strain ~ 1e-5
  for (const index_t i : lo) sim.body_forces().add(i, Vec3<double>(-F, 0, 0));
  for (const index_t i : hi) sim.body_forces().add(i, Vec3<double>(F, 0, 0));
  REQUIRE(settle(sim, 20.0, 1e-9) < 1e-9);
  // strains from the gauge section (the middle half along x, away from the loaded ends): the
  // mean stretch of the two quarter columns and the mean closing of the two side rows
  const auto& p = sim.particles();
  const double xq = xmin + 0.25 * (xmax - xmin), xr = xmax - 0.25 * (xmax - xmin);
  double ux_lo = 0, ux_hi = 0, uy_lo = 0, uy_hi = 0, n_lo = 0, n_hi = 0, m_lo = 0, m_hi = 0;
  for (index_t i = 0; i < p.size(); ++i) {
    const double x = p0.x(0, i), y = p0.x(1, i);
    if (std::abs(x - xq) < R) ux_lo += p.x(0, i) - x, n_lo += 1;
    if (std::abs(x - xr) < R) ux_hi += p.x(0, i) - x, n_hi += 1;
    if (x > xq && x < xr && y < ymin + R) uy_lo += p.x(1, i) - y, m_lo += 1;
    if (x > xq && x < xr && y > ymax - R) uy_hi += p.x(1, i) - y, m_hi += 1;
  }
  REQUIRE((n_lo > 0 && n_hi > 0 && m_lo > 0 && m_hi > 0));
  const double eps_x = (ux_hi / n_hi - ux_lo / n_lo) / (xr - xq);
  const double eps_y = (uy_hi / m_hi - uy_lo / m_lo) / (ymax - ymin);
  INFO("eps_x = " << eps_x << ", eps_y = " << eps_y);
  REQUIRE(eps_x > 0);
  return (0.0 - eps_y) / eps_x;  // 0.0 - : +0 when eps_y is 0
}

/// The point-load run: the lattice's measured D and nu, then the plate's deflection w0 under the
/// load against Hetényi's P / (8 sqrt(k D)).
struct PointLoad {
  double Db = 0, nu = 0, D = 0, l = 0, w0 = 0, hetenyi = 0;
};
PointLoad point_load(double kappa) {
  const auto s = ice(kappa);
  PointLoad r;
  r.Db = measured_bending_rigidity(s);
  r.nu = measured_poisson_ratio(s);
  r.D = r.Db / (1 - r.nu * r.nu);
  const double k = s.rho_w * standard_gravity;
  r.l = std::pow(r.D / k, 0.25);
  const double side = 5.8;  // 58 columns: the load sits between the four middle ones
  auto ps = sheet(s, side, side);
  std::vector<index_t> load;
  for (index_t i = 0; i < ps.size(); ++i)
    if (std::abs(ps.x(0, i)) < R + 1e-9 && std::abs(ps.x(1, i)) < R + 1e-9) load.push_back(i);
  REQUIRE(load.size() == 8);  // 2 x 2 columns, two layers
  const auto w = s.water();
  WetBody body(std::get<Gravity<double>>(w.forces), std::get<CellBuoyancy<double>>(w.forces),
               std::get<CellDrag<double>>(w.forces), PointLoads<double>{});
  WetSim sim(std::move(ps), LinearContact<double>(s.ice_ice), Bond(s.bp, MohrCoulomb<double>(s.mc)),
             CellList{}, std::move(body), LocalDamping(0.7), VelocityVerlet{});
  sim.bond_touching();
  auto zload = [&] {
    double z = 0;
    for (const index_t i : load) z += sim.particles().x(2, i) / static_cast<double>(load.size());
    return z;
  };
  const double z0 = zload();
  const double P = 100;  // N: w0 = 2.5 mm, an eighth of the freeboard h (1 - rho_i / rho_w) = 2 cm
  auto& pl = std::get<PointLoads<double>>(sim.body_forces().forces);
  for (const index_t i : load) pl.add(i, Vec3<double>(0, 0, -P / static_cast<double>(load.size())));
  r.hetenyi = P / (8 * std::sqrt(k * r.D));
  const double vmax = settle(sim, 8.0, 1e-3 * r.hetenyi);
  r.w0 = z0 - zload();
  INFO("kappa = " << kappa << ": D = " << r.D << " N m (nu = " << r.nu << "), l = " << r.l
                  << " m, w0 = " << r.w0 << " m against P / (8 sqrt(k D)) = " << r.hetenyi
                  << " m; fastest sphere " << vmax);
  // at rest: the deflection would move < 1e-3 of itself per second (settling to 1e-4 moves w0
  // by 0.02 %)
  REQUIRE(vmax < 1e-3 * r.hetenyi);
  return r;
}

}  // namespace

TEST_CASE("floating plate under a point load sinks P / (8 sqrt(k D)) (Hetényi)",
          "[regression][water][floating_plate][heavy]") {
  // k_s = k_n: the simple-cubic layer's in-plane shear modulus is k_s A / (2 d) = E / 2, the
  // isotropic G = E / (2 (1 + nu)) at its nu = 0: the lattice is an isotropic plate
  const auto r = point_load(1.0);
  INFO("D = " << r.D << " N m (nu = " << r.nu << "), l = " << r.l << " m, w0 = " << r.w0
              << " m against " << r.hetenyi << " m");
  // the closed form of the two-layer column (test_floating_strip.cpp's header): the cantilever
  // measures it to its clamp and shear deformation (0.5 % at E_b = 1e7, run once)
  CHECK(r.Db == Approx(1.25 * pi * E_b * R * R * R).epsilon(0.02));
  CHECK(std::abs(r.nu) < 0.05);  // simple cubic: the bonds along x do not pull y
  CHECK(r.w0 == Approx(r.hetenyi).epsilon(0.10));
  CHECK(r.w0 == Approx(r.hetenyi).epsilon(0.03));
}

TEST_CASE(
    "floating plate at k_n / k_s = 2.5 (the default): soft in twisting, sinks as an "
    "orthotropic plate",
    "[regression][water][floating_plate][heavy]") {
  // k_s = k_n / kappa makes the layer's in-plane shear modulus E / (2 kappa): the plate's
  // twisting rigidity H = 2 D_xy = D / kappa instead of D. A plate with D_x = D_y = D and H
  // has the directional rigidity D (1 + (H / D - 1) sin^2(2 theta) / 2) in Fourier space, and
  // Hetényi's integral gives w0 = P / (8 sqrt(k D)) x the mean over theta of its ratio to D to
  // the power -1/2: 1.091 at H / D = 0.4. Shear deformation grows with kappa too (2.5 x the
  // ~3-4 % at kappa = 1: ~+5 % more); the test holds the DEM to the orthotropic Hetényi within
  // the 10 % (measured: +5.0 %, against +14.6 % over the isotropic formula).
  const double kappa = 2.5;
  const auto r = point_load(kappa);
  double f = 0;
  const int n = 4000;
  for (int q = 0; q < n; ++q) {
    const double t = 2 * pi * (q + 0.5) / n, s2 = std::sin(2 * t);
    f += 1 / std::sqrt(1 + (1 / kappa - 1) * s2 * s2 / 2) / n;
  }
  INFO("D = " << r.D << " N m, w0 = " << r.w0 << " m against P / (8 sqrt(k D)) = " << r.hetenyi
              << " m x " << f << " (orthotropic)");
  CHECK(f == Approx(1.0911).epsilon(1e-4));
  CHECK(r.w0 == Approx(r.hetenyi * f).epsilon(0.10));
  CHECK(r.w0 > 1.05 * r.hetenyi);  // the isotropic formula underestimates it
}
