// Unit tests of icedem::ParticleStore (include/icedem/particles.hpp).
//
// Tolerances: mass and inertia are a handful of IEEE multiplications (each within 0.5 ulp), so
// they agree with an independent closed-form evaluation to a few 1e-16 relative; 1e-14 leaves
// room for a different evaluation order and still catches any wrong factor (2/5 vs 1/2, r^2 vs
// r^3, ...). Fields that are copied (permute, set_driven) are compared exactly.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/particles.hpp>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace {

using Gid = icedem::id_t;  // (a plain "id_t" clashes with POSIX ::id_t)
using icedem::index_t;
using icedem::Motion;
using icedem::ParticleStore;
using V3 = icedem::Vec3<double>;

constexpr double kPi = 3.14159265358979323846;

// The message of the E thrown by f; a different exception type propagates (and fails the test).
template <class E, class F>
std::string particles_message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "<nothing thrown>";
}

template <class S>
void require_consistent_sizes(const ParticleStore<S>& p) {
  const auto n = static_cast<Eigen::Index>(p.size());
  REQUIRE(p.x.cols() == n);
  REQUIRE(p.v.cols() == n);
  REQUIRE(p.omega.cols() == n);
  REQUIRE(p.f.cols() == n);
  REQUIRE(p.torque.cols() == n);
  REQUIRE(p.radius.size() == n);
  REQUIRE(p.mass.size() == n);
  REQUIRE(p.inv_mass.size() == n);
  REQUIRE(p.inv_inertia.size() == n);
  REQUIRE(p.motion.size() == p.id.size());
}

}  // namespace

TEST_CASE("ParticleStore::add computes sphere mass and inertia from radius and density",
          "[unit][particles]") {
  ParticleStore<double> p;
  REQUIRE(p.empty());
  const double r = 0.05, rho = 920.0;
  const index_t i = p.add(V3(1.0, -2.0, 0.5), r, rho);
  REQUIRE(i == 0);
  REQUIRE(p.size() == 1);
  require_consistent_sizes(p);

  // closed form, evaluated independently (Python: 4/3*pi*0.05**3*920)
  const double m = 4.0 / 3.0 * kPi * r * r * r * rho;
  CHECK(m == Approx(0.481710873550435).epsilon(1e-14));
  CHECK(p.mass[0] == Approx(m).epsilon(1e-14));
  CHECK(p.inv_mass[0] == Approx(1.0 / m).epsilon(1e-14));
  const double inertia = 2.0 / 5.0 * m * r * r;
  CHECK(p.inertia(0) == Approx(inertia).epsilon(1e-14));
  CHECK(p.inv_inertia[0] == Approx(1.0 / inertia).epsilon(1e-14));
  CHECK(p.inv_inertia[0] == Approx(2075.934040329069).epsilon(1e-14));

  // position and radius stored as given; every rate and load starts at zero; free motion
  CHECK(p.x.col(0) == V3(1.0, -2.0, 0.5));
  CHECK(p.radius[0] == r);
  CHECK(p.v.col(0).isZero(0.0));
  CHECK(p.omega.col(0).isZero(0.0));
  CHECK(p.f.col(0).isZero(0.0));
  CHECK(p.torque.col(0).isZero(0.0));
  CHECK(p.motion[0] == Motion::free);

  // mass scales with r^3 and density, inertia with r^5: doubling r -> 8 m, 32 I
  p.add(V3(0, 0, 0), 2 * r, rho);
  CHECK(p.mass[1] == Approx(8.0 * p.mass[0]).epsilon(1e-14));
  CHECK(p.inertia(1) == Approx(32.0 * p.inertia(0)).epsilon(1e-14));
  p.add(V3(0, 0, 0), r, 3 * rho);
  CHECK(p.mass[2] == Approx(3.0 * p.mass[0]).epsilon(1e-14));
}

TEST_CASE("ParticleStore<float> stores the same closed-form mass", "[unit][particles]") {
  ParticleStore<float> p;
  p.add(icedem::Vec3<float>(0.f, 0.f, 0.f), 0.05f, 920.f);
  // float: 24-bit mantissa, a few roundings -> agree with the double value to ~1e-7; 1e-6
  CHECK(static_cast<double>(p.mass[0]) == Approx(0.481710873550435).epsilon(1e-6));
  CHECK(static_cast<double>(p.inv_inertia[0]) == Approx(2075.934040329069).epsilon(1e-6));
}

