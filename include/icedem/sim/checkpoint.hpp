#pragma once
// Checkpoint and restart of a simulation (format: docs/checkpoint.md; the container is
// io/checkpoint.hpp). Sections, in order:
//   META  policies, integrator, configuration, time, counters, flags, skin, energy sums
//   PART  the particle store's field list (core/fields.hpp), orientation flag, next id
//   BOND  the bond store's field list
//   NBRS  build positions, neighbour list, contact histories, active entries, broken pairs
//   STRU  per structure: name, motion, candidates and their histories
//   CRAK  the crack log
// Reading builds every part aside, checks it against itself and against the simulation it is
// loaded into, and only then commits: a FormatError leaves the simulation unchanged.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../bond/crack_log.hpp"
#include "../broadphase/neighbor_list.hpp"
#include "../core/error.hpp"
#include "../geometry/mount.hpp"
#include "../geometry/structure.hpp"
#include "../io/checkpoint.hpp"
#include "../io/field_io.hpp"
#include "../particles/particle_store.hpp"
#include "detail/checkpoint_checks.hpp"
#include "detail/contact_stage.hpp"

namespace icedem::detail {

struct CheckpointIO {
  template <class Sim>
  static std::string write(const Sim& s) {
    using S = typename Sim::scalar;
    io::ckpt::Writer w(static_cast<std::uint32_t>(sizeof(S)));
    w.begin("META");
    w.value<std::uint8_t>(Sim::bonded);
    w.value<std::uint8_t>(Sim::contacts_on);
    w.string(Sim::integrator_name());
    w.string(s.opt_.configuration);
    w.string(s.opt_.checkpoint_payload ? s.opt_.checkpoint_payload() : std::string());
    w.value(s.time_);
    w.value(s.step_);
    w.value(s.rebuilds_);
    w.value(s.contacts_.active);
    w.value<std::uint8_t>(s.initialized_);
    w.value<std::uint8_t>(s.need_rebuild_);
    w.value(s.skin_for(s.p_.radius));
    w.value(s.contacts_.elastic);
    w.value(s.structures_.elastic);
    const double led[9] = {
        s.ledger_.work_driven,        s.ledger_.work_structures,      s.ledger_.work_body,
        s.ledger_.dissipated_damping, s.ledger_.dissipated_viscous,   s.ledger_.dissipated_friction,
        s.ledger_.released_by_breaks, s.ledger_.dissipated_structure, s.ledger_.carried_in};
    w.array(led, 9);
    w.end();

    w.begin("PART");
    w.value(static_cast<std::uint64_t>(s.p_.size()));
    io::ckpt::write_fields(w, s.p_);
    w.value<std::uint8_t>(s.p_.has_orientation());
    w.value(s.p_.next_id());
    w.end();

    w.begin("BOND");
    w.value(static_cast<std::uint64_t>(s.bonds_.store.size()));
    w.value(bond_state_bytes<Sim>());  // version 6
    io::ckpt::write_fields(w, s.bonds_.store);
    if constexpr (requires { s.bonds_.store.shared; })  // version 5: a section shared by all
      w.array(s.bonds_.store.shared.data(), s.bonds_.store.shared.size());
    w.end();

    w.begin("NBRS");
    const auto& c = s.contacts_;
    w.array(s.x_build_.data(), static_cast<std::size_t>(s.x_build_.size()));
    w.array(c.nl.offset);
    w.array(c.nl.nbr);
    // the entries' histories, then those of the broken pairs that have their own (version 5):
    // such a pair's entry is written as the column after the entries that holds it
    std::vector<S> hs(c.hist.data(), c.hist.data() + c.hist.size());
    std::vector<index_t> bp;
    auto own = static_cast<index_t>(c.nl.nbr.size());
    for (const auto& b : c.broken) {
      bp.insert(bp.end(), {b.i, b.j, b.entry >= 0 ? b.entry : own++});
      if (b.entry < 0) hs.insert(hs.end(), b.h.data(), b.h.data() + 3);
    }
    w.array(hs);
    w.array(c.act_e);
    w.array(bp);
    w.end();

    w.begin("STRU");
    w.value(static_cast<std::uint64_t>(s.structures_.list.size()));
    for (const auto& st : s.structures_.list) {
      w.string(st.name);
      for (const Vec3<S>* v : {&st.velocity, &st.displacement, &st.reference, &st.force, &st.moment,
                               &st.displacement_at_build})
        w.array(v->data(), 3);
      w.value(st.contacts);
      w.array(st.candidates);
      w.array(st.history.data(), static_cast<std::size_t>(st.history.size()));
    }
    // compliant mounts: their parameters and structures (checked on restart) and their motion
    w.value(static_cast<std::uint64_t>(s.structures_.mounts.size()));
    for (const auto& m : s.structures_.mounts) {
      const S par[6] = {m.params.x.mass, m.params.x.stiffness, m.params.x.damping,
                        m.params.y.mass, m.params.y.stiffness, m.params.y.damping};
      w.array(par, 6);
      std::vector<std::uint64_t> mem(m.structures.begin(), m.structures.end());
      w.array(mem);
      for (const Vec3<S>* v : {&m.u, &m.v, &m.a, &m.force}) w.array(v->data(), 3);
    }
    w.end();

    w.begin("CRAK");
    w.value(static_cast<std::uint64_t>(s.cracks_.size()));
    for (const auto& e : s.cracks_.events()) {
      w.value(e.time);
      w.value(e.step);
      w.value(e.id_a);
      w.value(e.id_b);
      w.array(e.position.data(), 3);
      w.value(static_cast<std::uint8_t>(e.mode));
      w.value(static_cast<std::uint8_t>(e.term));
      w.value(e.ratio);
      w.value(e.energy);
    }
    w.end();
    return w.finish();
  }

