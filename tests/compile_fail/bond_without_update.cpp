// expect: bond model: needs `index_t update(store_type&
// A bond model with a store but no kernel.
#include <icedem/sim/simulation.hpp>
struct Store {
  std::vector<icedem::index_t> a, b;
  std::vector<std::uint8_t> intact;
  [[nodiscard]] icedem::index_t size() const { return 0; }
  template <class Self, class V>
  static void fields(Self&, V&&) {}
};
struct NoKernel {
  using store_type = Store;
  static constexpr bool has_bonds = true;
  static constexpr bool can_break = false;
};
int main() {
  icedem::Simulation<double, icedem::NoContact<double>, NoKernel, icedem::NoBroadphase> sim(
      icedem::ParticleStore<double>{});
  return static_cast<int>(sim.steps());
}
