// The integrators (integrate/integrators.hpp) on a bare ParticleStore, no Simulation: one
// velocity-Verlet step under a constant load is x + v dt + f/(2m) dt^2, v + f/m dt (bitwise, on
// numbers every operation keeps exact; to round-off on a real sphere); fixed particles never
// move, driven ones drift with their velocity and are not kicked; leapfrog's start() is a half
// kick and a full drift, its later steps a full kick and a drift; the spin kick uses the sphere
// inertia 2/5 m r^2; with orientations on, the quaternion turns by |w| dt about w; the damping
// work the integrator reports is the sum of the particles' kicks.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/integrate/integrators.hpp>

using namespace icedem;

namespace {

using V = Vec3<double>;

/// A free particle with mass 2 kg and inverse inertia 4 (binary numbers, set by hand) so that
/// every product and sum of a step below is exact in double.
ParticleStore<double> dyadic_store() {
  ParticleStore<double> p;
  p.add({1.0, -2.0, 0.5}, 0.5, 1000);
  p.mass[0] = 2.0;
  p.inv_mass[0] = 0.5;
  p.inv_inertia[0] = 4.0;
  p.v.col(0) = V(0.25, 0.5, -1.0);
  p.f.col(0) = V(8.0, -4.0, 2.0);
  return p;
}

/// n steps of leapfrog (its start, then full steps) or of velocity Verlet, loads held fixed.
void steps(ParticleStore<double>& s, double dt, int n, bool leap) {
  for (int i = 0; i < n; ++i) {
    if (leap) {
      i == 0 ? Leapfrog{}.start(s, dt, NoDamping{}) : Leapfrog{}.after_forces(s, dt, NoDamping{});
    } else {
      VelocityVerlet{}.before_forces(s, dt, NoDamping{});
      VelocityVerlet{}.after_forces(s, dt, NoDamping{});
    }
  }
}

}  // namespace

TEST_CASE("velocity Verlet: one step under a constant load is the closed form, bitwise",
          "[unit][integrate]") {
  auto p = dyadic_store();
  const double dt = 1.0 / 64;  // 2^-6
  const V x0 = p.x.col(0), v0 = p.v.col(0), f = p.f.col(0);
  const VelocityVerlet vv;
  vv.before_forces(p, dt, NoDamping{});
  // x = x0 + v0 dt + f/(2m) dt^2: all terms dyadic with few bits, so exact in any order
  CHECK(V(p.x.col(0)) == V(x0 + v0 * dt + f / (2 * 2.0) * dt * dt));
  CHECK(V(p.v.col(0)) == V(v0 + f / 2.0 * (dt / 2)));  // the half kick
  vv.after_forces(p, dt, NoDamping{});                 // the same load at t + dt
  CHECK(V(p.v.col(0)) == V(v0 + f / 2.0 * dt));
}

TEST_CASE("velocity Verlet on a real sphere: the closed form to round-off", "[unit][integrate]") {
  ParticleStore<double> p;
  p.add({0.1, 0.2, 0.3}, 0.05, 920);
  const double m = static_cast<double>(p.mass[0]), dt = 3e-5;
  p.v.col(0) = V(0.7, -0.3, 0.11);
  p.f.col(0) = V(12.5, 3.0, -4.51);
  const V x0 = p.x.col(0), v0 = p.v.col(0), f = p.f.col(0);
  const VelocityVerlet vv;
  vv.start(p, dt, NoDamping{});  // VV's start is an ordinary first half
  vv.after_forces(p, dt, NoDamping{});
  // the library evaluates (v0 + f (1/m)(dt/2)) dt and two half kicks: a few roundings on each
  // term; 4 ulp of the largest term (x ~ 0.3, v ~ 0.7) bounds the difference
  const V xe = x0 + v0 * dt + f / (2 * m) * dt * dt, ve = v0 + f / m * dt;
  for (int k = 0; k < 3; ++k) {
    CHECK(std::abs(p.x(k, 0) - xe[k]) <= 4 * 0.5 * std::numeric_limits<double>::epsilon());
    CHECK(std::abs(p.v(k, 0) - ve[k]) <= 4 * 1.0 * std::numeric_limits<double>::epsilon());
  }
  // the spin: omega += torque / (2/5 m r^2) dt over the two halves
  ParticleStore<double> q;
  q.add({0, 0, 0}, 0.05, 920);
  q.torque.col(0) = V(0, 0, 1e-3);
  vv.before_forces(q, dt, NoDamping{});
  vv.after_forces(q, dt, NoDamping{});
  const double I = 0.4 * static_cast<double>(q.mass[0]) * 0.05 * 0.05;
  CHECK(q.omega(2, 0) == Approx(1e-3 / I * dt).epsilon(1e-14));
  CHECK(q.omega(0, 0) == 0);
}

