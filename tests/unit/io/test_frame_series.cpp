// FrameSeries (io/frame_series.hpp) on a three-sphere bonded chain: frames every N steps named
// vtk/particles_<9-digit step>.vtp (and bonds_) exist for exactly the expected steps, the .pvd
// files list them with the simulation times at which they were written, a forced frame is
// written once, the broken fraction per particle is 0 before any break and 1 - intact / bonded
// after one; every <= 0 writes nothing. io/vtk.hpp: PvdCollection::resume keeps the entries before
// a time and drops the later ones, and profile_surface has (profile points) x nseg points on the
// circles of the profile's radii.
#include <cmath>
#include <icedem/geometry/profile.hpp>
#include <icedem/io/frame_series.hpp>
#include <icedem/sim/simulation.hpp>
#include <map>
#include <set>

#include "io_helpers.hpp"

using namespace icedem;
using namespace icedem::test_io;

namespace {

using Bond = ParallelBond<double, MohrCoulomb<double>>;
using Sim = Simulation<double, NoContact<double>, Bond, NoBroadphase>;

/// Three touching spheres of radius 0.05 m along x, bonded 0-1 and 1-2.
Sim chain() {
  ParticleStore<double> ps;
  for (int i = 0; i < 3; ++i) ps.add({0.1 * i, 0, 0}, 0.05, 920);
  Sim sim(std::move(ps), {}, Bond({}, MohrCoulomb<double>({0.6e6, 0.6e6, 0.0})));
  REQUIRE(sim.bond_touching() == 2);
  return sim;
}

/// (timestep, file) of every DataSet of a .pvd, in file order.
std::vector<std::pair<double, std::string>> pvd_entries(const fs::path& p) {
  std::vector<std::pair<double, std::string>> out;
  std::istringstream in(io_slurp(p));
  std::string line;
  while (std::getline(in, line)) {
    const auto t = line.find("timestep=\""), f = line.find("file=\"");
    if (t == std::string::npos || f == std::string::npos) continue;
    out.emplace_back(std::strtod(line.c_str() + t + 10, nullptr),
                     line.substr(f + 6, line.find('"', f + 6) - f - 6));
  }
  return out;
}

std::set<std::string> files_in(const fs::path& d) {
  std::set<std::string> s;
  if (!fs::exists(d)) return s;
  for (const auto& e : fs::directory_iterator(d)) s.insert(e.path().filename().string());
  return s;
}

std::string step_name(const char* kind, std::int64_t step) {
  char b[64];
  std::snprintf(b, sizeof b, "%s_%09lld.vtp", kind, static_cast<long long>(step));
  return b;
}

}  // namespace

