#pragma once
// Broadphase: candidate pairs of spheres closer than r_i + r_j + skin.
//
// Both implementations fill the same half neighbour list (CSR by the lower index i; every row
// sorted by j > i), so they are interchangeable and BruteForce is the reference twin of CellList.
#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/types.hpp"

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
/// the box would need more than max(8 N, 4096) cells, e.g. after particles fly apart).
class CellList {
 public:
  static constexpr bool finds_pairs = true;

  template <class S>
  void build(const Mat3X<S>& x, const ArrayX<S>& r, S skin, NeighborList& out) {
    detail::require_finite_positions(x);
    const index_t n = static_cast<index_t>(x.cols());
    out.offset.assign(static_cast<std::size_t>(n) + 1, 0);
    out.nbr.clear();
    if (n < 2) return;
    bin(x, r, skin);
    // pass 1: count partners per row; pass 2: fill. Each row is independent, so the result is
    // the same for any thread count.
    row_count_.assign(static_cast<std::size_t>(n), 0);
    ICEDEM_OMP_FOR(n)
    for (index_t i = 0; i < n; ++i) {
      index_t c = 0;
      visit(x, r, skin, i, [&](index_t) { ++c; });
      row_count_[static_cast<std::size_t>(i)] = c;
    }
    for (index_t i = 0; i < n; ++i)
      out.offset[static_cast<std::size_t>(i) + 1] =
          out.offset[static_cast<std::size_t>(i)] + row_count_[static_cast<std::size_t>(i)];
    out.nbr.resize(static_cast<std::size_t>(out.offset.back()));
    ICEDEM_OMP_FOR(n)
    for (index_t i = 0; i < n; ++i) {
      auto* row = out.nbr.data() + out.offset[static_cast<std::size_t>(i)];
      index_t c = 0;
      visit(x, r, skin, i, [&](index_t j) { row[c++] = j; });
      std::sort(row, row + c);
    }
  }

  /// Number of cells of the last build (for reports and tests).
  [[nodiscard]] std::int64_t cells() const noexcept { return ncell_; }
  /// Sorted particle order by cell of the last build (a space-filling order for reordering).
  [[nodiscard]] const std::vector<index_t>& cell_order() const noexcept { return sorted_; }

 private:
  template <class S>
  void bin(const Mat3X<S>& x, const ArrayX<S>& r, S skin) {
    const index_t n = static_cast<index_t>(x.cols());
    const Vec3<S> lo = x.rowwise().minCoeff();
    const Vec3<S> hi = x.rowwise().maxCoeff();
    double h = 2.0 * static_cast<double>(r.maxCoeff()) + static_cast<double>(skin);
    const double limit = std::max(8.0 * n, 4096.0);
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(static_cast<double>(hi[k]) - static_cast<double>(lo[k])) ||
          !std::isfinite(h) || !(h > 0))
        throw SimulationError("cell list: particles span " +
                              std::to_string(static_cast<double>(hi[k]) -
                                             static_cast<double>(lo[k])) +
                              " m with a cell of " + std::to_string(h) +
                              " m: the domain cannot be binned");
    for (;;) {
      // count in double first: an extent of many cells must not overflow the integer dims
      double cells = 1, dk[3];
      for (int k = 0; k < 3; ++k) {
        dk[k] = std::floor((static_cast<double>(hi[k]) - static_cast<double>(lo[k])) / h) + 1;
        cells *= dk[k];
      }
      if (cells <= limit) {
        for (int k = 0; k < 3; ++k) dim_[k] = static_cast<std::int64_t>(dk[k]);
        break;
      }
      h *= 1.5;
    }
    h_ = h;
    for (int k = 0; k < 3; ++k) lo_[k] = static_cast<double>(lo[k]);
    ncell_ = dim_[0] * dim_[1] * dim_[2];
    cell_of_.resize(static_cast<std::size_t>(n));
    start_.assign(static_cast<std::size_t>(ncell_) + 1, 0);
    for (index_t i = 0; i < n; ++i) {
      const std::int64_t c = cell_index(x.col(i));
      cell_of_[static_cast<std::size_t>(i)] = c;
      ++start_[static_cast<std::size_t>(c) + 1];
    }
    for (std::int64_t c = 0; c < ncell_; ++c)
      start_[static_cast<std::size_t>(c) + 1] += start_[static_cast<std::size_t>(c)];
    sorted_.resize(static_cast<std::size_t>(n));
    fill_ = start_;
    for (index_t i = 0; i < n; ++i)
      sorted_[static_cast<std::size_t>(
          fill_[static_cast<std::size_t>(cell_of_[static_cast<std::size_t>(i)])]++)] = i;
  }

  std::int64_t coord(double v, int k) const {
    auto c = static_cast<std::int64_t>((v - lo_[k]) / h_);
    return std::clamp<std::int64_t>(c, 0, dim_[k] - 1);
  }
  template <class V>
  std::int64_t cell_index(const V& p) const {
    return (coord(static_cast<double>(p[2]), 2) * dim_[1] + coord(static_cast<double>(p[1]), 1)) *
               dim_[0] +
           coord(static_cast<double>(p[0]), 0);
  }

  template <class S, class F>
  void visit(const Mat3X<S>& x, const ArrayX<S>& r, S skin, index_t i, F&& emit) const {
    const auto xi = x.col(i);
    std::int64_t c[3];
    for (int k = 0; k < 3; ++k) c[k] = coord(static_cast<double>(xi[k]), k);
    for (std::int64_t cz = std::max<std::int64_t>(c[2] - 1, 0);
         cz <= std::min(c[2] + 1, dim_[2] - 1); ++cz)
      for (std::int64_t cy = std::max<std::int64_t>(c[1] - 1, 0);
           cy <= std::min(c[1] + 1, dim_[1] - 1); ++cy)
        for (std::int64_t cx = std::max<std::int64_t>(c[0] - 1, 0);
             cx <= std::min(c[0] + 1, dim_[0] - 1); ++cx) {
          const auto cell = static_cast<std::size_t>((cz * dim_[1] + cy) * dim_[0] + cx);
          for (index_t s = start_[cell]; s < start_[cell + 1]; ++s) {
            const index_t j = sorted_[static_cast<std::size_t>(s)];
            if (j <= i) continue;
            const S cut = r[i] + r[j] + skin;
            if ((x.col(j) - xi).squaredNorm() < cut * cut) emit(j);
          }
        }
  }

  double h_ = 1, lo_[3] = {0, 0, 0};
  std::int64_t dim_[3] = {1, 1, 1}, ncell_ = 0;
  std::vector<std::int64_t> cell_of_;
  std::vector<index_t> start_, fill_, sorted_, row_count_;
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

static_assert(BroadphaseFor<BruteForce, double>);
static_assert(BroadphaseFor<CellList, double>);
static_assert(BroadphaseFor<NoBroadphase, double>);

}  // namespace icedem
