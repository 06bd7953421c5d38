#pragma once
// The numerical three-point bending test of Di et al. 2017 (with the uniaxial compression test
// it calibrates the bond strengths).
//
// A bonded beam of span L (support distance) plus an overhang beyond each support, width b
// (along y) and depth h (along z) rests on two rigid rollers (geom::Cylinder, axis along the
// width) and is loaded at mid-span by a third roller moving down at the loading speed, reached
// after a linear ramp. Each roller just touches the nearest sphere (zero overlap, zero load at
// the start). The beam is shifted along x (by less than one spacing) so that a column of
// bottom-layer spheres sits right over the right support, then trimmed symmetric about x = 0.
//
// Measured each step: the load-roller travel, the beam's own mid-span deflection (the mean
// downward displacement of the bottom-layer spheres at mid-span minus that of those over the
// supports: the contact indentation at the rollers is left out), the load and the support
// reaction. The test ends once the load has fallen below stop_fraction of the peak after the
// peak (with a bond broken), or at max_deflection. Results: sigma_f = 3 F L / (2 b h^2) with the
// beam's actual extents; the elastic slope over 20-50 % of the peak; the moduli by
// Euler-Bernoulli, E = k L^3 / (48 I), and Timoshenko with kappa_s = 5/6, G = E / (2 (1 + nu)):
// E = k [L^3 / (48 I) + L (1 + nu) / (2 kappa_s A)].
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../geometry/primitives.hpp"
#include "lab.hpp"

namespace icedem::scene {

struct BendingSpec {
  double span = 1.5, width = 0.25, depth = 0.25, overhang = 0.1, roller_radius = 0.05;
  double speed = 0.01, ramp_time = 0.01, max_deflection = 0.005, stop_fraction = 0.5;
  double poisson_ratio = 0.3;  ///< nu of the Timoshenko shear correction (an assumption)
};

template <class S, class State = S>
class ThreePointBending {
 public:
  /// Builds the beam, the rollers and the gauges; InputError for a beam that does not reach
  /// past its supports.
  ThreePointBending(const LabMaterial& m, const BendingSpec& b)
      : spec_(b), sim_(make_lab_simulation<S, State>(m, beam(m, b))) {
    const double L = b.span, d = m.diameter;
    ex_ = extents(sim_.particles());
    if (!(ex_.hi.x() >= 0.5 * L + 0.25 * d && -ex_.lo.x() >= 0.5 * L + 0.25 * d))
      throw InputError("overhang = " + fmt(b.overhang) +
                       " m: the beam must reach past the supports (at least half a particle "
                       "diameter, " +
                       fmt(0.5 * d) + " m)");
    // rollers: a support touches the lowest sphere above it, the load roller the highest below
    // it (positions read in double whatever S is: the geometry is set up once)
    const auto& p0 = sim_.particles();
    auto X = [&](int c, index_t i) { return static_cast<double>(p0.x(c, i)); };
    const double rr = b.roller_radius;
    auto touch_z = [&](double xc, bool below) {
      double best = below ? 1e300 : -1e300;
      for (index_t i = 0; i < p0.size(); ++i) {
        const double dx = X(0, i) - xc, c = static_cast<double>(p0.radius[i]) + rr;
        if (std::abs(dx) >= c) continue;
        const double dz = std::sqrt(c * c - dx * dx);
        best = below ? std::min(best, X(2, i) - dz) : std::max(best, X(2, i) + dz);
      }
      return best;
    };
    const double half = 0.5 * ex_.size().y() + d;
    const auto law = lab_contact<S>(m, m.platen_friction);
    auto roller = [&](double xc, double zc) {
      return geom::Cylinder<S>{Vec3<double>(xc, 0, zc).template cast<S>(), Vec3<S>::UnitY(),
                               static_cast<S>(rr), static_cast<S>(half)};
    };
    il_ = sim_.add_structure(roller(-0.5 * L, touch_z(-0.5 * L, true)), law, "left_support");
    ir_ = sim_.add_structure(roller(0.5 * L, touch_z(0.5 * L, true)), law, "right_support");
    ip_ = sim_.add_structure(roller(0, touch_z(0, false)), law, "load_roller",
                             Vec3<S>(0, 0, static_cast<S>(-b.speed)));
    // deflection gauges: the bottom-layer spheres nearest mid-span and nearest the supports
    // (the column right above a support, or the two columns beside it)
    std::vector<index_t> bottom;
    for (index_t i = 0; i < p0.size(); ++i)
      if (X(2, i) <= ex_.lo.z() + 0.75 * d) bottom.push_back(i);
    auto gauge = [&](auto&& dist) {
      double dmin = std::numeric_limits<double>::infinity();
      for (index_t i : bottom) dmin = std::min(dmin, dist(X(0, i)));
      std::vector<index_t> g;
      for (index_t i : bottom)
        if (dist(X(0, i)) <= dmin + 0.25 * d) g.push_back(i);
      return g;
    };
    gmid_ = gauge([](double x) { return std::abs(x); });
    gsup_ = gauge([&](double x) { return std::abs(std::abs(x) - 0.5 * L); });
    zmid0_ = mean_z(gmid_), zsup0_ = mean_z(gsup_);
    for (const double xs : {-0.5 * L, 0.5 * L}) {
      double dmin = 1e300;
      for (index_t i : bottom) dmin = std::min(dmin, std::abs(X(0, i) - xs));
      supports_under_spheres_ = supports_under_spheres_ && dmin <= 0.05 * d;
    }
  }

