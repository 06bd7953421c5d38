#pragma once
// Parameters of the parallel bond and the per-bond strength scatter.
#include <cmath>
#include <cstdint>

#include "../core/error.hpp"
#include "../core/random.hpp"

namespace icedem {

/// Per-bond strength scatter (real specimens are not perfect). Scales multiply the strengths.
struct StrengthScatter {
  enum class Kind { none, normal, weibull } kind = Kind::none;
  double spread = 0.0;  ///< normal: coefficient of variation; weibull: shape modulus m (> 0)
  std::uint64_t seed = 7;
  void validate() const {
    if (kind == Kind::normal)
      require(std::isfinite(spread) && spread >= 0 && spread < 0.5, "strength scatter cov", spread,
              "in [0, 0.5)");
    if (kind == Kind::weibull) require_positive("strength scatter weibull modulus", spread);
  }
  /// Draws one scale with mean 1 (normal truncated at 0.05; Weibull scaled to mean 1).
  [[nodiscard]] double draw(Rng& rng) const {
    if (kind == Kind::normal) return std::max(0.05, 1.0 + spread * rng.normal());
    if (kind == Kind::weibull) {
      double u = rng.uniform();
      while (u <= 0.0) u = rng.uniform();
      return std::pow(-std::log(u), 1.0 / spread) / std::tgamma(1.0 + 1.0 / spread);
    }
    return 1.0;
  }
};

/// Parameters of the parallel bond (SI). Per-area stiffnesses: given directly (kn_per_area > 0)
/// or from the bond modulus, k_n = E_b / (R_A + R_B); k_s = k_n / stiffness_ratio.
struct ParallelBondParams {
  double bond_modulus = 1e9;              ///< E_b [Pa] (used when kn_per_area == 0)
  double kn_per_area = 0;                 ///< k_n [Pa/m]; 0 = derive from bond_modulus
  double stiffness_ratio = 2.5;           ///< kappa = k_n / k_s [-]
  double radius_multiplier = 1;           ///< lambda [-]
  double moment_factor = 1;               ///< beta [-]
  bool tensile_uses_abs_normal = false;   ///< the seed's literal |F_n| (see physics.md 1)
  bool keep_compression_contact = false;  ///< a compression-only contact acts beside the bond
  double bond_gap_tolerance = 0.01;  ///< pairs farther apart than (r_a + r_b)(1 + tol) are refused
  /// Pairs closer than (r_a + r_b)(1 - max_bond_overlap) are refused (docs/stability.md): a
  /// bond holds its initial overlap, and when it breaks the contact takes over the whole
  /// overlap at once (k_n delta^2 / 2 released in a step: an explosion).
  double max_bond_overlap = 0.05;
  StrengthScatter scatter{};
  void validate() const {
    if (kn_per_area == 0)
      require_positive("bond modulus", bond_modulus);
    else
      require_positive("bond kn_per_area", kn_per_area);
    require_positive("bond stiffness ratio", stiffness_ratio);
    require(std::isfinite(radius_multiplier) && radius_multiplier > 0 && radius_multiplier <= 2,
            "bond radius multiplier", radius_multiplier, "in (0, 2]");
    require(std::isfinite(moment_factor) && moment_factor >= 0 && moment_factor <= 1,
            "bond moment factor", moment_factor, "in [0, 1]");
    require(
        std::isfinite(bond_gap_tolerance) && bond_gap_tolerance >= 0 && bond_gap_tolerance < 0.5,
        "bond gap tolerance", bond_gap_tolerance, "in [0, 0.5)");
    require(std::isfinite(max_bond_overlap) && max_bond_overlap >= 0 && max_bond_overlap < 1,
            "bond max_bond_overlap", max_bond_overlap, "in [0, 1)");
    scatter.validate();
  }
};

}  // namespace icedem
