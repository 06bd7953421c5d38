#pragma once
// The time-step guard of a simulation (sim/timestep.hpp has the bound itself): the critical
// step of the current configuration from every active stiffness, and the mode that limits it.
//   - bonds: the exact 12x12 pair blocks of every intact bond (the model's LinkStiffness: axial,
//     shear, twist, bending), Gershgorin row sums per free particle;
//   - unbonded contact: the lightest free sphere pressed by contact_coordination identical
//     partners with the law's largest stiffness;
//   - each structure: the lightest free sphere against the rigid body with its law.
#include <string>
#include <vector>

#include "../core/parallel.hpp"
#include "../geometry/structure.hpp"
#include "../particles/particle_store.hpp"
#include "detail/body_stage.hpp"
#include "detail/bond_stage.hpp"
#include "timestep.hpp"

namespace icedem::detail {

struct ModeMask {
  bool axial = true, shear = true, twist = true, bending = true;
};

template <class S>
[[nodiscard]] Eigen::Matrix<double, 6, 1> scales(const ParticleStore<S>& p, index_t i) {
  return mass_scales(static_cast<double>(p.inv_mass[i]), static_cast<double>(p.inv_inertia[i]));
}

/// Link stiffness of bond k seen from particle i (i plays A), the modes of m only.
template <class S, class Bond>
[[nodiscard]] Mat12 bond_link(const ParticleStore<S>& p, const Bond& model,
                              const BondStage<S, Bond>& bonds, index_t k, index_t i, ModeMask m) {
  const index_t j = bonds.other(k, i);
  const LinkStiffness all = model.stiffness(bonds.store, k);
  LinkStiffness l;
  l.kn = m.axial ? all.kn : 0;
  l.ks = m.shear ? all.ks : 0;
  l.kt = m.twist ? all.kt : 0;
  l.kb = m.bending ? all.kb : 0;
  const Vec3<double> d = (p.x.col(j) - p.x.col(i)).template cast<double>();
  const double L = d.norm();
  const Vec3<double> n = d / L;
  const double ri = static_cast<double>(p.radius[i]), rj = static_cast<double>(p.radius[j]);
  const double ca = ri + 0.5 * (L - ri - rj);
  return link_stiffness(n, ca * n, (ca - L) * n, l);
}

/// Gershgorin bound on omega^2 of particle i's row over its intact bonds (the modes of m).
template <class S, class Bond>
[[nodiscard]] double bond_row(const ParticleStore<S>& p, const Bond& model,
                              const BondStage<S, Bond>& bonds, index_t i, ModeMask m) {
  GershgorinRows g;
  const auto si = scales(p, i);
  bonds.for_each_of(i, [&](index_t k) {
    if (bonds.intact(k))
      g.add(bond_link(p, model, bonds, k, i, m), si, scales(p, bonds.other(k, i)));
  });
  return g.bound(si);
}

template <class S, class Bond>
[[nodiscard]] std::string dominant_bond_mode(const ParticleStore<S>& p, const Bond& model,
                                             const BondStage<S, Bond>& bonds, index_t i) {
  const char* names[4] = {"bond axial", "bond shear", "bond twist", "bond bending"};
  double best = -1;
  int arg = 0;
  for (int mode = 0; mode < 4; ++mode) {
    const double b = bond_row(p, model, bonds, i, {mode == 0, mode == 1, mode == 2, mode == 3});
    if (b > best) best = b, arg = mode;
  }
  return names[arg];
}

/// Row bound of one link between a sphere (mass m, radius r) and an identical free partner
/// (partner = true) or a rigid wall (false), worst orientation (along x; isotropic in the bound).
[[nodiscard]] inline double pair_row(double m, double r, LinkStiffness l, bool partner) {
  const Vec3<double> n = Vec3<double>::UnitX();
  const Mat12 K = link_stiffness(n, r * n, -r * n, l);
  const auto s = mass_scales(1.0 / m, 1.0 / (0.4 * m * r * r));
  GershgorinRows g;
  g.add(K, s, partner ? s : Eigen::Matrix<double, 6, 1>::Zero());
  return g.bound(s);
}

template <class S>
[[nodiscard]] index_t lightest_free(const ParticleStore<S>& p) {
  index_t arg = -1;
  for (index_t i = 0; i < p.size(); ++i)
    if (integrated(p.motion[static_cast<std::size_t>(i)]) && (arg < 0 || p.mass[i] < p.mass[arg]))
      arg = i;
  return arg;
}

/// The critical step of the configuration and the mode that limits it. contact is the
/// sphere-sphere law, or nullptr when the scene has no sphere-sphere contacts; body forces that
/// limit the step (buoyancy, drag: critical_step) are evaluated on every free particle at
/// guard_speed or its own speed, whichever is larger.
template <class S, class Bond, class Contact, class Body>
[[nodiscard]] TimestepLimit timestep_limit(const ParticleStore<S>& p, const Bond& model,
                                           const BondStage<S, Bond>& bonds, const Contact* contact,
                                           const std::vector<Structure<S>>& structures,
                                           int coordination, const Body& body, double guard_speed) {
  TimestepLimit best;
  const index_t n = p.size();
  if constexpr (Bond::has_bonds) {
    // bonded network: exact pair blocks, per particle
    std::vector<double> row(static_cast<std::size_t>(n), 0.0);
    ICEDEM_OMP_FOR(n)
    for (index_t i = 0; i < n; ++i) {
      if (!integrated(p.motion[static_cast<std::size_t>(i)])) continue;
      row[static_cast<std::size_t>(i)] = bond_row(p, model, bonds, i, ModeMask{});
    }
    index_t arg = -1;
    double mx = 0;
    for (index_t i = 0; i < n; ++i)
      if (row[static_cast<std::size_t>(i)] > mx) mx = row[static_cast<std::size_t>(i)], arg = i;
    if (arg >= 0) {
      const double dt = critical_step(mx);
      if (dt < best.dt_crit) {
        best.dt_crit = dt;
        best.particle = p.id[static_cast<std::size_t>(arg)];
        best.mode = dominant_bond_mode(p, model, bonds, arg);
      }
    }
  }
  if (contact) {
    // unbonded contact: the lightest free sphere with `coordination` identical partners
    const index_t arg = lightest_free(p);
    if (arg >= 0) {
      const double m = static_cast<double>(p.mass[arg]), r = static_cast<double>(p.radius[arg]);
      const double kn = static_cast<double>(contact->max_normal_stiffness(S(m / 2), S(r / 2)));
      const double ks = static_cast<double>(contact->max_tangential_stiffness(S(m / 2), S(r / 2)));
      const double w2 = coordination * pair_row(m, r, {kn, ks, 0, 0}, true);
      const double dt = critical_step(w2, static_cast<double>(contact->damping_ratio()));
      if (dt < best.dt_crit)
        best = {dt, ks > kn ? "contact tangential" : "contact normal",
                p.id[static_cast<std::size_t>(arg)]};
    }
  }
  if constexpr (requires { body.critical_step(body_state(p, 0), 0.0); }) {
    for (index_t i = 0; i < n; ++i) {
      if (!integrated(p.motion[static_cast<std::size_t>(i)])) continue;
      const double speed = std::max(guard_speed, static_cast<double>(p.v.col(i).norm()));
      const BodyLimit l = body.critical_step(body_state(p, i), speed);
      if (l.dt < best.dt_crit) best = {l.dt, l.mode, p.id[static_cast<std::size_t>(i)]};
    }
  }
  for (const auto& s : structures) {
    const index_t arg = lightest_free(p);
    if (arg < 0) break;
    const double m = static_cast<double>(p.mass[arg]), r = static_cast<double>(p.radius[arg]);
    const double kn = s.model->max_normal_stiffness(S(m), S(r));
    const double ks = s.model->max_tangential_stiffness(S(m), S(r));
    const double dt =
        critical_step(pair_row(m, r, {kn, ks, 0, 0}, false), s.model->damping_ratio());
    if (dt < best.dt_crit)
      best = {dt, "structure contact (" + s.name + ")", p.id[static_cast<std::size_t>(arg)]};
  }
  return best;
}

}  // namespace icedem::detail