TEST_CASE("FrameSeries writes a frame every N steps, named by step, listed with its time",
          "[unit][io][frames]") {
  const fs::path dir = io_fresh_dir("frame_series_every");
  auto sim = chain();
  const double dt = 1e-5;
  io::FrameSeries<Sim> fs(dir, 10, sim);
  std::map<std::int64_t, double> written;  // step -> time
  fs.maybe(sim);                           // step 0
  written[0] = sim.time();
  sim.run(25, dt, [&](const Sim& s) {
    fs.maybe(s);
    if (s.steps() % 10 == 0) written[s.steps()] = s.time();
  });
  fs.maybe(sim);  // step 25: not a multiple, nothing
  CHECK(fs.frames() == 3);
  fs.maybe(sim, true);  // forced: step 25 written
  fs.maybe(sim, true);  // once per step only
  written[25] = sim.time();
  CHECK(fs.frames() == 4);
  // exactly the files of steps 0, 10, 20, 25
  std::set<std::string> expect;
  for (const auto& [step, t] : written) {
    expect.insert(step_name("particles", step));
    expect.insert(step_name("bonds", step));
  }
  CHECK(files_in(dir / "vtk") == expect);
  // the collections list them in order with the simulation time of each frame; the times are
  // written with max_digits10 digits, so they read back bitwise
  for (const char* kind : {"particles", "bonds"}) {
    const auto e = pvd_entries(dir / (std::string(kind) + ".pvd"));
    REQUIRE(e.size() == written.size());
    std::size_t k = 0;
    for (const auto& [step, t] : written) {
      CHECK(e[k].first == t);
      CHECK(e[k].second == "vtk/" + step_name(kind, step));
      ++k;
    }
  }
  CHECK(written[20] == Approx(20 * dt).epsilon(1e-12));  // 20 additions of dt
  // the last frame: nothing broke, broken fraction 0, two bonds for the middle sphere
  const std::string xml = io_slurp(dir / "vtk" / step_name("particles", 25));
  CHECK(io_data_array_after(xml, "Name=\"broken_fraction\"") == std::vector<double>{0, 0, 0});
  CHECK(io_data_array_after(xml, "Name=\"intact_bonds\"") == std::vector<double>{1, 2, 1});
  // and the files are valid VTK (Python's XML parser, the checker of test_vtk.cpp)
  const fs::path script = dir / "check_vtk.py";
  io_spit(script, kVtkChecker);
  CHECK(
      run_vtk_checker(script, {"vtp", (dir / "vtk" / step_name("particles", 25)).string(), "3", "3",
                               "0", "id,radius,velocity,intact_bonds,broken_fraction", "-"}) == 0);
  CHECK(run_vtk_checker(script, {"vtp", (dir / "vtk" / step_name("bonds", 10)).string(), "3", "0",
                                 "2", "-", "intact"}) == 0);
  CHECK(run_vtk_checker(script, {"pvd", (dir / "particles.pvd").string(), "4"}) == 0);
  CHECK(io_temp_leftovers(dir).empty());
}

TEST_CASE("FrameSeries: the broken fraction after a break is 1 - intact / bonded",
          "[unit][io][frames]") {
  const fs::path dir = io_fresh_dir("frame_series_break");
  auto sim = chain();
  sim.particles().set_fixed(0);
  sim.particles().set_fixed(1);
  sim.particles().set_driven(2, {1.0, 0, 0});  // pulls bond 1-2 apart at 1 m/s
  io::FrameSeries<Sim> fs(dir, 1000, sim);
  // pure tension breaks at elongation 6e-5 m (physics.md 1, R = 0.05 m, E_b = 1 GPa,
  // 0.6 MPa): 60 steps of 1 um; 200 steps are past it
  sim.run(200, 1e-6);
  REQUIRE(sim.cracks().size() == 1);
  fs.maybe(sim, true);
  const std::string xml = io_slurp(dir / "vtk" / step_name("particles", 200));
  // particle 0 keeps its one bond, 1 lost one of two, 2 lost its only one
  CHECK(io_data_array_after(xml, "Name=\"broken_fraction\"") == std::vector<double>{0, 0.5, 1});
  CHECK(io_data_array_after(xml, "Name=\"intact_bonds\"") == std::vector<double>{1, 1, 0});
  const std::string bxml = io_slurp(dir / "vtk" / step_name("bonds", 200));
  CHECK(io_data_array_after(bxml, "Name=\"intact\"") == std::vector<double>{1, 0});
}

TEST_CASE("FrameSeries with every <= 0 writes nothing", "[unit][io][frames]") {
  const fs::path dir = io_fresh_dir("frame_series_off");
  auto sim = chain();
  io::FrameSeries<Sim> fs(dir, 0, sim);
  fs.maybe(sim);
  sim.run(3, 1e-5, [&](const Sim& s) { fs.maybe(s, true); });
  CHECK(fs.frames() == 0);
  CHECK(files_in(dir).empty());
}

