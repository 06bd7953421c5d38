#pragma once
// ParticleStore: structure-of-arrays storage of spheres.
#include <algorithm>
#include <numeric>
#include <vector>

#include "../core/error.hpp"
#include "../core/fields.hpp"
#include "../core/types.hpp"

namespace icedem {

/// How the integrator treats a particle.
enum class Motion : std::uint8_t {
  free = 0,    ///< integrated from its forces
  fixed = 1,   ///< never moves (v = omega = 0)
  driven = 2,  ///< moves with its prescribed (constant) velocity and angular velocity
  guided = 3,  ///< horizontal velocity (x, y) prescribed; vertical motion and spin integrated
               ///< from its loads (a far-field edge that pushes a floating sheet but leaves
               ///< heave and pitch free)
  ghost = 4,   ///< another rank's particle in a distributed run (mpi/bonded_run.hpp): its loads
               ///< are computed, it is not integrated (its owner's state overwrites it), and
               ///< the energy ledger books none of it (half of a pair or bond it shares with an
               ///< owned particle: the owner's rank books the other half). Not checkpointed.
};

/// The share of a particle's energy terms its simulation books (0 for a ghost, else 1).
[[nodiscard]] constexpr double ledger_share(Motion m) noexcept {
  return m == Motion::ghost ? 0.0 : 1.0;
}

/// Whether the integrator moves the particle from its loads (in at least one direction).
[[nodiscard]] constexpr bool integrated(Motion m) noexcept {
  return m == Motion::free || m == Motion::guided;
}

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
    check_sphere(pos, r, density);
    const index_t i = size();
    grow_to(static_cast<std::size_t>(i) + 1);
    set_sphere(i, pos, r, density, gid);
    return i;
  }

  /// Appends many free spheres at once (one allocation); returns the index of the first.
  index_t append(const std::vector<Vec3<S>>& pos, const std::vector<S>& r, S density) {
    if (pos.size() != r.size()) throw InputError("append: positions and radii differ in length");
    // validate everything before growing: a throw must leave the store as it was
    require_positive("density", static_cast<double>(density));
    for (std::size_t k = 0; k < pos.size(); ++k) check_sphere(pos[k], r[k], density);
    const index_t first = size();
    grow_to(static_cast<std::size_t>(first) + pos.size());
    for (std::size_t k = 0; k < pos.size(); ++k)
      set_sphere(first + static_cast<index_t>(k), pos[k], r[k], density, -1);
    return first;
  }

  /// Sphere moment of inertia 2/5 m r^2 of particle i.
  [[nodiscard]] S inertia(index_t i) const { return S(0.4) * mass[i] * radius[i] * radius[i]; }

  /// Marks particle i a ghost (Motion::ghost), keeping its mass and motion.
  void set_ghost(index_t i) { motion[idx(i)] = Motion::ghost; }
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
  /// Prescribes the horizontal velocity (vx, vy) of particle i; its vertical velocity and its
  /// spin stay free (integrated from its loads), starting from `vz` and zero spin.
  void set_guided(index_t i, S vx, S vy, S vz = 0) {
    require_finite("guided velocity x", static_cast<double>(vx));
    require_finite("guided velocity y", static_cast<double>(vy));
    require_finite("guided velocity z", static_cast<double>(vz));
    motion[idx(i)] = Motion::guided;
    v.col(i) = Vec3<S>(vx, vy, vz);
    inv_mass[i] = S(1) / mass[i];
    inv_inertia[i] = S(1) / inertia(i);
  }
  /// Sets the mass of particle i (e.g. the mass of the lattice cell it stands for, physics.md
  /// 6) and its inverse mass and inertia to match its motion.
  void set_mass(index_t i, S m) {
    require_positive("particle mass", static_cast<double>(m));
    mass[i] = m;
    const bool moves = integrated(motion[idx(i)]);
    inv_mass[i] = moves ? S(1) / m : S(0);
    inv_inertia[i] = moves ? S(1) / inertia(i) : S(0);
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
  /// Marks orientations on or off without touching them (a checkpoint restored them).
  void set_orientation_flag(bool on) {
    orient_ = on;
    if (!on) orientation.clear();
  }

  /// Reorders every field so that new index k holds old particle perm[k].
  void permute(const std::vector<index_t>& perm) {
    if (static_cast<index_t>(perm.size()) != size())
      throw InputError("permute: wrong permutation size");
    field::permute(*this, perm);
  }

  /// Bytes held by the particle fields (for memory reports).
  [[nodiscard]] std::size_t bytes() const noexcept { return field::bytes(*this); }

  /// The field list (core/fields.hpp): resize, permutation, state hash (position, velocity,
  /// spin), checkpoint and memory accounting all walk it. Orientations are an optional field.
  template <class Self, class V>
  static void fields(Self& s, V&& visit) {
    visit("position", s.x, field::state);
    visit("velocity", s.v, field::state);
    visit("angular velocity", s.omega, field::state);
    visit("force", s.f, field::none);
    visit("torque", s.torque, field::none);
    visit("radius", s.radius, field::positive);
    visit("mass", s.mass, field::positive);
    visit("inverse mass", s.inv_mass, field::non_negative);
    visit("inverse inertia", s.inv_inertia, field::non_negative);
    visit("particle ids", s.id, field::none);
    visit("motion flags", s.motion, field::none);
    visit("orientations", s.orientation, field::optional);
  }

 private:
  static std::size_t idx(index_t i) { return static_cast<std::size_t>(i); }
  static void check_sphere(const Vec3<S>& pos, S r, S density) {
    require_positive("radius", static_cast<double>(r));
    require_positive("density", static_cast<double>(density));
    for (int k = 0; k < 3; ++k) require_finite("position", static_cast<double>(pos[k]));
  }
  void set_sphere(index_t i, const Vec3<S>& pos, S r, S density, id_t gid) {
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
    id[idx(i)] = gid >= 0 ? gid : next_id_;
    next_id_ = std::max(next_id_, id[idx(i)] + 1);
    motion[idx(i)] = Motion::free;
  }
  void grow_to(std::size_t n) {
    field::resize(*this, n);  // every field but the optional orientations
    if (orient_) orientation.resize(n, Eigen::Quaternion<S>::Identity());
  }
  bool orient_ = false;
  id_t next_id_ = 0;
};

}  // namespace icedem
