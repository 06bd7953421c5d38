#pragma once
// The parts of a BondedRun's re-assembly that need no communication (mpi/bonded_run.hpp): the
// owned particles and the ghosts merged in global-id order, the broken bonds set aside, the
// bond ends resolved to local indices, the held bonds collected back from a rank's Simulation,
// the tangential histories routed to the owners of their ends, and the step-count line of a
// BondedRun checkpoint's payload. Pure functions of their arguments.
#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../domain/decomposition.hpp"
#include "../particles/particle_store.hpp"
#include "bonds.hpp"
#include "carried.hpp"

namespace icedem::mpi::detail {

/// The ranks each held bond must be copied to: a bond whose higher-id end is not owned here but
/// a ghost goes to that ghost's owner (an end that is neither: resolve_ends names it).
template <class S, class BS>
std::vector<std::vector<index_t>> copy_routes(const RankBonds<BS>& bonds,
                                              const ParticleStore<S>& owned,
                                              const ParticleStore<S>& ghosts,
                                              const domain::Decomposition& d) {
  std::vector<std::vector<index_t>> to(static_cast<std::size_t>(d.ranks()));
  for (index_t k = 0; k < bonds.size(); ++k) {
    const id_t b = bonds.gb[static_cast<std::size_t>(k)];
    if (find_id(owned, b) >= 0) continue;
    const index_t g = find_id(ghosts, b);
    if (g >= 0) to[static_cast<std::size_t>(d.owner(position(ghosts, g)))].push_back(k);
  }
  return to;
}

/// Refuses a BondedRun's arguments by name: rebuild_every < 1, a decomposition of another rank
/// count than the communicator's.
inline void check_run(std::int64_t rebuild_every, int subdomains, int ranks) {
  if (rebuild_every < 1)
    throw InputError("BondedRun: rebuild_every = " + std::to_string(rebuild_every) +
                     ", must be >= 1");
  if (subdomains != ranks)
    throw InputError("BondedRun: the decomposition has " + std::to_string(subdomains) +
                     " sub-domains for " + std::to_string(ranks) + " ranks");
}

/// The intact bonds of st that are held here (held[k]), not copies.
template <class BS>
long long held_intact(const BS& st, const std::vector<std::uint8_t>& held) {
  long long n = 0;
  for (index_t k = 0; k < st.size(); ++k)
    n += held[static_cast<std::size_t>(k)] && st.intact[static_cast<std::size_t>(k)];
  return n;
}

/// Refuses a run whose particles moved `most` [m] between two migrations where the halo (halo
/// [m] wide) covers the longer of the longest bond and the contact range + twice that motion
/// (cover = halo - that longer length).
inline void check_motion(double most, double cover, double halo) {
  if (!(2 * most <= cover))
    throw InputError("BondedRun: a particle moved " + domain::detail::g6(most) +
                     " m between two migrations; the halo (" + domain::detail::g6(halo) +
                     " m) covers the longer of the longest bond and the contact range + twice "
                     "that motion, so at most " +
                     domain::detail::g6(0.5 * cover) +
                     " m: migrate more often (rebuild_every) or widen the halo");
}

/// owned and ghosts as one store sorted by global id, each ghost marked Motion::ghost (stepped,
/// not integrated, nothing booked: its owner's state overwrites it after every drift).
/// owned_at[k] and ghost_at[k]: where owned particle k and ghost k went.
template <class S>
ParticleStore<S> merge_in_id_order(const ParticleStore<S>& owned, const ParticleStore<S>& ghosts,
                                   std::vector<index_t>& owned_at, std::vector<index_t>& ghost_at) {
  ParticleStore<S> p = owned;
  owned_at.assign(static_cast<std::size_t>(owned.size()), 0);
  ghost_at.assign(static_cast<std::size_t>(ghosts.size()), 0);
  field::append(p, ghosts, static_cast<std::size_t>(owned.size()),
                static_cast<std::size_t>(ghosts.size()));
  const auto perm = id_order(p);
  p.permute(perm);
  for (std::size_t k = 0; k < perm.size(); ++k) {
    const auto was = static_cast<std::size_t>(perm[k]);
    if (was < owned_at.size())
      owned_at[was] = static_cast<index_t>(k);
    else
      ghost_at[was - owned_at.size()] = static_cast<index_t>(k);
  }
  for (const index_t g : ghost_at) p.set_ghost(g);
  return p;
}

/// r's intact bonds (first) and its broken ones (second), each in r's order. Broken bonds are
/// inert (their loads released, never updated again, no topology reads them): a run keeps them
/// aside on the rank that holds them (their ends may have drifted any distance apart).
template <class BS>
std::pair<RankBonds<BS>, RankBonds<BS>> split_broken(const RankBonds<BS>& r) {
  std::vector<index_t> live, dead;
  for (index_t k = 0; k < r.size(); ++k)
    (r.store.intact[static_cast<std::size_t>(k)] ? live : dead).push_back(k);
  return {subset(r, live), subset(r, dead)};
}

/// Sets the local ends (store.a, store.b) of every bond of `local` from its global ids (ga, gb)
/// by p's ids; returns the refusal naming the first bond with an end p does not have (empty:
/// all resolved). halo: the ghost width, for the message.
template <class S, class BS>
std::string resolve_ends(RankBonds<BS>& local, const ParticleStore<S>& p, double halo) {
  for (index_t k = 0; k < local.size(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const index_t i = find_id(p, local.ga[ku]), j = find_id(p, local.gb[ku]);
    if (i < 0 || j < 0)
      return "BondedRun: bond (" + std::to_string(local.ga[ku]) + ", " +
             std::to_string(local.gb[ku]) + "): particle " +
             std::to_string(i < 0 ? local.ga[ku] : local.gb[ku]) +
             " is neither owned nor a ghost here; the halo (" + domain::detail::g6(halo) +
             " m) must cover the longest bond + the contact range + the skin";
    local.store.a[ku] = i, local.store.b[ku] = j;
  }
  return {};
}

/// The bonds of a rank's Simulation (store st over particles p) that it holds (held[k]), with
/// the global ids of their ends, followed by the broken bonds it kept aside (parked).
template <class S, class BS>
RankBonds<BS> held_bonds(const BS& st, const std::vector<std::uint8_t>& held,
                         const ParticleStore<S>& p, const RankBonds<BS>& parked) {
  std::vector<index_t> keep;
  for (index_t k = 0; k < st.size(); ++k)
    if (held[static_cast<std::size_t>(k)]) keep.push_back(k);
  RankBonds<BS> b;
  b.store = st;
  field::select(b.store, keep, static_cast<std::size_t>(st.size()));
  for (const index_t k : keep) {
    const auto ku = static_cast<std::size_t>(k);
    b.ga.push_back(p.id[static_cast<std::size_t>(st.a[ku])]);
    b.gb.push_back(p.id[static_cast<std::size_t>(st.b[ku])]);
  }
  field::append(b.store, parked.store, static_cast<std::size_t>(b.size()),
                static_cast<std::size_t>(parked.size()));
  b.ga.insert(b.ga.end(), parked.ga.begin(), parked.ga.end());
  b.gb.insert(b.gb.end(), parked.gb.begin(), parked.gb.end());
  return b;
}

/// The histories per rank of d: each goes to the owner of each of its ends' positions (once
/// when both ends have the same owner).
template <class S>
std::vector<std::vector<Carried<S>>> route_histories(const std::vector<Carried<S>>& carried,
                                                     const domain::Decomposition& d) {
  std::vector<std::vector<Carried<S>>> out(static_cast<std::size_t>(d.ranks()));
  for (const auto& c : carried) {
    const int ra = d.owner(Vec3<double>(c.xa[0], c.xa[1], c.xa[2]));
    const int rb = d.owner(Vec3<double>(c.xb[0], c.xb[1], c.xb[2]));
    out[static_cast<std::size_t>(ra)].push_back(c);
    if (rb != ra) out[static_cast<std::size_t>(rb)].push_back(c);
  }
  return out;
}

/// The first line of a BondedRun checkpoint's payload ("BondedRun steps N"; the clock itself
/// is the checkpoint's): refused by name when absent; returns the caller's payload after it.
inline std::string caller_payload(const std::string& pay, const std::string& path) {
  const std::string key = "BondedRun steps ";
  const std::size_t eol = pay.find('\n');
  if (pay.rfind(key, 0) != 0 || eol == std::string::npos)
    throw FormatError(path + ": not a BondedRun checkpoint (its payload begins '" +
                      pay.substr(0, std::min<std::size_t>(pay.size(), 40)) + "')");
  const std::string n = pay.substr(key.size(), eol - key.size());
  if (n.empty() || n.find_first_not_of("0123456789") != std::string::npos)
    throw FormatError(path + ": not a BondedRun checkpoint (step count '" + n + "')");
  return pay.substr(eol + 1);
}

}  // namespace icedem::mpi::detail