  template <class Sim>
  static void read(Sim& s, std::string bytes, const std::string& source) {
    using S = typename Sim::scalar;
    io::ckpt::Reader rd(std::move(bytes), source, static_cast<std::uint32_t>(sizeof(S)));
    Meta m = read_meta<Sim>(rd, s.opt_.configuration);
    ParticleStore<S> np = read_particles<S>(rd);
    const auto n = static_cast<std::size_t>(np.size());
    typename Sim::bond_type::store_type nb = read_bonds<Sim>(rd, n);
    Neighbors<S> nbrs = read_neighbors<S>(rd, n, Sim::contacts_on);
    std::vector<Mount<S>> mounts = s.structures_.mounts;
    std::vector<StructureState<S>> sst = read_structures(rd, s.structures_.list, mounts, n);
    CrackLog log = read_cracks(rd);
    rd.finish();
    // the configuration must be the one the checkpoint was written by
    if (s.skin_for(np.radius) != m.skin)
      throw FormatError("checkpoint " + source + ": Verlet skin " +
                        fmt_value(static_cast<double>(m.skin)) +
                        " m differs from this simulation's " +
                        fmt_value(static_cast<double>(s.skin_for(np.radius))) +
                        " m (options().skin must be the same)");

    // ---- commit (nothing below throws but the colouring, which the checks above bound)
    s.p_ = std::move(np);
    if constexpr (Sim::bonded) s.bonds_.store = std::move(nb);
    s.cracks_ = std::move(log);
    s.time_ = m.time, s.step_ = m.step, s.rebuilds_ = m.rebuilds;
    s.initialized_ = m.initialized, s.need_rebuild_ = m.need_rebuild;
    s.ledger_ = m.ledger;
    s.restored_payload_ = std::move(m.payload);
    s.x_build_ = std::move(nbrs.x_build);
    auto& c = s.contacts_;
    c.active = m.contacts;
    c.elastic = m.contact_elastic;
    s.structures_.elastic = m.structure_elastic;
    c.nl = std::move(nbrs.nl);
    c.hist = std::move(nbrs.hist);
    c.row = std::move(nbrs.row);
    c.act_e = std::move(nbrs.act_e);
    c.act_u = std::move(nbrs.act_u);
    c.act_v = std::move(nbrs.act_v);
    c.broken = std::move(nbrs.broken);
    for (std::size_t k = 0; k < s.structures_.list.size(); ++k) {
      auto& st = s.structures_.list[k];
      auto& z = sst[k];
      st.velocity = z.v[0], st.displacement = z.v[1], st.reference = z.v[2];
      st.force = z.v[3], st.moment = z.v[4], st.displacement_at_build = z.v[5];
      st.contacts = z.contacts;
      st.candidates = std::move(z.cand);
      st.history = std::move(z.hist);
      st.buf_force.setZero(3, static_cast<Eigen::Index>(st.candidates.size()));
      st.buf_point.setZero(3, static_cast<Eigen::Index>(st.candidates.size()));
    }
    s.structures_.mounts = std::move(mounts);
    for (const auto& mt : s.structures_.mounts)
      for (const std::size_t k : mt.structures) {
        auto& st = s.structures_.list[k];
        st.response_velocity = st.response_predicted = mt.v;
      }
    s.bonds_.clear_pending();
    s.guard_dt_ = -1;
    s.dirty_ = true;
    s.prepare_topology();  // bond adjacency and colouring: a function of the bond list alone
    c.prepared(s.p_.size());
    c.keeps_bonded = s.list_keeps_bonded();  // else the by-pair order rebuilds it first
  }

