#pragma once
// What a distributed run (mpi/bonded_run.hpp) carries besides particles and bonds, keyed by
// global id so that no decomposition changes it: the tangential histories of contacts and of
// structure contacts across a re-assembly, and each structure's load, summed over every rank's
// spheres in id order (the order of a serial run's candidates) after every step.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "../bond/crack_log.hpp"
#include "../core/error.hpp"
#include "../geometry/mount.hpp"
#include "../particles/particle_store.hpp"
#include "../sim/energy.hpp"
#include "bonds.hpp"

namespace icedem::mpi::detail {

/// A tangential history carried across a re-assembly by global ids: a contact's (spheres
/// a < b, k = -1) or a structure contact's (sphere a, structure k, b = -1); xa, xb: where its
/// spheres were (their owners under the decomposition of the assembly receive it).
template <class S>
struct Carried {
  id_t a, b;
  std::int64_t k;
  S h[3];
  double xa[3], xb[3];
};
template <class S>
Carried<S> carry(id_t a, id_t b, std::int64_t k, const Vec3<S>& h, const Vec3<double>& xa,
                 const Vec3<double>& xb) {
  return {a, b, k, {h.x(), h.y(), h.z()}, {xa.x(), xa.y(), xa.z()}, {xb.x(), xb.y(), xb.z()}};
}
/// Sphere id's force on structure k and its contact point, one step.
template <class S>
struct LoadTerm {
  std::int64_t k;
  id_t id;
  S f[3], xc[3];
};
/// A structure's motion and last loads (the same on every rank).
template <class S>
struct StructureState {
  Vec3<S> displacement, force, moment;
  index_t contacts;
};

/// A crack-log event as a plain record (for the exchanges).
struct CrackRecord {
  double time;
  std::int64_t step;
  id_t a, b;
  double x[3];
  std::uint8_t mode, term;
  double ratio, energy;
};
inline CrackRecord record(const CrackEvent& e) {
  return {e.time,
          e.step,
          e.id_a,
          e.id_b,
          {e.position.x(), e.position.y(), e.position.z()},
          static_cast<std::uint8_t>(e.mode),
          static_cast<std::uint8_t>(e.term),
          e.ratio,
          e.energy};
}
inline CrackEvent event(const CrackRecord& r) {
  return {r.time,
          r.step,
          r.a,
          r.b,
          Vec3<double>(r.x[0], r.x[1], r.x[2]),
          static_cast<BreakMode>(r.mode),
          static_cast<BreakTerm>(r.term),
          r.ratio,
          r.energy};
}
/// The events of every rank in the order a serial run commits them: by step, then by bond,
/// (lower id, higher id).
inline CrackLog crack_log(std::vector<CrackRecord> all) {
  std::sort(all.begin(), all.end(), [](const CrackRecord& x, const CrackRecord& y) {
    return x.step != y.step ? x.step < y.step : x.a != y.a ? x.a < y.a : x.b < y.b;
  });
  CrackLog log;
  for (const auto& r : all) log.add(event(r));
  return log;
}

/// Each rank's ledger e, summed over the ranks (the same on every rank). Collective.
inline EnergyLedger sum_ledgers(const EnergyLedger& e, MPI_Comm comm) {
  double v[16] = {e.kinetic_translational,
                  e.kinetic_rotational,
                  e.contact_elastic,
                  e.bond_elastic,
                  e.potential,
                  e.structure_kinetic,
                  e.structure_elastic,
                  e.work_driven,
                  e.work_structures,
                  e.work_body,
                  e.dissipated_damping,
                  e.dissipated_viscous,
                  e.dissipated_friction,
                  e.released_by_breaks,
                  e.dissipated_structure,
                  e.carried_in};
  double t[16];
  check(MPI_Allreduce(v, t, 16, MPI_DOUBLE, MPI_SUM, comm), "MPI_Allreduce");
  EnergyLedger r;
  r.kinetic_translational = t[0], r.kinetic_rotational = t[1], r.contact_elastic = t[2];
  r.bond_elastic = t[3], r.potential = t[4], r.structure_kinetic = t[5];
  r.structure_elastic = t[6], r.work_driven = t[7], r.work_structures = t[8];
  r.work_body = t[9], r.dissipated_damping = t[10], r.dissipated_viscous = t[11];
  r.dissipated_friction = t[12], r.released_by_breaks = t[13], r.dissipated_structure = t[14];
  r.carried_in = t[15];
  return r;
}

/// The carried histories into sim's lists (after its rebuild): those whose ends are both there
/// and (owned given) one of them owned. A history the lists cannot take (its pair out of reach,
/// its sphere no candidate of the structure) is refused.
template <class Sim, class S>
void put_histories(Sim& sim, const std::vector<Carried<S>>& items,
                   const std::vector<std::uint8_t>* owned) {
  const auto& p = sim.particles();
  auto mine = [&](index_t i) {
    return i >= 0 && (!owned || (*owned)[static_cast<std::size_t>(i)]);
  };
  std::vector<typename Sim::PairHistory> pairs;
  for (const auto& c : items) {
    const index_t i = find_id(p, c.a);
    const Vec3<S> h(c.h[0], c.h[1], c.h[2]);
    if (c.k < 0) {
      const index_t j = find_id(p, c.b);
      if (i >= 0 && j >= 0 && (mine(i) || mine(j))) pairs.push_back({i, j, h});
      continue;
    }
    if (!mine(i)) continue;
    auto& s = sim.structures().at(static_cast<std::size_t>(c.k));
    const auto it = std::lower_bound(s.candidates.begin(), s.candidates.end(), i);
    if (it == s.candidates.end() || *it != i)
      throw InputError("BondedRun: sphere " + std::to_string(c.a) +
                       " has a tangential history with structure '" + s.name +
                       "' but is not among its candidates");
    s.history.col(it - s.candidates.begin()) = h;
  }
  sim.set_contact_histories(pairs);
}

/// This rank's terms of every structure's load: the owned candidates that pushed on it.
template <class Sim>
auto structure_terms(const Sim& sim, const std::vector<std::uint8_t>& owned) {
  using S = typename Sim::scalar;
  const auto& p = sim.particles();
  std::vector<LoadTerm<S>> mine;
  for (std::size_t k = 0; k < sim.structures().size(); ++k) {
    const auto& s = sim.structures()[k];
    for (std::size_t q = 0; q < s.candidates.size(); ++q) {
      const index_t i = s.candidates[q];
      const auto e = static_cast<Eigen::Index>(q);
      if (!owned[static_cast<std::size_t>(i)] || s.buf_force.col(e).isZero(0)) continue;
      LoadTerm<S> t{static_cast<std::int64_t>(k), p.id[static_cast<std::size_t>(i)], {}, {}};
      for (int c = 0; c < 3; ++c) t.f[c] = s.buf_force(c, e), t.xc[c] = s.buf_point(c, e);
      mine.push_back(t);
    }
  }
  return mine;
}

/// Each structure's force, moment and contact count from every rank's terms, summed in id order
/// with the arithmetic of the structure stage (sim/detail/structure_stage.hpp): the bits of a
/// serial run. The count is of the spheres that pushed (a serial run counts those touching).
template <class Sim, class S>
void sum_structure_terms(Sim& sim, std::vector<LoadTerm<S>> all) {
  std::sort(all.begin(), all.end(), [](const LoadTerm<S>& x, const LoadTerm<S>& y) {
    return x.k != y.k ? x.k < y.k : x.id < y.id;
  });
  std::size_t q = 0;
  for (std::size_t k = 0; k < sim.structures().size(); ++k) {
    auto& s = sim.structures()[k];
    Vec3<S> F = Vec3<S>::Zero(), M = Vec3<S>::Zero();
    const Vec3<S> ref = s.reference + s.displacement;
    index_t count = 0;
    for (; q < all.size() && all[q].k == static_cast<std::int64_t>(k); ++q, ++count) {
      const Vec3<S> f(all[q].f[0], all[q].f[1], all[q].f[2]);
      const Vec3<S> xc(all[q].xc[0], all[q].xc[1], all[q].xc[2]);
      F += f;
      M += Vec3<S>(xc - ref).cross(f);
    }
    s.force = F;
    s.moment = M;
    s.contacts = count;
  }
}

/// The nonzero tangential histories of sim's contacts whose lower sphere keep(i) takes and of
/// its structure contacts of spheres keep(i) takes, keyed by id with where the spheres are; and
/// each structure's motion and last load. Both vectors are replaced.
template <class Sim, class Keep>
void histories_of(const Sim& sim, Keep&& keep, std::vector<Carried<typename Sim::scalar>>& carried,
                  std::vector<StructureState<typename Sim::scalar>>& states) {
  using S = typename Sim::scalar;
  const auto& p = sim.particles();
  auto at = [&](index_t i) { return position(p, i); };
  auto id = [&](index_t i) { return p.id[static_cast<std::size_t>(i)]; };
  carried.clear();
  states.clear();
  for (const auto& c : sim.contact_histories())
    if (keep(c.i)) carried.push_back(carry(id(c.i), id(c.j), -1, c.h, at(c.i), at(c.j)));
  for (std::size_t k = 0; k < sim.structures().size(); ++k) {
    const auto& s = sim.structures()[k];
    states.push_back({s.displacement, s.force, s.moment, s.contacts});
    for (std::size_t q = 0; q < s.candidates.size(); ++q) {
      const index_t i = s.candidates[q];
      const auto e = static_cast<Eigen::Index>(q);
      if (!keep(i) || s.history.col(e).isZero(0)) continue;
      carried.push_back(carry(id(i), id_t{-1}, static_cast<std::int64_t>(k),
                              Vec3<S>(s.history.col(e)), at(i), at(i)));
    }
  }
}

/// The carried structures' state into sim's structures (the factory's, at their start); none
/// carried: left as they are.
template <class Sim>
void put_structures(Sim& sim, const std::vector<StructureState<typename Sim::scalar>>& states) {
  if (states.empty()) return;
  auto& list = sim.structures();
  if (list.size() != states.size())
    throw InputError("BondedRun: the factory makes " + std::to_string(list.size()) +
                     " structures, the run has " + std::to_string(states.size()));
  for (std::size_t k = 0; k < list.size(); ++k) {
    list[k].displacement = states[k].displacement;
    list[k].force = states[k].force;
    list[k].moment = states[k].moment;
    list[k].contacts = states[k].contacts;
  }
}

/// The compliant mounts' motion (u, v, a, the load) into sim's, which the factory made with the
/// same mounts; nothing when none is carried.
template <class Sim>
void put_mounts(Sim& sim, const std::vector<Mount<typename Sim::scalar>>& carried) {
  auto& list = sim.mounts();
  if (carried.empty() && list.empty()) return;
  if (list.size() != carried.size())
    throw InputError("BondedRun: the factory makes " + std::to_string(list.size()) +
                     " compliant mounts, the run has " + std::to_string(carried.size()));
  for (std::size_t k = 0; k < list.size(); ++k) {
    list[k].u = carried[k].u;
    list[k].v = carried[k].v;
    list[k].a = carried[k].a;
    list[k].force = carried[k].force;
  }
}

/// The events of sim's crack log from `seen` on whose bond the rank holds (its lower-id end
/// owned), appended to out; seen moves to the log's end.
template <class Sim>
void collect_cracks(const Sim& sim, const std::vector<std::uint8_t>& owned, std::size_t& seen,
                    std::vector<CrackRecord>& out) {
  const auto& ev = sim.cracks().events();
  for (; seen < ev.size(); ++seen) {
    const auto& e = ev[seen];
    const index_t i = find_id(sim.particles(), std::min(e.id_a, e.id_b));
    if (i >= 0 && owned[static_cast<std::size_t>(i)]) out.push_back(record(e));
  }
}

}  // namespace icedem::mpi::detail
