#pragma once
// Helpers of the io unit tests (fresh directories, reading files back, the VTK checker run by
// Python's XML parser).
#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <icedem/io/atomic_file.hpp>
#include <icedem/io/csv.hpp>
#include <icedem/io/vtk.hpp>
#include <icedem/particles.hpp>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "../../common/shell.hpp"

namespace icedem::test_io {

namespace fs = std::filesystem;
namespace io = icedem::io;
using V3 = icedem::Vec3<double>;

// A fresh, empty directory per test case (CTest may run the cases in parallel processes).
inline fs::path io_fresh_dir(const std::string& name) {
  const fs::path d = fs::path(ICEDEM_TEST_OUTPUT_DIR) / "unit_io" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::string io_slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void io_spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

// Names in d that look like leftovers of an atomic write.
inline std::vector<std::string> io_temp_leftovers(const fs::path& d) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp") != std::string::npos) out.push_back(n);
  }
  return out;
}

inline std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

template <class E, class F>
inline std::string io_message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "<nothing thrown>";
}

// The numbers of a DataArray: the first one after `anchor` when the anchor is an element
// ("<Points>"), else the one whose tag holds the anchor (an attribute such as Name="id").
inline std::vector<double> io_data_array_after(const std::string& xml, const std::string& anchor) {
  const auto a = xml.find(anchor);
  REQUIRE(a != std::string::npos);
  const auto tag = anchor.front() == '<' ? xml.find("<DataArray", a) : xml.rfind("<DataArray", a);
  REQUIRE(tag != std::string::npos);
  const auto open = xml.find('>', tag);
  const auto close = xml.find("</DataArray>", open);
  REQUIRE(close != std::string::npos);
  std::istringstream s(xml.substr(open + 1, close - open - 1));
  std::vector<double> v;
  std::string tok;
  while (s >> tok) v.push_back(std::strtod(tok.c_str(), nullptr));
  return v;
}

// Checker run by Python: exit 0 when the files are consistent, 3 on the first inconsistency.
inline constexpr const char* kVtkChecker = R"PY(
import os, sys
import xml.etree.ElementTree as ET

def fail(msg):
    print("vtk check failed: " + msg, file=sys.stderr)
    sys.exit(3)

def values(a):
    return a.text.split() if a.text else []

def check_vtp(path, np_expect, nverts_expect, nlines_expect, point_names, cell_names):
    root = ET.parse(path).getroot()
    if root.tag != "VTKFile" or root.get("type") != "PolyData":
        fail(path + ": not a VTK PolyData file")
    pieces = root.findall("./PolyData/Piece")
    if len(pieces) != 1:
        fail("expected one Piece, found %d" % len(pieces))
    piece = pieces[0]
    npts = int(piece.get("NumberOfPoints"))
    nverts = int(piece.get("NumberOfVerts"))
    nlines = int(piece.get("NumberOfLines"))
    if (npts, nverts, nlines) != (np_expect, nverts_expect, nlines_expect):
        fail("points/verts/lines %r, expected %r"
             % ((npts, nverts, nlines), (np_expect, nverts_expect, nlines_expect)))
    ncells = nverts + nlines
    for section, count, names in (("PointData", npts, point_names),
                                  ("CellData", ncells, cell_names)):
        arrays = piece.findall(section + "/DataArray")
        got = [a.get("Name") for a in arrays]
        if got != names:
            fail("%s arrays %r, expected %r" % (section, got, names))
        for a in arrays:
            comp = int(a.get("NumberOfComponents", "1"))
            vals = values(a)
            if len(vals) != comp * count:
                fail("%s '%s': %d values, expected %d x %d"
                     % (section, a.get("Name"), len(vals), comp, count))
            [float(v) for v in vals]
    pts = piece.findall("Points/DataArray")
    if len(pts) != 1 or pts[0].get("NumberOfComponents") != "3":
        fail("Points must hold one 3-component DataArray")
    if len(values(pts[0])) != 3 * npts:
        fail("Points: %d values for %d points" % (len(values(pts[0])), npts))
    kind, per = ("Verts", 1) if nverts else ("Lines", 2)
    conn = piece.find(kind + "/DataArray[@Name='connectivity']")
    offs = piece.find(kind + "/DataArray[@Name='offsets']")
    if conn is None or offs is None:
        fail(kind + ": connectivity or offsets missing")
    c = [int(v) for v in values(conn)]
    o = [int(v) for v in values(offs)]
    bad = [i for i in c if i < 0 or i >= npts]
    if bad:
        fail("connectivity index %d outside [0, %d)" % (bad[0], npts))
    if len(c) != per * ncells:
        fail("%d connectivity entries for %d cells" % (len(c), ncells))
    if o != [per * (k + 1) for k in range(ncells)]:
        fail("offsets %r" % o)

def names(arg):
    return [] if arg == "-" else arg.split(",")

mode = sys.argv[1]
if mode == "vtp":
    check_vtp(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]),
              names(sys.argv[6]), names(sys.argv[7]))
elif mode == "pvd":
    path, count = sys.argv[2], int(sys.argv[3])
    root = ET.parse(path).getroot()
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        fail(path + ": not a VTK collection")
    sets = root.findall("./Collection/DataSet")
    if len(sets) != count:
        fail("%d DataSets, expected %d" % (len(sets), count))
    parts = {}
    for s in sets:
        parts.setdefault(int(s.get("part")), []).append(float(s.get("timestep")))
    for part, times in parts.items():
        if times != sorted(times):
            fail("part %d: timesteps not increasing: %r" % (part, times))
    for s in sets:
        f = os.path.join(os.path.dirname(path), s.get("file"))
        if not os.path.isfile(f):
            fail("DataSet file %s does not exist" % f)
else:
    fail("unknown mode " + mode)
)PY";

// Runs the checker; `expect_failure` silences its message for the deliberate failures.
inline int run_vtk_checker(const fs::path& script, const std::vector<std::string>& args,
                           bool expect_failure = false) {
  std::vector<std::string> words{ICEDEM_PYTHON, script.string()};
  words.insert(words.end(), args.begin(), args.end());
  std::string cmd = icedem::test::command_line(words);
  if (expect_failure) cmd += " 2>/dev/null";
  return icedem::test::exit_status(cmd);
}

inline icedem::ParticleStore<double> io_small_store() {
  icedem::ParticleStore<double> p;
  p.add(V3(1.0 / 3.0, -0.0, 1e-300), 0.05, 920.0);
  p.add(V3(0.1, 0.2, 0.3), 0.04, 920.0);
  p.add(V3(-2.5e3, 7.0, 1.0 / 7.0), 0.06, 920.0, icedem::id_t{17});
  p.add(V3(0.0, 0.0, -1.0), 0.05, 920.0);
  p.v.col(0) = V3(1, 2, 3);
  p.v.col(2) = V3(-0.5, 0.25, 1.0 / 3.0);
  return p;
}

}  // namespace icedem::test_io
