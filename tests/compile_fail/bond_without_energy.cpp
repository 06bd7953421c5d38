// expect: bond model: needs `double energy(const store_type&, index_t) const`
// A bond model that has everything but its strain energy.
#include <icedem/sim/simulation.hpp>
using namespace icedem;
struct Store {
  std::vector<index_t> a, b;
  std::vector<std::uint8_t> intact;
  [[nodiscard]] index_t size() const { return 0; }
  template <class Self, class V>
  static void fields(Self&, V&&) {}
};
struct NoEnergy {
  using store_type = Store;
  static constexpr bool has_bonds = true, can_break = false;
  BondCreationLimits creation() const { return {}; }
  bool keep_compression_contact() const { return false; }
  void init(Store&, const ParticleStore<double>&, index_t) const {}
  void prepare(Store&) const {}
  index_t update(Store&, ParticleStore<double>&, index_t, index_t, double, std::uint8_t*) const {
    return 0;
  }
  BondBreak on_break(const Store&, const ParticleStore<double>&, index_t) const { return {}; }
  void release(Store&, index_t) const {}
  LinkStiffness stiffness(const Store&, index_t) const { return {}; }
  bool finite(const Store&, index_t) const { return true; }
};
int main() {
  Simulation<double, NoContact<double>, NoEnergy, NoBroadphase> sim(ParticleStore<double>{});
  return static_cast<int>(sim.steps());
}
