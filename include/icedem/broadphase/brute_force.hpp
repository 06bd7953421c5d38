#pragma once
// BruteForce: the O(N^2) reference twin of the cell list (tests and tiny scenes).
#include <vector>

#include "neighbor_list.hpp"

namespace icedem {

/// O(N^2) reference: checks every pair. For tests and tiny scenes.
struct BruteForce {
  static constexpr bool finds_pairs = true;
  template <class S>
  void build(const Mat3X<S>& x, const ArrayX<S>& r, S skin, NeighborList& out) const {
    detail::require_finite_positions(x);
    const index_t n = static_cast<index_t>(x.cols());
    out.offset.assign(static_cast<std::size_t>(n) + 1, 0);
    out.nbr.clear();
    for (index_t i = 0; i < n; ++i) {
      for (index_t j = i + 1; j < n; ++j) {
        const S c = r[i] + r[j] + skin;
        if ((x.col(j) - x.col(i)).squaredNorm() < c * c) out.nbr.push_back(j);
      }
      out.offset[static_cast<std::size_t>(i) + 1] = static_cast<index_t>(out.nbr.size());
    }
  }
};

/// Linked cells on the bounding box of the particles; cell edge = 2 r_max + skin (enlarged when

static_assert(BroadphaseFor<BruteForce, double>);

}  // namespace icedem
