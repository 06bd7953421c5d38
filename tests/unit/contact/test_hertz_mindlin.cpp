// The Hertz-Mindlin contact (contact/hertz_mindlin.hpp), called as a pure function: the Hertz
// force 4/3 E* sqrt(R*) delta^1.5 with E* = E / (2 (1 - nu^2)) and its stored energy
// 8/15 E* sqrt(R*) delta^2.5, the no-slip Mindlin tangential stiffness 8 G* a with
// a = sqrt(R* delta) and G* = G / (2 (2 - nu)), the Coulomb limit, the dashpot from the
// restitution, and the stiffness the time-step guard sees at the guard velocity.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/contact/hertz_mindlin.hpp>

using namespace icedem;

namespace {

using V = Vec3<double>;

HertzMindlin<double>::params make(double E, double nu, double mu, double e, double vg = 5) {
  HertzMindlin<double>::params p;
  p.youngs_modulus = E;
  p.poisson_ratio = nu;
  p.friction = mu;
  p.restitution = e;
  p.guard_velocity = vg;
  return p;
}

}  // namespace

TEST_CASE("Hertz: F = 4/3 E* sqrt(R*) delta^1.5 and the energy 8/15 E* sqrt(R*) delta^2.5",
          "[unit][contact][hertz]") {
  const double E = 1e9, nu = 0.3;
  const HertzMindlin<double> law(make(E, nu, 0.3, 1.0));
  const double es = E / (2 * (1 - nu * nu));
  // E* from E and nu: one division and a product, 1e-15 relative
  CHECK(law.e_star == Approx(es).epsilon(1e-15));
  CHECK(law.beta == 0);  // e = 1: no dashpot
  const double Rs = 0.025, m = 0.24;
  for (const double delta : {1e-6, 1e-5, 1e-4}) {
    V xi = V::Zero();
    const auto f = law(delta, 0, V(0, 0, 1), V::Zero(), m, Rs, 1e-6, xi);
    // the closed form through pow() against the law's delta * sqrt(delta): a few ulps
    CHECK(f.fn == Approx(4.0 / 3.0 * es * std::sqrt(Rs) * std::pow(delta, 1.5)).epsilon(1e-14));
    CHECK(f.elastic ==
          Approx(8.0 / 15.0 * es * std::sqrt(Rs) * std::pow(delta, 2.5)).epsilon(1e-14));
    CHECK(f.dissipated_viscous == 0);
  }
  // the stored energy is the integral of the force: dE/d delta = F, checked by a central
  // difference at delta = 1e-5 with step 1e-8 (truncation (h/delta)^2 / 8 ~ 1e-7 relative)
  V xi = V::Zero();
  const double d0 = 1e-5, h = 1e-8;
  const double ep = law(d0 + h, 0, V(0, 0, 1), V::Zero(), m, Rs, 1e-6, xi).elastic;
  const double em = law(d0 - h, 0, V(0, 0, 1), V::Zero(), m, Rs, 1e-6, xi).elastic;
  const double f0 = law(d0, 0, V(0, 0, 1), V::Zero(), m, Rs, 1e-6, xi).fn;
  CHECK((ep - em) / (2 * h) == Approx(f0).epsilon(1e-6));
}

TEST_CASE("Mindlin: tangential stiffness 8 G* sqrt(R* delta), G* = G / (2 (2 - nu))",
          "[unit][contact][hertz]") {
  const double E = 1e9, nu = 0.25;
  const HertzMindlin<double> law(make(E, nu, 0.5, 1.0));
  const double G = E / (2 * (1 + nu)), gs = G / (2 * (2 - nu));
  CHECK(law.g_star == Approx(gs).epsilon(1e-15));
  const double Rs = 0.025, delta = 1e-4, dt = 1e-6;
  const double a = std::sqrt(Rs * delta), kt = 8 * gs * a;
  // a small tangential displacement, far below the Coulomb limit (mu fn = 0.5 * 2.9e4 N,
  // kt |xi| = 1.1e8 * 1e-7 = 11 N): the spring sticks, ft = -kt xi
  const V n(0, 0, 1), vt(0.1, 0, 0);
  V xi = V::Zero();
  const auto f = law(delta, 0, n, vt, 0.24, Rs, dt, xi);
  CHECK(xi.x() == Approx(vt.x() * dt).epsilon(1e-15));
  CHECK(f.ft.x() == Approx(-kt * vt.x() * dt).epsilon(1e-14));
  CHECK(f.ft.y() == 0);
  CHECK(f.ft.z() == 0);
  CHECK(f.elastic == Approx(8.0 / 15.0 * law.e_star * std::sqrt(Rs) * std::pow(delta, 2.5) +
                            0.5 * kt * xi.squaredNorm())
                         .epsilon(1e-14));
  // the spring has nothing left when the contact opens (k_t vanishes with the overlap)
  CHECK(law.separation_energy(xi) == 0);
}