TEST_CASE("ParticleStore ids are stable and unique", "[unit][particles]") {
  ParticleStore<double> p;
  for (int k = 0; k < 5; ++k) REQUIRE(p.add(V3(k, 0, 0), 0.1, 1000.0) == k);
  for (int k = 0; k < 5; ++k) CHECK(p.id[static_cast<std::size_t>(k)] == k);

  // an explicit id is kept; automatic ids continue above the largest id seen
  CHECK(p.add(V3(9, 0, 0), 0.1, 1000.0, Gid{42}) == 5);
  CHECK(p.id[5] == 42);
  p.add(V3(10, 0, 0), 0.1, 1000.0);
  CHECK(p.id[6] == 43);

  std::map<Gid, int> seen;
  for (auto g : p.id) ++seen[g];
  CHECK(seen.size() == p.id.size());

  // ids survive state changes
  const auto before = p.id;
  p.set_fixed(1);
  p.set_driven(2, V3(1, 0, 0));
  p.set_free(1);
  p.enable_orientation();
  CHECK(p.id == before);
}

TEST_CASE("ParticleStore::append adds many spheres like repeated add", "[unit][particles]") {
  ParticleStore<double> p;
  p.add(V3(-1, -1, -1), 0.2, 500.0);
  const std::vector<V3> pos = {V3(0, 0, 0), V3(1, 0, 0), V3(0, 2, 0), V3(0, 0, 3)};
  const std::vector<double> rad = {0.1, 0.2, 0.3, 0.4};
  const index_t first = p.append(pos, rad, 900.0);
  REQUIRE(first == 1);
  REQUIRE(p.size() == 5);
  require_consistent_sizes(p);

  ParticleStore<double> q;  // the same spheres added one by one
  q.add(V3(-1, -1, -1), 0.2, 500.0);
  for (std::size_t k = 0; k < pos.size(); ++k) q.add(pos[k], rad[k], 900.0);
  for (index_t i = 0; i < p.size(); ++i) {
    CHECK(p.x.col(i) == q.x.col(i));
    CHECK(p.radius[i] == q.radius[i]);
    CHECK(p.mass[i] == q.mass[i]);
    CHECK(p.inv_inertia[i] == q.inv_inertia[i]);
    CHECK(p.id[static_cast<std::size_t>(i)] == i);
  }
  for (std::size_t k = 0; k < pos.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k) + 1;
    CHECK(p.mass[i] == Approx(4.0 / 3.0 * kPi * std::pow(rad[k], 3) * 900.0).epsilon(1e-14));
  }

  // lengths must match
  REQUIRE_THROWS_AS(p.append(pos, {0.1}, 900.0), icedem::InputError);
  CHECK(p.size() == 5);
}

TEST_CASE("ParticleStore::append with one bad sphere leaves the store unchanged",
          "[unit][particles]") {
  ParticleStore<double> p;
  p.add(V3(0, 0, 0), 0.1, 900.0);
  const std::vector<V3> pos = {V3(1, 0, 0), V3(2, 0, 0), V3(3, 0, 0)};
  CHECK_THAT(particles_message_of<icedem::InputError>([&] {
               p.append(pos, {0.1, 0.0, 0.1}, 900.0);
             }),
             Catch::Contains("radius"));
  CHECK(p.size() == 1);
  require_consistent_sizes(p);  // no pre-grown columns beyond size()

  const std::vector<V3> bad = {V3(1, 0, 0), V3(std::numeric_limits<double>::quiet_NaN(), 0, 0)};
  CHECK_THAT(particles_message_of<icedem::InputError>([&] {
               p.append(bad, {0.1, 0.1}, 900.0);
             }),
             Catch::Contains("position"));
  CHECK_THAT(particles_message_of<icedem::InputError>([&] {
               p.append(pos, {0.1, 0.1, 0.1}, 0.0);
             }),
             Catch::Contains("density"));
  CHECK(p.size() == 1);
  require_consistent_sizes(p);
}

