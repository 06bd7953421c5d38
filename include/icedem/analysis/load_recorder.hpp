#pragma once
// LoadRecorder: the load histories of chosen structures. The raw contact force rings at the
// contact frequency, so each row is the mean of force and moment over a group of steps; one CSV
// per structure (time, force x/y/z, moment about y, contacts, bonds broken) and the series in
// memory for the analysis.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include "../core/types.hpp"
#include "../io/csv.hpp"

namespace icedem::load {

class LoadRecorder {
 public:
  /// One CSV per structure index (csv[k] for structures[k]); an empty path writes none.
  LoadRecorder(std::vector<std::size_t> structures, const std::vector<std::filesystem::path>& csv)
      : ids_(std::move(structures)), series_(ids_.size()), acc_(ids_.size(), Acc{}) {
    for (const auto& p : csv) {
      if (p.empty()) {
        csv_.emplace_back();
        continue;
      }
      csv_.push_back(
          std::make_unique<io::CsvWriter>(p, std::vector<io::Column>{{"time", "s"},
                                                                     {"force_x", "N"},
                                                                     {"force_y", "N"},
                                                                     {"force_z", "N"},
                                                                     {"moment_y", "N m"},
                                                                     {"contacts", "-"},
                                                                     {"bonds_broken", "-"}}));
    }
    csv_.resize(ids_.size());
  }
  /// Adds this step's loads (call after every step).
  template <class Sim>
  void accumulate(const Sim& sim) {
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      const auto& c = sim.structure(ids_[k]);
      acc_[k].f += c.force.template cast<double>();
      acc_[k].my += static_cast<double>(c.moment.y());
    }
    ++n_;
  }
  /// Closes the step group: one row per structure.
  template <class Sim>
  void sample(const Sim& sim) {
    if (n_ == 0) return;
    const auto n = static_cast<double>(n_);  // (divided, not times 1 / n)
    t_.push_back(sim.time());
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      const Vec3<double> f = acc_[k].f / n;
      const auto& c = sim.structure(ids_[k]);
      if (csv_[k])
        csv_[k]->row({sim.time(), f.x(), f.y(), f.z(), acc_[k].my / n,
                      static_cast<double>(c.contacts), static_cast<double>(sim.cracks().size())});
      series_[k].fx.push_back(f.x());
      series_[k].fy.push_back(f.y());
      series_[k].fz.push_back(f.z());
      acc_[k] = Acc{};
    }
    n_ = 0;
  }
  void close() {
    for (auto& c : csv_)
      if (c) c->close();
  }
  struct Series {
    std::vector<double> fx, fy, fz;
  };
  [[nodiscard]] const std::vector<double>& time() const { return t_; }
  [[nodiscard]] const Series& series(std::size_t k) const { return series_.at(k); }
  [[nodiscard]] std::size_t size() const { return ids_.size(); }

 private:
  struct Acc {
    Vec3<double> f = Vec3<double>::Zero();
    double my = 0;
  };
  std::vector<std::size_t> ids_;
  std::vector<std::unique_ptr<io::CsvWriter>> csv_;
  std::vector<double> t_;
  std::vector<Series> series_;
  std::vector<Acc> acc_;
  std::int64_t n_ = 0;
};

}  // namespace icedem::load
