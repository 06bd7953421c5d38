#pragma once
// The broadphase slot: the half neighbour list every broadphase fills, its contract, and the
// null policy.
#include <concepts>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/types.hpp"

namespace icedem {

/// Half neighbour list in CSR form: the partners of i are nbr[offset[i] .. offset[i+1]), all > i,
/// ascending.
struct NeighborList {
  std::vector<index_t> offset{0};
  std::vector<index_t> nbr;
  [[nodiscard]] index_t rows() const noexcept { return static_cast<index_t>(offset.size()) - 1; }
  [[nodiscard]] std::size_t pairs() const noexcept { return nbr.size(); }
  bool operator==(const NeighborList&) const = default;
};

namespace detail {
template <class S>
void require_finite_positions(const Mat3X<S>& x) {
  for (Eigen::Index i = 0; i < x.cols(); ++i)
    if (!x.col(i).allFinite())
      throw SimulationError("broadphase: particle index " + std::to_string(i) +
                            " has a non-finite position");
}
}  // namespace detail

/// Broadphase contract: fill a NeighborList with every pair i < j whose centre distance is
/// below r_i + r_j + skin.
template <class B, class S>
concept BroadphaseFor = requires(B& b, const Mat3X<S>& x, const ArrayX<S>& r, S skin,
                                 NeighborList& out) {
  {b.build(x, r, skin, out)};
  { B::finds_pairs } -> std::convertible_to<bool>;
};

/// No pair search: for scenes without particle-particle contacts.
struct NoBroadphase {
  static constexpr bool finds_pairs = false;
  template <class S>
  void build(const Mat3X<S>& x, const ArrayX<S>&, S, NeighborList& out) const {
    out.offset.assign(static_cast<std::size_t>(x.cols()) + 1, 0);
    out.nbr.clear();
  }
};

static_assert(BroadphaseFor<NoBroadphase, double>);

}  // namespace icedem