TEST_CASE("ParticleStore motion flags set and restore inverse masses", "[unit][particles]") {
  ParticleStore<double> p;
  for (int k = 0; k < 3; ++k) p.add(V3(k, 0, 0), 0.1 * (k + 1), 900.0);
  for (index_t i = 0; i < 3; ++i) {
    p.v.col(i) = V3(1, 2, 3);
    p.omega.col(i) = V3(4, 5, 6);
  }
  const auto mass = p.mass;

  p.set_fixed(0);
  CHECK(p.motion[0] == Motion::fixed);
  CHECK(p.inv_mass[0] == 0.0);
  CHECK(p.inv_inertia[0] == 0.0);
  CHECK(p.v.col(0).isZero(0.0));
  CHECK(p.omega.col(0).isZero(0.0));
  CHECK(p.mass[0] == mass[0]);  // the mass itself is kept (energy, momentum reports)
  // the other particles are untouched
  CHECK(p.v.col(1) == V3(1, 2, 3));
  CHECK(p.omega.col(2) == V3(4, 5, 6));
  CHECK(p.inv_mass[1] == Approx(1.0 / mass[1]).epsilon(1e-14));
  CHECK(p.motion[2] == Motion::free);

  const V3 vel(0.5, -0.25, 0.0), ang(0.0, 0.0, 2.0);
  p.set_driven(1, vel, ang);
  CHECK(p.motion[1] == Motion::driven);
  CHECK(p.v.col(1) == vel);
  CHECK(p.omega.col(1) == ang);
  CHECK(p.inv_mass[1] == 0.0);
  CHECK(p.inv_inertia[1] == 0.0);
  p.set_driven(2, vel);  // angular velocity defaults to zero
  CHECK(p.omega.col(2).isZero(0.0));

  for (index_t i = 0; i < 3; ++i) {
    p.set_free(i);
    CHECK(p.motion[static_cast<std::size_t>(i)] == Motion::free);
    CHECK(p.inv_mass[i] == Approx(1.0 / mass[i]).epsilon(1e-14));
    const double r = p.radius[i];
    CHECK(p.inv_inertia[i] == Approx(1.0 / (0.4 * mass[i] * r * r)).epsilon(1e-14));
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THAT(particles_message_of<icedem::InputError>([&] { p.set_driven(0, V3(nan, 0, 0)); }),
             Catch::Contains("driven velocity"));
  CHECK_THAT(particles_message_of<icedem::InputError>(
                 [&] { p.set_driven(0, V3(0, 0, 0), V3(0, 0, nan)); }),
             Catch::Contains("driven angular velocity"));
  CHECK(p.motion[0] == Motion::free);  // a rejected call changes nothing
}

TEST_CASE("ParticleStore::permute moves every field consistently", "[unit][particles]") {
  ParticleStore<double> p;
  const int n = 6;
  for (int k = 0; k < n; ++k) p.add(V3(k, 10.0 * k, -k), 0.01 * (k + 1), 900.0 + k, Gid{100 + k});
  p.enable_orientation();
  for (index_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i);
    p.v.col(i) = V3(s, s + 0.1, s + 0.2);
    p.omega.col(i) = V3(-s, -s - 0.1, -s - 0.2);
    p.f.col(i) = V3(2 * s, 0, 1);
    p.torque.col(i) = V3(0, 3 * s, 1);
    p.orientation[static_cast<std::size_t>(i)] =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * s, V3::UnitZ()));
  }
  p.set_fixed(1);
  p.set_driven(4, V3(7, 7, 7));
  const ParticleStore<double> old = p;

  const std::vector<index_t> perm = {3, 0, 5, 1, 4, 2};
  p.permute(perm);
  require_consistent_sizes(p);
  REQUIRE(p.orientation.size() == static_cast<std::size_t>(n));
  for (index_t k = 0; k < n; ++k) {
    const index_t o = perm[static_cast<std::size_t>(k)];
    const auto ku = static_cast<std::size_t>(k), ou = static_cast<std::size_t>(o);
    CHECK(p.x.col(k) == old.x.col(o));
    CHECK(p.v.col(k) == old.v.col(o));
    CHECK(p.omega.col(k) == old.omega.col(o));
    CHECK(p.f.col(k) == old.f.col(o));
    CHECK(p.torque.col(k) == old.torque.col(o));
    CHECK(p.radius[k] == old.radius[o]);
    CHECK(p.mass[k] == old.mass[o]);
    CHECK(p.inv_mass[k] == old.inv_mass[o]);
    CHECK(p.inv_inertia[k] == old.inv_inertia[o]);
    CHECK(p.id[ku] == old.id[ou]);
    CHECK(p.motion[ku] == old.motion[ou]);
    CHECK(p.orientation[ku].coeffs() == old.orientation[ou].coeffs());
  }
  // ids follow positions: the particle with id 100 + k is still at (k, 10 k, -k)
  for (index_t k = 0; k < n; ++k) {
    const double g = static_cast<double>(p.id[static_cast<std::size_t>(k)] - 100);
    CHECK(p.x.col(k) == V3(g, 10.0 * g, -g));
  }
  CHECK(p.motion[3] == Motion::fixed);   // old particle 1 now at index 3
  CHECK(p.motion[4] == Motion::driven);  // old particle 4 stays at index 4

  // the inverse permutation restores the original store exactly
  std::vector<index_t> inv(perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k)
    inv[static_cast<std::size_t>(perm[k])] = static_cast<index_t>(k);
  p.permute(inv);
  CHECK(p.x == old.x);
  CHECK(p.v == old.v);
  CHECK(p.id == old.id);
  CHECK(p.motion == old.motion);
  CHECK((p.mass == old.mass).all());

  // new particles after a permutation still get fresh ids
  p.add(V3(0, 0, 0), 0.1, 900.0);
  CHECK(p.id.back() == 106);

  REQUIRE_THROWS_AS(p.permute({0, 1, 2}), icedem::InputError);
}