 private:
  template <class S>
  struct Neighbors {
    Mat3X<S> x_build;
    NeighborList nl;
    Mat3X<S> hist;
    std::vector<index_t> row, act_e, act_u, act_v;
    std::vector<typename detail::ContactStage<S>::BrokenPair> broken;
  };

  template <class Sim>
  static Meta read_meta(io::ckpt::Reader& rd, const std::string& configuration) {
    io::ckpt::Section m = rd.next("META");
    const auto b_on = m.value<std::uint8_t>("bonded flag");
    const auto c_on = m.value<std::uint8_t>("contacts flag");
    if (b_on != static_cast<std::uint8_t>(Sim::bonded) ||
        c_on != static_cast<std::uint8_t>(Sim::contacts_on))
      m.fail("policies",
             std::string("bonds ") + (Sim::bonded ? "on" : "off") + ", contacts " +
                 (Sim::contacts_on ? "on" : "off") + " (this simulation)",
             std::string("bonds ") + (b_on ? "on" : "off") + ", contacts " + (c_on ? "on" : "off"));
    const std::string integ = m.string("integrator name", 64);
    if (integ != Sim::integrator_name())
      m.fail("integrator", std::string(Sim::integrator_name()), "'" + integ + "'");
    const std::string conf = m.string("configuration", 1u << 20);
    check_configuration(m, configuration, conf);
    Meta r;
    r.payload = m.string("payload", std::numeric_limits<std::uint64_t>::max());
    r.time = m.value<double>("time");
    r.step = m.value<std::int64_t>("step count");
    r.rebuilds = m.value<std::int64_t>("rebuild count");
    r.contacts = m.value<index_t>("active contacts");
    const auto init = m.value<std::uint8_t>("initialized flag");
    const auto need = m.value<std::uint8_t>("rebuild flag");
    r.skin = static_cast<double>(m.value<typename Sim::scalar>("skin"));
    r.contact_elastic = m.value<double>("contact elastic energy");
    r.structure_elastic = m.value<double>("structure elastic energy");
    double led[9] = {};
    m.exact("energy ledger", led, rd.version() >= 4 ? 9 : 8);  // version 3: no carried_in
    m.expect_end();
    if (!std::isfinite(r.time) || r.time < 0) m.fail("time", "finite and >= 0", fmt_value(r.time));
    if (r.step < 0 || r.rebuilds < 0 || r.contacts < 0 || init > 1 || need > 1)
      m.fail("counters and flags", "step, rebuilds, contacts >= 0 and flags 0 or 1",
             std::to_string(r.step) + ", " + std::to_string(r.rebuilds) + ", " +
                 std::to_string(r.contacts) + ", " + std::to_string(init) + ", " +
                 std::to_string(need));
    if (!std::isfinite(r.contact_elastic) || !std::isfinite(r.structure_elastic))
      m.fail("elastic energies", "finite",
             fmt_value(r.contact_elastic) + ", " + fmt_value(r.structure_elastic));
    for (double v : led)
      if (!std::isfinite(v)) m.fail("energy ledger", "finite sums", fmt_value(v));
    r.initialized = init != 0;
    r.need_rebuild = need != 0;
    r.ledger.work_driven = led[0], r.ledger.work_structures = led[1], r.ledger.work_body = led[2];
    r.ledger.dissipated_damping = led[3], r.ledger.dissipated_viscous = led[4];
    r.ledger.dissipated_friction = led[5], r.ledger.released_by_breaks = led[6];
    r.ledger.dissipated_structure = led[7], r.ledger.carried_in = led[8];
    return r;
  }

