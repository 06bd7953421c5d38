// The linear spring-dashpot contact (contact/linear.hpp), called as a pure function: the normal
// force k delta + c delta_dot with c = 2 zeta sqrt(m* k) and its clamp at zero, the Coulomb limit
// |ft| <= mu fn with the tangential spring cut back to mu fn / ks on slip, the energies it reports
// (stored, dashpot, slip), and the damping ratio it derives from the restitution: the clamped
// law's e(zeta) against an independent RK4 integration of the unit oscillator, the attractive
// law's against e = exp(-zeta pi / sqrt(1 - zeta^2)).
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/contact/linear.hpp>

using namespace icedem;

namespace {

using V = Vec3<double>;

LinearContact<double>::params make(double kn, double ks, double mu, double e, bool attract) {
  LinearContact<double>::params p;
  p.kn = kn;
  p.ks = ks;
  p.friction = mu;
  p.restitution = e;
  p.allow_attraction = attract;
  return p;
}

/// Restitution of the unit oscillator x'' = -x - 2 zeta x', x(0) = 0, x'(0) = 1, when the
/// contact ends at the first zero of `end(x, x')` after the start: RK4 at step h, then the end
/// located by bisection inside the last step (each trial a single RK4 sub-step from its start).
template <class End>
double restitution_rk4(double zeta, End end) {
  const auto rhs = [zeta](double x, double v) { return -x - 2 * zeta * v; };
  const auto step = [&](double& x, double& v, double h) {
    const double k1x = v, k1v = rhs(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = rhs(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = rhs(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = rhs(x + h * k3x, v + h * k3v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  };
  const double h = 1e-3;
  double x = 0, v = 1;
  step(x, v, h);  // leave the start, where x = 0 (end() may vanish there)
  for (int i = 0; i < 100000; ++i) {
    double x1 = x, v1 = v;
    step(x1, v1, h);
    if (end(x1, v1) <= 0) {
      double lo = 0, hi = h;
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        double xm = x, vm = v;
        step(xm, vm, mid);
        (end(xm, vm) > 0 ? lo : hi) = mid;
      }
      double xe = x, ve = v;
      step(xe, ve, 0.5 * (lo + hi));
      return -ve;
    }
    x = x1, v = v1;
  }
  return std::nan("");
}

}  // namespace

TEST_CASE("linear contact: normal force k delta + 2 zeta sqrt(m k) delta_dot and its energies",
          "[unit][contact][linear]") {
  const double kn = 1e6, m = 2.0, e = 0.5;
  const LinearContact<double> law(make(kn, 4e5, 0.3, e, false));
  REQUIRE(law.zeta == detail::zeta_from_restitution_clamped(e));
  REQUIRE(law.damping_ratio() == law.zeta);
  const V n(0, 0, 1), vt = V::Zero();
  // delta / delta_dot = 1e-2 s >> dt: the contact is well past its onset, the dashpot weight is 1
  const double delta = 1e-3, ddot = 0.1, dt = 1e-5;
  V xi = V::Zero();
  const auto f = law(delta, ddot, n, vt, m, 0.05, dt, xi);
  const double cn = 2 * law.zeta * std::sqrt(m * kn);
  // the law's own expression in another order: a few ulps apart at most, so 1e-14 relative
  CHECK(f.fn == Approx(kn * delta + cn * ddot).epsilon(1e-14));
  CHECK(f.elastic == Approx(0.5 * kn * delta * delta).epsilon(1e-14));
  // the dashpot's power c ddot^2 over the step
  CHECK(f.dissipated_viscous == Approx(cn * ddot * ddot * dt).epsilon(1e-12));
  CHECK(f.dissipated_friction == 0);
  CHECK(f.ft == V::Zero());
  // an elastic law (e = 1) has no dashpot at all
  const LinearContact<double> elastic(make(kn, 4e5, 0.3, 1.0, false));
  CHECK(elastic.zeta == 0);
  CHECK(elastic(delta, ddot, n, vt, m, 0.05, dt, xi).fn == kn * delta);
  // separating (ddot < 0): the dashpot lowers the force by c |ddot|
  const auto g = law(delta, -0.1, n, vt, m, 0.05, dt, xi);
  CHECK(g.fn == Approx(kn * delta - cn * 0.1).epsilon(1e-13));
  CHECK(g.dissipated_viscous == Approx(cn * 0.01 * dt).epsilon(1e-12));
  CHECK(law.max_normal_stiffness(m, 0.05) == kn);
  CHECK(law.max_tangential_stiffness(m, 0.05) == 4e5);
}

TEST_CASE("linear contact: the force is clamped at zero unless attraction is allowed",
          "[unit][contact][linear]") {
  const double kn = 1e6, m = 1.0, e = 0.5;
  const V n(1, 0, 0);
  // separating fast: k delta = 100 N, c |ddot| = 2 zeta sqrt(m k) * 1 m/s ~ 300-430 N; the
  // time to separation delta / |ddot| = 1e-4 s equals dt, so the dashpot weight is still 1
  const double delta = 1e-4, ddot = -1.0, dt = 1e-4;
  const LinearContact<double> clamped(make(kn, 4e5, 0.3, e, false));
  const LinearContact<double> attract(make(kn, 4e5, 0.3, e, true));
  REQUIRE(attract.zeta == detail::zeta_from_restitution_attractive(e));
  const double cc = 2 * clamped.zeta * std::sqrt(m * kn), ca = 2 * attract.zeta * std::sqrt(m * kn);
  REQUIRE(kn * delta + cc * ddot < 0);
  REQUIRE(kn * delta + ca * ddot < 0);
  V xi(0, 1e-5, 0);  // a stretched tangential spring
  const auto f = clamped(delta, ddot, n, V::Zero(), m, 0.05, dt, xi);
  CHECK(f.fn == 0);
  // the dashpot force is then fn - k delta = -k delta: it dissipates k delta |ddot| dt
  CHECK(f.dissipated_viscous == Approx(kn * delta * 1.0 * dt).epsilon(1e-14));
  // with no normal force the Coulomb limit is zero: no tangential force, the spring is emptied
  CHECK(f.ft == V::Zero());
  CHECK(xi == V::Zero());
  CHECK(f.elastic == Approx(0.5 * kn * delta * delta).epsilon(1e-14));
  V xi2(0, 1e-5, 0);
  const auto g = attract(delta, ddot, n, V::Zero(), m, 0.05, dt, xi2);
  CHECK(g.fn == Approx(kn * delta + ca * ddot).epsilon(1e-13));
  CHECK(g.dissipated_viscous == Approx(ca * ddot * ddot * dt).epsilon(1e-12));
  // a pulling normal force gives no friction either (the limit uses max(fn, 0))
  CHECK(g.ft == V::Zero());
}

TEST_CASE("linear contact: the tangential spring sticks below mu fn and is cut back on slip",
          "[unit][contact][linear]") {
  const double kn = 1e6, ks = 4e5, mu = 0.3, m = 1.0, dt = 1e-4;
  const LinearContact<double> law(make(kn, ks, mu, 1.0, false));
  const V n(0, 0, 1);
  const double delta = 1e-3;  // fn = 1000 N, mu fn = 300 N; delta_dot = 0: increment v_t dt
  const double fn = kn * delta, flim = mu * fn;
  SECTION("stick: ft = -ks xi, xi grows by v_t dt") {
    const V xi0(1e-4, 0, 0), vt(0, 2.0, 0);  // |ks xi| = 40 + 80 N after the step: below 300 N
    V xi = xi0;
    const auto f = law(delta, 0, n, vt, m, 0.05, dt, xi);
    const V xi1 = xi0 + vt * dt;
    CHECK((xi - xi1).norm() <= 1e-18);  // xi0 + vt dt, one addition per component: exact
    CHECK((f.ft + ks * xi1).norm() <= 1e-12 * ks * xi1.norm());
    CHECK(f.dissipated_friction == 0);
    CHECK(f.elastic ==
          Approx(0.5 * kn * delta * delta + 0.5 * ks * xi1.squaredNorm()).epsilon(1e-14));
    CHECK(law.separation_energy(xi) == Approx(0.5 * ks * xi1.squaredNorm()).epsilon(1e-14));
  }
  SECTION("slip: |ft| = mu fn against the trial spring, ks |xi| = mu fn, slip loss closed form") {
    const V xi0(5e-4, 0, 0), vt(0, 10.0, 0);  // trial spring (5e-4, 1e-3): ks |xi| = 447 N > 300
    V xi = xi0;
    const auto f = law(delta, 0, n, vt, m, 0.05, dt, xi);
    const V du = vt * dt, trial = xi0 + du;
    REQUIRE(ks * trial.norm() > flim);
    CHECK(f.ft.norm() == Approx(flim).epsilon(1e-14));
    // the same direction as the trial force -ks trial (parallel to 1e-14)
    CHECK((f.ft.normalized() + trial.normalized()).norm() <= 1e-14);
    CHECK(ks * xi.norm() == Approx(flim).epsilon(1e-14));
    CHECK((xi + f.ft / ks).norm() <= 1e-14 * xi.norm());
    // slip loss: the trapezoidal work on the spring minus the change of its stored energy
    const double w = 0.5 * ks * (xi0 + xi).dot(du);
    const double de = 0.5 * ks * (xi.squaredNorm() - xi0.squaredNorm());
    // these differ by ~1e-3 of each other; 1e-12 relative covers the round-off of that difference
    CHECK(f.dissipated_friction == Approx(w - de).epsilon(1e-12));
    CHECK(f.elastic == Approx(0.5 * kn * delta * delta + 0.5 * flim * flim / ks).epsilon(1e-13));
  }
  SECTION("a spring out of the tangent plane is turned into it, keeping its length") {
    const V xi0(3e-4, 0, 4e-4);  // |xi0| = 5e-4, ks |xi0| = 200 N: sticks
    V xi = xi0;
    const auto f = law(delta, 0, n, V::Zero(), m, 0.05, dt, xi);
    CHECK(xi.z() == 0);
    CHECK(xi.norm() == Approx(5e-4).epsilon(1e-14));
    CHECK(xi.x() == Approx(5e-4).epsilon(1e-14));
    CHECK(f.ft.x() == Approx(-ks * 5e-4).epsilon(1e-14));
  }
}

TEST_CASE("linear contact: a contact that began within the step slides only since its onset",
          "[unit][contact][linear]") {
  const double kn = 1e6, ks = 4e5, dt = 1e-4;
  const LinearContact<double> law(make(kn, ks, 0.5, 1.0, false));
  // delta / delta_dot = 2e-5 s < dt: the spring grows by v_t * 2e-5, not v_t dt
  const double delta = 2e-5, ddot = 1.0;
  V xi = V::Zero();
  const V vt(0, 1.0, 0);
  law(delta, ddot, V(1, 0, 0), vt, 1.0, 0.05, dt, xi);
  CHECK(xi.y() == Approx(delta / ddot).epsilon(1e-14));
  CHECK(xi.x() == 0);
}

TEST_CASE("linear contact: zeta of the clamped law reproduces the requested restitution",
          "[unit][contact][linear]") {
  for (const double e : {0.1, 0.3, 0.5, 0.8, 0.95}) {
    const double z = detail::zeta_from_restitution_clamped(e);
    // 200 bisection steps pin zeta to the last bit: e(zeta) comes back to round-off
    CHECK(detail::restitution_clamped(z) == Approx(e).epsilon(1e-12));
    CHECK(LinearContact<double>(make(1e6, 0, 0, e, false)).zeta == z);
  }
  CHECK(detail::zeta_from_restitution_clamped(1.0) == 0);
  CHECK(detail::restitution_clamped(0.0) == 1);
  // e = 0.1 needs an overdamped dashpot (e(1) = e^-2 = 0.135 > 0.1)
  CHECK(detail::zeta_from_restitution_clamped(0.1) > 1);
  CHECK(detail::restitution_clamped(1.0) == std::exp(-2.0));
}

TEST_CASE("linear contact: restitution_clamped equals an RK4 solution of the oscillator",
          "[unit][contact][linear]") {
  // the contact of the clamped law ends when the force x + 2 zeta x' vanishes; RK4 at h = 1e-3
  // has a global error ~h^4 = 1e-12 over t* < 4 and the bisection locates t* to round-off, so
  // 1e-9 relative is a safe bound (the under-, critically and over-damped branches all appear)
  for (const double z : {0.05, 0.3, 0.7, 0.999, 1.0, 1.001, 1.5, 3.0}) {
    const double ref = restitution_rk4(z, [z](double x, double v) { return x + 2 * z * v; });
    INFO("zeta = " << z);
    CHECK(detail::restitution_clamped(z) == Approx(ref).epsilon(1e-9));
  }
  // the attractive law ends at x = 0: the same integration gives exp(-zeta pi / sqrt(1 - z^2))
  for (const double z : {0.05, 0.3, 0.7}) {
    const double ref = restitution_rk4(z, [](double x, double) { return x; });
    CHECK(ref == Approx(std::exp(-z * pi / std::sqrt(1 - z * z))).epsilon(1e-9));
  }
}

TEST_CASE("linear contact: zeta of the attractive law = -ln e / sqrt(pi^2 + ln^2 e)",
          "[unit][contact][linear]") {
  for (const double e : {0.1, 0.5, 0.9}) {
    const double z = detail::zeta_from_restitution_attractive(e);
    // inverting the closed form: exp of a few-ulp argument, 1e-13 relative
    CHECK(std::exp(-z * pi / std::sqrt(1 - z * z)) == Approx(e).epsilon(1e-13));
    CHECK(LinearContact<double>(make(1e6, 0, 0, e, true)).zeta == z);
    // for the same zeta the clamped law gives back more: it stops before the dashpot pulls
    CHECK(detail::restitution_clamped(z) > e);
  }
  CHECK(detail::zeta_from_restitution_attractive(1.0) == 0);
}

TEST_CASE("linear contact: non-physical parameters are refused", "[unit][contact][linear]") {
  CHECK_THROWS_AS(LinearContact<double>(make(0, 1, 0.3, 0.5, false)), InputError);
  CHECK_THROWS_AS(LinearContact<double>(make(1, -1, 0.3, 0.5, false)), InputError);
  CHECK_THROWS_AS(LinearContact<double>(make(1, 1, -0.1, 0.5, false)), InputError);
  CHECK_THROWS_AS(LinearContact<double>(make(1, 1, 0.3, 0.0, false)), InputError);
  CHECK_THROWS_AS(LinearContact<double>(make(1, 1, 0.3, 1.5, false)), InputError);
  CHECK_THROWS_WITH(LinearContact<double>(make(1, 1, 0.3, 1.5, false)),
                    Catch::Contains("contact restitution") && Catch::Contains("1.5"));
}

TEST_CASE("linear contact: contact_time is half a damped period, an upper bound for the clamp",
          "[unit][contact][linear]") {
  // The head-on contact m x'' = -k x - c x' (x: overlap), integrated by RK4 at 1e-4 of the
  // period, ends when x returns to 0 (the attractive law) or when the force k x + c x' reaches
  // 0 (the clamped law). The damped half period pi / (omega sqrt(1 - zeta^2)) is the first
  // exactly (RK4's phase error at this step ~1e-12: 1e-8 relative); the clamp ends the contact
  // earlier, by the phase at which the dashpot's pull equals the spring's push.
  const double kn = 2e6, m = 0.9;
  for (const double e : {1.0, 0.8, 0.5}) {
    for (const bool attract : {true, false}) {
      const LinearContact<double> law(make(kn, 4e5, 0.3, e, attract));
      const double w = std::sqrt(kn / m), z = law.zeta, c = 2 * z * std::sqrt(m * kn);
      const double h = 1e-4 * 2 * pi / w;
      double x = 0, v = 1, t = 0;
      auto acc = [&](double xx, double vv) { return -(kn * xx + c * vv) / m; };
      auto ended = [&](double xx, double vv) { return attract ? xx <= 0 : kn * xx + c * vv <= 0; };
      for (int i = 0; i < 200000; ++i) {
        const double k1x = v, k1v = acc(x, v);
        const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
        const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        if (t > 0 && ended(xn, vn)) {
          // linear interpolation of the end criterion inside the step: O(h^2) = 1e-8 of t
          const double g0 = attract ? x : kn * x + c * v, g1 = attract ? xn : kn * xn + c * vn;
          t += h * g0 / (g0 - g1);
          break;
        }
        x = xn, v = vn, t += h;
      }
      INFO("e = " << e << (attract ? ", attractive" : ", clamped") << ": measured " << t
                  << " s, contact_time " << law.contact_time(m));
      if (attract || e == 1.0) {
        CHECK(t == Approx(law.contact_time(m)).epsilon(1e-6));
      } else {
        // the clamped contact ends where k x + c x' = 0: tan(omega_d t) = -2 zeta sqrt(1 -
        // zeta^2) / (1 - 2 zeta^2), i.e. t = (pi - atan(...)) / omega_d, shorter than the half
        // period by atan(...) / pi (zeta = 0.1: 6.4 %); contact_time is its upper bound
        const double wd = w * std::sqrt(1 - z * z);
        const double cut = std::atan2(2 * z * std::sqrt(1 - z * z), 1 - 2 * z * z);
        CHECK(t == Approx((pi - cut) / wd).epsilon(1e-6));
        CHECK(t < law.contact_time(m));
      }
    }
  }
  CHECK_THROWS_WITH(LinearContact<double>().contact_time(0.0), Catch::Contains("m_eff"));
}
