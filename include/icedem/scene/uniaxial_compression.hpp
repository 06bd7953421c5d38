#pragma once
// The numerical uniaxial compression test of Di et al. 2017: a bonded prism between two rigid
// platens (geom::Box), the bottom one fixed, the top one moving down at the loading speed
// (reached after a linear ramp), strain controlled.
//
// Measured each step: the platen strain (travel / height), the specimen's own strain from gauge
// layers (the spheres within 0.75 d of the top and bottom surfaces: the platen indentation left
// out), the stress (top platen force / cross-section). The test ends once the stress has fallen
// below stop_fraction of the peak after the peak (with a bond broken), or at max_strain.
// Results: sigma_c (the peak), Young's modulus from the rising branch (20-50 % of the peak).
//
// The lattice's orientation: pack::box lays fcc and hcp layers normal to z (hcp rows along x),
// so by default the prism is loaded across the layers. A level-ice sheet of the same lattice is
// pushed in its plane, along x: axis = 0 builds the prism with the lattice's x along the
// loading direction (the box is laid out with its height along x, then every position rotated
// by the cyclic permutation (x, y, z) -> (y, z, x) of the axes, a proper rotation).
#include <algorithm>
#include <cmath>
#include <vector>

#include "../geometry/primitives.hpp"
#include "lab.hpp"

namespace icedem::scene {

struct CompressionSpec {
  double width = 0.3, depth = 0.3, height = 0.6;
  double speed = 0.05, ramp_time = 0.002, max_strain = 0.01, stop_fraction = 0.5;
  int axis = 2;  ///< the lattice axis along the loading direction: 0 x, 1 y, 2 z (pack::box's)
};

/// The prism's spheres, the lattice axis c.axis along z (the loading direction), width along
/// x and depth along y. InputError for an axis other than 0, 1, 2.
inline pack::Packing<double> compression_packing(const LabMaterial& m, const CompressionSpec& c) {
  require(c.axis >= 0 && c.axis <= 2, "compression lattice axis", c.axis, "0 (x), 1 (y) or 2 (z)");
  const int a = c.axis, b = (a + 1) % 3, e = (a + 2) % 3;
  Vec3<double> size;
  size[a] = c.height;
  size[b] = c.width;
  size[e] = c.depth;
  pack::Packing<double> pk = lab_packing(m, size);
  if (a == 2) return pk;
  for (auto& p : pk.positions) p = Vec3<double>(p[b], p[e], p[a]);
  return pk;
}

class UniaxialCompression {
 public:
  UniaxialCompression(const LabMaterial& m, const CompressionSpec& c)
      : spec_(c), sim_(make_lab_simulation<double>(m, compression_packing(m, c))) {
    ex_ = extents(sim_.particles());
    const double w = ex_.size().x(), dp = ex_.size().y(), h = ex_.size().z();
    const double margin = 0.5 * std::max(w, dp), t = std::max(m.diameter, 0.1 * h);
    const Vec3<double> lo = ex_.lo, hi = ex_.hi;
    geom::Box<double> bottom{{lo.x() - margin, lo.y() - margin, lo.z() - t},
                             {hi.x() + margin, hi.y() + margin, lo.z()}};
    geom::Box<double> top{{lo.x() - margin, lo.y() - margin, hi.z()},
                          {hi.x() + margin, hi.y() + margin, hi.z() + t}};
    const auto law = lab_contact<double>(m, m.platen_friction);
    ib_ = sim_.add_structure(bottom, law, "bottom_platen");
    it_ = sim_.add_structure(top, law, "top_platen", Vec3<double>(0, 0, -c.speed));
    // gauge layers: particles whose centre lies within 0.75 d of the top / bottom surface
    const auto& p0 = sim_.particles();
    for (index_t i = 0; i < p0.size(); ++i) {
      if (p0.x(2, i) >= hi.z() - 0.75 * m.diameter) gtop_.push_back(i);
      if (p0.x(2, i) <= lo.z() + 0.75 * m.diameter) gbot_.push_back(i);
    }
    gauge0_ = mean_z(gtop_) - mean_z(gbot_);
  }

  [[nodiscard]] LabSim<double>& sim() { return sim_; }
  [[nodiscard]] const LabSim<double>& sim() const { return sim_; }
  [[nodiscard]] const Extents& extents_m() const { return ex_; }
  [[nodiscard]] double area() const { return ex_.size().x() * ex_.size().y(); }
  [[nodiscard]] double height() const { return ex_.size().z(); }
  [[nodiscard]] std::size_t top_platen() const { return it_; }
  [[nodiscard]] std::size_t bottom_platen() const { return ib_; }
  /// Steps to max_strain (plus half the ramp) at dt; InputError beyond 1e9 steps.
  [[nodiscard]] std::int64_t max_steps(double dt) const {
    const double n =
        std::ceil((spec_.max_strain * height() / spec_.speed + 0.5 * spec_.ramp_time) / dt);
    require(n <= 1e9, "compression test steps (max strain height / loading speed + ramp / 2) / dt",
            n, "<= 1e9");
    return static_cast<std::int64_t>(n) + 1;
  }

  /// One step with the ramped platen speed; the sample is recorded. Returns whether the stress
  /// has dropped past the peak (the test is over).
  bool step(double dt) {
    sim_.structure(it_).velocity =
        Vec3<double>(0, 0, -spec_.speed * ramp_factor(sim_.time() + 0.5 * dt, spec_.ramp_time));
    sim_.step(dt);
    return record();
  }
  /// Records the sample of the state now (what step() does after stepping; a run restored from
  /// a checkpoint taken inside a step records that step with it). Returns whether the stress
  /// has dropped past the peak.
  bool record() {
    const auto& top_s = sim_.structure(it_);
    const double u = -top_s.displacement.z();
    const double e = u / height();
    const double sig = top_s.force.z() / area();
    const double ge = 1.0 - (mean_z(gtop_) - mean_z(gbot_)) / gauge0_;
    strain.push_back(e);
    specimen_strain.push_back(ge);
    stress.push_back(sig);
    broken.push_back(static_cast<double>(sim_.cracks().size()));
    if (sig > peak) peak = sig, ipeak = stress.size() - 1;
    return peak > 0 && sim_.cracks().size() > 0 && e > strain[ipeak] &&
           sig < spec_.stop_fraction * peak;
  }

  // the history, one sample per step
  std::vector<double> strain, specimen_strain, stress;
  std::vector<double> broken;  ///< bonds broken at each sample
  double peak = 0;
  std::size_t ipeak = 0;

  [[nodiscard]] LineFit modulus() const { return rising_fit(strain, stress, ipeak); }
  /// The history as bytes (a checkpoint's payload) and back.
  [[nodiscard]] std::string history() const {
    return write_history({&strain, &specimen_strain, &stress, &broken}, peak, ipeak);
  }
  void restore_history(const std::string& b) {
    read_history(b, {&strain, &specimen_strain, &stress, &broken}, peak, ipeak);
  }
  [[nodiscard]] LineFit specimen_modulus() const {
    return rising_fit(specimen_strain, stress, ipeak);
  }

 private:
  [[nodiscard]] double mean_z(const std::vector<index_t>& g) const {
    double z = 0;
    for (index_t i : g) z += sim_.particles().x(2, i);
    return z / static_cast<double>(g.size());
  }
  CompressionSpec spec_;
  LabSim<double> sim_;
  Extents ex_;
  std::size_t ib_ = 0, it_ = 0;
  std::vector<index_t> gtop_, gbot_;
  double gauge0_ = 0;
};

}  // namespace icedem::scene