  template <class S>
  static ParticleStore<S> read_particles(io::ckpt::Reader& rd) {
    io::ckpt::Section ps = rd.next("PART");
    const auto nn = ps.value<std::uint64_t>("particle count");
    if (nn > max_index)
      ps.fail("particle count", "at most " + std::to_string(max_index), std::to_string(nn));
    const auto n = static_cast<std::size_t>(nn);
    ParticleStore<S> np;
    io::ckpt::read_fields(ps, np, n);
    const auto orient = ps.value<std::uint8_t>("orientation flag");
    const auto next_id = ps.value<id_t>("next id");
    ps.expect_end();
    if (orient > 1 || np.orientation.size() != (orient ? n : 0))
      ps.fail("orientations", orient ? std::to_string(n) + " quaternions" : "none (flag 0)",
              std::to_string(np.orientation.size()) + ", flag " + std::to_string(orient));
    np.set_orientation_flag(orient != 0);
    check_particles(ps, np, next_id);
    np.set_next_id(std::max<id_t>(next_id, 0));
    return np;
  }

  /// The size of the scalar the bond store keeps its state in (a mixed-precision bond: float
  /// beside a double simulation), the simulation's scalar size for a store that says none.
  template <class Sim>
  static std::uint32_t bond_state_bytes() {
    using St = typename Sim::bond_type::store_type;
    if constexpr (requires { typename St::state_scalar; })
      return static_cast<std::uint32_t>(sizeof(typename St::state_scalar));
    else
      return static_cast<std::uint32_t>(sizeof(typename Sim::scalar));
  }
  template <class Sim>
  static typename Sim::bond_type::store_type read_bonds(io::ckpt::Reader& rd, std::size_t n) {
    io::ckpt::Section bsec = rd.next("BOND");
    typename Sim::bond_type::store_type nb;
    const auto mm = bsec.value<std::uint64_t>("bond count");
    if (mm > max_index)
      bsec.fail("bond count", "at most " + std::to_string(max_index), std::to_string(mm));
    // versions 3 to 5: the bond state in the simulation's scalar
    const std::uint32_t sb = rd.version() >= 6
                                 ? bsec.value<std::uint32_t>("bond state scalar size")
                                 : static_cast<std::uint32_t>(sizeof(typename Sim::scalar));
    if (sb != bond_state_bytes<Sim>()) {
      auto name = [](std::uint32_t b) {
        return std::to_string(b) + " bytes (" + (b == 4 ? "float" : b == 8 ? "double" : "?") + ")";
      };
      bsec.fail("bond state scalar size", name(bond_state_bytes<Sim>()),
                name(sb) + ": a checkpoint restarts with the bond precision it was written with");
    }
    if constexpr (Sim::bonded) {
      io::ckpt::read_fields(bsec, nb, static_cast<std::size_t>(mm));
      if constexpr (requires { nb.shared; })  // versions 3 and 4: every bond has its own
        if (rd.version() >= 5)
          bsec.exact("bond shared section", nb.shared.data(), nb.shared.size());
      check_bond_list(bsec, n, nb);
      if constexpr (requires { nb.inconsistency(); })
        if (const char* why = nb.inconsistency()) bsec.fail("bond store", "consistent fields", why);
    } else {
      if (mm != 0) bsec.fail("bond count", "0 (no bond policy)", std::to_string(mm));
    }
    bsec.expect_end();
    return nb;
  }

