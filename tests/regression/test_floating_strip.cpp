// The floating-ice oracle of physics.md 6 on the whole floating chain (bond bending stiffness,
// the cells' hydrostatic foundation, bond strength): a long strip of level ice (simple cubic, two
// layers of d = 0.1 m through h = 0.2 m, two spheres wide) floating in equilibrium, loaded down
// at its end. A semi-infinite beam on an elastic foundation k = rho_w g per unit area under an
// end load P per unit width deflects at its end by w(0) = 2 P beta / k and carries its largest
// moment 0.3224 P / beta at x = pi / (4 beta) from the end, beta = (k / (4 D))^(1/4); so it breaks
// there at P_f = sigma_f h^2 beta / (6 x 0.3224).
//
// D and sigma_f are the lattice's own, in closed form for this packing: under a uniform curvature
// kappa the two layers' bonds (k_n = E_b / 2R, area pi R^2, at z = +-R) carry the couple
// 2 E_b pi R^4 kappa and their bending moments k_n I L kappa = E_b pi R^4 kappa / 4 each, so a
// column of width d = 2R has M / kappa = 2.5 pi E_b R^4 (0.94 of the continuum pi/4 E_b d h^3/12)
// and D = 1.25 pi E_b R^3 per unit width. The outer bond's stress, F / A + M_b R / I =
// 2 E_b R kappa, reaches sigma_b^n at the column moment sigma_b pi R^3 / 0.8: sigma_f =
// 6 M / (d h^2) = 0.736 sigma_b^n. E_b is softened to 1e7 Pa so that 1 / beta ~ 1.2 m: the strip
// (8.5 m = 7 / beta) counts as semi-infinite (e^-7 = 1e-3), the foundation period (0.86 s) spans
// ~3000 steps instead of ~30 000, and the beam is slender (h beta = 0.17: shear deformation
// ~3 % with k_s = k_n). The foundation is linear only while the loaded end stays above water:
// once its top floods (a deflection beyond the freeboard h (1 - rho_i / rho_w) = 2 cm) the cells
// are fully submerged and the buoyancy stops growing, in the DEM as in the sea. The loads below
// keep w(0) under 45 % of the freeboard: the bond strength is chosen low for that (the oracle
// does not depend on its value).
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

using Body =
    BodyForces<double, Gravity<double>, CellBuoyancy<double>, CellDrag<double>, PointLoads<double>>;
using StripSim =
    Simulation<double, LinearContact<double>, ParallelBond<double, MohrCoulomb<double>>, CellList,
               Body, LocalDamping, VelocityVerlet>;

constexpr double R = 0.05, h = 0.2, E_b = 1e7, length = 8.5, width = 0.2;

struct Strip {
  std::unique_ptr<StripSim> sim;
  std::vector<index_t> end;  ///< the loaded end column
  double edge = 0;           ///< x of the strip's loaded end face
  double beta = 0, k = 0, D = 0;
};

Strip make_strip(double sigma_b) {
  scene::LevelIce s;
  s.h = h;
  s.d = 2 * R;
  s.bp.bond_modulus = E_b;
  s.bp.stiffness_ratio = 1;
  s.mc = {sigma_b, 1e12, 0.0};  // tension governs: the shear strength is out of reach
  // contacts as stiff as the bonds (the scenes' choice): they do not set the step
  const MatchedStiffness ks = bond_matched_contact(s.bp, R);
  s.ice_ice.kn = ks.kn;
  s.ice_ice.ks = ks.ks;
  auto ps = scene::floating_sheet(s, length, 0.0, length, width);
  for (index_t i = 0; i < ps.size(); ++i) ps.set_free(i);  // no far field: a free strip
  ps.v.setZero();                                          // at rest, not drifting
  const auto w = s.water();
  Body body(std::get<Gravity<double>>(w.forces), std::get<CellBuoyancy<double>>(w.forces),
            std::get<CellDrag<double>>(w.forces), PointLoads<double>{});
  Strip st;
  st.sim = std::make_unique<StripSim>(
      std::move(ps), LinearContact<double>(s.ice_ice),
      ParallelBond<double, MohrCoulomb<double>>(s.bp, MohrCoulomb<double>(s.mc)), CellList{},
      std::move(body), LocalDamping(0.7), VelocityVerlet{});
  st.sim->bond_touching();
  const auto& p = st.sim->particles();
  const double xmax = p.x.row(0).maxCoeff();
  for (index_t i = 0; i < p.size(); ++i)
    if (p.x(0, i) > xmax - R) st.end.push_back(i);
  st.edge = xmax + R;
  st.k = s.rho_w * standard_gravity;
  st.D = 1.25 * pi * E_b * R * R * R;
  st.beta = std::pow(st.k / (4 * st.D), 0.25);
  return st;
}