  [[nodiscard]] LabSim<S, State>& sim() { return sim_; }
  [[nodiscard]] const LabSim<S, State>& sim() const { return sim_; }
  [[nodiscard]] const Extents& extents_m() const { return ex_; }
  [[nodiscard]] double width() const { return ex_.size().y(); }
  [[nodiscard]] double depth() const { return ex_.size().z(); }
  [[nodiscard]] double length() const { return ex_.size().x(); }
  [[nodiscard]] double second_moment() const {
    const double b = width(), h = depth();
    return b * h * h * h / 12;
  }
  /// Flexural stress per newton of load, 3 L / (2 b h^2).
  [[nodiscard]] double stress_per_newton() const {
    return 3 * spec_.span / (2 * width() * depth() * depth());
  }
  /// Whether a column of spheres sits over each support (else the beam pivots on the inner
  /// columns and the effective span shortens by up to one diameter).
  [[nodiscard]] bool supports_under_spheres() const { return supports_under_spheres_; }
  /// Steps to max_deflection (plus half the ramp) at dt; InputError beyond 1e9 steps.
  [[nodiscard]] std::int64_t max_steps(double dt) const {
    const double n = std::ceil((spec_.max_deflection / spec_.speed + 0.5 * spec_.ramp_time) / dt);
    require(n <= 1e9, "bending test steps (max deflection / loading speed + ramp / 2) / dt", n,
            "<= 1e9");
    return static_cast<std::int64_t>(n) + 1;
  }

  /// One step of dt with the ramped roller speed; the sample is recorded. Returns whether the
  /// load has dropped past the peak (the test is over).
  bool step(double dt) {
    sim_.structure(ip_).velocity = Vec3<S>(
        0, 0, static_cast<S>(-spec_.speed * ramp_factor(sim_.time() + 0.5 * dt, spec_.ramp_time)));
    sim_.step(static_cast<S>(dt));
    return record();
  }
  /// Records the sample of the state now (what step() does after stepping; a run restored from
  /// a checkpoint taken inside a step records that step with it). Returns whether the load has
  /// dropped past the peak.
  bool record() {
    const auto u = -static_cast<double>(sim_.structure(ip_).displacement.z());
    const auto F = static_cast<double>(sim_.structure(ip_).force.z());
    const auto R =
        -static_cast<double>(sim_.structure(il_).force.z() + sim_.structure(ir_).force.z());
    const double dlt = (mean_z(gsup_) - zsup0_) - (mean_z(gmid_) - zmid0_);
    travel.push_back(u);
    deflection.push_back(dlt);
    force.push_back(F);
    support.push_back(R);
    if (F > peak) peak = F, ipeak = force.size() - 1;
    return peak > 0 && sim_.cracks().size() > 0 && u > travel[ipeak] &&
           F < spec_.stop_fraction * peak;
  }

