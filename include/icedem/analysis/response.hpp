#pragma once
// The response of a compliant mount (geometry/mount.hpp): ResponseRecorder samples its
// displacement, velocity and acceleration (x and y) at the load recorder's samples, one CSV and
// the series in memory; analyse_response gives the amplitude, the dominant response frequency,
// the amplitude spectrum and the dynamic amplification.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/types.hpp"
#include "../io/csv.hpp"
#include "../io/record_bytes.hpp"

namespace icedem::load {

class ResponseRecorder {
 public:
  static constexpr int channels = 6;  ///< u_x, u_y, v_x, v_y, a_x, a_y
  /// Records mount `mount`; an empty path writes no CSV.
  ResponseRecorder(std::size_t mount, const std::filesystem::path& csv) : mount_(mount) {
    if (!csv.empty())
      csv_ = std::make_unique<io::CsvWriter>(csv,
                                             std::vector<io::Column>{{"time", "s"},
                                                                     {"displacement_x", "m"},
                                                                     {"displacement_y", "m"},
                                                                     {"velocity_x", "m/s"},
                                                                     {"velocity_y", "m/s"},
                                                                     {"acceleration_x", "m/s^2"},
                                                                     {"acceleration_y", "m/s^2"}});
  }
  /// One row: the mount's state now (call at the load recorder's samples).
  template <class Sim>
  void sample(const Sim& sim) {
    const auto& m = sim.mount(mount_);
    const double row[channels] = {static_cast<double>(m.u.x()), static_cast<double>(m.u.y()),
                                  static_cast<double>(m.v.x()), static_cast<double>(m.v.y()),
                                  static_cast<double>(m.a.x()), static_cast<double>(m.a.y())};
    t_.push_back(sim.time());
    for (int c = 0; c < channels; ++c) y_[c].push_back(row[c]);
    if (csv_) csv_->row({sim.time(), row[0], row[1], row[2], row[3], row[4], row[5]});
  }
  void close() {
    if (csv_) csv_->close();
  }
  [[nodiscard]] const std::vector<double>& time() const { return t_; }
  [[nodiscard]] const std::vector<double>& displacement_x() const { return y_[0]; }
  [[nodiscard]] const std::vector<double>& channel(int c) const {
    return y_.at(static_cast<std::size_t>(c));
  }

  /// The record so far as bytes a checkpoint can carry (restore() continues it).
  [[nodiscard]] std::string state() const {
    io::RecordWriter w;
    w.vec(t_);
    for (const auto& y : y_) w.vec(y);
    w.value(static_cast<std::uint64_t>(csv_ ? csv_->rows() : 0));
    w.bytes(csv_ ? csv_->body() : std::string());
    return w.str();
  }
  void restore(const std::string& b) {
    io::RecordReader r(b, "response recorder state");
    r.vec(t_);
    for (auto& y : y_) {
      r.vec(y);
      if (y.size() != t_.size()) r.fail("ragged channels");
    }
    std::uint64_t rows = 0, len = 0;
    r.value(rows);
    r.value(len);
    if (len != r.left()) r.fail("truncated");
    const std::string body = r.bytes(static_cast<std::size_t>(len));
    if (csv_) csv_->append_rows(body, rows);
  }

 private:
  std::size_t mount_;
  std::unique_ptr<io::CsvWriter> csv_;
  std::vector<double> t_;
  std::vector<std::vector<double>> y_ = std::vector<std::vector<double>>(channels);
};

/// One-sided amplitude spectrum of the mean-removed y(t) (uniform sampling assumed) by a direct
/// DFT at frequencies f (a sinusoid of amplitude A shows as A at its frequency).
inline std::vector<double> amplitude_spectrum(const std::vector<double>& t,
                                              const std::vector<double>& y,
                                              const std::vector<double>& f) {
  std::vector<double> a(f.size(), 0.0);
  const std::size_t n = y.size();
  if (n < 4) return a;
  const double mean = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(n);
  for (std::size_t k = 0; k < f.size(); ++k) {
    double re = 0, im = 0;
    const double w = 2 * pi * f[k];
    for (std::size_t i = 0; i < n; ++i) {
      re += (y[i] - mean) * std::cos(w * t[i]);
      im += (y[i] - mean) * std::sin(w * t[i]);
    }
    a[k] = 2 * std::hypot(re, im) / static_cast<double>(n);
  }
  return a;
}

/// What a mount's response record says (from t_from on).
struct ResponseStats {
  std::size_t samples = 0;           ///< analysed (fewer than 4: no statistics, all zero)
  double max = 0, min = 0;           ///< of the displacement [m]
  double amplitude = 0;              ///< half the peak-to-peak displacement [m]
  double rms = 0;                    ///< of the mean-removed displacement [m]
  double dominant_frequency = 0;     ///< peak of the amplitude spectrum [Hz]
  double dynamic_amplification = 0;  ///< k max|u| / max|F|: 1 when the structure follows the load
  std::vector<double> frequency, spectrum;  ///< the amplitude spectrum [Hz], [m]
};

/// The displacement record u(t) of a mount of stiffness k under loads whose largest magnitude
/// is f_max, from t_from on; the spectrum on a grid of 1 / (4 T) up to f_top.
inline ResponseStats analyse_response(const std::vector<double>& t, const std::vector<double>& u,
                                      double t_from, double k, double f_max, double f_top) {
  require_positive("analyse_response: stiffness [N/m]", k);
  require_positive("analyse_response: highest frequency [Hz]", f_top);
  ResponseStats s;
  std::vector<double> tt, uu;
  for (std::size_t i = 0; i < t.size() && i < u.size(); ++i)
    if (t[i] >= t_from) tt.push_back(t[i]), uu.push_back(u[i]);
  if (uu.size() < 4) return s;
  s.samples = uu.size();
  const auto [lo, hi] = std::minmax_element(uu.begin(), uu.end());
  s.min = *lo, s.max = *hi;
  s.amplitude = 0.5 * (s.max - s.min);
  const double mean = std::accumulate(uu.begin(), uu.end(), 0.0) / static_cast<double>(uu.size());
  double ss = 0;
  for (const double x : uu) ss += (x - mean) * (x - mean);
  s.rms = std::sqrt(ss / static_cast<double>(uu.size()));
  if (f_max > 0) s.dynamic_amplification = k * std::max(std::abs(s.max), std::abs(s.min)) / f_max;
  const double T = tt.back() - tt.front();
  if (!(T > 0)) return s;
  const double df = 1.0 / (4.0 * T);
  for (double f = df; f <= f_top; f += df) s.frequency.push_back(f);
  s.spectrum = amplitude_spectrum(tt, uu, s.frequency);
  const auto best = std::max_element(s.spectrum.begin(), s.spectrum.end());
  if (best != s.spectrum.end() && *best > 0)
    s.dominant_frequency = s.frequency[static_cast<std::size_t>(best - s.spectrum.begin())];
  return s;
}

}  // namespace icedem::load
