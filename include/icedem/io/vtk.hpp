#pragma once
// VTK XML PolyData (.vtp) frames and a ParaView .pvd time collection, written atomically.
// Particles are points with vertex cells; bonds are line cells between particle points.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/types.hpp"
#include "atomic_file.hpp"

namespace icedem::io {

/// One data array attached to points or cells: 1 (scalar) or 3 (vector) components.
struct VtkArray {
  std::string name;
  int components = 1;
  std::vector<double> values;  ///< components * count values
};

/// A PolyData piece: points, then either vertex cells (one per point) or line cells.
struct VtkPolyData {
  std::vector<double> points;       ///< 3 per point
  std::vector<std::int64_t> lines;  ///< 2 point indices per line; empty: vertices
  std::vector<VtkArray> point_data, cell_data;

  [[nodiscard]] std::size_t npoints() const { return points.size() / 3; }
  [[nodiscard]] std::size_t ncells() const { return lines.empty() ? npoints() : lines.size() / 2; }

  [[nodiscard]] std::string xml() const {
    const std::size_t np = npoints(), nc = ncells();
    for (const auto& a : point_data)
      if (a.values.size() != np * static_cast<std::size_t>(a.components))
        throw InputError("vtk point array '" + a.name + "' has the wrong length");
    for (const auto& a : cell_data)
      if (a.values.size() != nc * static_cast<std::size_t>(a.components))
        throw InputError("vtk cell array '" + a.name + "' has the wrong length");
    std::ostringstream o;
    o.precision(std::numeric_limits<double>::max_digits10);
    o << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << np << "\" NumberOfVerts=\"" << (lines.empty() ? nc : 0)
      << "\" NumberOfLines=\"" << (lines.empty() ? 0 : nc)
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    auto arrays = [&](const char* tag, const std::vector<VtkArray>& v) {
      o << '<' << tag << ">\n";
      for (const auto& a : v) {
        o << "<DataArray type=\"Float64\" Name=\"" << a.name << "\" NumberOfComponents=\""
          << a.components << "\" format=\"ascii\">\n";
        for (double x : a.values) o << x << ' ';
        o << "\n</DataArray>\n";
      }
      o << "</" << tag << ">\n";
    };
    arrays("PointData", point_data);
    arrays("CellData", cell_data);
    o << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (double x : points) o << x << ' ';
    o << "\n</DataArray>\n</Points>\n";
    const char* kind = lines.empty() ? "Verts" : "Lines";
    o << '<' << kind << ">\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    if (lines.empty())
      for (std::size_t k = 0; k < np; ++k) o << k << ' ';
    else
      for (auto c : lines) o << c << ' ';
    o << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t k = 1; k <= nc; ++k) o << (lines.empty() ? k : 2 * k) << ' ';
    o << "\n</DataArray>\n</" << kind << ">\n</Piece>\n</PolyData>\n</VTKFile>\n";
    return o.str();
  }
  void write(const std::filesystem::path& path) const { write_atomic(path, xml()); }
};

/// Particles as points: id, radius, velocity, intact bond count (and any extra arrays).
template <class Store>
VtkPolyData particle_frame(const Store& p, const std::vector<int>& intact_bonds = {}) {
  VtkPolyData d;
  const auto n = static_cast<std::size_t>(p.size());
  d.points.resize(3 * n);
  VtkArray id{"id", 1, {}}, r{"radius", 1, {}}, v{"velocity", 3, {}}, nb{"intact_bonds", 1, {}};
  id.values.reserve(n), r.values.reserve(n), v.values.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    for (int k = 0; k < 3; ++k) {
      d.points[3 * i + static_cast<std::size_t>(k)] = static_cast<double>(p.x(k, ii));
      v.values.push_back(static_cast<double>(p.v(k, ii)));
    }
    id.values.push_back(static_cast<double>(p.id[i]));
    r.values.push_back(static_cast<double>(p.radius[ii]));
    nb.values.push_back(intact_bonds.empty() ? 0.0 : static_cast<double>(intact_bonds[i]));
  }
  d.point_data = {std::move(id), std::move(r), std::move(v), std::move(nb)};
  return d;
}

