// Input validation of every params struct: each bad value throws InputError naming the field
// and the value (the table in docs/stability.md lists the same cases).
#include <catch2/catch.hpp>
#include <functional>
#include <icedem/packing.hpp>
#include <icedem/simulation.hpp>

using namespace icedem;
using Catch::Matchers::Contains;

namespace {
constexpr double qnan = std::numeric_limits<double>::quiet_NaN();
constexpr double qinf = std::numeric_limits<double>::infinity();

struct Bad {
  const char* input;
  std::function<void()> make;
  const char* message;  // what the user reads (a part of it)
};

void check_all(const std::vector<Bad>& cases) {
  for (const auto& c : cases) {
    std::string msg;
    try {
      c.make();
    } catch (const InputError& e) {
      msg = e.what();
    }
    INFO(c.input << " -> \"" << msg << "\"");
    CHECK_THAT(msg, Contains(c.message));
  }
}

using BondSim =
    Simulation<double, LinearContact<double>, ParallelBond<double, MohrCoulomb<double>>>;
ParticleStore<double> two_spheres(double gap) {
  ParticleStore<double> ps;
  ps.add({0, 0, 0}, 0.05, 920);
  ps.add({0.1 + gap, 0, 0}, 0.05, 920);
  return ps;
}
}  // namespace

TEST_CASE("validation: particles, packing and time step", "[unit][validation]") {
  ParticleStore<double> ps;
  check_all({
      {"radius 0",
       [&] {
         ps.add({0, 0, 0}, 0.0, 920);
       },
       "radius = 0: must be finite and > 0"},
      {"radius -0.1",
       [&] {
         ps.add({0, 0, 0}, -0.1, 920);
       },
       "radius = -0.1"},
      {"radius NaN",
       [&] {
         ps.add({0, 0, 0}, qnan, 920);
       },
       "radius = nan"},
      {"density 0",
       [&] {
         ps.add({0, 0, 0}, 0.05, 0);
       },
       "density = 0: must be finite and > 0"},
      {"density Inf",
       [&] {
         ps.add({0, 0, 0}, 0.05, qinf);
       },
       "density = inf"},
      {"position NaN",
       [&] {
         ps.add({qnan, 0, 0}, 0.05, 920);
       },
       "position = nan: must be finite"},
      {"driven velocity Inf",
       [&] {
         ParticleStore<double> q;
         q.add({0, 0, 0}, 0.05, 920);
         q.set_driven(0, {qinf, 0, 0});
       },
       "driven velocity = inf"},
      {"box diameter -1",
       [] {
         pack::BoxSpec b;
         b.diameter = -1;
         (void)pack::box<double>(b);
       },
       "diameter = -1"},
      {"box size NaN",
       [] {
         pack::BoxSpec b;
         b.size = {qnan, 1, 1};
         (void)pack::box<double>(b);
       },
       "size = nan"},
      {"box jitter 0.3",
       [] {
         pack::BoxSpec b;
         b.jitter = 0.3;
         (void)pack::box<double>(b);
       },
       "jitter = 0.3: must be in [0, 0.2]"},
      {"time step 0",
       [] {
         Simulation<double> s(two_spheres(0));
         s.step(0);
       },
       "time step = 0: must be finite and > 0"},
      {"time step NaN",
       [] {
         Simulation<double> s(two_spheres(0));
         s.step(qnan);
       },
       "time step = nan"},
      {"time step -1e-5",
       [] {
         Simulation<double> s(two_spheres(0));
         s.step(-1e-5);
       },
       "time step = -1e-05"},
  });
}