TEST_CASE("fixed particles never move, driven ones drift with their velocity, unkicked",
          "[unit][integrate]") {
  ParticleStore<double> p;
  p.add({0, 0, 0}, 0.05, 920);
  p.add({1, 0, 0}, 0.05, 920);
  p.add({2, 0, 0}, 0.05, 920);
  p.set_fixed(0);
  p.set_driven(1, V(-0.5, 0.25, 0), V(0, 0, 2.0));
  p.f.setConstant(100.0);  // a load on every particle
  p.torque.setConstant(1.0);
  const double dt = 1.0 / 128;
  for (const bool leap : {false, true}) {
    auto s = p;
    steps(s, dt, 10, leap);
    INFO((leap ? "leapfrog" : "velocity Verlet"));
    CHECK(V(s.x.col(0)) == V(0, 0, 0));
    CHECK(V(s.v.col(0)) == V::Zero());
    CHECK(V(s.omega.col(0)) == V::Zero());
    // driven: x = x0 + 10 v dt (dyadic: exact), v and omega as prescribed
    CHECK(V(s.x.col(1)) == V(1 - 10 * 0.5 * dt, 10 * 0.25 * dt, 0));
    CHECK(V(s.v.col(1)) == V(-0.5, 0.25, 0));
    CHECK(V(s.omega.col(1)) == V(0, 0, 2.0));
    // the free one does move (the control): 10 steps of f/m dt, leapfrog's velocity lags half a
    // step (it belongs to t - dt/2). Ten additions on O(10) numbers: 1e-13
    const double steps = leap ? 9.5 : 10.0;
    CHECK(s.v(0, 2) == Approx(100.0 / static_cast<double>(p.mass[2]) * steps * dt).epsilon(1e-13));
  }
}

TEST_CASE("leapfrog: start() is a half kick then a full drift, later steps a kick and a drift",
          "[unit][integrate]") {
  auto p = dyadic_store();
  const double dt = 1.0 / 32;
  const V x0 = p.x.col(0), v0 = p.v.col(0), f = p.f.col(0);
  const Leapfrog lf;
  STATIC_REQUIRE(!Leapfrog::synchronous_velocity);
  STATIC_REQUIRE(VelocityVerlet::synchronous_velocity);
  lf.start(p, dt, NoDamping{});
  const V vh = v0 + f * (0.5 * dt / 2.0);  // v(dt/2)
  CHECK(V(p.v.col(0)) == vh);
  CHECK(V(p.x.col(0)) == V(x0 + vh * dt));
  // before_forces does nothing for leapfrog
  const auto before = p;
  lf.before_forces(p, dt, NoDamping{});
  CHECK(p.x == before.x);
  CHECK(p.v == before.v);
  // next step: v(3dt/2) = v(dt/2) + f/m dt, x(2dt) = x(dt) + v(3dt/2) dt (dyadic: exact)
  p.f.col(0) = V(-2.0, 1.0, 0.0);
  lf.after_forces(p, dt, NoDamping{});
  const V v32 = vh + V(-2.0, 1.0, 0.0) * (dt / 2.0);
  CHECK(V(p.v.col(0)) == v32);
  CHECK(V(p.x.col(0)) == V(x0 + vh * dt + v32 * dt));
}

TEST_CASE("orientation: the quaternion turns by |w| dt about w", "[unit][integrate]") {
  ParticleStore<double> p;
  p.add({0, 0, 0}, 0.05, 920);
  p.add({1, 0, 0}, 0.05, 920);
  p.enable_orientation();
  const V w(1.0, -2.0, 2.0);  // |w| = 3 rad/s
  p.omega.col(0) = w;
  p.omega.col(1) = V::Zero();
  const double dt = 0.01;
  const int n = 7;
  for (int i = 0; i < n; ++i) {
    VelocityVerlet{}.before_forces(p, dt, NoDamping{});
    VelocityVerlet{}.after_forces(p, dt, NoDamping{});
  }
  // no torque, so w is constant: after n steps the turn is n |w| dt = 0.21 rad about w / |w|
  const Eigen::Quaterniond qe(Eigen::AngleAxisd(n * 3.0 * dt, w / 3.0));
  const auto& q = p.orientation[0];
  // n products of unit quaternions, each renormalised: ~n ulp on unit numbers, 1e-14
  CHECK(std::abs(std::abs(q.dot(qe)) - 1.0) <= 1e-14);
  CHECK((q.coeffs() - qe.coeffs()).norm() <= 1e-14);
  const Eigen::AngleAxisd aa(q);
  CHECK(aa.angle() == Approx(n * 3.0 * dt).epsilon(1e-12));
  CHECK((aa.axis() - w / 3.0).norm() <= 1e-12);
  // a body at rest keeps the identity
  CHECK(p.orientation[1].coeffs() == Eigen::Quaterniond::Identity().coeffs());
  // without enable_orientation there are no quaternions to turn
  ParticleStore<double> r;
  r.add({0, 0, 0}, 0.05, 920);
  r.omega.col(0) = w;
  VelocityVerlet{}.before_forces(r, dt, NoDamping{});
  CHECK(r.orientation.empty());
}

