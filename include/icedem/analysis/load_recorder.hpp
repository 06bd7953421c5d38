#pragma once
// LoadRecorder: the load histories of chosen structures. The raw contact force rings at the
// contact frequency, so each row is the mean of force and moment over a group of steps; one CSV
// per structure (time, force x/y/z, moment about y, contacts, bonds broken) and the series in
// memory for the analysis.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/types.hpp"
#include "../io/csv.hpp"
#include "../io/record_bytes.hpp"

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
    sample(sim, sim.cracks().size());
  }
  /// sample() with the run's count of broken bonds given (a distributed run's: its ranks'
  /// Simulations each log only their part).
  template <class Sim>
  void sample(const Sim& sim, std::size_t broken) {
    if (n_ == 0) return;
    const auto n = static_cast<double>(n_);  // (divided, not times 1 / n)
    t_.push_back(sim.time());
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      const Vec3<double> f = acc_[k].f / n;
      const auto& c = sim.structure(ids_[k]);
      if (csv_[k])
        csv_[k]->row({sim.time(), f.x(), f.y(), f.z(), acc_[k].my / n,
                      static_cast<double>(c.contacts), static_cast<double>(broken)});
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
  /// Everything recorded so far (series, the open step group, the CSV rows), as bytes a
  /// checkpoint can carry; restore() of them continues the record as if it had never stopped.
  [[nodiscard]] std::string state() const {
    io::RecordWriter w;
    w.value(static_cast<std::uint64_t>(ids_.size()));
    w.value(n_);
    w.vec(t_);
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      w.vec(series_[i].fx), w.vec(series_[i].fy), w.vec(series_[i].fz);
      w.raw(acc_[i].f.data(), 3 * sizeof(double));
      w.value(acc_[i].my);
      w.value(static_cast<std::uint64_t>(csv_[i] ? csv_[i]->rows() : 0));
      w.bytes(csv_[i] ? csv_[i]->body() : std::string());
    }
    return w.str();
  }
  /// The record state() wrote (InputError if it does not fit this recorder).
  void restore(const std::string& b) {
    io::RecordReader r(b, "load recorder state");
    std::uint64_t k = 0;
    r.value(k);
    if (k != ids_.size())
      r.fail(std::to_string(k) + " structures, this one has " + std::to_string(ids_.size()));
    r.value(n_);
    r.vec(t_);
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      r.vec(series_[i].fx), r.vec(series_[i].fy), r.vec(series_[i].fz);
      r.raw(acc_[i].f.data(), 3 * sizeof(double));
      r.value(acc_[i].my);
      std::uint64_t rows = 0, len = 0;
      r.value(rows);
      r.value(len);
      if (len > r.left()) r.fail("truncated");
      const std::string body = r.bytes(static_cast<std::size_t>(len));
      if (csv_[i]) csv_[i]->append_rows(body, rows);
    }
    r.expect_end();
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
