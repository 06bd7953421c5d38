#pragma once
// The structural checks of a checkpoint being read (sim/checkpoint.hpp): every index, count and
// flag against the state it describes, so that what loads can also step without a memory error.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../../bond/concept.hpp"
#include "../../broadphase/neighbor_list.hpp"
#include "../../io/checkpoint.hpp"
#include "../../particles/particle_store.hpp"
#include "../energy.hpp"

namespace icedem::detail {

/// Counts must fit index_t.
inline constexpr std::uint64_t max_index =
    static_cast<std::uint64_t>(std::numeric_limits<index_t>::max());

/// The META section's values.
struct Meta {
  double time = 0, skin = 0, contact_elastic = 0, structure_elastic = 0;
  std::int64_t step = 0, rebuilds = 0;
  index_t contacts = 0;
  bool initialized = false, need_rebuild = false;
  EnergyLedger ledger;
  std::string payload;  ///< the program's own state (SimulationOptions::checkpoint_payload)
};

/// One structure's state as read.
template <class S>
struct StructureState {
  Vec3<S> v[6];
  index_t contacts = 0;
  std::vector<index_t> cand;
  Mat3X<S> hist;
};

/// "key = value" lines into (key, value) pairs in order.
inline std::vector<std::pair<std::string, std::string>> config_lines(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t b = 0;
  while (b < text.size()) {
    std::size_t e = text.find('\n', b);
    if (e == std::string::npos) e = text.size();
    const std::string line = text.substr(b, e - b);
    const std::size_t eq = line.find(" = ");
    if (eq == std::string::npos)
      out.emplace_back(line, "");
    else
      out.emplace_back(line.substr(0, eq), line.substr(eq + 3));
    b = e + 1;
  }
  return out;
}

/// A checkpoint restores only into the configuration that wrote it (when this simulation states
/// one): the first key that differs, is missing or is extra is named.
inline void check_configuration(io::ckpt::Section& m, const std::string& mine,
                                const std::string& theirs) {
  if (mine.empty() || mine == theirs) return;
  if (theirs.empty())
    m.fail("configuration", "the scene's configuration (this run states one)",
           "none (written by a program that did not state its configuration)");
  const auto a = config_lines(mine), b = config_lines(theirs);
  for (const auto& [k, v] : a) {
    const auto it = std::find_if(b.begin(), b.end(), [&](const auto& x) { return x.first == k; });
    if (it == b.end())
      m.fail("configuration '" + k + "'", "'" + v + "' (this run)",
             "no such key (the checkpoint's run)");
    if (it->second != v)
      m.fail("configuration '" + k + "'", "'" + v + "' (this run)",
             "'" + it->second + "' (the run that wrote the checkpoint)");
  }
  for (const auto& [k, v] : b)
    if (std::none_of(a.begin(), a.end(), [&](const auto& x) { return x.first == k; }))
      m.fail("configuration '" + k + "'", "no such key (this run)",
             "'" + v + "' (the run that wrote the checkpoint)");
}

/// Motion flags, unique non-negative ids, the id counter past them.
template <class S>
void check_particles(io::ckpt::Section& ps, const ParticleStore<S>& np, id_t next_id) {
  const auto n = static_cast<std::size_t>(np.size());
  for (std::size_t i = 0; i < n; ++i)
    if (static_cast<std::uint8_t>(np.motion[i]) > 3)
      ps.fail("motion flag of particle " + std::to_string(i),
              "0, 1, 2 or 3 (free, fixed, driven, guided)",
              std::to_string(static_cast<unsigned>(np.motion[i])));
  std::vector<id_t> ids = np.id;
  std::sort(ids.begin(), ids.end());
  if (n > 0 && ids.front() < 0) ps.fail("particle ids", ">= 0", std::to_string(ids.front()));
  const auto d = std::adjacent_find(ids.begin(), ids.end());
  if (d != ids.end()) ps.fail("particle ids", "unique ids", "id " + std::to_string(*d) + " twice");
  if (n > 0 && next_id <= ids.back())
    ps.fail("next id", "> " + std::to_string(ids.back()), std::to_string(next_id));
}

/// The greedy colouring needs at most deg(u) + deg(v) - 1 colours per pair: refuse what it
/// cannot colour (256) before anything is committed.
inline void check_degree(io::ckpt::Section& sec, std::size_t n, const std::vector<index_t>& u,
                         const std::vector<index_t>& v, const char* what) {
  std::vector<index_t> deg(n, 0);
  for (std::size_t k = 0; k < u.size(); ++k)
    ++deg[static_cast<std::size_t>(u[k])], ++deg[static_cast<std::size_t>(v[k])];
  for (std::size_t k = 0; k < u.size(); ++k) {
    const index_t d = deg[static_cast<std::size_t>(u[k])] + deg[static_cast<std::size_t>(v[k])] - 1;
    if (d > 256) sec.fail(what, "at most 256 colours per pair", std::to_string(d) + " partners");
  }
}

/// Bond ends 0 <= a < b < n, flags 0 or 1, no pair twice, colourable.
template <class Store>
void check_bond_list(io::ckpt::Section& bsec, std::size_t n, const Store& nb) {
  const std::size_t mb = nb.a.size();
  std::vector<std::uint64_t> keys(mb);
  for (std::size_t k = 0; k < mb; ++k) {
    const index_t a = nb.a[k], b = nb.b[k];
    if (a < 0 || b <= a || static_cast<std::size_t>(b) >= n)
      bsec.fail("bond " + std::to_string(k), "ends 0 <= a < b < " + std::to_string(n),
                "(" + std::to_string(a) + ", " + std::to_string(b) + ")");
    if (nb.intact[k] > 1)
      bsec.fail("intact flag of bond " + std::to_string(k), "0 or 1", std::to_string(nb.intact[k]));
    keys[k] = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
              static_cast<std::uint32_t>(b);
  }
  std::sort(keys.begin(), keys.end());
  if (std::adjacent_find(keys.begin(), keys.end()) != keys.end())
    bsec.fail("bonds", "distinct pairs", "a duplicate bond");
  check_degree(bsec, n, nb.a, nb.b, "bonds");
}

/// CSR offsets from 0 to the entry count, every row strictly increasing partners above the row.
inline void check_neighbor_list(io::ckpt::Section& ns, std::size_t n, const NeighborList& nl) {
  if (nl.offset.size() != n + 1 || nl.offset[0] != 0 ||
      static_cast<std::size_t>(nl.offset.back()) != nl.nbr.size())
    ns.fail("neighbour offsets",
            std::to_string(n + 1) + " offsets from 0 to " + std::to_string(nl.nbr.size()),
            std::to_string(nl.offset.size()) + " offsets");
  for (std::size_t i = 0; i < n; ++i) {
    const index_t b0 = nl.offset[i], b1 = nl.offset[i + 1];
    if (b1 < b0 || b0 < 0)
      ns.fail("neighbour offsets", "non-decreasing", "a decrease at row " + std::to_string(i));
    if (static_cast<std::size_t>(b1) > nl.nbr.size())
      ns.fail("neighbour offsets", "at most " + std::to_string(nl.nbr.size()),
              std::to_string(b1) + " at row " + std::to_string(i));
    for (index_t e = b0; e < b1; ++e) {
      const index_t j = nl.nbr[static_cast<std::size_t>(e)];
      const index_t lo = e > b0 ? nl.nbr[static_cast<std::size_t>(e) - 1] : static_cast<index_t>(i);
      if (j <= lo || static_cast<std::size_t>(j) >= n)
        ns.fail("neighbours of row " + std::to_string(i),
                "increasing partners in (" + std::to_string(i) + ", " + std::to_string(n) + ")",
                std::to_string(j));
    }
  }
}

}  // namespace icedem::detail