  template <class S>
  static Neighbors<S> read_neighbors(io::ckpt::Reader& rd, std::size_t n, bool contacts_on) {
    constexpr std::uint64_t any = std::numeric_limits<std::uint64_t>::max();
    io::ckpt::Section ns = rd.next("NBRS");
    Neighbors<S> r;
    {
      const std::size_t c = ns.count("build positions", sizeof(S), any);
      if (c != 0 && c != 3 * n)
        ns.fail("build positions", "0 or " + std::to_string(3 * n), std::to_string(c));
      r.x_build.resize(3, static_cast<Eigen::Index>(c / 3));
      ns.array("build positions", r.x_build.data(), c);
      if (r.x_build.size() > 0 && !r.x_build.allFinite())
        ns.fail("build positions", "finite values", "a NaN or Inf");
    }
    r.nl.offset = ns.vector<index_t>("neighbour offsets", any);
    r.nl.nbr = ns.vector<index_t>("neighbours", any);
    {
      const std::size_t c = ns.count("contact histories", sizeof(S), any);
      if (c < 3 * r.nl.nbr.size() || c % 3 != 0)
        ns.fail("contact histories",
                "3 scalars per neighbour entry and broken pair, at least " +
                    std::to_string(3 * r.nl.nbr.size()),
                std::to_string(c));
      r.hist.resize(3, static_cast<Eigen::Index>(c / 3));
      ns.array("contact histories", r.hist.data(), c);
      if (r.hist.size() > 0 && !r.hist.allFinite())
        ns.fail("contact histories", "finite values", "a NaN or Inf");
    }
    r.act_e = ns.vector<index_t>("active entries", any);
    const auto bp = ns.vector<index_t>("broken pairs", any);
    ns.expect_end();
    const bool empty_list = r.nl.offset.size() == 1 && r.nl.offset[0] == 0 && r.nl.nbr.empty();
    if (!empty_list) check_neighbor_list(ns, n, r.nl);
    if (!contacts_on && !empty_list) ns.fail("neighbour list", "none (no contacts)", "a list");
    if (r.x_build.cols() == 0 && !empty_list)
      ns.fail("build positions", "present with a list", "none");
    r.row.assign(r.nl.nbr.size(), 0);
    if (!empty_list)
      for (std::size_t i = 0; i < n; ++i)
        for (index_t e = r.nl.offset[i]; e < r.nl.offset[i + 1]; ++e)
          r.row[static_cast<std::size_t>(e)] = static_cast<index_t>(i);
    for (std::size_t k = 0; k < r.act_e.size(); ++k) {
      const index_t e = r.act_e[k];
      if (e < 0 || static_cast<std::size_t>(e) >= r.nl.nbr.size() || (k > 0 && e <= r.act_e[k - 1]))
        ns.fail("active entries", "increasing entries below " + std::to_string(r.nl.nbr.size()),
                std::to_string(e));
      r.act_u.push_back(r.row[static_cast<std::size_t>(e)]);
      r.act_v.push_back(r.nl.nbr[static_cast<std::size_t>(e)]);
    }
    check_degree(ns, n, r.act_u, r.act_v, "contacts");
    if (bp.size() % 3 != 0)
      ns.fail("broken pairs", "triples", std::to_string(bp.size()) + " indices");
    // a broken pair is an entry of the list, or (version 5) the next history column after them
    const auto entries = static_cast<index_t>(r.nl.nbr.size());
    index_t own = entries;
    for (std::size_t k = 0; k < bp.size(); k += 3) {
      const index_t e = bp[k + 2], i = bp[k], j = bp[k + 1];
      auto at = [&] {
        std::ostringstream m;
        m << "(" << i << ", " << j << ") at entry " << e;
        return m.str();
      };
      if (e >= entries) {
        if (e != own || e >= r.hist.cols() || i < 0 || j <= i || static_cast<std::size_t>(j) >= n)
          ns.fail("broken pair " + std::to_string(k / 3),
                  "particles i < j below " + std::to_string(n) + " and history column " +
                      std::to_string(own),
                  at());
        r.broken.push_back({i, j, -1, r.hist.col(own++)});
        continue;
      }
      if (e < 0 || r.row[static_cast<std::size_t>(e)] != i ||
          r.nl.nbr[static_cast<std::size_t>(e)] != j)
        ns.fail("broken pair " + std::to_string(k / 3), "an entry of the neighbour list", at());
      r.broken.push_back({i, j, e});
    }
    if (own != r.hist.cols())
      ns.fail("contact histories", std::to_string(3 * own) + " scalars",
              std::to_string(3 * r.hist.cols()));
    r.hist.conservativeResize(3, entries);
    return r;
  }

