#pragma once
// CellList: linked-cell broadphase, the candidate pairs of spheres closer than r_i + r_j + skin.
//
// It fills the same half neighbour list as BruteForce (CSR by the lower index i; every row
// sorted by j > i), so the two are interchangeable and BruteForce is its reference twin.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "../core/parallel.hpp"
#include "neighbor_list.hpp"
#if defined(_OPENMP)
#include <omp.h>
#endif

namespace icedem {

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
    // one pass: each thread takes a contiguous range of rows into its own buffer, and the
    // buffers are joined in row order, so the list is the same for any thread count
    int nt = 1;
#if defined(_OPENMP)
    nt = n >= parallel_threshold ? omp_get_max_threads() : 1;
#endif
    if (static_cast<int>(buf_.size()) < nt) buf_.resize(static_cast<std::size_t>(nt));
    row_count_.resize(static_cast<std::size_t>(n));
    int used = 1;
#if defined(_OPENMP)
#pragma omp parallel num_threads(nt) if (nt > 1)
#endif
    {
      int t = 0, tn = 1;
#if defined(_OPENMP)
      t = omp_get_thread_num(), tn = omp_get_num_threads();
#pragma omp single
      used = tn;
#endif
      const index_t i0 = row_begin(n, t, tn), i1 = row_begin(n, t + 1, tn);
      auto& buf = buf_[static_cast<std::size_t>(t)];
      buf.clear();
      for (index_t i = i0; i < i1; ++i) {
        const std::size_t before = buf.size();
        visit(x, r, skin, i, buf);
        std::sort(buf.begin() + static_cast<std::ptrdiff_t>(before), buf.end());
        row_count_[static_cast<std::size_t>(i)] = static_cast<index_t>(buf.size() - before);
      }
    }
    for (index_t i = 0; i < n; ++i)
      out.offset[static_cast<std::size_t>(i) + 1] =
          out.offset[static_cast<std::size_t>(i)] + row_count_[static_cast<std::size_t>(i)];
    out.nbr.resize(static_cast<std::size_t>(out.offset.back()));
    for (int t = 0; t < used; ++t) {
      const auto& buf = buf_[static_cast<std::size_t>(t)];
      std::copy(buf.begin(), buf.end(),
                out.nbr.begin() + out.offset[static_cast<std::size_t>(row_begin(n, t, used))]);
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
        throw SimulationError(
            "cell list: particles span " +
            std::to_string(static_cast<double>(hi[k]) - static_cast<double>(lo[k])) +
            " m with a cell of " + std::to_string(h) + " m: the domain cannot be binned");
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
    ICEDEM_OMP_FOR(n)
    for (index_t i = 0; i < n; ++i) cell_of_[static_cast<std::size_t>(i)] = cell_index(x.col(i));
    for (index_t i = 0; i < n; ++i)
      ++start_[static_cast<std::size_t>(cell_of_[static_cast<std::size_t>(i)]) + 1];
    for (std::int64_t c = 0; c < ncell_; ++c)
      start_[static_cast<std::size_t>(c) + 1] += start_[static_cast<std::size_t>(c)];
    sorted_.resize(static_cast<std::size_t>(n));
    fill_ = start_;
    for (index_t i = 0; i < n; ++i)
      sorted_[static_cast<std::size_t>(
          fill_[static_cast<std::size_t>(cell_of_[static_cast<std::size_t>(i)])]++)] = i;
    auto& xs = sorted_store<S>(xs_d_, xs_f_);
    auto& rs = sorted_store<S>(rs_d_, rs_f_);
    xs.resize(3 * static_cast<std::size_t>(n));
    rs.resize(static_cast<std::size_t>(n));
    ICEDEM_OMP_FOR(n)
    for (index_t si = 0; si < n; ++si) {
      const auto s = static_cast<std::size_t>(si);
      const index_t i = sorted_[s];
      xs[3 * s] = x(0, i), xs[3 * s + 1] = x(1, i), xs[3 * s + 2] = x(2, i);
      rs[s] = r[i];
    }
  }
  template <class S>
  static std::vector<S>& sorted_store(std::vector<double>& d, std::vector<float>& f) {
    if constexpr (std::is_same_v<S, float>)
      return f;
    else
      return d;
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

  static index_t row_begin(index_t n, int t, int tn) {
    return static_cast<index_t>(static_cast<std::int64_t>(n) * t / tn);
  }

  /// Appends the partners j > i of particle i. The three cells of a row along x are consecutive
  /// in the cell order, so each of the 9 rows around i is one contiguous range of the sorted
  /// copies of positions and radii.
  template <class S>
  void visit(const Mat3X<S>& x, const ArrayX<S>& r, S skin, index_t i,
             std::vector<index_t>& out) const {
    const S xi0 = x(0, i), xi1 = x(1, i), xi2 = x(2, i), ri = r[i];
    const std::int64_t c0 = coord(static_cast<double>(xi0), 0),
                       c1 = coord(static_cast<double>(xi1), 1),
                       c2 = coord(static_cast<double>(xi2), 2);
    const std::int64_t x0 = std::max<std::int64_t>(c0 - 1, 0), x1 = std::min(c0 + 1, dim_[0] - 1);
    const S* xs = sorted_x<S>().data();
    const S* rs = sorted_r<S>().data();
    for (std::int64_t cz = std::max<std::int64_t>(c2 - 1, 0); cz <= std::min(c2 + 1, dim_[2] - 1);
         ++cz)
      for (std::int64_t cy = std::max<std::int64_t>(c1 - 1, 0); cy <= std::min(c1 + 1, dim_[1] - 1);
           ++cy) {
        const std::int64_t base = (cz * dim_[1] + cy) * dim_[0];
        const index_t s0 = start_[static_cast<std::size_t>(base + x0)],
                      s1 = start_[static_cast<std::size_t>(base + x1) + 1];
        for (index_t s = s0; s < s1; ++s) {
          const index_t j = sorted_[static_cast<std::size_t>(s)];
          const auto su = static_cast<std::size_t>(s);
          const S d0 = xs[3 * su] - xi0, d1 = xs[3 * su + 1] - xi1, d2 = xs[3 * su + 2] - xi2;
          const S cut = ri + rs[su] + skin;
          if (j > i && d0 * d0 + d1 * d1 + d2 * d2 < cut * cut) out.push_back(j);
        }
      }
  }

  template <class S>
  [[nodiscard]] const std::vector<S>& sorted_x() const {
    if constexpr (std::is_same_v<S, float>)
      return xs_f_;
    else
      return xs_d_;
  }
  template <class S>
  [[nodiscard]] const std::vector<S>& sorted_r() const {
    if constexpr (std::is_same_v<S, float>)
      return rs_f_;
    else
      return rs_d_;
  }

  double h_ = 1, lo_[3] = {0, 0, 0};
  std::int64_t dim_[3] = {1, 1, 1}, ncell_ = 0;
  std::vector<std::int64_t> cell_of_;
  std::vector<index_t> start_, fill_, sorted_, row_count_;
  std::vector<std::vector<index_t>> buf_;  // per-thread rows (kept: no allocation per rebuild)
  std::vector<double> xs_d_, rs_d_;        // positions and radii in cell order
  std::vector<float> xs_f_, rs_f_;
};

static_assert(BroadphaseFor<CellList, double>);

}  // namespace icedem
