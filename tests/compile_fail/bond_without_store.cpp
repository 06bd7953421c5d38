// expect: bond model: needs `using store_type = ...`
// A bond model that declares no per-bond state.
#include <icedem/sim/simulation.hpp>
struct Broken {
  static constexpr bool has_bonds = true;
  static constexpr bool can_break = false;
};
int main() {
  icedem::Simulation<double, icedem::NoContact<double>, Broken, icedem::NoBroadphase> sim(
      icedem::ParticleStore<double>{});
  return static_cast<int>(sim.steps());
}
