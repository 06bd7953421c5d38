// Numerical damping (forces/damping.hpp): NoDamping's kick is v += f h / m to the bit; Cundall's
// local damping takes alpha |F_k| sign(v_k) off each component and reports the work of that
// reduction at the mean velocity of the kick; global viscous damping decays the velocity by the
// exact exp(-c t) and books the kinetic energy it removes, and its exponential kicks make
// velocity Verlet second order under a constant load (the error falls 4x per halving of dt);
// out-of-range coefficients are refused.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/forces/damping.hpp>

using namespace icedem;

namespace {

using V = Vec3<double>;

/// Velocity after time T of a unit-mass particle under a constant force F and viscous damping c,
/// integrated as velocity Verlet does: per step a first-half kick then a second-half kick.
double viscous_run(double c, double F, double v0, double T, int n) {
  const ViscousDamping d(c);
  const double dt = T / n;
  V v(v0, 0, 0);
  const V f(F, 0, 0);
  for (int i = 0; i < n; ++i) {
    d.kick(v, f, 1.0, 1.0, 0.5 * dt, KickPart::first_half);
    d.kick(v, f, 1.0, 1.0, 0.5 * dt, KickPart::second_half);
  }
  return v.x();
}

}  // namespace

TEST_CASE("NoDamping: the kick is v += f h / m exactly and does no work",
          "[unit][forces][damping]") {
  const NoDamping d;
  // binary fractions: every product and sum below is exact, so == is the right comparison
  V v(1.0, -0.5, 0.25);
  const V f(2.0, 4.0, -8.0);
  const double w = d.kick(v, f, 0.5, 2.0, 0.25, KickPart::full);
  CHECK(v == V(1.25, 0.0, -0.75));
  CHECK(w == 0);
  V g(1, 2, 3);
  d.apply(g, V(1, 1, 1), 1.0);
  CHECK(g == V(1, 2, 3));
  STATIC_REQUIRE(!NoDamping::active);
}

TEST_CASE("LocalDamping: each component loses alpha |F_k| sign(v_k)", "[unit][forces][damping]") {
  const LocalDamping d(0.7);
  V f(3.0, 4.0, -5.0);
  d.apply(f, V(1.0, -2.0, 0.0), 1.0);
  // x: moving with the force, reduced to 0.3 of it; y: moving against it, raised by 0.7 of it;
  // z: at rest (sign 0), untouched. One product and a difference: 1 ulp of each component
  CHECK(f.x() == Approx(0.3 * 3.0).epsilon(1e-15));
  CHECK(f.y() == Approx(1.7 * 4.0).epsilon(1e-15));
  CHECK(f.z() == -5.0);
  // the reduction is independent of the size of v (scale-free) and of the mass
  V g(3.0, 4.0, -5.0);
  d.apply(g, V(1e-9, -1e6, -1e-300), 1e6);
  CHECK(g.x() == f.x());
  CHECK(g.y() == f.y());
  CHECK(g.z() == Approx(-5.0 * 0.3).epsilon(1e-15));  // v_z, F_z both < 0: along, reduced
  STATIC_REQUIRE(LocalDamping::active);
  CHECK(LocalDamping{}.alpha == 0.7);
}

TEST_CASE("LocalDamping: the kick uses the damped load and reports (fd - f).(v0 + v)/2 h",
          "[unit][forces][damping]") {
  const double alpha = 0.4, inv_m = 0.5, h = 1e-3;
  const LocalDamping d(alpha);
  const V v0(0.2, -0.1, 0.05), f(10.0, 6.0, -3.0);
  // the damped force by hand: sign(v) = (+, -, +)
  const V fd(10.0 - alpha * 10.0, 6.0 + alpha * 6.0, -3.0 - alpha * 3.0);
  V v = v0;
  const double w = d.kick(v, f, inv_m, 2.0, h, KickPart::first_half);
  const V ve = v0 + fd * (inv_m * h);
  CHECK((v - ve).norm() <= 1e-16);  // v ~ 0.2: a few ulps
  const double we = (fd - f).dot(0.5 * (v0 + ve)) * h;
  CHECK(w == Approx(we).epsilon(1e-13));
  // energy: m (v - v0) = fd h exactly, so the kinetic energy gained is fd.(v0 + v)/2 h, the
  // undamped load's work at the mean velocity plus the reported damping work (an identity of the
  // kick, independent of the formula above; round-off of the differences ~1e-12 relative)
  const double m = 1 / inv_m;
  const double dke = 0.5 * m * (v.squaredNorm() - v0.squaredNorm());
  CHECK(dke == Approx(f.dot(0.5 * (v0 + v)) * h + w).epsilon(1e-12));
}