TEST_CASE("ParticleStore::permute without orientation leaves orientation empty",
          "[unit][particles]") {
  ParticleStore<double> p;
  for (int k = 0; k < 4; ++k) p.add(V3(k, 0, 0), 0.1, 900.0);
  p.permute({3, 2, 1, 0});
  CHECK(p.orientation.empty());
  CHECK_FALSE(p.has_orientation());
  CHECK(p.id == std::vector<Gid>{3, 2, 1, 0});
  CHECK(p.x(0, 3) == 0.0);
  CHECK(p.x(0, 0) == 3.0);
}

TEST_CASE("ParticleStore orientation exists only after enable_orientation", "[unit][particles]") {
  ParticleStore<double> p;
  CHECK_FALSE(p.has_orientation());
  p.add(V3(0, 0, 0), 0.1, 900.0);
  p.add(V3(1, 0, 0), 0.1, 900.0);
  CHECK_FALSE(p.has_orientation());
  CHECK(p.orientation.empty());
  const std::size_t bytes_without = p.bytes();

  p.enable_orientation();
  CHECK(p.has_orientation());
  REQUIRE(p.orientation.size() == 2);
  for (const auto& q : p.orientation) CHECK(q.coeffs() == Eigen::Quaterniond::Identity().coeffs());
  CHECK(p.bytes() > bytes_without);

  // later particles get an identity orientation too
  p.add(V3(2, 0, 0), 0.1, 900.0);
  REQUIRE(p.orientation.size() == 3);
  CHECK(p.orientation[2].coeffs() == Eigen::Quaterniond::Identity().coeffs());
  p.append({V3(3, 0, 0), V3(4, 0, 0)}, {0.1, 0.1}, 900.0);
  CHECK(p.orientation.size() == 5);

  // enabling on an empty store: flagged, and the first particle gets one
  ParticleStore<double> e;
  e.enable_orientation();
  CHECK(e.has_orientation());
  e.add(V3(0, 0, 0), 0.1, 900.0);
  CHECK(e.orientation.size() == 1);
}

TEST_CASE("ParticleStore::add rejects non-physical input naming the field", "[unit][particles]") {
  ParticleStore<double> p;
  p.add(V3(0, 0, 0), 0.1, 900.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  using icedem::InputError;

  for (double r : {0.0, -0.1, nan, inf}) {
    INFO("radius " << r);
    CHECK_THAT(particles_message_of<InputError>([&] { p.add(V3(1, 0, 0), r, 900.0); }),
               Catch::Contains("radius"));
  }
  for (double rho : {0.0, -900.0, nan}) {
    INFO("density " << rho);
    CHECK_THAT(particles_message_of<InputError>([&] { p.add(V3(1, 0, 0), 0.1, rho); }),
               Catch::Contains("density"));
  }
  for (int k = 0; k < 3; ++k) {
    V3 pos(1, 2, 3);
    pos[k] = nan;
    CHECK_THAT(particles_message_of<InputError>([&] { p.add(pos, 0.1, 900.0); }),
               Catch::Contains("position"));
    pos[k] = -inf;
    CHECK_THAT(particles_message_of<InputError>([&] { p.add(pos, 0.1, 900.0); }),
               Catch::Contains("position"));
  }
  // the message also carries the value
  CHECK_THAT(particles_message_of<InputError>([&] { p.add(V3(1, 0, 0), -0.25, 900.0); }),
             Catch::Contains("-0.25"));

  // nothing was added by the rejected calls
  CHECK(p.size() == 1);
  require_consistent_sizes(p);
  CHECK(p.add(V3(1, 0, 0), 0.1, 900.0) == 1);
  CHECK(p.id[1] == 1);
}
