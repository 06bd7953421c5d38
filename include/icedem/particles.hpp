#pragma once
// ParticleStore: structure-of-arrays storage of spheres.
#include <algorithm>
#include <numeric>
#include <vector>

#include "core/error.hpp"
#include "core/types.hpp"

namespace icedem {

/// How the integrator treats a particle.
enum class Motion : std::uint8_t {
  free = 0,    ///< integrated from its forces
  fixed = 1,   ///< never moves (v = omega = 0)
  driven = 2,  ///< moves with its prescribed (constant) velocity and angular velocity
};

/// Structure of arrays of spheres. One Eigen 3xN matrix per vector field; orientation
/// quaternions exist only when enable_orientation() was called (a policy that needs them asks).
/// Driven particles keep their prescribed v and omega in the ordinary velocity fields.
template <Scalar S = double>
class ParticleStore {
 public:
  using scalar = S;

  Mat3X<S> x;             ///< position [m]
  Mat3X<S> v;             ///< velocity [m/s]
  Mat3X<S> omega;         ///< angular velocity [rad/s]
  Mat3X<S> f;             ///< net force of the current step [N]
  Mat3X<S> torque;        ///< net torque of the current step [N m]
  ArrayX<S> radius;       ///< [m]
  ArrayX<S> mass;         ///< [kg]
  ArrayX<S> inv_mass;     ///< [1/kg], 0 for fixed and driven particles
  ArrayX<S> inv_inertia;  ///< [1/(kg m^2)], sphere: 1 / (2/5 m r^2); 0 when not free
  std::vector<id_t> id;   ///< stable global id
  std::vector<Motion> motion;
  std::vector<Eigen::Quaternion<S>> orientation;  ///< empty unless enabled

  [[nodiscard]] index_t size() const noexcept { return static_cast<index_t>(id.size()); }
  [[nodiscard]] bool empty() const noexcept { return id.empty(); }
  [[nodiscard]] bool has_orientation() const noexcept { return !orientation.empty() || orient_; }

  void reserve(index_t n) {
    id.reserve(static_cast<std::size_t>(n));
    motion.reserve(static_cast<std::size_t>(n));
  }

  /// Adds a free sphere of the given radius [m] and density [kg/m^3]; returns its index.
  index_t add(const Vec3<S>& pos, S r, S density, id_t gid = -1) {
    require_positive("radius", static_cast<double>(r));
    require_positive("density", static_cast<double>(density));
    for (int k = 0; k < 3; ++k) require_finite("position", static_cast<double>(pos[k]));
    const index_t i = size();
    const auto n = static_cast<Eigen::Index>(i) + 1;
    grow(n);
    x.col(i) = pos;
    v.col(i).setZero();
    omega.col(i).setZero();
    f.col(i).setZero();
    torque.col(i).setZero();
    radius[i] = r;
    const S m = S(4.0 / 3.0 * pi) * r * r * r * density;
    mass[i] = m;
    inv_mass[i] = S(1) / m;
    inv_inertia[i] = S(1) / (S(0.4) * m * r * r);
    id.push_back(gid >= 0 ? gid : next_id_);
    next_id_ = std::max(next_id_, id.back() + 1);
    motion.push_back(Motion::free);
    if (orient_) orientation.push_back(Eigen::Quaternion<S>::Identity());
    return i;
  }

  /// Appends many free spheres at once (one allocation); returns the index of the first.
  index_t append(const std::vector<Vec3<S>>& pos, const std::vector<S>& r, S density) {
    if (pos.size() != r.size()) throw InputError("append: positions and radii differ in length");
    // validate everything before growing: a throw must leave the store as it was (add() below
    // writes into pre-grown columns, which would otherwise outnumber size())
    require_positive("density", static_cast<double>(density));
    for (std::size_t k = 0; k < pos.size(); ++k) {
      require_positive("radius", static_cast<double>(r[k]));
      for (int c = 0; c < 3; ++c) require_finite("position", static_cast<double>(pos[k][c]));
    }
    const index_t first = size();
    reserve(first + static_cast<index_t>(pos.size()));
    grow(static_cast<Eigen::Index>(first) + static_cast<Eigen::Index>(pos.size()));
    // grow() sized the arrays; add() below writes in place without reallocating
    for (std::size_t k = 0; k < pos.size(); ++k) add(pos[k], r[k], density);
    return first;
  }

