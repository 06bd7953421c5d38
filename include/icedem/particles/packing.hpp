#pragma once
// Packings: regular lattices (simple cubic, FCC, HCP) and irregular variants that fill boxes,
// beams, plates and level-ice sheets, and the bonded-pair finder.
#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "../broadphase/cell_list.hpp"
#include "../core/error.hpp"
#include "../core/random.hpp"
#include "../core/types.hpp"

namespace icedem::pack {

enum class Lattice { simple_cubic, fcc, hcp };

/// Parses "sc" / "simple_cubic", "fcc", "hcp"; throws InputError naming the value otherwise.
inline Lattice parse_lattice(std::string_view s) {
  if (s == "sc" || s == "simple_cubic" || s == "cubic") return Lattice::simple_cubic;
  if (s == "fcc") return Lattice::fcc;
  if (s == "hcp") return Lattice::hcp;
  throw InputError("packing = " + std::string(s) + ": must be sc, fcc or hcp");
}
inline const char* to_string(Lattice l) {
  switch (l) {
    case Lattice::simple_cubic:
      return "sc";
    case Lattice::fcc:
      return "fcc";
    case Lattice::hcp:
      return "hcp";
  }
  return "?";
}

/// Box filled with a lattice of spheres of diameter d (nearest-neighbour distance d). Every
/// sphere lies inside [origin, origin + size]. Irregularity: each centre is moved by a uniform
/// random offset of at most jitter * d per axis and each radius is scaled by a uniform factor in
/// [1 - radius_scatter, 1] (radii only shrink, so scatter opens gaps and never overlaps).
struct BoxSpec {
  Vec3<double> origin{0, 0, 0};  ///< lower corner [m]
  Vec3<double> size{1, 1, 1};    ///< edge lengths [m]
  double diameter = 0.1;         ///< particle diameter [m]
  Lattice lattice = Lattice::simple_cubic;
  double jitter = 0.0;          ///< fraction of d, in [0, 0.2]
  double radius_scatter = 0.0;  ///< fraction of r, in [0, 0.5)
  std::uint64_t seed = 1;

