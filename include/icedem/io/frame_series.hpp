#pragma once
// FrameSeries: a simulation as a ParaView time series. Every `every` steps one particle frame
// (id, radius, velocity, intact bonds, broken fraction) and one bond frame (lines, intact flag)
// go to <dir>/vtk/particles_<step>.vtp and <dir>/vtk/bonds_<step>.vtp, listed in
// <dir>/particles.pvd and <dir>/bonds.pvd. Frames are named by step, so a restarted run writes
// new files; the collections of a resumed series keep the earlier run's frames before the
// restart time. Every file is written atomically.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "vtk.hpp"

namespace icedem::io {

template <class Sim>
class FrameSeries {
 public:
  /// every <= 0: no frames. resume: continue the collections in dir (a restarted run).
  FrameSeries(std::filesystem::path dir, std::int64_t every, const Sim& sim, bool resume = false)
      : dir_(std::move(dir)),
        every_(every),
        pp_(resume ? PvdCollection::resume(dir_ / "particles.pvd", sim.time())
                   : PvdCollection(dir_ / "particles.pvd")),
        pb_(resume ? PvdCollection::resume(dir_ / "bonds.pvd", sim.time())
                   : PvdCollection(dir_ / "bonds.pvd")) {
    if (every_ <= 0) return;
    // bonds per particle at bonding: the whole bond list, broken bonds included
    const auto& b = sim.bonds();
    total_.assign(static_cast<std::size_t>(sim.particles().size()), 0);
    if constexpr (Sim::bonded)
      for (std::size_t k = 0; k < b.a.size(); ++k)
        ++total_[static_cast<std::size_t>(b.a[k])], ++total_[static_cast<std::size_t>(b.b[k])];
  }
  /// Writes a frame when the step is a multiple of `every` (or when forced), once per step.
  void maybe(const Sim& sim, bool force = false) {
    if (every_ <= 0) return;
    if (!force && sim.steps() % every_ != 0) return;
    if (sim.steps() == last_) return;
    last_ = sim.steps();
    char name[64];
    std::snprintf(name, sizeof name, "%09lld", static_cast<long long>(sim.steps()));
    const auto counts = sim.intact_bond_counts();
    auto pd = particle_frame(sim.particles(), counts);
    VtkArray bf{"broken_fraction", 1, {}};
    bf.values.reserve(counts.size());
    for (std::size_t i = 0; i < counts.size(); ++i)
      bf.values.push_back(i < total_.size() && total_[i] > 0
                              ? 1.0 - static_cast<double>(counts[i]) / total_[i]
                              : 0.0);
    pd.point_data.push_back(std::move(bf));
    const std::string pf = std::string("vtk/particles_") + name + ".vtp";
    pd.write(dir_ / pf);
    pp_.add(sim.time(), pf);
    if constexpr (Sim::bonded) {
      const auto& bs = sim.bonds();
      std::vector<double> intact(bs.intact.begin(), bs.intact.end());
      const std::string bfile = std::string("vtk/bonds_") + name + ".vtp";
      bond_frame(sim.particles(), bs.a, bs.b, intact, "intact").write(dir_ / bfile);
      pb_.add(sim.time(), bfile);
    }
  }
  [[nodiscard]] std::size_t frames() const { return pp_.size(); }

 private:
  std::filesystem::path dir_;
  std::int64_t every_;
  PvdCollection pp_, pb_;
  std::vector<int> total_;
  std::int64_t last_ = -1;
};

}  // namespace icedem::io