TEST_CASE("validation: contact, bond, breakage and damping parameters", "[unit][validation]") {
  using LC = LinearContact<double>;
  using HM = HertzMindlin<double>;
  auto bond = [](auto edit) {
    ParallelBondParams p;
    edit(p);
    (void)ParallelBond<double, MohrCoulomb<double>>(
        p, MohrCoulomb<double>(MohrCoulomb<double>::params{}));
  };
  check_all({
      {"contact kn 0",
       [] {
         (void)LC({0, 4e7, 0.3, 1});
       },
       "contact kn = 0: must be finite and > 0"},
      {"contact kn NaN",
       [] {
         (void)LC({qnan, 4e7, 0.3, 1});
       },
       "contact kn = nan"},
      {"contact ks -1",
       [] {
         (void)LC({1e8, -1, 0.3, 1});
       },
       "contact ks = -1: must be finite and >= 0"},
      {"contact friction -0.1",
       [] {
         (void)LC({1e8, 4e7, -0.1, 1});
       },
       "contact friction = -0.1"},
      {"contact friction Inf",
       [] {
         (void)LC({1e8, 4e7, qinf, 1});
       },
       "contact friction = inf"},
      {"contact restitution 0",
       [] {
         (void)LC({1e8, 4e7, 0.3, 0});
       },
       "contact restitution = 0: must be in (0, 1]"},
      {"contact restitution 1.5",
       [] {
         (void)LC({1e8, 4e7, 0.3, 1.5});
       },
       "contact restitution = 1.5"},
      {"hertz E 0",
       [] {
         HM::params p;
         p.youngs_modulus = 0;
         (void)HM(p);
       },
       "hertz youngs_modulus = 0"},
      {"hertz poisson 0.6",
       [] {
         HM::params p;
         p.poisson_ratio = 0.6;
         (void)HM(p);
       },
       "hertz poisson_ratio = 0.6"},
      {"bond modulus 0", [&] { bond([](auto& p) { p.bond_modulus = 0; }); }, "bond modulus = 0"},
      {"bond modulus NaN", [&] { bond([](auto& p) { p.bond_modulus = qnan; }); },
       "bond modulus = nan"},
      {"bond stiffness ratio -2.5", [&] { bond([](auto& p) { p.stiffness_ratio = -2.5; }); },
       "bond stiffness ratio = -2.5"},
      {"bond radius multiplier 3", [&] { bond([](auto& p) { p.radius_multiplier = 3; }); },
       "bond radius multiplier = 3: must be in (0, 2]"},
      {"bond gap tolerance 0.7", [&] { bond([](auto& p) { p.bond_gap_tolerance = 0.7; }); },
       "bond gap tolerance = 0.7"},
      {"bond max overlap 1", [&] { bond([](auto& p) { p.max_bond_overlap = 1; }); },
       "bond max_bond_overlap = 1: must be in [0, 1)"},
      {"strength scatter cov 0.7",
       [&] {
         bond([](auto& p) {
           p.scatter.kind = StrengthScatter::Kind::normal;
           p.scatter.spread = 0.7;
         });
       },
       "strength scatter cov = 0.7"},
      {"tensile strength 0",
       [] {
         (void)MohrCoulomb<double>({0, 0.6e6, 0});
       },
       "bond tensile strength = 0"},
      {"shear strength -1",
       [] {
         (void)MohrCoulomb<double>({0.6e6, -1, 0});
       },
       "bond shear strength = -1"},
      {"bond friction NaN",
       [] {
         (void)MohrCoulomb<double>({0.6e6, 0.6e6, qnan});
       },
       "bond friction = nan"},
      {"local damping 1", [] { (void)LocalDamping(1.0); },
       "local damping alpha = 1: must be in [0, 1)"},
      {"viscous damping -1", [] { (void)ViscousDamping(-1.0); },
       "viscous damping coefficient = -1"},
  });
}

TEST_CASE("validation: bonds, options and structures", "[unit][validation]") {
  check_all({
      {"bond self", [] { BondSim(two_spheres(0)).add_bond(1, 1); }, "bond (1, 1): self bond"},
      {"bond out of range", [] { BondSim(two_spheres(0)).add_bond(0, 5); },
       "particle index out of range [0, 2)"},
      {"bond duplicate",
       [] {
         BondSim s(two_spheres(0));
         s.add_bonds({{0, 1}, {1, 0}});
       },
       "bond (0, 1): duplicate bond"},
      {"bond between non-touching spheres", [] { BondSim(two_spheres(0.01)).add_bond(0, 1); },
       // the gap prints at round-trip precision (0.00999...), so the value is not matched
       "m exceeds the bond gap tolerance (the spheres do not touch)"},
      {"bond with a 20 % overlap", [] { BondSim(two_spheres(-0.02)).add_bond(0, 1); },
       "overlap 0.02 m = 20 % of r_a + r_b exceeds max_bond_overlap = 0.05"},
      {"options timestep_safety 1.5",
       [] {
         SimulationOptions o;
         o.timestep_safety = 1.5;
         Simulation<double> s(two_spheres(0), {}, {}, {}, {}, {}, {}, o);
       },
       "timestep_safety = 1.5: must be in (0, 1]"},
      {"options skin NaN",
       [] {
         SimulationOptions o;
         o.skin = qnan;
         Simulation<double> s(two_spheres(0), {}, {}, {}, {}, {}, {}, o);
       },
       "skin = nan: must be finite"},
      {"options checkpoint_every -1",
       [] {
         SimulationOptions o;
         o.checkpoint_every = -1;
         Simulation<double> s(two_spheres(0), {}, {}, {}, {}, {}, {}, o);
       },
       "checkpoint_every = -1: must be >= 0"},
      {"options checkpoint_every without a path",
       [] {
         SimulationOptions o;
         o.checkpoint_every = 10;
         Simulation<double> s(two_spheres(0), {}, {}, {}, {}, {}, {}, o);
       },
       "checkpoint_path is empty"},
      {"plane normal 0",
       [] {
         Simulation<double> s(two_spheres(0));
         s.add_structure(geom::Plane<double>{{0, 0, 0}, {0, 0, 0}}, LinearContact<double>{});
       },
       "plane normal |n| = 0"},
      {"structure velocity NaN",
       [] {
         Simulation<double> s(two_spheres(0));
         s.add_structure(geom::Plane<double>{}, LinearContact<double>{}, "p",
                         Vec3<double>(qnan, 0, 0));
       },
       "structure velocity = nan"},
      {"cone angle 95", [] { (void)geom::upward_cone(2.0, 95, 0.0, 0.5, 0.0); },
       "upward_cone angle_deg = 95"},
  });
}
