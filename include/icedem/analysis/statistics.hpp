#pragma once
// Confidence intervals for reported loads (issue 15: every reported load carries a 95 %
// confidence interval over seeds and events): the Student t quantile, the t interval of a mean
// of independent values (event peaks, seeds), and batch means for the mean of an autocorrelated
// record (the load history between breaking events).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "../core/error.hpp"

namespace icedem::load {

/// The two-sided 95 % quantile of Student's t with `dof` degrees of freedom, t_{0.975, dof}:
/// a table for 1-30 (to 4 decimals, as printed in the standard tables), beyond it the
/// Cornish-Fisher expansion about z = 1.959964 to 1/dof^3 (error below 1e-4 from 31 on).
inline double student_t975(std::size_t dof) {
  require(dof >= 1, "student_t975 degrees of freedom", static_cast<double>(dof), ">= 1");
  static constexpr double table[30] = {
      12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
      2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
      2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof - 1 < 30) return table[dof - 1];  // (dof >= 1: checked above)
  const double z = 1.959963984540054, n = static_cast<double>(dof);
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
}

/// A mean and the half-width of its 95 % confidence interval (NaN when n < 2: no interval).
struct Interval {
  double mean = 0;
  double half_width = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
  [[nodiscard]] bool has_interval() const { return std::isfinite(half_width); }
};

/// The t interval of the mean of independent, roughly normal values: mean +- t_{0.975, n-1}
/// s / sqrt(n), s the sample standard deviation. Empty input: mean 0, n 0.
inline Interval mean_ci95(const std::vector<double>& x) {
  Interval r;
  r.n = x.size();
  if (x.empty()) return r;
  double m = 0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  r.mean = m;
  if (x.size() < 2) return r;
  double ss = 0;
  for (double v : x) ss += (v - m) * (v - m);
  const double s = std::sqrt(ss / static_cast<double>(x.size() - 1));
  r.half_width = student_t975(x.size() - 1) * s / std::sqrt(static_cast<double>(x.size()));
  return r;
}

/// Batch means of a sampled record y(t) from t0 on: the span [t0, t_end] cut into `blocks`
/// equal time blocks, the mean of each (samples with t in the block). A block as long as the
/// record's correlation time (a breaking period) or longer makes its means about independent,
/// so that mean_ci95 of them bounds the record's mean. Blocks without samples are left out.
inline std::vector<double> batch_means(const std::vector<double>& t, const std::vector<double>& y,
                                       double t0, std::size_t blocks) {
  if (t.size() != y.size()) throw InputError("batch_means: time and value series differ in length");
  require(blocks >= 1, "batch_means blocks", static_cast<double>(blocks), ">= 1");
  std::vector<double> out;
  if (t.empty() || !(t.back() > t0)) return out;
  const double span = (t.back() - t0) / static_cast<double>(blocks);
  std::vector<double> sum(blocks, 0.0);
  std::vector<std::size_t> count(blocks, 0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0) continue;
    auto k = static_cast<std::size_t>((t[i] - t0) / span);
    if (k >= blocks) k = blocks - 1;  // the last sample closes the last block
    sum[k] += y[i];
    ++count[k];
  }
  for (std::size_t k = 0; k < blocks; ++k)
    if (count[k] > 0) out.push_back(sum[k] / static_cast<double>(count[k]));
  return out;
}

/// The 95 % interval of a record's mean from t0 on by batch means over blocks at least
/// `correlation_s` long (at most `max_blocks`); fewer than 2 blocks give no interval.
inline Interval record_mean_ci95(const std::vector<double>& t, const std::vector<double>& y,
                                 double t0, double correlation_s, std::size_t max_blocks = 20) {
  require(correlation_s > 0 && std::isfinite(correlation_s), "record_mean_ci95 correlation time",
          correlation_s, "> 0");
  if (t.empty() || !(t.back() > t0)) return {};
  const double n = std::floor((t.back() - t0) / correlation_s);
  const auto blocks = static_cast<std::size_t>(std::clamp(n, 1.0, static_cast<double>(max_blocks)));
  return mean_ci95(batch_means(t, y, t0, blocks));
}

}  // namespace icedem::load
