#pragma once
// Body forces: per-particle loads that depend on the particle alone (gravity; water comes with
// water.hpp). Each is a small value type with apply(); BodyForces<...> composes several.
#include <algorithm>
#include <concepts>
#include <cstdint>
#include <limits>
#include <tuple>
#include <vector>

#include "../core/error.hpp"
#include "../core/types.hpp"

namespace icedem {

/// Per-particle inputs a body force may read.
template <class S>
struct BodyState {
  Vec3<S> x, v, omega;
  S radius, mass;
  index_t index;  ///< position in the particle store
};

/// The bond list as a body force that depends on its particle's neighbours may read it
/// (optional member topology(positions, bonds) of a body force, e.g. CellDrag's exposed faces):
/// bond k joins a[k] and b[k] and holds while intact[k] != 0. Empty for an unbonded scene.
struct BondListView {
  const index_t* a = nullptr;
  const index_t* b = nullptr;
  const std::uint8_t* intact = nullptr;
  std::size_t size = 0;
};

/// What limits the time step of a body force on one particle (critical_step, optional member
/// of a body force): the step and the mode, e.g. buoyancy's hydrostatic stiffness or the
/// relaxation rate of drag at the speed the guard must cover.
struct BodyLimit {
  double dt = std::numeric_limits<double>::infinity();
  const char* mode = "none";
};

/// Constant gravitational acceleration g (default -9.80665 m/s^2 along z).
template <class S = double>
struct Gravity {
  Vec3<S> g = Vec3<S>(0, 0, S(-standard_gravity));
  static constexpr bool conservative = true;
  void apply(const BodyState<S>& b, Vec3<S>& f, Vec3<S>&) const { f += b.mass * g; }
  /// Potential energy -m g.x [J].
  [[nodiscard]] S potential(const BodyState<S>& b) const { return -b.mass * g.dot(b.x); }
};

/// Constant point loads (force and moment) on chosen particles, e.g. a cantilever's tip load.
/// Non-conservative in the ledger's sense: their work is booked as external work.
template <class S = double>
struct PointLoads {
  struct Load {
    index_t index;
    Vec3<S> force = Vec3<S>::Zero();
    Vec3<S> moment = Vec3<S>::Zero();
  };
  std::vector<Load> loads;  ///< sorted by index (add() keeps the order)
  static constexpr bool conservative = false;
  void add(index_t i, const Vec3<S>& f, const Vec3<S>& m = Vec3<S>::Zero()) {
    for (int k = 0; k < 3; ++k) {
      require_finite("point load force", static_cast<double>(f[k]));
      require_finite("point load moment", static_cast<double>(m[k]));
    }
    auto it = std::lower_bound(loads.begin(), loads.end(), i,
                               [](const Load& l, index_t j) { return l.index < j; });
    if (it != loads.end() && it->index == i) {
      it->force += f;
      it->moment += m;
    } else {
      loads.insert(it, Load{i, f, m});
    }
  }
  void apply(const BodyState<S>& b, Vec3<S>& f, Vec3<S>& t) const {
    if (loads.empty()) return;
    auto it = std::lower_bound(loads.begin(), loads.end(), b.index,
                               [](const Load& l, index_t j) { return l.index < j; });
    if (it != loads.end() && it->index == b.index) {
      f += it->force;
      t += it->moment;
    }
  }
  [[nodiscard]] S potential(const BodyState<S>&) const { return 0; }
};

/// No body force.
template <class S = double>
struct NoBodyForce {
  static constexpr bool conservative = true;
  void apply(const BodyState<S>&, Vec3<S>&, Vec3<S>&) const {}
  [[nodiscard]] S potential(const BodyState<S>&) const { return 0; }
};

/// Several body forces applied in order. Non-conservative members (drag) report potential 0;
/// their work shows up in the ledger as external work.
template <class S, class... F>
struct BodyForces {
  std::tuple<F...> forces;
  BodyForces() = default;
  explicit BodyForces(F... f) : forces(std::move(f)...) {}
  static constexpr bool conservative = (F::conservative && ...);
  void apply(const BodyState<S>& b, Vec3<S>& f, Vec3<S>& t) const {
    std::apply([&](const auto&... x) { (x.apply(b, f, t), ...); }, forces);
  }
  /// Only the members without a potential (drag, point loads): their work is external work in
  /// the energy ledger, while gravity and buoyancy enter it through potential().
  void apply_nonconservative(const BodyState<S>& b, Vec3<S>& f, Vec3<S>& t) const {
    std::apply(
        [&](const auto&... x) {
          auto one = [&](const auto& y) {
            if constexpr (!std::decay_t<decltype(y)>::conservative) y.apply(b, f, t);
          };
          (one(x), ...);
        },
        forces);
  }
  [[nodiscard]] S potential(const BodyState<S>& b) const {
    return std::apply([&](const auto&... x) { return (S(0) + ... + x.potential(b)); }, forces);
  }
  /// Tells the members that read the bond list (topology(x, bonds)) that it changed.
  template <class X>
  void topology(const X& x, const BondListView& bonds) {
    std::apply(
        [&](auto&... y) {
          auto one = [&](auto& z) {
            if constexpr (requires { z.topology(x, bonds); }) z.topology(x, bonds);
          };
          (one(y), ...);
        },
        forces);
  }
  /// The tightest limit of the members that have one.
  [[nodiscard]] BodyLimit critical_step(const BodyState<S>& b, double speed) const {
    BodyLimit best;
    std::apply(
        [&](const auto&... x) {
          auto one = [&](const auto& y) {
            if constexpr (requires { y.critical_step(b, speed); }) {
              const BodyLimit l = y.critical_step(b, speed);
              if (l.dt < best.dt) best = l;
            }
          };
          (one(x), ...);
        },
        forces);
    return best;
  }
};

template <class B, class S>
concept BodyForcePolicy = requires(const B& bf, const BodyState<S>& b, Vec3<S>& f) {
  {bf.apply(b, f, f)};
  { bf.potential(b) } -> std::convertible_to<S>;
};

template <class B>
inline constexpr bool is_null_body_force = false;
template <class S>
inline constexpr bool is_null_body_force<NoBodyForce<S>> = true;

static_assert(BodyForcePolicy<Gravity<double>, double>);
static_assert(BodyForcePolicy<NoBodyForce<double>, double>);
static_assert(BodyForcePolicy<PointLoads<double>, double>);
static_assert(BodyForcePolicy<BodyForces<double, Gravity<double>>, double>);

}  // namespace icedem