  void validate() const {
    require_positive("diameter", diameter);
    for (int k = 0; k < 3; ++k) {
      require_finite("origin", origin[k]);
      require_positive("size", size[k]);
    }
    const char* axis[3] = {"size x (length)", "size y (width)", "size z (thickness)"};
    for (int k = 0; k < 3; ++k)
      require(size[k] >= diameter, axis[k], size[k],
              ">= the particle diameter " + detail::fmt_value(diameter));
    require_in("jitter", jitter, 0.0, 0.2, "in [0, 0.2]");
    require(std::isfinite(radius_scatter) && radius_scatter >= 0.0 && radius_scatter < 0.5,
            "radius_scatter", radius_scatter, "in [0, 0.5)");
  }
};

/// Particles of a packing, in creation order (index = id).
template <class S = double>
struct Packing {
  std::vector<Vec3<S>> positions;
  std::vector<S> radii;
  [[nodiscard]] index_t size() const noexcept { return static_cast<index_t>(positions.size()); }
};

namespace detail {
// Number of lattice sites with coordinate r + k * step <= L - r.
inline long count_along(double L, double d, double step, double offset = 0.0) {
  const double avail = L - d - offset;
  if (avail < -1e-12 * d) return 0;
  return static_cast<long>(std::floor(avail / step + 1e-9)) + 1;
}
}  // namespace detail

/// The cell one sphere of a lattice stands for, as box() lays the lattice out (layers along z):
/// its plan area per sphere in a layer and the layer pitch. Their product is the volume per
/// sphere, d^3 / phi with the solid fraction phi: pi / 6 (simple cubic), pi / (3 sqrt 2) (fcc,
/// hcp).
///
/// face_x and face_y are the widths of the vertical faces a sphere on a straight edge of one
/// layer exposes, normal to x and to y: the edge length per exposed sphere, with a sphere
/// exposed on a face when none of its bonds points within acos(0.6) = 53 deg of the face's
/// normal (CellDrag, forces/water.hpp). Simple cubic: d, d (every edge sphere). hcp (rows along
/// x): an x edge exposes the end of every row (rows d sqrt(3) / 2 apart; the 60-degree bonds
/// do not cover), a y edge every sphere of its outer row (d apart). fcc (cubic axes along x, y,
/// z; sites at (i, j, k) d / sqrt 2 with i + j + k even): the spheres of the outermost lattice
/// plane are exposed, one per 2 (d / sqrt 2) = sqrt 2 d of edge in each layer; the plane behind
/// it is covered by its 45-degree bonds.
struct LatticeCell {
  double plan_area;  ///< [m^2]
  double height;     ///< layer pitch [m]
  double face_x;     ///< edge length per exposed sphere on an edge normal to x [m]
  double face_y;     ///< the same on an edge normal to y [m]
  [[nodiscard]] double volume() const { return plan_area * height; }
};
inline LatticeCell cell(Lattice l, double d) {
  require_positive("lattice cell diameter", d);
  switch (l) {
    case Lattice::simple_cubic:
      return {d * d, d, d, d};
    case Lattice::fcc:  // cubic cell a = sqrt 2 d, 2 sites per a^2 layer, layers a / 2 apart
      return {d * d, d / std::sqrt(2.0), std::sqrt(2.0) * d, std::sqrt(2.0) * d};
    default:  // hcp: rows d apart, row pitch d sqrt(3) / 2, layers d sqrt(2/3) apart
      return {d * d * std::sqrt(3.0) / 2.0, d * std::sqrt(2.0 / 3.0), d * std::sqrt(3.0) / 2.0, d};
  }
}

/// Layers of spheres box() lays through a thickness h (at least one).
inline long layers_through(Lattice l, double d, double h) {
  require_positive("layers_through diameter", d);
  require(h >= d * (1 - 1e-9), "layers_through thickness", h, ">= the particle diameter");
  return std::max(1L, detail::count_along(h, d, cell(l, d).height));
}

/// The cell a sphere of a level-ice sheet of thickness h stands for: the lattice's plan area and
/// faces, and the height h / layers, so that the cells of a column add up to the ice thickness
/// (mass per area rho_i h, buoyancy to the draft rho_i h / rho_w). For simple cubic with h a
/// multiple of d the cells are centred on their spheres and tile the sheet exactly; for fcc and
/// hcp the layer pitch differs from h / layers, so neighbouring layers' cells overlap (or leave
/// gaps) by the difference: the totals stay exact, the hydrostatic stiffness is exact while the
/// waterline crosses one layer's cell only.
inline LatticeCell sheet_cell(Lattice l, double d, double h) {
  LatticeCell c = cell(l, d);
  c.height = h / static_cast<double>(layers_through(l, d, h));
  return c;
}

/// An upper bound on the number of lattice sites box(spec) makes, computed without making them
/// (in double: any size; a program checks it against its memory before it builds a scene).
inline double site_bound(const BoxSpec& spec) {
  const double d = spec.diameter;
  auto along = [&](double L, double step) {
    const double avail = L - d;
    return avail < -1e-12 * d ? 0.0 : std::floor(avail / step + 1e-9) + 1;
  };
  const Vec3<double> L = spec.size;
  switch (spec.lattice) {
    case Lattice::simple_cubic:
      return along(L[0], d) * along(L[1], d) * along(L[2], d);
    case Lattice::fcc: {
      const double h = 0.5 * std::sqrt(2.0) * d;
      return std::ceil(0.5 * along(L[0], h) * along(L[1], h) * along(L[2], h)) + 1;
    }
    default:  // hcp: rows at d, row pitch d sqrt(3)/2, layers d sqrt(2/3)
      return (along(L[0], d) + 1) * (along(L[1], d * std::sqrt(3.0) / 2) + 1) *
             along(L[2], d * std::sqrt(2.0 / 3.0));
  }
}

/// The most sites a packing may hold: particle indices are 32-bit.
inline constexpr double max_sites = 2.0e9;

/// Lattice sites inside the box (before jitter and scatter).
template <class S = double>
Packing<S> box(const BoxSpec& spec) {
  spec.validate();
  require(site_bound(spec) <= max_sites, "box sites", site_bound(spec),
          "<= 2e9 (particle indices are 32-bit): a smaller box or larger spheres");
  const double d = spec.diameter, r = 0.5 * d;
  const Vec3<double> L = spec.size;
  std::vector<Vec3<double>> pts;
  auto add = [&](double px, double py, double pz) {
    // keep sites whose sphere is inside the box (a tiny tolerance for round-off)
    const double eps = 1e-9 * d;
    if (px < r - eps || py < r - eps || pz < r - eps) return;
    if (px > L[0] - r + eps || py > L[1] - r + eps || pz > L[2] - r + eps) return;
    pts.emplace_back(px, py, pz);
  };
  switch (spec.lattice) {
    case Lattice::simple_cubic: {
      const long nx = detail::count_along(L[0], d, d), ny = detail::count_along(L[1], d, d),
                 nz = detail::count_along(L[2], d, d);
      pts.reserve(static_cast<std::size_t>(nx * ny * nz));
      for (long k = 0; k < nz; ++k)
        for (long j = 0; j < ny; ++j)
          for (long i = 0; i < nx; ++i)
            add(r + static_cast<double>(i) * d, r + static_cast<double>(j) * d,
                r + static_cast<double>(k) * d);
      break;
    }
    case Lattice::fcc: {
      // cubic cell a = sqrt(2) d with the 4-site basis; nearest neighbours at distance d
      const double a = std::sqrt(2.0) * d, h = 0.5 * a;
      const long nx = static_cast<long>(std::floor((L[0] - d) / h + 1e-9)) + 1;
      const long ny = static_cast<long>(std::floor((L[1] - d) / h + 1e-9)) + 1;
      const long nz = static_cast<long>(std::floor((L[2] - d) / h + 1e-9)) + 1;
      for (long k = 0; k < nz; ++k)
        for (long j = 0; j < ny; ++j)
          for (long i = 0; i < nx; ++i)
            if ((i + j + k) % 2 == 0)
              add(r + static_cast<double>(i) * h, r + static_cast<double>(j) * h,
                  r + static_cast<double>(k) * h);
      break;
    }
    case Lattice::hcp: {
      // close-packed layers (rows along x at spacing d, row pitch d sqrt(3)/2), ABAB stacking
      const double dy = d * std::sqrt(3.0) / 2.0, dz = d * std::sqrt(2.0 / 3.0);
      const long nz = static_cast<long>(std::floor((L[2] - d) / dz + 1e-9)) + 1;
      for (long k = 0; k < nz; ++k) {
        const double oy = (k % 2) ? d * std::sqrt(3.0) / 6.0 : 0.0;
        const double ox0 = (k % 2) ? 0.5 * d : 0.0;
        const long ny = static_cast<long>(std::floor((L[1] - d - oy) / dy + 1e-9)) + 1;
        for (long j = 0; j < ny; ++j) {
          const double ox = ox0 + ((j % 2) ? 0.5 * d : 0.0);
          const double oxm = std::fmod(ox, d);
          const long nx = detail::count_along(L[0], d, d, oxm);
          for (long i = 0; i < nx; ++i)
            add(r + oxm + static_cast<double>(i) * d, r + oy + static_cast<double>(j) * dy,
                r + static_cast<double>(k) * dz);
        }
      }
      break;
    }
  }
  Packing<S> out;
  out.positions.reserve(pts.size());
  out.radii.reserve(pts.size());
  Rng rng(spec.seed);
  for (const auto& p : pts) {
    Vec3<double> q = p + spec.origin;
    if (spec.jitter > 0)
      for (int k = 0; k < 3; ++k) q[k] += spec.jitter * d * rng.uniform(-1.0, 1.0);
    double ri = r;
    if (spec.radius_scatter > 0) ri *= 1.0 - spec.radius_scatter * rng.uniform();
    out.positions.push_back(q.cast<S>());
    out.radii.push_back(static_cast<S>(ri));
  }
  return out;
}

/// A beam of length x width x depth along x, lower corner at the origin.
template <class S = double>
Packing<S> beam(double length, double width, double depth, double diameter,
                Lattice lattice = Lattice::simple_cubic) {
  BoxSpec s;
  s.size = {length, width, depth};
  s.diameter = diameter;
  s.lattice = lattice;
  return box<S>(s);
}

/// A level-ice sheet: length along x, width along y, thickness along z, centred on y = 0, the
/// upstream edge at x = x0, top at z = top (floating equilibrium puts the top at
/// h (1 - rho_i / rho_w) above the waterline).
struct SheetSpec {
  double length = 10, width = 5, thickness = 0.2, diameter = 0.05;
  double x0 = 0, top = 0;
  Lattice lattice = Lattice::simple_cubic;
  double jitter = 0, radius_scatter = 0;
  std::uint64_t seed = 1;
};
template <class S = double>
Packing<S> level_ice(const SheetSpec& s) {
  require_positive("sheet length", s.length);
  require_positive("sheet width", s.width);
  require_positive("ice thickness", s.thickness);
  require_positive("particle diameter", s.diameter);
  require_finite("sheet x0", s.x0);
  require_finite("sheet top", s.top);
  require(s.thickness >= s.diameter, "ice thickness", s.thickness,
          ">= the particle diameter " + icedem::detail::fmt_value(s.diameter));
  BoxSpec b;
  b.origin = {s.x0, -0.5 * s.width, s.top - s.thickness};
  b.size = {s.length, s.width, s.thickness};
  b.diameter = s.diameter;
  b.lattice = s.lattice;
  b.jitter = s.jitter;
  b.radius_scatter = s.radius_scatter;
  b.seed = s.seed;
  return box<S>(b);
}

/// The bond gap tolerance that bonds every lattice neighbour of a packing with this jitter and
/// radius scatter: the jitter moves two neighbours apart by up to 2 jitter d along their axis
/// (2.2: the off-axis offsets add a second-order part), radius scatter opens gaps of up to
/// rs / (1 - rs) of r_a + r_b; 0.01 for round-off; at most 0.49.
inline double bond_gap_tolerance(double jitter, double radius_scatter) {
  return std::min(0.49, 0.01 + 2.2 * jitter + radius_scatter / (1 - radius_scatter));
}

/// Every pair of touching neighbours: centre distance <= (r_i + r_j)(1 + rel_gap). Each pair
/// once, lower index first, sorted; identical for every thread count.
template <class S>
std::vector<std::pair<index_t, index_t>> bonded_pairs(const Mat3X<S>& x, const ArrayX<S>& r,
                                                      double rel_gap) {
  require(std::isfinite(rel_gap) && rel_gap >= 0 && rel_gap < 1, "bond gap tolerance", rel_gap,
          "in [0, 1)");
  NeighborList nl;
  CellList cl;
  // The broadphase keeps pairs strictly closer than r_i + r_j + skin; the criterion below is
  // "<=" in double. The extra 1e-5 r_max keeps exactly touching pairs (rel_gap = 0) and pairs
  // at the limit up to round-off (float stores) among the candidates.
  const double rmax = r.size() ? static_cast<double>(r.maxCoeff()) : 0.0;
  const S skin = static_cast<S>((2.0 * rel_gap * 1.0001 + 1e-5) * rmax);
  cl.build(x, r, skin, nl);
  std::vector<std::pair<index_t, index_t>> out;
  for (index_t i = 0; i < nl.rows(); ++i)
    for (index_t k = nl.offset[static_cast<std::size_t>(i)];
         k < nl.offset[static_cast<std::size_t>(i) + 1]; ++k) {
      const index_t j = nl.nbr[static_cast<std::size_t>(k)];
      const double lim = static_cast<double>(r[i] + r[j]) * (1.0 + rel_gap);
      if ((x.col(j) - x.col(i)).template cast<double>().norm() <= lim) out.emplace_back(i, j);
    }
  return out;
}

/// Same for a Packing.
template <class S>
std::vector<std::pair<index_t, index_t>> bonded_pairs(const Packing<S>& p, double rel_gap) {
  Mat3X<S> x(3, p.size());
  ArrayX<S> r(p.size());
  for (index_t i = 0; i < p.size(); ++i) {
    x.col(i) = p.positions[static_cast<std::size_t>(i)];
    r[i] = p.radii[static_cast<std::size_t>(i)];
  }
  return bonded_pairs(x, r, rel_gap);
}

}  // namespace icedem::pack
