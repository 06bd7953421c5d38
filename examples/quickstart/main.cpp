// The README's usage sketch, compiled as an example so it cannot rot: a bonded ice beam on two
// rollers, pressed at mid-span, until its first bond breaks.
#include <icedem/icedem.hpp>
#include <iostream>
#include <string>
using namespace icedem;

int main(int argc, char** argv) {
  if (argc > 1) {  // the sketch takes no options
    const std::string a = argv[1];
    if (a == "--help" || a == "-h") {
      std::cout << "quickstart: the README's usage sketch (a bonded beam on two rollers pressed "
                   "at mid-span until its first bond breaks); it takes no options\n";
      return 0;
    }
    std::cerr << "quickstart: unknown option '" << a << "' (it takes none; see --help)\n";
    return 2;
  }
  auto pk = pack::beam<double>(1.0, 0.2, 0.2, 0.05);  // length, width, depth, diameter [m]
  ParticleStore<double> ice;
  ice.append(pk.positions, pk.radii, 920.0);  // density [kg/m^3]
  using Bond = ParallelBond<double, MohrCoulomb<double>>;
  Simulation sim(
      std::move(ice), LinearContact<double>({.kn = 2e7, .ks = 8e6, .friction = 0.3}),
      Bond({.bond_modulus = 1e9, .stiffness_ratio = 2.5}, MohrCoulomb<double>({0.6e6, 0.6e6, 0.3})),
      CellList{}, NoBodyForce<double>{}, LocalDamping(0.7));
  sim.bond_touching();
  const LinearContact<double> steel({.kn = 2e7, .ks = 8e6, .friction = 0.1});
  for (double x : {0.1, 0.9})
    sim.add_structure(geom::Cylinder<double>{{x, 0.1, -0.05}, {0, 1, 0}, 0.05}, steel);
  const auto press = sim.add_structure(geom::Cylinder<double>{{0.5, 0.1, 0.25}, {0, 1, 0}, 0.05},
                                       steel, "press", Vec3<double>(0, 0, -0.05));
  const double dt = 0.2 * sim.timestep_limit().dt_crit;
  sim.run(200000, dt,
          [&](const auto& s) { return s.cracks().size() == 0; });  // until the first break
  std::cout << "first crack after " << sim.time()
            << " s at x = " << sim.cracks().events()[0].position.x() << " m, press force "
            << sim.structure(press).force.z() << " N\n";
}
