#pragma once
// The bond slot's contract. A bond model owns the physics of one kind of bond; the simulation
// owns the bond list, its adjacency and colouring, the order of the stages and the crack log,
// and calls the model only through the members below (docs/architecture.md, "a new bond law").
//
//   using store_type = ...;               per-bond state, with the bond list a, b, intact and a
//                                         field list (core/fields.hpp)
//   has_bonds, can_break                  static constexpr bool
//   creation()                            BondCreationLimits: which touching pairs it bonds
//   init(store, particles, k)             reference state of new bond k (a[k], b[k] are set)
//   prepare(store)                        once the bond list is final (e.g. strength scatter)
//   update(store, particles, k0, k1, dt, pending)
//                                         the intact bonds of [k0, k1) in order: new loads, their
//                                         forces and torques added to particles.f / .torque, and
//                                         pending[k] = a nonzero BreakMode for each bond that fails
//                                         (pending[k0..k1) is cleared first); returns how many
//   update_loads(store, particles, k0, k1, dt, pending, loads)
//                                         optional: update() with bond k's force on b and
//                                         torques on a and b written to loads[9k, 9k + 9)
//                                         instead of added to the particles (needed for
//                                         SimulationOptions::bond_sum_order = by_bond)
//   on_break(store, particles, k)         BondBreak: mode, dominant term, stress ratio, energy held
//   release(store, k)                     zero the loads of broken bond k
//   withdraw(store, particles, k)         optional: take bond k's forces and torques of this
//                                         step back off particles.f / .torque (a break is then
//                                         applied in the step it is found, not one step late)
//   energy(store, k)                      strain energy [J]
//   stiffness(store, k)                   LinkStiffness for the time-step guard
//   finite(store, k)                      whether bond k's loads are finite (watchdog)
//   keep_compression_contact()            a contact acts beside an intact bond in compression
//
// A model that misses a member fails Simulation's check_bond_model with one message per member.
#include <concepts>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "../core/types.hpp"
#include "../particles/particle_store.hpp"
#include "breakage.hpp"

