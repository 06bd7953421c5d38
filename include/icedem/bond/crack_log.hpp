#pragma once
// The crack log: every bond break in commit order (time, place, pair, mode, dominant term).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "../core/types.hpp"
#include "breakage.hpp"

namespace icedem {

/// One break: when, where, between whom, how and how badly.
struct CrackEvent {
  double time;
  std::int64_t step;
  id_t id_a, id_b;
  Vec3<double> position;
  BreakMode mode;
  BreakTerm term;
  double ratio;   ///< stress / strength
  double energy;  ///< strain energy the bond held [J]
};

/// Every break in commit order, with counts per mode.
class CrackLog {
 public:
  void add(const CrackEvent& e) {
    events_.push_back(e);
    if (e.mode == BreakMode::tensile) ++tensile_;
    if (e.mode == BreakMode::shear) ++shear_;
  }
  [[nodiscard]] const std::vector<CrackEvent>& events() const noexcept { return events_; }
  [[nodiscard]] std::size_t size() const noexcept { return events_.size(); }
  [[nodiscard]] std::size_t tensile() const noexcept { return tensile_; }
  [[nodiscard]] std::size_t shear() const noexcept { return shear_; }
  [[nodiscard]] std::size_t count(BreakTerm t) const {
    return static_cast<std::size_t>(std::count_if(
        events_.begin(), events_.end(), [&](const CrackEvent& e) { return e.term == t; }));
  }
  void clear() { events_.clear(), tensile_ = shear_ = 0; }

 private:
  std::vector<CrackEvent> events_;
  std::size_t tensile_ = 0, shear_ = 0;
};

}  // namespace icedem