/// Bonds as lines between particle centres with one scalar per bond.
template <class Store>
VtkPolyData bond_frame(const Store& p, const std::vector<index_t>& a, const std::vector<index_t>& b,
                       const std::vector<double>& scalar, const std::string& scalar_name) {
  VtkPolyData d;
  const auto n = static_cast<std::size_t>(p.size());
  // b[k] is read for every k < a.size(), and a line must join two existing points
  if (b.size() != a.size()) throw InputError("vtk bond end lists differ in length");
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k] < 0 || b[k] < 0 || static_cast<std::size_t>(a[k]) >= n ||
        static_cast<std::size_t>(b[k]) >= n)
      throw InputError("vtk bond " + std::to_string(k) + " joins a particle index outside [0, " +
                       std::to_string(n) + ")");
  d.points.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      d.points[3 * i + static_cast<std::size_t>(k)] =
          static_cast<double>(p.x(k, static_cast<Eigen::Index>(i)));
  d.lines.reserve(2 * a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    d.lines.push_back(a[k]);
    d.lines.push_back(b[k]);
  }
  if (scalar.size() != a.size()) throw InputError("vtk bond scalar has the wrong length");
  d.cell_data.push_back({scalar_name, 1, scalar});
  return d;
}

/// The surface of an axisymmetric profile body as a line mesh (meridians and parallels, nseg
/// around), its axis at (cx, cy): ParaView can show a cone beside the ice.
template <class Profile>
VtkPolyData profile_surface(const Profile& prof, double cx, double cy, int nseg = 48) {
  VtkPolyData d;
  for (const auto& q : prof.points)
    for (int k = 0; k < nseg; ++k) {
      const double r = static_cast<double>(q.x()), z = static_cast<double>(q.y());
      const double a = 2 * pi * k / nseg;
      d.points.insert(d.points.end(), {cx + r * std::cos(a), cy + r * std::sin(a), z});
    }
  const auto nr = static_cast<std::int64_t>(prof.points.size());
  for (std::int64_t i = 0; i < nr; ++i)
    for (std::int64_t k = 0; k < nseg; ++k) {
      const std::int64_t p = i * nseg + k;
      d.lines.push_back(p);
      d.lines.push_back(i * nseg + (k + 1) % nseg);  // parallel
      if (i + 1 < nr) {
        d.lines.push_back(p);
        d.lines.push_back(p + nseg);  // meridian
      }
    }
  return d;
}

/// ParaView collection of frames (time, file), rewritten atomically after every add.
class PvdCollection {
 public:
  explicit PvdCollection(std::filesystem::path path) : path_(std::move(path)) {}
  /// The collection at path as a restarted run continues it: the entries an earlier run wrote
  /// before time t_max are kept (the restarted run writes the frame at t_max again, and later
  /// ones belong to the part of the run being redone).
  static PvdCollection resume(std::filesystem::path path, double t_max) {
    PvdCollection c(std::move(path));
    std::ifstream in(c.path_);
    std::string line;
    while (std::getline(in, line)) {
      const auto t = line.find("timestep=\""), f = line.find("file=\""), p = line.find("part=\"");
      if (t == std::string::npos || f == std::string::npos) continue;
      char* end = nullptr;
      const double time = std::strtod(line.c_str() + t + 10, &end);
      const auto fe = line.find('"', f + 6);
      if (fe == std::string::npos || !(time < t_max)) continue;
      const int part = p == std::string::npos ? 0 : std::atoi(line.c_str() + p + 6);
      c.entries_.push_back({time, line.substr(f + 6, fe - f - 6), part});
    }
    if (in.is_open()) c.write();  // the dropped entries leave the file at once
    return c;
  }
  void add(double time, const std::string& file, int part = 0) {
    entries_.push_back({time, file, part});
    write();
  }
  void write() const {
    std::ostringstream o;
    o.precision(std::numeric_limits<double>::max_digits10);
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<Collection>\n";
    for (const auto& e : entries_)
      o << "<DataSet timestep=\"" << e.time << "\" group=\"\" part=\"" << e.part << "\" file=\""
        << e.file << "\"/>\n";
    o << "</Collection>\n</VTKFile>\n";
    write_atomic(path_, o.str());
  }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    double time;
    std::string file;
    int part;
  };
  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace icedem::io