TEST_CASE("PvdCollection::resume keeps the entries before a time and drops the others",
          "[unit][io][frames]") {
  const fs::path dir = io_fresh_dir("pvd_resume");
  const fs::path p = dir / "run.pvd";
  const double t1 = 0.1, t2 = 1.0 / 3.0, t3 = 0.7;
  {
    io::PvdCollection c(p);
    c.add(0.0, "a.vtp");
    c.add(t1, "b.vtp");
    c.add(t2, "c.vtp", 1);
    c.add(t3, "d.vtp");
  }
  // t_max equal to a written time drops that entry: the restarted run writes its frame again
  // (max_digits10: the time reads back exactly, so the comparison is exact)
  auto r = io::PvdCollection::resume(p, t3);
  CHECK(r.size() == 3);
  r.add(t3, "d.vtp");  // the redone part of the run
  const auto e = pvd_entries(p);
  REQUIRE(e.size() == 4);
  CHECK(e[0] == std::make_pair(0.0, std::string("a.vtp")));
  CHECK(e[1] == std::make_pair(t1, std::string("b.vtp")));
  CHECK(e[2] == std::make_pair(t2, std::string("c.vtp")));
  CHECK(e[3] == std::make_pair(t3, std::string("d.vtp")));
  CHECK(io_slurp(p).find("part=\"1\" file=\"c.vtp\"") != std::string::npos);  // part kept
  // the dropped entries leave the file at once, before any new frame
  CHECK(io::PvdCollection::resume(p, t2).size() == 2);
  CHECK(pvd_entries(p).size() == 2);
  // a time before everything keeps nothing; a missing file is an empty collection
  CHECK(io::PvdCollection::resume(p, -1.0).size() == 0);
  CHECK(io::PvdCollection::resume(dir / "none.pvd", 10.0).size() == 0);
  // a resumed FrameSeries continues the collections of a run at the restart time
  const fs::path fdir = io_fresh_dir("frame_series_resume");
  auto sim = chain();
  {
    io::FrameSeries<Sim> fs(fdir, 5, sim);
    fs.maybe(sim);
    sim.run(15, 1e-5, [&](const Sim& s) { fs.maybe(s); });  // frames 0, 5, 10, 15
  }
  auto fresh = chain();
  fresh.run(10, 1e-5);  // a run restarted at step 10: the same time as the first run's step 10
  io::FrameSeries<Sim> again(fdir, 5, fresh, true);
  CHECK(again.frames() == 2);  // 0, 5 kept; 10 is written again, 15 dropped
  again.maybe(fresh, true);
  CHECK(again.frames() == 3);
  const auto pe = pvd_entries(fdir / "particles.pvd");
  REQUIRE(pe.size() == 3);
  CHECK(pe[2].second == "vtk/" + step_name("particles", 10));
}

TEST_CASE("profile_surface: profile points x nseg points on the profile's circles",
          "[unit][io][frames]") {
  const auto cone = geom::upward_cone<double>(2.0, 50.0, 0.8, 0.5, 1.0);
  const std::size_t nr = cone.points.size();
  REQUIRE(nr == 5);
  const double cx = 3.0, cy = -1.5;
  for (const int nseg : {8, 48}) {
    const auto d = io::profile_surface(cone, cx, cy, nseg);
    const auto ns = static_cast<std::size_t>(nseg);
    CHECK(d.npoints() == nr * ns);
    // a parallel for every profile point, a meridian between consecutive ones
    CHECK(d.ncells() == nr * ns + (nr - 1) * ns);
    for (std::size_t i = 0; i < nr; ++i)
      for (std::size_t k = 0; k < ns; ++k) {
        const double* q = &d.points[3 * (i * ns + k)];
        const double r = std::hypot(q[0] - cx, q[1] - cy);
        // r cos a and r sin a on a 3 m offset: round-off ~1e-15 of the coordinates
        CHECK(r == Approx(cone.points[i].x()).margin(1e-14));
        CHECK(q[2] == cone.points[i].y());
        if (cone.points[i].x() > 0)
          CHECK(
              std::atan2(q[1] - cy, q[0] - cx) ==
              Approx(std::remainder(2 * pi * static_cast<double>(k) / nseg, 2 * pi)).margin(1e-12));
      }
    for (const auto c : d.lines) CHECK((c >= 0 && c < static_cast<std::int64_t>(d.npoints())));
  }
}
