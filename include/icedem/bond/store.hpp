#pragma once
// BondStore: the per-bond state of the parallel bond, structure of arrays aligned with the bond
// list. Its field list (core/fields.hpp) serves resize, the state hash, the checkpoint and the
// memory report alike. The loads and the last normal may be kept in a narrower type T than the
// simulation's scalar S (mixed precision: float loads beside double positions, 44 B per bond
// less); the reference length, the section and the strength scales stay in S.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../core/fields.hpp"
#include "../core/types.hpp"
#include "kernel.hpp"

namespace icedem {

/// Structure-of-arrays state of all parallel bonds. The bond list itself (a, b, intact) is what
/// every bond model's store has (bond/concept.hpp); the rest is this model's. T: the type of the
/// loads and the last normal (S, or float beside a double S).
template <class S, class T = S>
struct BondStore {
  static_assert(sizeof(T) <= sizeof(S), "BondStore: the bond state type is not wider than S");
  using state_scalar = T;
  std::vector<index_t> a, b;  ///< particle indices (a < b)
  ArrayX<S> L0;               ///< length at bonding
  /// Bond radius and per-area stiffnesses, per bond; empty while every bond has the same ones
  /// (a monodisperse packing), which `shared` then holds: 24 B per bond less.
  ArrayX<S> rbar, knbar, ksbar;
  std::array<S, 3> shared{};         ///< rbar, knbar, ksbar of every bond while those are empty
  Mat3X<T> n_prev;                   ///< unit normal of the last update
  ArrayX<T> fn;                      ///< normal force (tension > 0) [N]
  Mat3X<T> fs, mb;                   ///< shear force [N], bending moment [N m]
  ArrayX<T> mt;                      ///< twisting moment [N m]
  std::vector<std::uint8_t> intact;  ///< 1 while the bond holds
  ArrayX<S> scale_n, scale_s;        ///< strength scales (empty: all 1)

  [[nodiscard]] index_t size() const noexcept { return static_cast<index_t>(a.size()); }
  [[nodiscard]] bool per_bond_section() const noexcept { return rbar.size() > 0; }
  [[nodiscard]] S rbar_of(index_t k) const { return per_bond_section() ? rbar[k] : shared[0]; }
  [[nodiscard]] S knbar_of(index_t k) const { return per_bond_section() ? knbar[k] : shared[1]; }
  [[nodiscard]] S ksbar_of(index_t k) const { return per_bond_section() ? ksbar[k] : shared[2]; }
  /// Sets bond k's radius and stiffnesses (k < size(); the fields are sized): shared while
  /// they equal every other bond's, per bond from the first bond that differs.
  void set_section(index_t k, S r, S kn, S ks) {
    const index_t m = size();
    if (!per_bond_section()) {
      const bool first = m == 1 || shared[0] == S(0);
      if (first || (shared[0] == r && shared[1] == kn && shared[2] == ks)) {
        shared = {r, kn, ks};
        return;
      }
      rbar.setConstant(m, shared[0]);
      knbar.setConstant(m, shared[1]);
      ksbar.setConstant(m, shared[2]);
    } else if (rbar.size() < m) {
      const auto old = rbar.size();
      for (auto* f : {&rbar, &knbar, &ksbar}) f->conservativeResize(m);
      rbar.tail(m - old).setConstant(r);
      knbar.tail(m - old).setConstant(kn);
      ksbar.tail(m - old).setConstant(ks);
    }
    rbar[k] = r, knbar[k] = kn, ksbar[k] = ks;
  }
  [[nodiscard]] index_t count_intact() const {
    return static_cast<index_t>(std::count(intact.begin(), intact.end(), std::uint8_t{1}));
  }
  [[nodiscard]] BondLoads<S> loads(index_t k) const {
    return {static_cast<S>(fn[k]), fs.col(k).template cast<S>(), static_cast<S>(mt[k]),
            mb.col(k).template cast<S>()};
  }
  [[nodiscard]] std::size_t bytes() const noexcept { return field::bytes(*this) + sizeof(shared); }

  /// The field list. The state hash mixes fn, fs, mb, mt and intact in this order.
  template <class Self, class V>
  static void fields(Self& s, V&& visit) {
    visit("bond ends a", s.a, field::none);
    visit("bond ends b", s.b, field::none);
    visit("bond reference length", s.L0, field::positive);
    visit("bond radius", s.rbar, field::positive | field::optional);
    visit("bond normal stiffness", s.knbar, field::positive | field::optional);
    visit("bond shear stiffness", s.ksbar, field::positive | field::optional);
    visit("bond normal", s.n_prev, field::none);
    visit("bond normal force", s.fn, field::state);
    visit("bond shear force", s.fs, field::state);
    visit("bond bending moment", s.mb, field::state);
    visit("bond twisting moment", s.mt, field::state);
    visit("bond intact flags", s.intact, field::state);
    visit("bond strength scales n", s.scale_n, field::optional);
    visit("bond strength scales s", s.scale_s, field::optional);
  }
  /// What the field checks cannot see: both strength scales or neither; the three section
  /// fields all per bond or all shared, and the shared ones positive where they serve.
  [[nodiscard]] const char* inconsistency() const {
    if (scale_n.size() != scale_s.size()) return "strength scales of different lengths";
    if (rbar.size() != knbar.size() || rbar.size() != ksbar.size())
      return "bond radius and stiffnesses of different lengths";
    if (size() > 0 && !per_bond_section() &&
        !(shared[0] > S(0) && shared[1] > S(0) && shared[2] > S(0) && std::isfinite(shared[0]) &&
          std::isfinite(shared[1]) && std::isfinite(shared[2])))
      return "shared bond radius and stiffnesses not all finite and > 0";
    return nullptr;
  }
};

}  // namespace icedem
