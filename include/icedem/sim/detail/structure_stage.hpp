#pragma once
// The structure stage: sphere-structure contacts. StructureOf<S, Shape, Law> implements a
// structure's model (geometry/structure.hpp) for one shape and one contact law: the loop over
// the structure's candidate spheres is compiled for them, and the stage calls it once per
// structure and step.
//
// Determinism: the spheres' loads are written per candidate (each sphere once per structure);
// the body's force and moment are summed serially in candidate order.
#include <algorithm>
#include <memory>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "../../contact/contact_law.hpp"
#include "../../core/parallel.hpp"
#include "../../geometry/mount.hpp"
#include "../../geometry/structure.hpp"
#include "../../particles/particle_store.hpp"
#include "../energy.hpp"

namespace icedem::detail {

template <class S, class G, class Law>
class StructureOf final : public StructureModel<S> {
 public:
  StructureOf(G g, Law law) : g_(std::move(g)), law_(std::move(law)) {}

  [[nodiscard]] geom::SurfacePoint<S> closest(const Vec3<S>& p) const override {
    return g_.closest(p);
  }
  void mark_near(const ParticleStore<S>& p, const Vec3<S>& disp, S skin,
                 std::vector<std::uint8_t>& near) const override {
    const index_t n = p.size();
    ICEDEM_OMP_FOR(n)
    for (index_t i = 0; i < n; ++i) {
      const auto sp = g_.closest(Vec3<S>(p.x.col(i) - disp));
      if (sp.distance < p.radius[i] + skin) near[static_cast<std::size_t>(i)] = 1;
    }
  }
  StageSums contacts(ParticleStore<S>& p, Structure<S>& s, const Mat3X<S>& vpred, bool pred, S dt,
                     bool energy) const override {
    return energy ? run<true>(p, s, vpred, pred, dt) : run<false>(p, s, vpred, pred, dt);
  }
  [[nodiscard]] double max_normal_stiffness(S m, S r) const override {
    return static_cast<double>(law_.max_normal_stiffness(m, r));
  }
  [[nodiscard]] double max_tangential_stiffness(S m, S r) const override {
    return static_cast<double>(law_.max_tangential_stiffness(m, r));
  }
  [[nodiscard]] double damping_ratio() const override {
    return static_cast<double>(law_.damping_ratio());
  }
  [[nodiscard]] const std::type_info& law_type() const override { return typeid(Law); }
  [[nodiscard]] const std::type_info& shape_type() const override { return typeid(G); }
  [[nodiscard]] const void* law_ptr() const override { return &law_; }
  [[nodiscard]] const void* shape_ptr() const override { return &g_; }

 private:
  template <bool Energy>
  StageSums run(ParticleStore<S>& p, Structure<S>& s, const Mat3X<S>& vpred, bool pred,
                S dt) const {
    const auto nc = static_cast<index_t>(s.candidates.size());
    StageSums sums;
    parallel_accumulate(
        nc >= parallel_threshold, 0, nc, sums,
        [&](std::int64_t qq, StageSums& acc) ICEDEM_LAMBDA_INLINE {
          const auto q = static_cast<Eigen::Index>(qq);
          const index_t i = s.candidates[static_cast<std::size_t>(q)];
          auto sp = g_.closest(Vec3<S>(p.x.col(i) - s.displacement));
          const S delta = p.radius[i] - sp.distance;
          const double w = ledger_share(p.motion[static_cast<std::size_t>(i)]);
          if (delta <= S(0)) {
            if constexpr (Energy)
              acc.df += w * static_cast<double>(law_.separation_energy(s.history.col(q)));
            s.history.col(q).setZero();
            s.buf_force.col(q).setZero();
            return;
          }
          const Vec3<S> n = -sp.normal;  // from the sphere (i) to the body (j)
          const Vec3<S> xc = p.x.col(i) + (p.radius[i] - S(0.5) * delta) * n;
          // the body's velocity: the prescribed one, plus the mount's (rigid: exactly the
          // prescribed one, so that a rigid structure's arithmetic is the same as before)
          const Vec3<S> vs = s.mount < 0 ? s.velocity : Vec3<S>(s.velocity + s.response_velocity);
          const Vec3<S> vrel = vs - (p.v.col(i) + p.omega.col(i).cross(Vec3<S>(xc - p.x.col(i))));
          const S vn = vrel.dot(n);
          const Vec3<S> vt = vrel - vn * n;
          const Vec3<S> vs_end =
              s.mount < 0 ? s.velocity : Vec3<S>(s.velocity + s.response_predicted);
          const S vn_end = pred ? Vec3<S>(vs_end - vpred.col(i)).dot(n) : vn;
          Vec3<S> h = s.history.col(q);
          const ContactForce<S> cf = law_(delta, -vn_end, n, vt, p.mass[i], p.radius[i], dt, h);
          s.history.col(q) = h;
          const Vec3<S> fbody = cf.fn * n + cf.ft;
          p.f.col(i) -= fbody;
          p.torque.col(i) += Vec3<S>(xc - p.x.col(i)).cross(Vec3<S>(-fbody));
          s.buf_force.col(q) = fbody;
          s.buf_point.col(q) = xc;
          ++acc.count;
          if constexpr (Energy) {
            acc.el += w * static_cast<double>(cf.elastic);
            acc.dv += w * static_cast<double>(cf.dissipated_viscous);
            acc.df += w * static_cast<double>(cf.dissipated_friction);
          }
        });
    return sums;
  }
  G g_;
  Law law_;
};

/// The structures of a simulation and what the step does with them.
template <class S>
class StructureStage {
 public:
  std::vector<Structure<S>> list;
  std::vector<Mount<S>> mounts;  ///< compliant mounts (geometry/mount.hpp)
  double elastic = 0;            ///< elastic energy of the structure contacts, last step [J]