TEST_CASE("Hertz-Mindlin: the tangential force is limited to mu fn", "[unit][contact][hertz]") {
  const double mu = 0.2;
  const HertzMindlin<double> law(make(1e9, 0.3, mu, 1.0));
  const double Rs = 0.025, delta = 1e-5, dt = 1e-4;
  const V n(1, 0, 0), vt(0, 3.0, 4.0);  // |v_t| = 5 m/s over 1e-4 s: far past the limit
  V xi = V::Zero();
  const auto f = law(delta, 0, n, vt, 0.24, Rs, dt, xi);
  const double kt = 8 * law.g_star * std::sqrt(Rs * delta);
  REQUIRE(kt * vt.norm() * dt > mu * f.fn);
  CHECK(f.ft.norm() == Approx(mu * f.fn).epsilon(1e-14));
  CHECK((f.ft.normalized() + vt.normalized()).norm() <= 1e-14);  // opposes the sliding
  CHECK(kt * xi.norm() == Approx(mu * f.fn).epsilon(1e-14));
  // the slip loss: trapezoidal work on the spring minus its stored energy (the spring was empty)
  const V du = vt * dt;
  CHECK(f.dissipated_friction ==
        Approx(0.5 * kt * xi.dot(du) - 0.5 * kt * xi.squaredNorm()).epsilon(1e-12));
  // no friction: no tangential force whatever the sliding
  const HertzMindlin<double> smooth(make(1e9, 0.3, 0, 1.0));
  V xi0 = V::Zero();
  CHECK(smooth(delta, 0, n, vt, 0.24, Rs, dt, xi0).ft.norm() == 0);
}

TEST_CASE("Hertz-Mindlin: the dashpot, its ratio from e and the clamp at zero",
          "[unit][contact][hertz]") {
  const double e = 0.5, m = 0.24, Rs = 0.025;
  const HertzMindlin<double> law(make(1e9, 0.3, 0.3, e));
  const double l = std::log(e), beta = -l / std::sqrt(l * l + pi * pi);
  CHECK(law.beta == Approx(beta).epsilon(1e-15));
  CHECK(law.damping_ratio() == Approx(beta * std::sqrt(5.0 / 6.0)).epsilon(1e-15));
  // approaching at 1 m/s, delta / ddot = 1e-5 s >> dt: the dashpot weight is 1
  const double delta = 1e-5, ddot = 1.0, dt = 1e-8;
  V xi = V::Zero();
  const auto f = law(delta, ddot, V(0, 0, 1), V::Zero(), m, Rs, dt, xi);
  const double fe = 4.0 / 3.0 * law.e_star * std::sqrt(Rs) * std::pow(delta, 1.5);
  const double sn = 2 * law.e_star * std::sqrt(Rs * delta);
  const double cn = 2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(sn * m);
  CHECK(f.fn == Approx(fe + cn * ddot).epsilon(1e-13));
  CHECK(f.dissipated_viscous == Approx(cn * ddot * ddot * dt).epsilon(1e-12));
  // separating faster than the spring can hold: clamped at 0
  REQUIRE(fe - cn * 100 < 0);
  const auto g = law(delta, -100.0, V(0, 0, 1), V::Zero(), m, Rs, 1e-8, xi);
  CHECK(g.fn == 0);
}

TEST_CASE("Hertz-Mindlin: max_normal_stiffness = 2 E* sqrt(R* delta_max) at the guard velocity",
          "[unit][contact][hertz]") {
  const double E = 5e8, nu = 0.33, vg = 3.0;
  const HertzMindlin<double> law(make(E, nu, 0.3, 0.7, vg));
  const double es = E / (2 * (1 - nu * nu)), m = 0.48, Rs = 0.05;
  const double dmax = std::pow(15 * m * vg * vg / (16 * es * std::sqrt(Rs)), 0.4);
  const double k = 2 * es * std::sqrt(Rs * dmax);
  CHECK(law.max_normal_stiffness(m, Rs) == Approx(k).epsilon(1e-14));
  // independently: the energy 8/15 E* sqrt(R*) dmax^2.5 at the peak is the kinetic m* v^2 / 2,
  // and the tangent stiffness dF/d delta = 2 E* sqrt(R* delta) there
  CHECK(8.0 / 15.0 * es * std::sqrt(Rs) * std::pow(dmax, 2.5) ==
        Approx(0.5 * m * vg * vg).epsilon(1e-13));
  V xi = V::Zero();
  const double h = 1e-4 * dmax;
  const double fp = law(dmax + h, 0, V(0, 0, 1), V::Zero(), m, Rs, 1e-6, xi).fn;
  const double fm = law(dmax - h, 0, V(0, 0, 1), V::Zero(), m, Rs, 1e-6, xi).fn;
  // central difference of delta^1.5 at step 1e-4 delta: truncation (1e-4)^2 / 16 ~ 1e-9
  CHECK((fp - fm) / (2 * h) == Approx(k).epsilon(1e-8));
  // the tangential one scales by 4 G* / E* (8 G* a against 2 E* a)
  CHECK(law.max_tangential_stiffness(m, Rs) == Approx(k * 4 * law.g_star / es).epsilon(1e-14));
}

TEST_CASE("Hertz-Mindlin: non-physical parameters are refused", "[unit][contact][hertz]") {
  CHECK_THROWS_AS(HertzMindlin<double>(make(0, 0.3, 0.3, 1)), InputError);
  CHECK_THROWS_AS(HertzMindlin<double>(make(1e9, 0.5, 0.3, 1)), InputError);
  CHECK_THROWS_AS(HertzMindlin<double>(make(1e9, -1, 0.3, 1)), InputError);
  CHECK_THROWS_AS(HertzMindlin<double>(make(1e9, 0.3, -0.1, 1)), InputError);
  CHECK_THROWS_AS(HertzMindlin<double>(make(1e9, 0.3, 0.3, 0)), InputError);
  CHECK_THROWS_AS(HertzMindlin<double>(make(1e9, 0.3, 0.3, 1, 0)), InputError);
  CHECK_THROWS_WITH(HertzMindlin<double>(make(1e9, 0.7, 0.3, 1)),
                    Catch::Contains("hertz poisson_ratio") && Catch::Contains("0.7"));
}
