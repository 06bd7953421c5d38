#pragma once
// Spatial domain decomposition for the MPI layer (docs/distributed.md), MPI-free so that it is
// tested serially: recursive coordinate bisection of a point set into sub-domains, the owner of
// a point, the sub-domains within a distance of a point (where its ghosts go), and the halo a
// simulation needs.
//
// The cuts are planes; a point with x[axis] < cut lies below a cut, anything else above it, so
// every point of space has exactly one owner (a point on a face belongs to the upper side). The
// outermost sub-domains extend to infinity: a particle that drifts out of the points' bounding
// box still has an owner. The cuts depend on the set of coordinates only, not on their order,
// so every rank that holds the same points computes the same decomposition.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/types.hpp"

namespace icedem::domain {

/// An axis-aligned box, possibly unbounded (faces at +-infinity).
struct Box {
  Vec3<double> lo = Vec3<double>::Constant(-std::numeric_limits<double>::infinity());
  Vec3<double> hi = Vec3<double>::Constant(std::numeric_limits<double>::infinity());
  /// Whether x lies in [lo, hi) on every axis.
  [[nodiscard]] bool contains(const Vec3<double>& x) const {
    for (int a = 0; a < 3; ++a)
      if (!(x[a] >= lo[a] && x[a] < hi[a])) return false;
    return true;
  }
  /// Euclidean distance from x to the box (0 inside).
  [[nodiscard]] double distance(const Vec3<double>& x) const {
    double s = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = std::max({lo[a] - x[a], 0.0, x[a] - hi[a]});
      s += d * d;
    }
    return std::sqrt(s);
  }
};

/// What the halo of a sub-domain must cover, and the width it gives.
struct HaloNeeds {
  double longest_bond = 0;   ///< the longest bond the run can hold [m]
  double contact_range = 0;  ///< the largest centre distance of a contact, 2 r_max [m]
  double skin = 0;           ///< the neighbour list's skin [m]
  /// longest bond + contact range + skin: a ghost set chosen at a list rebuild covers every
  /// bond of an owned particle and every contact the list can produce until the next rebuild.
  [[nodiscard]] double width() const { return longest_bond + contact_range + skin; }
};

namespace detail {
/// Six significant digits (a message's numbers: 0.211, not 0.21100000000000002).
inline std::string g6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace detail

/// Refuses a halo thinner than `needs` asks, naming the numbers.
inline void check_halo(double halo, const HaloNeeds& needs) {
  using detail::g6;
  if (!(std::isfinite(needs.longest_bond) && needs.longest_bond >= 0 &&
        std::isfinite(needs.contact_range) && needs.contact_range >= 0 &&
        std::isfinite(needs.skin) && needs.skin >= 0))
    throw InputError("halo needs: the longest bond " + g6(needs.longest_bond) +
                     " m, the contact range " + g6(needs.contact_range) + " m and the skin " +
                     g6(needs.skin) + " m must be finite and >= 0");
  if (!(std::isfinite(halo) && halo >= needs.width()))
    throw InputError("halo " + g6(halo) + " m is thinner than the longest bond " +
                     g6(needs.longest_bond) + " m + the contact range " + g6(needs.contact_range) +
                     " m + the skin " + g6(needs.skin) + " m = " + g6(needs.width()) +
                     " m: a bond or a contact across a sub-domain face would miss its ghost");
}

/// A decomposition of space into `ranks()` sub-domains by recursive coordinate bisection.
class Decomposition {
 public:
  /// One sub-domain covering everything (a run on one rank).
  Decomposition() {
    nodes_.push_back({-1, 0.0, -1, -1, 0});
    boxes_.emplace_back();
  }

  /// Bisects the points x (3 x n) into `ranks` sub-domains: the rank count is split in two
  /// halves (p / 2 and the rest), the points across the longest extent of their bounding box at
  /// the coordinate that gives each half its share of the points (the plane halfway between the
  /// two nearest coordinates), and so on down to one rank. Equal coordinates stay together (a
  /// share may then be off by their number). A half with no points is cut at the middle of its
  /// parent's extent: its ranks own empty space.
  static Decomposition rcb(const Mat3X<double>& x, int ranks) {
    if (ranks < 1) throw InputError("rcb: ranks = " + std::to_string(ranks) + ", must be >= 1");
    for (Eigen::Index i = 0; i < x.cols(); ++i)
      if (!x.col(i).allFinite())
        throw InputError("rcb: point " + std::to_string(i) + " is not finite");
    Decomposition d;
    d.nodes_.clear();
    d.boxes_.assign(static_cast<std::size_t>(ranks), Box{});
    std::vector<Eigen::Index> idx(static_cast<std::size_t>(x.cols()));
    for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = static_cast<Eigen::Index>(k);
    d.split(x, idx, 0, ranks, Box{}, Box{});
    return d;
  }