  template <class S>
  static std::vector<StructureState<S>> read_structures(io::ckpt::Reader& rd,
                                                        const std::vector<Structure<S>>& list,
                                                        std::vector<Mount<S>>& mounts,
                                                        std::size_t n) {
    constexpr std::uint64_t any = std::numeric_limits<std::uint64_t>::max();
    io::ckpt::Section ss = rd.next("STRU");
    const auto nst = ss.value<std::uint64_t>("structure count");
    if (nst != list.size())
      ss.fail("structure count", std::to_string(list.size()) + " (this simulation's)",
              std::to_string(nst));
    std::vector<StructureState<S>> sst(list.size());
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string nm = ss.string("structure name", 4096);
      if (nm != list[k].name)
        ss.fail("structure " + std::to_string(k) + " name", "'" + list[k].name + "'",
                "'" + nm + "'");
      auto& z = sst[k];
      for (auto& v : z.v) {
        ss.exact("structure motion", v.data(), 3);
        if (!v.allFinite()) ss.fail("structure motion", "finite values", "a NaN or Inf");
      }
      z.contacts = ss.value<index_t>("structure contacts");
      z.cand = ss.vector<index_t>("structure candidates", n);
      for (std::size_t c = 0; c < z.cand.size(); ++c)
        if (z.cand[c] < 0 || static_cast<std::size_t>(z.cand[c]) >= n ||
            (c > 0 && z.cand[c] <= z.cand[c - 1]))
          ss.fail("structure candidates", "increasing indices below " + std::to_string(n),
                  std::to_string(z.cand[c]));
      const std::size_t c = ss.count("structure histories", sizeof(S), any);
      if (c != 3 * z.cand.size())
        ss.fail("structure histories", std::to_string(3 * z.cand.size()) + " scalars",
                std::to_string(c));
      z.hist.resize(3, static_cast<Eigen::Index>(z.cand.size()));
      ss.array("structure histories", z.hist.data(), c);
      if (z.hist.size() > 0 && !z.hist.allFinite())
        ss.fail("structure histories", "finite values", "a NaN or Inf");
    }
    const auto nm = ss.value<std::uint64_t>("mount count");
    if (nm != mounts.size())
      ss.fail("mount count", std::to_string(mounts.size()) + " (this simulation's)",
              std::to_string(nm));
    for (std::size_t k = 0; k < mounts.size(); ++k) {
      auto& m = mounts[k];
      const std::string what = "mount " + std::to_string(k);
      S par[6];
      ss.exact(what + " parameters", par, 6);
      const S want[6] = {m.params.x.mass, m.params.x.stiffness, m.params.x.damping,
                         m.params.y.mass, m.params.y.stiffness, m.params.y.damping};
      for (int q = 0; q < 6; ++q)
        if (par[q] != want[q])
          ss.fail(what + " parameters (mass, stiffness, damping in x and y)",
                  fmt_value(static_cast<double>(want[q])) + " (this simulation's)",
                  fmt_value(static_cast<double>(par[q])));
      const auto mem = ss.vector<std::uint64_t>(what + " structures", list.size());
      if (mem.size() != m.structures.size() ||
          !std::equal(mem.begin(), mem.end(), m.structures.begin()))
        ss.fail(what + " structures", "this simulation's", "another set");
      for (Vec3<S>* v : {&m.u, &m.v, &m.a, &m.force}) {
        ss.exact(what + " motion", v->data(), 3);
        if (!v->allFinite()) ss.fail(what + " motion", "finite values", "a NaN or Inf");
      }
    }
    ss.expect_end();
    return sst;
  }

  static CrackLog read_cracks(io::ckpt::Reader& rd) {
    constexpr std::uint64_t any = std::numeric_limits<std::uint64_t>::max();
    io::ckpt::Section cs = rd.next("CRAK");
    constexpr std::size_t event_bytes = 8 * 4 + 3 * 8 + 2 + 2 * 8;
    const std::size_t nc = cs.count("crack events", event_bytes, any);
    CrackLog log;
    for (std::size_t k = 0; k < nc; ++k) {
      CrackEvent e{};
      e.time = cs.value<double>("crack time");
      e.step = cs.value<std::int64_t>("crack step");
      e.id_a = cs.value<id_t>("crack id a");
      e.id_b = cs.value<id_t>("crack id b");
      cs.exact("crack position", e.position.data(), 3);
      const auto mode = cs.value<std::uint8_t>("crack mode");
      const auto term = cs.value<std::uint8_t>("crack term");
      if (mode > 2 || term > 4)
        cs.fail("crack " + std::to_string(k), "mode <= 2 and term <= 4",
                std::to_string(mode) + " and " + std::to_string(term));
      e.mode = static_cast<BreakMode>(mode);
      e.term = static_cast<BreakTerm>(term);
      e.ratio = cs.value<double>("crack ratio");
      e.energy = cs.value<double>("crack energy");
      log.add(e);
    }
    cs.expect_end();
    return log;
  }
};

}  // namespace icedem::detail
