// The contact slot's contract (contact/contact_law.hpp): the ContactLaw concept accepts the laws
// the library ships and a user's law, and refuses what lacks a member; NoContact returns nothing;
// the shared helpers: project_history turns a tangential spring into the tangent plane keeping
// its length, dashpot_weight stretches the first (and, for the attractive law, the last) dashpot
// sample to the time the contact really lasted within the step.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/contact/contact_law.hpp>
#include <icedem/contact/hertz_mindlin.hpp>
#include <icedem/contact/linear.hpp>

using namespace icedem;

namespace {

using V = Vec3<double>;

/// A user's law: a constant repulsion while in contact.
struct ConstantPush {
  ContactForce<double> operator()(double delta, double, const V&, const V&, double, double, double,
                                  V&) const {
    ContactForce<double> f;
    f.fn = delta > 0 ? 1.0 : 0.0;
    return f;
  }
  [[nodiscard]] double max_normal_stiffness(double, double) const { return 0; }
  [[nodiscard]] double max_tangential_stiffness(double, double) const { return 0; }
  [[nodiscard]] double damping_ratio() const { return 0; }
  [[nodiscard]] double separation_energy(const V&) const { return 0; }
};

/// The same without damping_ratio(): not a contact law.
struct NoDampingRatio {
  ContactForce<double> operator()(double, double, const V&, const V&, double, double, double,
                                  V&) const {
    return {};
  }
  [[nodiscard]] double max_normal_stiffness(double, double) const { return 0; }
  [[nodiscard]] double max_tangential_stiffness(double, double) const { return 0; }
  [[nodiscard]] double separation_energy(const V&) const { return 0; }
};

/// Returns a bare fn instead of a ContactForce: not a contact law.
struct WrongReturn {
  double operator()(double, double, const V&, const V&, double, double, double, V&) const {
    return 0;
  }
  [[nodiscard]] double max_normal_stiffness(double, double) const { return 0; }
  [[nodiscard]] double max_tangential_stiffness(double, double) const { return 0; }
  [[nodiscard]] double damping_ratio() const { return 0; }
  [[nodiscard]] double separation_energy(const V&) const { return 0; }
};

}  // namespace

TEST_CASE("ContactLaw: the shipped laws and a user's law satisfy it, others do not",
          "[unit][contact][concept]") {
  STATIC_REQUIRE(ContactLaw<NoContact<double>, double>);
  STATIC_REQUIRE(ContactLaw<NoContact<float>, float>);
  STATIC_REQUIRE(ContactLaw<LinearContact<double>, double>);
  STATIC_REQUIRE(ContactLaw<LinearContact<float>, float>);
  STATIC_REQUIRE(ContactLaw<HertzMindlin<double>, double>);
  STATIC_REQUIRE(ContactLaw<HertzMindlin<float>, float>);
  STATIC_REQUIRE(ContactLaw<ConstantPush, double>);
  STATIC_REQUIRE(!ContactLaw<int, double>);
  STATIC_REQUIRE(!ContactLaw<NoDampingRatio, double>);
  STATIC_REQUIRE(!ContactLaw<WrongReturn, double>);
  STATIC_REQUIRE(is_null_contact<NoContact<double>>);
  STATIC_REQUIRE(!is_null_contact<LinearContact<double>>);
  // a float law is not a double one: its operator() takes Vec3<float>
  STATIC_REQUIRE(!ContactLaw<LinearContact<float>, double>);
}

TEST_CASE("NoContact returns no force, no energy and no stiffness", "[unit][contact][concept]") {
  const NoContact<double> c;
  V xi(1e-3, 2e-3, 0);
  const auto f = c(1e-3, 1.0, V(0, 0, 1), V(1, 0, 0), 1.0, 0.05, 1e-5, xi);
  CHECK(f.fn == 0);
  CHECK(f.ft == V::Zero());
  CHECK(f.elastic == 0);
  CHECK(f.dissipated_viscous == 0);
  CHECK(f.dissipated_friction == 0);
  CHECK(xi == V(1e-3, 2e-3, 0));  // the history it was handed is untouched
  CHECK(c.separation_energy(xi) == 0);
  CHECK(c.max_normal_stiffness(1, 1) == 0);
  CHECK(c.max_tangential_stiffness(1, 1) == 0);
  CHECK(c.damping_ratio() == 0);
}

