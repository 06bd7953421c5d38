#pragma once
// Ice-load analysis of a structure's force history: statistics, breaking-event peaks, the
// dominant breaking frequency, and the sizes of broken ice pieces from the bond network.
//
// Peak detection (documented for comparison with measurements): the series is smoothed by a
// centred moving average of width `smooth_s`; a breaking event is a local maximum of the smoothed
// series whose prominence -- its height above the higher of the two minima that separate it from
// higher neighbours (the topographic definition) -- is at least `min_prominence` times the
// series' maximum, and peaks closer than `min_separation_s` keep only the higher one. The event's
// load is the maximum of the raw series within half a smoothing window of the smoothed peak.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "../bond/crack_log.hpp"
#include "../core/error.hpp"
#include "../core/types.hpp"

namespace icedem::load {

struct PeakOptions {
  double smooth_s = 0.02;         ///< moving-average width [s]
  double min_prominence = 0.25;   ///< fraction of the series maximum
  double min_separation_s = 0.1;  ///< [s]
  double skip_s = 0.0;            ///< ignore the first part of the record (first contact) [s]
};

struct Peak {
  double time, value;
};

/// Summary of one load component.
struct LoadStats {
  double max = 0, mean = 0, stddev = 0;
  std::vector<Peak> peaks;
  double mean_peak = 0;           ///< mean of the event peaks (0 if none)
  double mean_period = 0;         ///< mean interval between event peaks [s] (0 if < 2 peaks)
  double frequency_peaks = 0;     ///< 1 / mean_period [Hz]
  double frequency_spectrum = 0;  ///< dominant frequency of the (mean-removed) spectrum [Hz]
};

namespace detail {
inline std::vector<double> moving_average(const std::vector<double>& y, std::size_t w) {
  const std::size_t n = y.size();
  std::vector<double> out(n, 0.0), c(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) c[i + 1] = c[i] + y[i];
  const std::size_t h = w / 2;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i >= h ? i - h : 0, b = std::min(n, i + h + 1);
    out[i] = (c[b] - c[a]) / static_cast<double>(b - a);
  }
  return out;
}
}  // namespace detail

/// Event peaks of a sampled series (t ascending, uniform or not).
inline std::vector<Peak> find_peaks(const std::vector<double>& t, const std::vector<double>& y,
                                    const PeakOptions& o = {}) {
  if (t.size() != y.size()) throw InputError("find_peaks: time and value series differ in length");
  const std::size_t n = y.size();
  if (n < 3) return {};
  require(o.smooth_s >= 0 && std::isfinite(o.smooth_s), "peak smooth_s", o.smooth_s, ">= 0");
  require(o.min_prominence >= 0 && o.min_prominence <= 1, "peak min_prominence", o.min_prominence,
          "in [0, 1]");
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  const auto w =
      static_cast<std::size_t>(std::max(1.0, std::round(o.smooth_s / std::max(dt, 1e-300))));
  const auto s = detail::moving_average(y, w);
  const double ymax = *std::max_element(y.begin(), y.end());
  const double need = o.min_prominence * ymax;
  std::vector<std::size_t> cand;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (t[i] < t.front() + o.skip_s) continue;
    if (s[i] > s[i - 1] && s[i] >= s[i + 1]) cand.push_back(i);
  }
  std::vector<Peak> peaks;
  std::vector<std::size_t> kept;
  for (std::size_t c : cand) {
    // prominence: walk left and right until a higher value; the lowest point on each side
    double lmin = s[c], rmin = s[c];
    std::size_t l = c;
    while (l > 0 && s[l - 1] <= s[c]) lmin = std::min(lmin, s[--l]);
    std::size_t r = c;
    while (r + 1 < n && s[r + 1] <= s[c]) rmin = std::min(rmin, s[++r]);
    const double prom = s[c] - std::max(lmin, rmin);
    if (prom < need) continue;
    kept.push_back(c);
  }
  // separation: keep the higher of two close peaks
  std::vector<std::size_t> sel;
  for (std::size_t c : kept) {
    if (!sel.empty() && t[c] - t[sel.back()] < o.min_separation_s) {
      if (s[c] > s[sel.back()]) sel.back() = c;
      continue;
    }
    sel.push_back(c);
  }
  const std::size_t h = w / 2 + 1;
  for (std::size_t c : sel) {
    const std::size_t a = c >= h ? c - h : 0, b = std::min(n - 1, c + h);
    std::size_t arg = a;
    for (std::size_t i = a; i <= b; ++i)
      if (y[i] > y[arg]) arg = i;
    peaks.push_back({t[arg], y[arg]});
  }
  return peaks;
}