  template <class G, class Law>
  std::size_t add(const G& g, const Law& law, std::string name, const Vec3<S>& velocity) {
    Structure<S> s{};
    s.name = name.empty() ? "structure" + std::to_string(list.size()) : std::move(name);
    s.model = std::make_shared<const StructureOf<S, G, Law>>(g, law);
    s.velocity = velocity;
    list.push_back(std::move(s));
    return list.size() - 1;
  }
  /// Puts structures on a new compliant mount (checked: InputError naming the value).
  std::size_t add_mount(const MountParams<S>& mp, std::vector<std::size_t> members,
                        const Vec3<S>& u0, const Vec3<S>& v0) {
    mp.validate();
    if (members.empty()) throw InputError("add_mount: no structures to carry");
    for (std::size_t q = 0; q < members.size(); ++q) {
      const std::size_t k = members[q];
      if (k >= list.size())
        throw InputError("add_mount: structure index " + std::to_string(k) + " (there are " +
                         std::to_string(list.size()) + ")");
      if (list[k].mount >= 0)
        throw InputError("add_mount: structure '" + list[k].name + "' is already on mount " +
                         std::to_string(list[k].mount));
      for (std::size_t r = 0; r < q; ++r)
        if (members[r] == k)
          throw InputError("add_mount: structure '" + list[k].name + "' named twice");
      if (list[k].velocity != list[members[0]].velocity)
        throw InputError("add_mount: structure '" + list[k].name +
                         "' has another prescribed velocity than '" + list[members[0]].name +
                         "' (the structures of a mount move as one)");
    }
    for (int c = 0; c < 3; ++c) {
      require_finite("add_mount: initial displacement", static_cast<double>(u0[c]));
      require_finite("add_mount: initial velocity", static_cast<double>(v0[c]));
    }
    Mount<S> m;
    m.params = mp;
    m.structures = std::move(members);
    for (int c = 0; c < 2; ++c) {
      if (!mp.axis(c).compliant() && (u0[c] != 0 || v0[c] != 0))
        throw InputError("add_mount: an initial displacement or velocity in direction " +
                         std::string(c == 0 ? "x" : "y") + ", which is rigid");
      if (mp.axis(c).compliant()) m.u[c] = u0[c], m.v[c] = v0[c];
    }
    if (u0[2] != 0 || v0[2] != 0)
      throw InputError(
          "add_mount: an initial displacement or velocity in z (a mount is rigid in z)");
    const auto id = static_cast<std::ptrdiff_t>(mounts.size());
    for (const std::size_t k : m.structures) {
      auto& s = list[k];
      s.mount = id;
      s.displacement += m.u;
      s.response_velocity = s.response_predicted = m.v;
      for (int c = 0; c < 2; ++c) s.rigid_axes[c] = mp.axis(c).compliant() ? S(0) : S(1);
    }
    mounts.push_back(std::move(m));
    start_mount(mounts.back());
    return mounts.size() - 1;
  }
  /// The mounts' accelerations from the last loads (the start of the first step).
  void start_mounts() {
    for (auto& m : mounts) start_mount(m);
  }
  /// First half of the step: rigid structures move on their prescribed path; a mount kicks its
  /// velocity by half a step and moves its structures by the prescribed motion plus its own.
  void move(S dt) {
    for (auto& s : list)
      if (s.mount < 0) s.displacement += s.velocity * dt;
    start_v_.resize(mounts.size());
    start_f_.resize(mounts.size());
    for (std::size_t q = 0; q < mounts.size(); ++q) {
      auto& m = mounts[q];
      start_v_[q] = m.v;
      start_f_[q] = spring_force(m);
      Vec3<S> du = Vec3<S>::Zero();
      for (int c = 0; c < 2; ++c)
        if (m.params.axis(c).compliant()) du[c] = mount::drift(m.u[c], m.v[c], m.a[c], dt);
      const Vec3<S> vpred = m.v + S(0.5) * dt * m.a;
      for (const std::size_t k : m.structures) {
        auto& s = list[k];
        s.displacement += s.velocity * dt + du;
        s.response_velocity = m.v;
        s.response_predicted = vpred;
      }
    }
  }
  /// Second half of the step, once the loads at the new position are known: each mount's
  /// acceleration under its structures' load and its second half kick; the dashpot's
  /// dissipation and the work of moving the base go to the ledger.
  void settle(S dt, EnergyLedger& ledger) {
    for (std::size_t q = 0; q < mounts.size(); ++q) {
      auto& m = mounts[q];
      Vec3<S> f = Vec3<S>::Zero();
      for (const std::size_t k : m.structures) f += list[k].force;
      m.force = f;
      double diss = 0;
      for (int c = 0; c < 2; ++c)
        if (m.params.axis(c).compliant())
          diss += mount::kick(m.params.axis(c), m.u[c], m.v[c], m.a[c], f[c], start_v_[q][c], dt);
      ledger.dissipated_structure += diss;
      const Vec3<S>& vb = list[m.structures[0]].velocity;
      ledger.work_structures -= 0.5 * static_cast<double>(dt) *
                                static_cast<double>(vb.dot(Vec3<S>(start_f_[q] + spring_force(m))));
      for (const std::size_t k : m.structures)
        list[k].response_velocity = list[k].response_predicted = m.v;
    }
  }
  /// The mounts' kinetic and spring energies [J].
  [[nodiscard]] double mount_kinetic() const {
    double e = 0;
    for (const auto& m : mounts) e += m.kinetic_energy(list[m.structures[0]].velocity);
    return e;
  }
  [[nodiscard]] double mount_spring() const {
    double e = 0;
    for (const auto& m : mounts) e += m.spring_energy();
    return e;
  }
  /// The largest natural angular frequency of the mounts [rad/s] (0: none).
  [[nodiscard]] double max_mount_omega() const {
    double w = 0;
    for (const auto& m : mounts) w = std::max(w, m.max_omega());
    return w;
  }
  /// Whether any structure's law has a dashpot (it then reads the predicted velocity).
  [[nodiscard]] bool damped() const {
    bool any = false;
    for (const auto& s : list) any = any || s.model->damping_ratio() > 0;
    return any;
  }
  /// Largest displacement of a structure since the last rebuild.
  [[nodiscard]] S moved() const {
    S ms = 0;
    for (const auto& s : list) ms = std::max(ms, (s.displacement - s.displacement_at_build).norm());
    return ms;
  }
  /// The first particle that map drops (map[i] < 0) while it touches a structure (a load on it
  /// last step, or a tangential history): {structure, candidate index}; {-1, -1} if none.
  [[nodiscard]] std::pair<std::ptrdiff_t, index_t> dropped_in_contact(
      const std::vector<index_t>& map) const {
    for (std::size_t k = 0; k < list.size(); ++k) {
      const auto& s = list[k];
      for (std::size_t q = 0; q < s.candidates.size(); ++q) {
        const auto e = static_cast<Eigen::Index>(q);
        const bool touching = (e < s.buf_force.cols() && !s.buf_force.col(e).isZero(0)) ||
                              (e < s.history.cols() && !s.history.col(e).isZero(0));
        if (touching && map[static_cast<std::size_t>(s.candidates[q])] < 0)
          return {static_cast<std::ptrdiff_t>(k), s.candidates[q]};
      }
    }
    return {-1, -1};
  }
  /// Particles were removed: map[i] is particle i's new index, or -1. The candidates that
  /// remain keep their histories (the next rebuild carries them over).
  void remap(const std::vector<index_t>& map) {
    for (auto& s : list) {
      std::vector<index_t> cand;
      std::vector<Eigen::Index> cols;
      for (std::size_t q = 0; q < s.candidates.size(); ++q) {
        const index_t ni = map[static_cast<std::size_t>(s.candidates[q])];
        if (ni < 0) continue;
        cand.push_back(ni);
        cols.push_back(static_cast<Eigen::Index>(q));
      }
      Mat3X<S> h(3, static_cast<Eigen::Index>(cols.size()));
      for (std::size_t q = 0; q < cols.size(); ++q)
        h.col(static_cast<Eigen::Index>(q)) = s.history.col(cols[q]);
      s.candidates = std::move(cand);
      s.history = std::move(h);
      s.buf_force.setZero(3, static_cast<Eigen::Index>(s.candidates.size()));
      s.buf_point.setZero(3, static_cast<Eigen::Index>(s.candidates.size()));
    }
  }
  /// New candidates (spheres within their radius + skin of the body), histories carried over.
  void rebuild(const ParticleStore<S>& p, S skin) {
    for (auto& s : list) {
      std::vector<index_t> cand;
      const index_t n = p.size();
      std::vector<std::uint8_t> near(static_cast<std::size_t>(n), 0);
      s.model->mark_near(p, s.displacement, skin, near);
      for (index_t i = 0; i < n; ++i)
        if (near[static_cast<std::size_t>(i)]) cand.push_back(i);
      Mat3X<S> h = Mat3X<S>::Zero(3, static_cast<Eigen::Index>(cand.size()));
      std::size_t o = 0;
      for (std::size_t q = 0; q < cand.size(); ++q) {
        while (o < s.candidates.size() && s.candidates[o] < cand[q]) ++o;
        if (o < s.candidates.size() && s.candidates[o] == cand[q])
          h.col(static_cast<Eigen::Index>(q)) = s.history.col(static_cast<Eigen::Index>(o));
      }
      s.candidates = std::move(cand);
      s.history = std::move(h);
      s.buf_force.resize(3, static_cast<Eigen::Index>(s.candidates.size()));
      s.buf_point.resize(3, static_cast<Eigen::Index>(s.candidates.size()));
      s.displacement_at_build = s.displacement;
    }
  }
  /// Every structure's contacts; its force and moment summed serially in candidate order.
  template <bool Energy>
  void compute(ParticleStore<S>& p, const Mat3X<S>& vpred, bool pred, S dt, EnergyLedger& ledger) {
    double el = 0, dv = 0, df = 0;
    for (auto& s : list) {
      const auto nc = static_cast<index_t>(s.candidates.size());
      const StageSums sums = s.model->contacts(p, s, vpred, pred, dt, Energy);
      Vec3<S> F = Vec3<S>::Zero(), M = Vec3<S>::Zero();
      const Vec3<S> ref = s.reference + s.displacement;
      for (index_t q = 0; q < nc; ++q) {
        if (s.buf_force.col(q).isZero(0)) continue;
        F += s.buf_force.col(q);
        M += Vec3<S>(s.buf_point.col(q) - ref).cross(Vec3<S>(s.buf_force.col(q)));
      }
      s.force = F;
      s.moment = M;
      s.contacts = static_cast<index_t>(sums.count);
      el += sums.el, dv += sums.dv, df += sums.df;
    }
    if constexpr (Energy) {
      elastic = el;
      ledger.dissipated_viscous += dv;
      ledger.dissipated_friction += df;
    }
  }

 private:
  static Vec3<S> spring_force(const Mount<S>& m) {
    Vec3<S> f = Vec3<S>::Zero();
    for (int c = 0; c < 2; ++c)
      f[c] = m.params.axis(c).stiffness * m.u[c] + m.params.axis(c).damping * m.v[c];
    return f;
  }
  void start_mount(Mount<S>& m) {
    Vec3<S> f = Vec3<S>::Zero();
    for (const std::size_t k : m.structures) f += list[k].force;
    m.force = f;
    for (int c = 0; c < 2; ++c)
      if (m.params.axis(c).compliant())
        m.a[c] = mount::acceleration(m.params.axis(c), m.u[c], m.v[c], f[c]);
  }
  std::vector<Vec3<S>> start_v_, start_f_;  ///< each mount's velocity and spring force at the
                                            ///< start of the step
};

}  // namespace icedem::detail