  // the history, one sample per step
  std::vector<double> travel, deflection, force, support;
  double peak = 0;
  std::size_t ipeak = 0;

  /// Elastic slope of load against the beam's deflection (and against the roller travel).
  [[nodiscard]] LineFit slope() const { return rising_fit(deflection, force, ipeak); }
  [[nodiscard]] LineFit load_point_slope() const { return rising_fit(travel, force, ipeak); }
  [[nodiscard]] double modulus_euler_bernoulli(double k) const {
    const double L = spec_.span;
    return k * L * L * L / (48 * second_moment());
  }
  [[nodiscard]] double modulus_timoshenko(double k) const {
    const double L = spec_.span, A = width() * depth(), kappa_s = 5.0 / 6.0;
    return k *
           (L * L * L / (48 * second_moment()) + L * (1 + spec_.poisson_ratio) / (2 * kappa_s * A));
  }
  [[nodiscard]] std::size_t load_roller() const { return ip_; }
  /// The history as bytes (a checkpoint's payload) and back.
  [[nodiscard]] std::string history() const {
    return write_history({&travel, &deflection, &force, &support}, peak, ipeak);
  }
  void restore_history(const std::string& b) {
    read_history(b, {&travel, &deflection, &force, &support}, peak, ipeak);
  }

 private:
  static std::string fmt(double v) { return icedem::detail::fmt_value(v); }
  /// The packing, shifted and trimmed (generated one diameter longer at each end so that the
  /// shift and the trim leave the overhang).
  static pack::Packing<double> beam(const LabMaterial& m, const BendingSpec& b) {
    const double L = b.span, d = m.diameter;
    pack::Packing<double> pk = lab_packing(m, {L + 2 * b.overhang + 2 * d, b.width, b.depth});
    const Extents e0 = extents(pk);
    const double xr = e0.center().x() + 0.5 * L;  // where the right support would be
    double zb = 1e300;
    for (const auto& q : pk.positions) zb = std::min(zb, q.z());
    double xs = xr, best = 1e300;
    for (const auto& q : pk.positions)
      if (q.z() <= zb + 0.25 * d && std::abs(q.x() - xr) < best)
        best = std::abs(q.x() - xr), xs = q.x();
    const double xc = xs - 0.5 * L;  // the new x = 0
    const Vec3<double> shift(-xc, -e0.center().y(), -e0.lo.z());
    for (auto& q : pk.positions) q += shift;
    const double halfx =
        std::min({-(e0.lo.x() - xc), e0.hi.x() - xc, 0.5 * L + b.overhang}) + 1e-9 * d;
    pack::Packing<double> kept;
    for (std::size_t i = 0; i < pk.positions.size(); ++i)
      if (std::abs(pk.positions[i].x()) + pk.radii[i] <= halfx) {
        kept.positions.push_back(pk.positions[i]);
        kept.radii.push_back(pk.radii[i]);
      }
    return kept;
  }
  [[nodiscard]] double mean_z(const std::vector<index_t>& g) const {
    double z = 0;
    for (index_t i : g) z += static_cast<double>(sim_.particles().x(2, i));
    return z / static_cast<double>(g.size());
  }

  BendingSpec spec_;
  LabSim<S, State> sim_;
  Extents ex_;
  std::size_t il_ = 0, ir_ = 0, ip_ = 0;
  std::vector<index_t> gmid_, gsup_;
  double zmid0_ = 0, zsup0_ = 0;
  bool supports_under_spheres_ = true;
};

}  // namespace icedem::scene