/// Dominant frequency of y(t) (uniform sampling assumed) by a direct DFT of the mean-removed
/// series over frequencies up to fmax, on a grid fine enough to resolve 1 / (4 T).
inline double dominant_frequency(const std::vector<double>& t, const std::vector<double>& y,
                                 double fmin, double fmax) {
  const std::size_t n = y.size();
  if (n < 4) return 0;
  const double T = t.back() - t.front();
  if (!(T > 0) || !(fmax > fmin)) return 0;
  const double mean = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(n);
  const double df = 1.0 / (4.0 * T);
  double best = 0, arg = 0;
  for (double f = std::max(fmin, df); f <= fmax; f += df) {
    double re = 0, im = 0;
    const double w = 2 * pi * f;
    for (std::size_t i = 0; i < n; ++i) {
      re += (y[i] - mean) * std::cos(w * t[i]);
      im += (y[i] - mean) * std::sin(w * t[i]);
    }
    const double p = re * re + im * im;
    if (p > best) best = p, arg = f;
  }
  return arg;
}

/// Statistics of a load record. fmax bounds the spectral search (e.g. 10 v / h).
inline LoadStats analyse(const std::vector<double>& t, const std::vector<double>& y,
                         const PeakOptions& o, double fmin, double fmax) {
  LoadStats s;
  const std::size_t n = y.size();
  if (n == 0) return s;
  s.max = *std::max_element(y.begin(), y.end());
  s.mean = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(n);
  double v = 0;
  for (double x : y) v += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(v / static_cast<double>(n));
  s.peaks = find_peaks(t, y, o);
  if (!s.peaks.empty()) {
    double m = 0;
    for (const auto& p : s.peaks) m += p.value;
    s.mean_peak = m / static_cast<double>(s.peaks.size());
  }
  if (s.peaks.size() >= 2) {
    s.mean_period =
        (s.peaks.back().time - s.peaks.front().time) / static_cast<double>(s.peaks.size() - 1);
    s.frequency_peaks = 1.0 / s.mean_period;
  }
  s.frequency_spectrum = dominant_frequency(t, y, fmin, fmax);
  return s;
}

/// The breaking-cycle settings of a sheet of thickness h drifting at v: smoothing 0.05 h / v
/// (>= 10 ms), events at least 0.5 h / v apart (faster than v / (2 h) is not a bending cycle),
/// prominence 0.25 of the max.
inline PeakOptions breaking_cycle_options(double h, double v) {
  PeakOptions po;
  po.smooth_s = std::max(0.01, 0.05 * h / v);
  po.min_separation_s = 0.5 * h / v;
  po.min_prominence = 0.25;
  return po;
}

/// analyse() of y(t) over t >= t_from with the breaking-cycle settings of (h, v) and the
/// spectral band 0.02 v / h .. 10 v / h; abs_value: |y| (the vertical load on an upward cone is
/// downward). Empty statistics when fewer than 3 samples remain.
inline LoadStats analyse_breaking(const std::vector<double>& t, const std::vector<double>& y,
                                  double t_from, double h, double v, bool abs_value = false) {
  std::vector<double> ti, yi;
  for (std::size_t k = 0; k < t.size() && k < y.size(); ++k)
    if (t[k] >= t_from) ti.push_back(t[k]), yi.push_back(abs_value ? std::abs(y[k]) : y[k]);
  if (ti.size() < 3) return {};  // nothing to analyse (the ice never got there)
  return analyse(ti, yi, breaking_cycle_options(h, v), 0.2 * v / (10 * h), 10 * v / h);
}

