// io/vtk.hpp: particle and bond frames and PVD collections parse as consistent XML (Python's
// parser) and hold the particle data exactly when read back.
#include "io_helpers.hpp"

using namespace icedem::test_io;

TEST_CASE("io VTK particle and bond frames and PVD parse as consistent XML", "[unit][io]") {
  const fs::path dir = io_fresh_dir("vtk_frames");
  const fs::path script = dir / "check_vtk.py";
  io_spit(script, kVtkChecker);

  const auto p = io_small_store();
  const std::vector<int> intact = {1, 2, 2, 1};
  io::particle_frame(p, intact).write(dir / "particles_0000.vtp");
  io::particle_frame(p).write(dir / "particles_0001.vtp");  // bond counts default to 0
  const std::vector<icedem::index_t> a = {0, 1, 1}, b = {1, 2, 3};
  const std::vector<double> damage = {0.0, 0.5, 1.0 / 3.0};
  io::bond_frame(p, a, b, damage, "damage").write(dir / "bonds_0000.vtp");

  io::PvdCollection pvd(dir / "run.pvd");
  pvd.add(0.0, "particles_0000.vtp");
  CHECK(run_vtk_checker(script, {"pvd", (dir / "run.pvd").string(), "1"}) == 0);
  pvd.add(1.0 / 3.0, "particles_0001.vtp");
  pvd.add(0.0, "bonds_0000.vtp", 1);
  CHECK(pvd.size() == 3);

  const std::string pnames = "id,radius,velocity,intact_bonds";
  CHECK(run_vtk_checker(script, {"vtp", (dir / "particles_0000.vtp").string(), "4", "4", "0",
                                 pnames, "-"}) == 0);
  CHECK(run_vtk_checker(script, {"vtp", (dir / "particles_0001.vtp").string(), "4", "4", "0",
                                 pnames, "-"}) == 0);
  CHECK(run_vtk_checker(
            script, {"vtp", (dir / "bonds_0000.vtp").string(), "4", "0", "3", "-", "damage"}) == 0);
  CHECK(run_vtk_checker(script, {"pvd", (dir / "run.pvd").string(), "3"}) == 0);
  CHECK(io_temp_leftovers(dir).empty());

  // the checker can fail: a line to a point that does not exist, and a wrong expectation
  io::VtkPolyData broken;
  broken.points = {0, 0, 0, 1, 0, 0};
  broken.lines = {0, 2};
  broken.write(dir / "broken.vtp");
  CHECK(run_vtk_checker(script, {"vtp", (dir / "broken.vtp").string(), "2", "0", "1", "-", "-"},
                        true) == 3);
  CHECK(run_vtk_checker(script,
                        {"vtp", (dir / "bonds_0000.vtp").string(), "5", "0", "3", "-", "damage"},
                        true) == 3);
}

TEST_CASE("io VTK frames read back in C++ hold the particle data exactly", "[unit][io]") {
  const fs::path dir = io_fresh_dir("vtk_read_back");
  const auto p = io_small_store();
  io::particle_frame(p, {1, 2, 2, 1}).write(dir / "f.vtp");
  const std::string xml = io_slurp(dir / "f.vtp");

  const auto pts = io_data_array_after(xml, "<Points>");
  REQUIRE(pts.size() == 3 * static_cast<std::size_t>(p.size()));
  for (icedem::index_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      INFO("particle " << i << " axis " << k);
      CHECK(bits(pts[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(k)]) ==
            bits(p.x(k, i)));
    }
  const auto ids = io_data_array_after(xml, "Name=\"id\"");
  CHECK(ids == std::vector<double>{0, 1, 17, 18});
  const auto rad = io_data_array_after(xml, "Name=\"radius\"");
  CHECK(rad == std::vector<double>{0.05, 0.04, 0.06, 0.05});
  const auto vel = io_data_array_after(xml, "Name=\"velocity\"");
  REQUIRE(vel.size() == 12);
  CHECK(bits(vel[8]) == bits(1.0 / 3.0));
  CHECK(io_data_array_after(xml, "Name=\"intact_bonds\"") == std::vector<double>{1, 2, 2, 1});

  // bond frame: the lines join the given particle indices
  io::bond_frame(p, {0, 2}, {3, 1}, {0.25, 0.75}, "stress").write(dir / "b.vtp");
  const std::string bx = io_slurp(dir / "b.vtp");
  CHECK(io_data_array_after(bx, "Name=\"connectivity\"").size() == 4);
  CHECK(io_data_array_after(bx, "<Lines>") == std::vector<double>{0, 3, 2, 1});
  CHECK(io_data_array_after(bx, "Name=\"stress\"") == std::vector<double>{0.25, 0.75});

  // pvd timesteps keep full precision
  io::PvdCollection pvd(dir / "c.pvd");
  pvd.add(1.0 / 3.0, "f.vtp");
  const std::string c = io_slurp(dir / "c.pvd");
  const auto at = c.find("timestep=\"");
  REQUIRE(at != std::string::npos);
  CHECK(bits(std::strtod(c.c_str() + at + 10, nullptr)) == bits(1.0 / 3.0));
}

TEST_CASE("io VTK rejects inconsistent arrays and bonds", "[unit][io]") {
  const auto p = io_small_store();
  io::VtkPolyData d = io::particle_frame(p);
  d.point_data.push_back({"short", 1, {1.0, 2.0}});
  CHECK_THAT(io_message_of<icedem::InputError>([&] { (void)d.xml(); }), Catch::Contains("short"));
  io::VtkPolyData e = io::particle_frame(p);
  e.cell_data.push_back({"per_cell", 3, {1.0, 2.0, 3.0}});
  CHECK_THAT(io_message_of<icedem::InputError>([&] { (void)e.xml(); }),
             Catch::Contains("per_cell"));

  CHECK_THROWS_AS(io::bond_frame(p, {0, 1}, {1, 2}, {1.0}, "s"), icedem::InputError);
  CHECK_THROWS_AS(io::bond_frame(p, {0, 1}, {1}, {1.0, 2.0}, "s"), icedem::InputError);
  CHECK_THROWS_AS(io::bond_frame(p, {0}, {4}, {1.0}, "s"), icedem::InputError);
  CHECK_THROWS_AS(io::bond_frame(p, {-1}, {0}, {1.0}, "s"), icedem::InputError);
  CHECK_NOTHROW(io::bond_frame(p, {0}, {3}, {1.0}, "s"));
}
