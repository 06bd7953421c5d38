#pragma once
// Time-step guard: a bound on the highest natural frequency of the linearised system from every
// active stiffness and mass, by Gershgorin's theorem on M^-1/2 K M^-1/2 (row sums of the exact
// pair stiffness blocks, summed over a particle's links before taking absolute values, so the
// bound is tight for regular lattices: exact for a chain's axial mode, 0.5 % above the coupled
// rotation mode of a bonded chain). dt_crit = 2 / omega_max for the explicit central-difference
// family (velocity Verlet, leapfrog), reduced by sqrt(1 + zeta^2) - zeta for dashpots.
#include <cmath>
#include <limits>
#include <string>

#include "../core/types.hpp"

namespace icedem {

/// The limiting mode and where it sits.
struct TimestepLimit {
  double dt_crit = std::numeric_limits<double>::infinity();  ///< [s]
  std::string mode = "none";  ///< "bond axial", "bond shear", "bond bending", "bond twist", ...
  id_t particle = -1;         ///< id of the particle whose row bound is largest
};

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// 12x12 stiffness of a link with normal n (A -> B) and contact point at arms a = x_c - x_A,
/// b = x_c - x_B, DOF order (u_A, theta_A, u_B, theta_B): K = B^T D B with the relative
/// displacement at the contact point delta = u_B - u_A + theta_B x b - theta_A x a and the
/// relative rotation theta_B - theta_A.
inline Mat12 link_stiffness(const Vec3<double>& n, const Vec3<double>& a, const Vec3<double>& b,
                            const LinkStiffness& k) {
  auto skew = [](const Vec3<double>& v) {
    Mat3<double> m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
  };
  Eigen::Matrix<double, 6, 12> B = Eigen::Matrix<double, 6, 12>::Zero();
  const Mat3<double> I = Mat3<double>::Identity();
  B.block<3, 3>(0, 0) = -I;
  B.block<3, 3>(0, 3) = skew(a);
  B.block<3, 3>(0, 6) = I;
  B.block<3, 3>(0, 9) = -skew(b);
  B.block<3, 3>(3, 3) = -I;
  B.block<3, 3>(3, 9) = I;
  const Mat3<double> nn = n * n.transpose(), P = I - nn;
  Mat6 D = Mat6::Zero();
  D.block<3, 3>(0, 0) = k.kn * nn + k.ks * P;
  D.block<3, 3>(3, 3) = k.kt * nn + k.kb * P;
  return B.transpose() * D * B;
}

/// Accumulates one particle's Gershgorin rows: its own 6x6 block (summed over links before the
/// absolute values) and the absolute row sums of its cross blocks, each scaled by the inverse
/// square roots of the masses / inertias (0 for fixed or driven bodies).
struct GershgorinRows {
  Mat6 own = Mat6::Zero();
  Eigen::Matrix<double, 6, 1> cross = Eigen::Matrix<double, 6, 1>::Zero();
  /// K is the link stiffness with this particle as A (rows 0..5); partner's scales sb.
  void add(const Mat12& K, const Eigen::Matrix<double, 6, 1>& sa,
           const Eigen::Matrix<double, 6, 1>& sb) {
    own += K.block<6, 6>(0, 0);
    for (int r = 0; r < 6; ++r) {
      double s = 0;
      for (int c = 0; c < 6; ++c) s += std::abs(K(r, 6 + c)) * sb[c];
      cross[r] += s * sa[r];
    }
  }
  /// Largest row bound on omega^2.
  [[nodiscard]] double bound(const Eigen::Matrix<double, 6, 1>& sa) const {
    double best = 0;
    for (int r = 0; r < 6; ++r) {
      double s = 0;
      for (int c = 0; c < 6; ++c) s += std::abs(own(r, c)) * sa[c];
      best = std::max(best, s * sa[r] + cross[r]);
    }
    return best;
  }
};

/// Inverse square roots of (m, m, m, I, I, I).
inline Eigen::Matrix<double, 6, 1> mass_scales(double inv_mass, double inv_inertia) {
  Eigen::Matrix<double, 6, 1> s;
  const double a = std::sqrt(inv_mass), b = std::sqrt(inv_inertia);
  s << a, a, a, b, b, b;
  return s;
}

/// dt_crit from a bound on omega^2 and a damping ratio.
inline double critical_step(double omega2, double zeta = 0) {
  if (!(omega2 > 0)) return std::numeric_limits<double>::infinity();
  return 2.0 / std::sqrt(omega2) * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

}  // namespace icedem