/// The bond breaks of one breaking event, by mode.
struct EventModes {
  std::size_t tensile = 0, shear = 0;
};
/// How each breaking event failed: the breaks (crack log, commit order) within window_s of the
/// event's peak time and at least r_min horizontally from the structure's vertical axis through
/// (x0, y0), counted by mode per event. The load of a bending event drops when the circumferential
/// crack forms, so the breaks about the peak are the ones that end it; r_min leaves out the local
/// crushing at the waterline and the rubble on the cone face, which break in every cycle whatever
/// ends it. A break within the windows of two peaks counts for both (it cannot happen with the
/// breaking-cycle settings: their peaks are 0.5 h / v apart, ten smoothing widths).
inline std::vector<EventModes> event_failure_modes(const std::vector<CrackEvent>& cracks,
                                                   const std::vector<Peak>& peaks, double window_s,
                                                   double x0, double y0, double r_min) {
  require_non_negative("event window [s]", window_s);
  require_non_negative("event r_min [m]", r_min);
  require_finite("event axis x0 [m]", x0);
  require_finite("event axis y0 [m]", y0);
  for (std::size_t k = 1; k < peaks.size(); ++k)
    if (!(peaks[k].time >= peaks[k - 1].time))
      throw InputError("event_failure_modes: peak times not ascending at " + std::to_string(k));
  std::vector<EventModes> out(peaks.size());
  for (const CrackEvent& c : cracks) {
    if (c.mode != BreakMode::tensile && c.mode != BreakMode::shear) continue;
    if (std::hypot(c.position.x() - x0, c.position.y() - y0) < r_min) continue;
    auto it = std::lower_bound(peaks.begin(), peaks.end(), c.time - window_s,
                               [](const Peak& p, double t) { return p.time < t; });
    for (; it != peaks.end() && it->time <= c.time + window_s; ++it) {
      auto& m = out[static_cast<std::size_t>(it - peaks.begin())];
      ++(c.mode == BreakMode::tensile ? m.tensile : m.shear);
    }
  }
  return out;
}

/// Sizes (particle counts) of the pieces the intact bonds hold together, largest first.
inline std::vector<index_t> piece_sizes(index_t n, const std::vector<index_t>& a,
                                        const std::vector<index_t>& b,
                                        const std::vector<std::uint8_t>& intact) {
  std::vector<index_t> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](index_t x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  };
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!intact[k]) continue;
    const index_t ra = find(a[k]), rb = find(b[k]);
    if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  std::vector<index_t> count(static_cast<std::size_t>(n), 0);
  for (index_t i = 0; i < n; ++i) ++count[static_cast<std::size_t>(find(i))];
  std::vector<index_t> sizes;
  for (index_t c : count)
    if (c > 0) sizes.push_back(c);
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  return sizes;
}

/// Broken pieces of two or more spheres and their mean size.
struct Pieces {
  std::size_t count = 0;
  double mean_size_m = 0;  ///< square root of the mean plan area
};
/// The pieces of a sheet of `layers` spheres of diameter d through its thickness: the mean
/// sphere count of a piece over the layers is its plan area in d^2.
inline Pieces broken_pieces(index_t n, const std::vector<index_t>& a, const std::vector<index_t>& b,
                            const std::vector<std::uint8_t>& intact, double layers, double d) {
  const auto sizes = piece_sizes(n, a, b, intact);
  double mean = 0;
  Pieces p;
  for (std::size_t k = 1; k < sizes.size(); ++k)
    if (sizes[k] >= 2) mean += sizes[k], ++p.count;
  if (p.count) mean /= static_cast<double>(p.count);
  p.mean_size_m = p.count ? std::sqrt(mean / std::max(1.0, layers)) * d : 0.0;
  return p;
}

}  // namespace icedem::load