namespace icedem {

/// Which touching pairs a bond model accepts: centre distance within
/// (r_a + r_b)(1 - max_overlap) .. (r_a + r_b)(1 + gap_tolerance).
struct BondCreationLimits {
  double gap_tolerance = 0.01;
  double max_overlap = 0.05;
};

/// What a bond model reports about a bond it breaks (crack log and energy ledger).
struct BondBreak {
  BreakMode mode = BreakMode::none;
  BreakTerm term = BreakTerm::none;
  double ratio = 0;   ///< stress / strength of the failing mode
  double energy = 0;  ///< strain energy the bond held [J]
};

/// The bond list every bond store carries.
template <class St>
concept BondList = requires(const St& s) {
  { s.a } -> std::convertible_to<const std::vector<index_t>&>;
  { s.b } -> std::convertible_to<const std::vector<index_t>&>;
  { s.intact } -> std::convertible_to<const std::vector<std::uint8_t>&>;
  { s.size() } -> std::convertible_to<index_t>;
};

namespace detail {
template <class B>
concept HasStore = requires {
  typename B::store_type;
};
template <class B, class S>
concept BondCore = HasStore<B> &&
    requires(const B& m, typename B::store_type& st, ParticleStore<S>& p, index_t k, S dt,
             std::uint8_t* pend) {
  { m.update(st, p, k, k, dt, pend) } -> std::same_as<index_t>;
};
}  // namespace detail

/// Full contract of a bond model in scalar S (a model without bonds only says so).
template <class B, class S>
concept BondModel = (!B::has_bonds) ||
                    (detail::BondCore<B, S> && BondList<typename B::store_type> &&
                     requires(const B& m, typename B::store_type& st,
                              const typename B::store_type& cst, const ParticleStore<S>& cp,
                              index_t k) {
                       { B::can_break } -> std::convertible_to<bool>;
                       { m.creation() } -> std::same_as<BondCreationLimits>;
                       {m.init(st, cp, k)};
                       {m.prepare(st)};
                       { m.on_break(cst, cp, k) } -> std::same_as<BondBreak>;
                       {m.release(st, k)};
                       { m.energy(cst, k) } -> std::convertible_to<double>;
                       { m.stiffness(cst, k) } -> std::same_as<LinkStiffness>;
                       { m.finite(cst, k) } -> std::convertible_to<bool>;
                       { m.keep_compression_contact() } -> std::convertible_to<bool>;
                     });

/// The same contract member by member, one readable message for each one missing (the
/// simulation calls it in a static_assert, so a wrong policy stops there).
template <class B, class S>
consteval bool check_bond_model() {
  static_assert(
      requires { B::has_bonds; },
      "bond model: needs `static constexpr bool has_bonds` (NoBonds: false)");
  if constexpr (requires { requires !B::has_bonds; }) {
    return true;
  } else if constexpr (!detail::HasStore<B>) {
    static_assert(detail::HasStore<B>,
                  "bond model: needs `using store_type = ...` (the per-bond state)");
    return false;
  } else {
    using St = typename B::store_type;
    static_assert(BondList<St>,
                  "bond model: store_type needs the bond list: std::vector<index_t> a, b, "
                  "std::vector<std::uint8_t> intact and size()");
    static_assert(
        requires { St::fields(std::declval<St&>(), [](const char*, auto&, unsigned) {}); },
        "bond model: store_type needs a field list: template <class Self, class V> "
        "static void fields(Self&, V&&) (core/fields.hpp)");
    static_assert(
        requires { B::can_break; }, "bond model: needs `static constexpr bool can_break`");
    static_assert(
        requires(const B& m) {
          { m.creation() } -> std::same_as<BondCreationLimits>;
        },
        "bond model: needs `BondCreationLimits creation() const` (which pairs it bonds)");
    static_assert(
        requires(const B& m, St& st, const ParticleStore<S>& p, index_t k) { m.init(st, p, k); },
        "bond model: needs `void init(store_type&, const ParticleStore<S>&, index_t k) const` "
        "(the reference state of a new bond)");
    static_assert(
        requires(const B& m, St& st) { m.prepare(st); },
        "bond model: needs `void prepare(store_type&) const` (called once the bond list "
        "is final)");
    static_assert(detail::BondCore<B, S>,
                  "bond model: needs `index_t update(store_type&, ParticleStore<S>&, index_t k0, "
                  "index_t k1, S dt, std::uint8_t* pending) const` (the bond stage's kernel)");
    static_assert(
        requires(const B& m, const St& st, const ParticleStore<S>& p, index_t k) {
          { m.on_break(st, p, k) } -> std::same_as<BondBreak>;
        },
        "bond model: needs `BondBreak on_break(const store_type&, const ParticleStore<S>&, "
        "index_t) const` (what the crack log records)");
    static_assert(
        requires(const B& m, St& st, index_t k) { m.release(st, k); },
        "bond model: needs `void release(store_type&, index_t) const` (zero the loads "
        "of a broken bond)");
    static_assert(
        requires(const B& m, const St& st, index_t k) {
          { m.energy(st, k) } -> std::convertible_to<double>;
        },
        "bond model: needs `double energy(const store_type&, index_t) const` (strain energy [J])");
    static_assert(
        requires(const B& m, const St& st, index_t k) {
          { m.stiffness(st, k) } -> std::same_as<LinkStiffness>;
        },
        "bond model: needs `LinkStiffness stiffness(const store_type&, index_t) const` (for the "
        "time-step guard)");
    static_assert(
        requires(const B& m, const St& st, index_t k) {
          { m.finite(st, k) } -> std::convertible_to<bool>;
        },
        "bond model: needs `bool finite(const store_type&, index_t) const` (for the watchdog)");
    static_assert(
        requires(const B& m) {
          { m.keep_compression_contact() } -> std::convertible_to<bool>;
        },
        "bond model: needs `bool keep_compression_contact() const`");
    return true;
  }
}

/// The store of a simulation without bonds: holds nothing (an empty type).
struct NoBondStore {
  [[nodiscard]] index_t size() const noexcept { return 0; }
  [[nodiscard]] index_t count_intact() const noexcept { return 0; }
  template <class Self, class V>
  static void fields(Self&, V&&) {}
};

/// No bonds (granular scenes): the null bond policy.
struct NoBonds {
  static constexpr bool has_bonds = false;
  static constexpr bool can_break = false;
  using store_type = NoBondStore;
};

/// Kept for code written against the first version: any type with has_bonds.
template <class B>
concept BondPolicy = requires {
  { B::has_bonds } -> std::convertible_to<bool>;
};

static_assert(BondModel<NoBonds, double>);

}  // namespace icedem
