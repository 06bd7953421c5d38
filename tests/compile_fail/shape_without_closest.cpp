// expect: add_structure: the shape needs `geom::SurfacePoint<S> closest(const Vec3<S>&) const`
// A structure whose shape has no closest-point query.
#include <icedem/sim/simulation.hpp>
using namespace icedem;
struct Blob {
  void validate() const {}
};
int main() {
  Simulation<double, LinearContact<double>> sim(ParticleStore<double>{});
  sim.add_structure(Blob{}, LinearContact<double>{});
  return 0;
}
