// expect: add_structure: the contact law must satisfy ContactLaw
// A structure whose contact law is not one.
#include <icedem/sim/simulation.hpp>
using namespace icedem;
int main() {
  Simulation<double, LinearContact<double>> sim(ParticleStore<double>{});
  sim.add_structure(geom::Plane<double>{}, 42.0);
  return 0;
}