  [[nodiscard]] int ranks() const noexcept { return static_cast<int>(boxes_.size()); }
  /// Sub-domain of rank r.
  [[nodiscard]] const Box& box(int r) const { return boxes_.at(static_cast<std::size_t>(r)); }
  /// The rank that owns point x.
  [[nodiscard]] int owner(const Vec3<double>& x) const {
    int q = 0;
    while (nodes_[static_cast<std::size_t>(q)].axis >= 0) {
      const Node& nd = nodes_[static_cast<std::size_t>(q)];
      q = x[nd.axis] < nd.cut ? nd.left : nd.right;
    }
    return nodes_[static_cast<std::size_t>(q)].rank;
  }
  /// Appends to `out` every rank whose sub-domain lies within distance h of x (the owner too),
  /// in ascending rank order.
  void within(const Vec3<double>& x, double h, std::vector<int>& out) const {
    const std::size_t o = out.size();
    visit(0, x, h, out);
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(o), out.end());
  }
  /// The cut planes as (axis, position) in tree order (for reports and tests).
  [[nodiscard]] std::vector<std::pair<int, double>> cuts() const {
    std::vector<std::pair<int, double>> c;
    for (const Node& nd : nodes_)
      if (nd.axis >= 0) c.emplace_back(nd.axis, nd.cut);
    return c;
  }

 private:
  struct Node {
    int axis;    ///< -1: a leaf
    double cut;  ///< below: x[axis] < cut
    int left, right;
    int rank;  ///< a leaf's rank
  };
  std::vector<Node> nodes_;
  std::vector<Box> boxes_;

  // region: the sub-domain being split (unbounded faces at +-inf); parent: its parent's points'
  // bounding box (where an empty half is cut)
  int split(const Mat3X<double>& x, std::vector<Eigen::Index>& idx, int r0, int r1,
            const Box& region, const Box& parent) {
    const int me = static_cast<int>(nodes_.size());
    nodes_.push_back({-1, 0.0, -1, -1, r0});
    if (r1 - r0 == 1) {
      boxes_[static_cast<std::size_t>(r0)] = region;
      return me;
    }
    const int p = r1 - r0, pl = p / 2;
    // the points' bounding box (the parent's when there are none)
    Box bb = parent;
    if (!idx.empty()) {
      bb.lo = bb.hi = x.col(idx[0]);
      for (const Eigen::Index i : idx) {
        bb.lo = bb.lo.cwiseMin(x.col(i));
        bb.hi = bb.hi.cwiseMax(x.col(i));
      }
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (extent(bb, a) > extent(bb, axis)) axis = a;
    double cut;
    const std::size_t m = idx.size();
    if (m == 0) {
      cut = middle(bb, region, axis);
    } else {
      std::vector<double> c(m);
      for (std::size_t k = 0; k < m; ++k) c[k] = x(axis, idx[k]);
      std::sort(c.begin(), c.end());
      const std::size_t k = m * static_cast<std::size_t>(pl) / static_cast<std::size_t>(p);
      if (k == 0)
        cut = c[0] - gap(c[0], region.lo[axis], bb);
      else if (k == m)
        cut = c[m - 1] + gap(c[m - 1], region.hi[axis], bb);
      else
        cut = c[k - 1] + 0.5 * (c[k] - c[k - 1]);
    }
    std::vector<Eigen::Index> below, above;
    for (const Eigen::Index i : idx) (x(axis, i) < cut ? below : above).push_back(i);
    idx.clear();
    idx.shrink_to_fit();
    Box rl = region, ru = region;
    rl.hi[axis] = cut;
    ru.lo[axis] = cut;
    nodes_[static_cast<std::size_t>(me)].axis = axis;
    nodes_[static_cast<std::size_t>(me)].cut = cut;
    const int l = split(x, below, r0, r0 + pl, rl, bb);
    const int u = split(x, above, r0 + pl, r1, ru, bb);
    nodes_[static_cast<std::size_t>(me)].left = l;
    nodes_[static_cast<std::size_t>(me)].right = u;
    return me;
  }
  static double extent(const Box& b, int a) {
    const double e = b.hi[a] - b.lo[a];
    return std::isfinite(e) ? e : 0.0;
  }
  // a point of the region's extent along the axis: the middle of the finite part
  static double middle(const Box& bb, const Box& region, int a) {
    const double lo = std::isfinite(region.lo[a]) ? region.lo[a] : bb.lo[a];
    const double hi = std::isfinite(region.hi[a]) ? region.hi[a] : bb.hi[a];
    if (std::isfinite(lo) && std::isfinite(hi)) return lo + 0.5 * (hi - lo);
    if (std::isfinite(lo)) return lo;
    if (std::isfinite(hi)) return hi;
    return 0.0;
  }
  // the distance from an outermost coordinate to the cut that leaves every point on one side:
  // halfway to the region's face, or the points' extent (at least 1 m) when that face is open
  static double gap(double c, double face, const Box& bb) {
    if (std::isfinite(face) && face != c) return 0.5 * std::abs(face - c);
    return std::max({extent(bb, 0), extent(bb, 1), extent(bb, 2), 1.0});
  }
  void visit(int q, const Vec3<double>& x, double h, std::vector<int>& out) const {
    const Node& nd = nodes_[static_cast<std::size_t>(q)];
    if (nd.axis < 0) {
      if (boxes_[static_cast<std::size_t>(nd.rank)].distance(x) <= h) out.push_back(nd.rank);
      return;
    }
    if (x[nd.axis] - h <= nd.cut) visit(nd.left, x, h, out);
    if (x[nd.axis] + h >= nd.cut) visit(nd.right, x, h, out);
  }
};

}  // namespace icedem::domain