TEST_CASE("project_history: the spring is made tangent and keeps its length",
          "[unit][contact][concept]") {
  const V n = V(1, 2, 2) / 3.0;  // unit normal (|(1,2,2)| = 3)
  SECTION("a general spring") {
    V xi(0.3, -0.1, 0.5);
    const double l = xi.norm();
    const V t = xi - xi.dot(n) * n;  // its tangential part, by hand
    detail::project_history(xi, n);
    // a projection and one rescale: round-off of a few ulps on unit-sized numbers
    CHECK(std::abs(xi.dot(n)) <= 1e-15);
    CHECK(xi.norm() == Approx(l).epsilon(1e-15));
    CHECK((xi.normalized() - t.normalized()).norm() <= 1e-15);
  }
  SECTION("a tangent spring is left as it is (to round-off)") {
    const V t = V(2, -1, 0) / std::sqrt(5.0);  // t . n = (2 - 2) / 3 = 0
    V xi = 1e-4 * t;
    detail::project_history(xi, n);
    CHECK((xi - 1e-4 * t).norm() <= 1e-19);
  }
  SECTION("an empty spring stays empty; a purely normal one is dropped") {
    V z = V::Zero();
    detail::project_history(z, n);
    CHECK(z == V::Zero());
    V along = 2.0 * V(0, 0, 1);
    detail::project_history(along, V(0, 0, 1));
    CHECK(along == V::Zero());  // no tangential direction to keep its length in
  }
}

TEST_CASE("dashpot_weight: the onset sample covers tau + dt/2 of contact",
          "[unit][contact][concept]") {
  const double dt = 1e-4;
  // well inside the contact: weight 1
  CHECK(detail::dashpot_weight(1e-3, 1.0, dt, false) == 1);
  CHECK(detail::dashpot_weight(1e-3, 1.0, 0.0, false) == 1);  // no step: nothing to correct
  CHECK(detail::dashpot_weight(1e-3, 0.0, dt, false) == 1);   // at rest: tau infinite
  // approaching, began tau = delta / ddot = 2.5e-5 s ago: (tau + dt/2) / dt = 0.75
  CHECK(detail::dashpot_weight(2.5e-5, 1.0, dt, false) == Approx(0.75).epsilon(1e-14));
  // just touched: half a step
  CHECK(detail::dashpot_weight(0.0, 1.0, dt, false) == 0.5);
  // tau exactly dt is the boundary: the sample covers the whole step
  CHECK(detail::dashpot_weight(1e-4, 1.0, dt, false) == 1);
  // separating: the clamped laws need no end correction (the force vanishes before delta = 0)
  CHECK(detail::dashpot_weight(2.5e-5, -1.0, dt, false) == 1);
  // the attractive law ends at delta = 0: the sample covers tau until separation + dt/2
  CHECK(detail::dashpot_weight(2.5e-5, -1.0, dt, true) == Approx(0.75).epsilon(1e-14));
  CHECK(detail::dashpot_weight(5e-4, -1.0, dt, true) == 1);
}

TEST_CASE("dashpot_weight enters the linear law's dashpot", "[unit][contact][concept]") {
  LinearContact<double>::params p;
  p.kn = 1e6;
  p.restitution = 0.5;
  const LinearContact<double> law(p);
  const double m = 1, dt = 1e-4, delta = 2.5e-5, ddot = 1.0;  // weight 0.75 (case above)
  V xi = V::Zero();
  const auto f = law(delta, ddot, V(0, 0, 1), V::Zero(), m, 0.05, dt, xi);
  const double cn = 2 * law.zeta * std::sqrt(m * p.kn);
  CHECK(f.fn == Approx(p.kn * delta + 0.75 * cn * ddot).epsilon(1e-13));
}