/// Puts the end load P per unit width on the end column (shared equally).
void load_end(Strip& st, double P) {
  auto& pl = std::get<PointLoads<double>>(st.sim->body_forces().forces);
  pl.loads.clear();
  for (const index_t i : st.end)
    pl.add(i, Vec3<double>(0, 0, -P * width / static_cast<double>(st.end.size())));
}

}  // namespace

TEST_CASE("floating strip under an end load: the end deflects 2 P beta / k",
          "[regression][water][floating_plate]") {
  auto st = make_strip(1e12);  // unbreakable
  REQUIRE(st.end.size() == 4);
  auto& sim = *st.sim;
  const double dt = 0.5 * sim.timestep_limit().dt_crit;
  double z0 = 0;
  for (const index_t i : st.end) z0 += sim.particles().x(2, i) / 4;
  const double P = 40;  // N per metre of width: w(0) = 6.8 mm, a third of the freeboard
  load_end(st, P);
  // local damping brings the strip to rest within a few foundation periods (0.86 s)
  sim.run(static_cast<std::int64_t>(std::ceil(5.0 / dt)), dt);
  double z = 0, vmax = 0;
  for (const index_t i : st.end) z += sim.particles().x(2, i) / 4;
  for (index_t i = 0; i < sim.particles().size(); ++i)
    vmax = std::max(vmax, sim.particles().v.col(i).norm());
  const double w0 = z0 - z, want = 2 * P * st.beta / st.k;
  INFO("beta = " << st.beta << " 1/m, w(0) = " << w0 << " m against 2 P beta / k = " << want
                 << " m; fastest particle " << vmax << " m/s");
  CHECK(vmax < 1e-3 * want);  // at rest
  // the physics.md tolerance for the floating plate (10 %): the load acts on the end spheres'
  // centres, d / 2 inside the end face (beta d / 2 = 4.2 %), and the beam shears (~3 %)
  CHECK(w0 == Approx(want).epsilon(0.10));
}

TEST_CASE("floating strip under a growing end load breaks at P_f, pi / (4 beta) from its end",
          "[regression][water][floating_plate]") {
  const double sigma_b = 4e3;  // P_f = 51.5 N/m, w(0) = 8.7 mm at the break
  auto st = make_strip(sigma_b);
  auto& sim = *st.sim;
  const double dt = 0.5 * sim.timestep_limit().dt_crit;
  const double sigma_f = 6 * pi / 25.6 * sigma_b;  // 0.736 sigma_b^n, see the header
  const double P_f = sigma_f * h * h * st.beta / (6 * 0.3224);
  const double x_f = pi / (4 * st.beta);
  // ramp the load to 1.5 P_f over 10 s (the break after ~7 s, 8 foundation periods:
  // quasi-static under the damping)
  const double rate = 1.5 * P_f / 10.0;
  double P = 0;
  while (sim.cracks().size() == 0 && P < 1.5 * P_f) {
    P += rate * dt;
    load_end(st, P);
    sim.step(dt);
  }
  REQUIRE(sim.cracks().size() > 0);
  const auto& c = sim.cracks().events().front();
  const double x = st.edge - c.position.x();
  INFO("broke at P = " << P << " N/m (P_f = " << P_f << "), " << x << " m from the end (pi / (4 "
                       << "beta) = " << x_f << " m), mode " << static_cast<int>(c.mode) << ", term "
                       << static_cast<int>(c.term) << ", z " << c.position.z() << ", pair "
                       << c.id_a << "-" << c.id_b << ", t " << c.time);
  CHECK(c.mode == BreakMode::tensile);
  // the 15 % for both: the bonds sit d apart (x to +-d/2 = 4 % of x_f), the moment's
  // maximum is flat there (M within 1 % over +-20 % of x_f), the end load is d / 2 inside the end
  CHECK(P == Approx(P_f).epsilon(0.15));
  CHECK(x == Approx(x_f).epsilon(0.15));
}