TEST_CASE("ViscousDamping: no load, the velocity decays as exp(-c t) and the work is the loss",
          "[unit][forces][damping]") {
  const double c = 3.0, m = 2.0, h = 1e-3;
  const ViscousDamping d(c);
  V v(1.0, -2.0, 0.5);
  const V v0 = v;
  double w = 0;
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    w += d.kick(v, V::Zero().eval(), 1 / m, m, h, i % 2 ? KickPart::first_half : KickPart::full);
  }
  // the half kicks decay by exp(-c h), the full kick by exp(-c h/2) twice: the same per kick.
  // After 1000 products of exp(-c h): relative round-off ~ n * ulp = 1e-13
  const double decay = std::exp(-c * n * h);
  CHECK((v - decay * v0).norm() <= 1e-12 * v0.norm());
  // the work booked is the kinetic energy lost (summed over kicks: ~1e-13)
  CHECK(w == Approx(0.5 * m * (v.squaredNorm() - v0.squaredNorm())).epsilon(1e-12));
  // apply: F -= c m v
  V f(1, 1, 1);
  d.apply(f, V(1.0, 0.0, -1.0), m);
  CHECK(f == V(1 - c * m, 1, 1 + c * m));
}

TEST_CASE("ViscousDamping: velocity Verlet with a constant load is second order",
          "[unit][forces][damping]") {
  // v' = F/m - c v: v(T) = F/(c m) + (v0 - F/(c m)) exp(-c T) (unit mass)
  const double c = 5.0, F = 2.0, v0 = 1.0, T = 1.0;
  const double exact = F / c + (v0 - F / c) * std::exp(-c * T);
  const double e1 = std::abs(viscous_run(c, F, v0, T, 50) - exact);
  const double e2 = std::abs(viscous_run(c, F, v0, T, 100) - exact);
  const double e3 = std::abs(viscous_run(c, F, v0, T, 200) - exact);
  // local error (c dt)^3 / 12 per step -> global O(dt^2): the ratios tend to 4. At c dt = 0.1
  // the next term is c dt smaller, so 4 within 10 %
  CHECK(e1 / e2 == Approx(4.0).epsilon(0.1));
  CHECK(e2 / e3 == Approx(4.0).epsilon(0.1));
  // the discrete map per step is v' = v K + (F dt/2)(1 + K) with K = exp(-c dt): its exact
  // solution v_n = v* + (v0 - v*) K^n, v* = (F dt/2)(1 + K)/(1 - K), reproduced to round-off
  // (100 steps of ulp-sized errors on O(1) numbers: 1e-13)
  const double dt = T / 100, K = std::exp(-c * dt), vs = 0.5 * F * dt * (1 + K) / (1 - K);
  CHECK(viscous_run(c, F, v0, T, 100) == Approx(vs + (v0 - vs) * std::pow(K, 100)).epsilon(1e-13));
}

TEST_CASE("damping coefficients are validated", "[unit][forces][damping]") {
  CHECK_NOTHROW(LocalDamping(0.0));
  CHECK_NOTHROW(LocalDamping(0.999));
  CHECK_THROWS_AS(LocalDamping(1.0), InputError);
  CHECK_THROWS_AS(LocalDamping(-0.1), InputError);
  CHECK_THROWS_AS(LocalDamping(std::nan("")), InputError);
  CHECK_THROWS_WITH(LocalDamping(1.5),
                    Catch::Contains("local damping alpha") && Catch::Contains("1.5"));
  CHECK_NOTHROW(ViscousDamping(0.0));
  CHECK_THROWS_AS(ViscousDamping(-1.0), InputError);
  CHECK_THROWS_WITH(ViscousDamping(INFINITY), Catch::Contains("viscous damping coefficient"));
}

TEST_CASE("DampingPolicy: the three policies satisfy it, others do not",
          "[unit][forces][damping]") {
  STATIC_REQUIRE(DampingPolicy<NoDamping, double>);
  STATIC_REQUIRE(DampingPolicy<LocalDamping, double>);
  STATIC_REQUIRE(DampingPolicy<ViscousDamping, double>);
  STATIC_REQUIRE(DampingPolicy<LocalDamping, float>);
  STATIC_REQUIRE(!DampingPolicy<int, double>);
}