  /// Sphere moment of inertia 2/5 m r^2 of particle i.
  [[nodiscard]] S inertia(index_t i) const { return S(0.4) * mass[i] * radius[i] * radius[i]; }

  void set_fixed(index_t i) {
    motion[idx(i)] = Motion::fixed;
    v.col(i).setZero();
    omega.col(i).setZero();
    inv_mass[i] = 0;
    inv_inertia[i] = 0;
  }
  /// Prescribes a constant velocity (and angular velocity) for particle i.
  void set_driven(index_t i, const Vec3<S>& vel, const Vec3<S>& ang = Vec3<S>::Zero()) {
    for (int k = 0; k < 3; ++k) {
      require_finite("driven velocity", static_cast<double>(vel[k]));
      require_finite("driven angular velocity", static_cast<double>(ang[k]));
    }
    motion[idx(i)] = Motion::driven;
    v.col(i) = vel;
    omega.col(i) = ang;
    inv_mass[i] = 0;
    inv_inertia[i] = 0;
  }
  void set_free(index_t i) {
    motion[idx(i)] = Motion::free;
    inv_mass[i] = S(1) / mass[i];
    inv_inertia[i] = S(1) / inertia(i);
  }

  /// The id the next added particle gets when none is given.
  [[nodiscard]] id_t next_id() const noexcept { return next_id_; }
  /// Restores the id counter (checkpoint restart): later particles continue from it.
  void set_next_id(id_t n) noexcept { next_id_ = n; }

  /// Turns on orientation quaternions (identity for existing particles).
  void enable_orientation() {
    orient_ = true;
    orientation.assign(id.size(), Eigen::Quaternion<S>::Identity());
  }

  /// Reorders every field so that new index k holds old particle perm[k].
  void permute(const std::vector<index_t>& perm) {
    const index_t n = size();
    if (static_cast<index_t>(perm.size()) != n) throw InputError("permute: wrong permutation size");
    auto pm = [&](Mat3X<S>& m) {
      Mat3X<S> t(3, n);
      for (index_t k = 0; k < n; ++k) t.col(k) = m.col(perm[idx(k)]);
      m.swap(t);
    };
    auto pa = [&](ArrayX<S>& a) {
      ArrayX<S> t(n);
      for (index_t k = 0; k < n; ++k) t[k] = a[perm[idx(k)]];
      a.swap(t);
    };
    pm(x), pm(v), pm(omega), pm(f), pm(torque);
    pa(radius), pa(mass), pa(inv_mass), pa(inv_inertia);
    std::vector<id_t> nid(id.size());
    std::vector<Motion> nm(motion.size());
    for (index_t k = 0; k < n; ++k) nid[idx(k)] = id[idx(perm[idx(k)])];
    for (index_t k = 0; k < n; ++k) nm[idx(k)] = motion[idx(perm[idx(k)])];
    id.swap(nid);
    motion.swap(nm);
    if (!orientation.empty()) {
      std::vector<Eigen::Quaternion<S>> no(orientation.size());
      for (index_t k = 0; k < n; ++k) no[idx(k)] = orientation[idx(perm[idx(k)])];
      orientation.swap(no);
    }
  }

  /// Bytes held by the particle fields (for memory reports).
  [[nodiscard]] std::size_t bytes() const noexcept {
    const std::size_t n = id.size();
    return n * (15 * sizeof(S) + 4 * sizeof(S) + sizeof(id_t) + sizeof(Motion)) +
           orientation.size() * sizeof(Eigen::Quaternion<S>);
  }

 private:
  static std::size_t idx(index_t i) { return static_cast<std::size_t>(i); }
  void grow(Eigen::Index n) {
    if (x.cols() >= n) return;
    // amortised growth: Eigen's conservativeResize reallocates, so grow geometrically
    x.conservativeResize(3, n);
    v.conservativeResize(3, n);
    omega.conservativeResize(3, n);
    f.conservativeResize(3, n);
    torque.conservativeResize(3, n);
    radius.conservativeResize(n);
    mass.conservativeResize(n);
    inv_mass.conservativeResize(n);
    inv_inertia.conservativeResize(n);
  }
  bool orient_ = false;
  id_t next_id_ = 0;
};

}  // namespace icedem
