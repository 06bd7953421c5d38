// Speed against error for the integrators: a sphere resting on a linear spring (a wall contact)
// under gravity oscillates about its equilibrium; the closed form is the damped oscillator.
// Measured: position error at t = T for four step sizes, the observed order, and the cost.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <icedem/simulation.hpp>
#include <iostream>

using namespace icedem;

namespace {
struct Result {
  double error, ns_per_step;
};
template <class Integrator>
Result oscillate(double dt, double restitution) {
  const double r = 0.05, rho = 920, k = 1e5, g = standard_gravity;
  ParticleStore<double> ps;
  ps.add({0, 0, r}, r, rho);
  const double m = ps.mass[0];
  const double d_eq = m * g / k, amp = 0.5 * d_eq;  // never separates: overlap stays > 0
  ps.x(2, 0) = r - d_eq - amp;
  LinearContact<double>::params cp;
  cp.kn = k;
  cp.ks = 0;
  cp.friction = 0;
  cp.restitution = restitution;
  cp.allow_attraction = true;  // a pure linear oscillator
  using G = BodyForces<double, Gravity<double>>;
  Simulation<double, LinearContact<double>, NoBonds, NoBroadphase, G, NoDamping, Integrator> sim(
      ps, LinearContact<double>(cp), {}, {}, G(Gravity<double>{}), {}, Integrator{});
  sim.add_structure(geom::Plane<double>{}, LinearContact<double>(cp));
  const double w = std::sqrt(k / m),
               zeta = sim.structure(0).template law<LinearContact<double>>().zeta,
               wd = w * std::sqrt(1 - zeta * zeta);
  // 4.25 periods: the end falls near a zero crossing, where the position error is first order in
  // the phase error (at an extremum it would be second order and fake a fourth-order scheme)
  const double T = 4.25 * 2 * pi / w;
  const auto n = static_cast<long>(std::llround(T / dt));
  const auto t0 = std::chrono::steady_clock::now();
  for (long s = 0; s < n; ++s) sim.step(dt);
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
      static_cast<double>(n);
  const double t = sim.time();
  // overlap excess u = delta - d_eq: u(0) = amp, u'(0) = 0
  const double u =
      amp * std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t));
  const double z_exact = r - d_eq - u;
  return {std::abs(sim.particles().x(2, 0) - z_exact) / amp, ns};
}

template <class Integrator>
double order(const char* name, double restitution) {
  const double r = 0.05, m = 4.0 / 3.0 * pi * r * r * r * 920, w = std::sqrt(1e5 / m);
  const double period = 2 * pi / w;
  double prev = 0, p = 0;
  for (int q = 0; q < 4; ++q) {
    const double dt = period / (20.0 * std::pow(2.0, q));
    const auto res = oscillate<Integrator>(dt, restitution);
    if (q > 0) p = std::log2(prev / res.error);
    std::cout << name << " e=" << restitution << " dt=T/" << 20 * (1 << q) << ": error "
              << res.error << " (relative to the amplitude), " << res.ns_per_step << " ns/step"
              << (q > 0 ? ", order " + std::to_string(p) : std::string()) << "\n";
    prev = res.error;
  }
  return p;
}
}  // namespace

TEST_CASE("integrators: second order on the undamped and the damped oscillator",
          "[regression][integrator]") {
  // Both schemes are second order in position. With a dashpot, the predicted end-of-step
  // velocity keeps them second order (the half-step velocity alone would make them first).
  // The observed order from the last halving must lie within 0.15 of 2.
  CHECK(order<VelocityVerlet>("velocity_verlet", 1.0) == Approx(2.0).margin(0.15));
  CHECK(order<Leapfrog>("leapfrog", 1.0) == Approx(2.0).margin(0.15));
  CHECK(order<VelocityVerlet>("velocity_verlet", 0.5) == Approx(2.0).margin(0.15));
  CHECK(order<Leapfrog>("leapfrog", 0.5) == Approx(2.0).margin(0.15));
}
