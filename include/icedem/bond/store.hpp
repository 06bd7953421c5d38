#pragma once
// BondStore: the per-bond state of the parallel bond, structure of arrays aligned with the bond
// list. Its field list (core/fields.hpp) serves resize, the state hash, the checkpoint and the
// memory report alike.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "../core/fields.hpp"
#include "../core/types.hpp"
#include "kernel.hpp"

namespace icedem {

/// Structure-of-arrays state of all parallel bonds. The bond list itself (a, b, intact) is what
/// every bond model's store has (bond/concept.hpp); the rest is this model's.
template <class S>
struct BondStore {
  std::vector<index_t> a, b;         ///< particle indices (a < b)
  ArrayX<S> L0, rbar, knbar, ksbar;  ///< length at bonding, bond radius, per-area stiffnesses
  Mat3X<S> n_prev;                   ///< unit normal of the last update
  ArrayX<S> fn;                      ///< normal force (tension > 0) [N]
  Mat3X<S> fs, mb;                   ///< shear force [N], bending moment [N m]
  ArrayX<S> mt;                      ///< twisting moment [N m]
  std::vector<std::uint8_t> intact;  ///< 1 while the bond holds
  ArrayX<S> scale_n, scale_s;        ///< strength scales (empty: all 1)

  [[nodiscard]] index_t size() const noexcept { return static_cast<index_t>(a.size()); }
  [[nodiscard]] index_t count_intact() const {
    return static_cast<index_t>(std::count(intact.begin(), intact.end(), std::uint8_t{1}));
  }
  [[nodiscard]] BondLoads<S> loads(index_t k) const { return {fn[k], fs.col(k), mt[k], mb.col(k)}; }
  [[nodiscard]] std::size_t bytes() const noexcept { return field::bytes(*this); }

  /// The field list. The state hash mixes fn, fs, mb, mt and intact in this order.
  template <class Self, class V>
  static void fields(Self& s, V&& visit) {
    visit("bond ends a", s.a, field::none);
    visit("bond ends b", s.b, field::none);
    visit("bond reference length", s.L0, field::positive);
    visit("bond radius", s.rbar, field::positive);
    visit("bond normal stiffness", s.knbar, field::positive);
    visit("bond shear stiffness", s.ksbar, field::positive);
    visit("bond normal", s.n_prev, field::none);
    visit("bond normal force", s.fn, field::state);
    visit("bond shear force", s.fs, field::state);
    visit("bond bending moment", s.mb, field::state);
    visit("bond twisting moment", s.mt, field::state);
    visit("bond intact flags", s.intact, field::state);
    visit("bond strength scales n", s.scale_n, field::optional);
    visit("bond strength scales s", s.scale_s, field::optional);
  }
  /// What the field checks cannot see: both strength scales or neither.
  [[nodiscard]] const char* inconsistency() const {
    return scale_n.size() != scale_s.size() ? "strength scales of different lengths" : nullptr;
  }
};

}  // namespace icedem