TEST_CASE("the reported damping work is the sum of the particles' kicks, serial and parallel",
          "[unit][integrate]") {
  const LocalDamping damp(0.5);
  for (const index_t n : {index_t(3), index_t(parallel_threshold + 100)}) {
    ParticleStore<double> p;
    for (index_t i = 0; i < n; ++i) {
      p.add({0.1 * i, 0, 0}, 0.05, 920);
      p.v.col(i) = V(std::sin(i), std::cos(i), 0.3);
      p.f.col(i) = V(1.0 + (i % 7), -2.0, std::cos(3 * i));
      p.torque.col(i) = V(0.0, 1e-3 * (i % 3), 0.0);
      p.omega.col(i) = V(0.0, 0.1, 0.0);
    }
    // the same kicks by hand, particle by particle
    double expected = 0;
    const double dt = 1e-4;
    for (index_t i = 0; i < n; ++i) {
      V v = p.v.col(i), w = p.omega.col(i);
      expected +=
          damp.kick(v, V(p.f.col(i)), p.inv_mass[i], p.mass[i], 0.5 * dt, KickPart::first_half);
      expected += damp.kick(w, V(p.torque.col(i)), p.inv_inertia[i], p.inertia(i), 0.5 * dt,
                            KickPart::first_half);
    }
    const auto rep = VelocityVerlet{}.before_forces(p, dt, damp);
    INFO("n = " << n);
    // a sum of n terms in another order (threads): n ulp of the sum's magnitude at most
    CHECK(rep.damping_work == Approx(expected).epsilon(1e-12));
  }
  STATIC_REQUIRE(IntegratorFor<VelocityVerlet, double>);
  STATIC_REQUIRE(IntegratorFor<Leapfrog, float>);
  STATIC_REQUIRE(!IntegratorFor<int, double>);
}

TEST_CASE("guided particles keep their horizontal velocity, heave and spin follow their loads",
          "[unit][integrate]") {
  // A guided particle (the far-field edge of a floating sheet) under a load with horizontal
  // and vertical parts and a torque: x and y drift at the prescribed velocity whatever the
  // load, z and the spin are kicked as a free particle's are (the free twin beside it is the
  // control). Dyadic numbers: exact.
  ParticleStore<double> p;
  p.add({0, 0, 0}, 0.5, 1000);
  p.add({5, 0, 0}, 0.5, 1000);
  for (index_t i = 0; i < 2; ++i) {
    p.mass[i] = 2.0;
    p.inv_mass[i] = 0.5;
    p.inv_inertia[i] = 4.0;
  }
  p.set_guided(0, 0.5, -0.25);
  CHECK(p.motion[0] == Motion::guided);
  CHECK(p.inv_mass[0] == 0.5);  // it keeps its mass for the vertical motion
  CHECK(p.inv_inertia[0] == Approx(1 / p.inertia(0)).epsilon(1e-15));
  p.inv_inertia[0] = 4.0;  // the twin's (dyadic) inertia again
  p.v.col(1) = V(0.5, -0.25, 0);
  p.f.col(0) = p.f.col(1) = V(8.0, -4.0, 2.0);
  p.torque.col(0) = p.torque.col(1) = V(1.0, 0.5, -2.0);
  const double dt = 1.0 / 64;
  for (const bool leap : {false, true}) {
    auto s = p;
    steps(s, dt, 8, leap);
    INFO((leap ? "leapfrog" : "velocity Verlet"));
    CHECK(s.v(0, 0) == 0.5);
    CHECK(s.v(1, 0) == -0.25);
    CHECK(s.x(0, 0) == 8 * 0.5 * dt);
    CHECK(s.x(1, 0) == -8 * 0.25 * dt);
    // vertical motion and spin: the free twin's
    CHECK(s.v(2, 0) == s.v(2, 1));
    CHECK(s.x(2, 0) == s.x(2, 1));
    CHECK(V(s.omega.col(0)) == V(s.omega.col(1)));
    CHECK(s.v(2, 0) != 0);
    // the twin is kicked horizontally (the control)
    CHECK(s.v(0, 1) != 0.5);
  }
  // set_guided validates its velocity; set_mass keeps the inverse mass of a moving particle
  CHECK_THROWS_WITH(p.set_guided(1, std::nan(""), 0), Catch::Contains("guided velocity x"));
  p.set_mass(0, 4.0);
  CHECK(p.inv_mass[0] == 0.25);
  p.set_fixed(1);
  p.set_mass(1, 4.0);
  CHECK(p.inv_mass[1] == 0);
  CHECK_THROWS_WITH(p.set_mass(0, -1.0), Catch::Contains("particle mass"));
}
