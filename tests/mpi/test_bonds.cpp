// Bonds across MPI ranks (mpi/bonds.hpp), run with mpirun -np 2 and -np 4. A bonded cluster
// (12 x 12 x 2 simple cubic spheres, d = 0.1 m, 672 parallel bonds with loads) is built the
// same way on every rank as the reference; the decomposition cuts through it (2 x 2 x 1 on 4
// ranks). The cluster then turns and circles around the decomposition's centre so that its
// bonds cross every face; after each move the ranks migrate particles and bonds, build the halo
// and resolve the bond ends. Checked on every rank, every round: each bond is held once, by the
// owner of its lower-id end, its fields equal to the reference bit for bit, its ends resolved to
// the right particles (owned or ghost). Hard cases: a row of bonds lying exactly on a cut face;
// bonds broken across a face in the round they migrate; the whole cluster in one sub-domain
// (ranks with nothing); a halo thinner than a bond, refused by name. The state hash of the
// gathered particles and bonds equals the reference's in every round.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <icedem/mpi/bonds.hpp>
#include <icedem/mpi/gather.hpp>
#include <icedem/packing.hpp>
#include <icedem/simulation.hpp>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "../common/scenes.hpp"
#include "collective_check.hpp"

using namespace icedem;
using mpi_check::expect, mpi_check::me, mpi_check::nranks;
using gid = icedem::id_t;  // (POSIX has an id_t of its own)

namespace {
using Bond = ParallelBond<double, MohrCoulomb<double>>;
using Store = Bond::store_type;
using Sim = Simulation<double, NoContact<double>, Bond, NoBroadphase>;

/// The cluster, its bonds loaded with values that differ per bond.
std::pair<ParticleStore<double>, Store> cluster() {
  Sim sim(scenes::moving_block({1.2, 1.2, 0.2}, 1, 0.0, 0.0), {}, scenes::block_bond(1e12));
  sim.bond_touching();
  sim.initialize();
  Store s = sim.bonds();
  Rng rng(31);
  for (index_t k = 0; k < s.size(); ++k) {
    s.fn[k] = rng.uniform(-1e3, 1e3);
    s.mt[k] = rng.uniform(-10.0, 10.0);
    for (int c = 0; c < 3; ++c) {
      s.fs(c, k) = rng.uniform(-1e2, 1e2);
      s.mb(c, k) = rng.uniform(-1.0, 1.0);
    }
  }
  return {sim.particles(), s};
}

/// Bitwise equality of bond k of `a` and bond q of `b`, every field but the ends.
bool same_bond(const Store& a, index_t k, const Store& b, index_t q) {
  bool ok = true;
  Store::fields(a, [&](const char* name, const auto& f, unsigned) {
    if (std::strncmp(name, "bond ends", 9) == 0) return;
    Store::fields(b, [&](const char* name2, const auto& g, unsigned) {
      if (std::strcmp(name, name2) != 0) return;
      using T = field::traits<decltype(f)>;
      using U = field::traits<decltype(g)>;
      if constexpr (std::is_same_v<T, U>) {
        if (T::items(f) == 0 && U::items(g) == 0) return;
        if (T::items(f) <= static_cast<std::size_t>(k) ||
            U::items(g) <= static_cast<std::size_t>(q)) {
          ok = false;
          return;
        }
        const std::size_t w = T::per_item;
        ok = ok && std::memcmp(T::data(f) + static_cast<std::size_t>(k) * w,
                               U::data(g) + static_cast<std::size_t>(q) * w,
                               w * sizeof(typename T::value)) == 0;
      }
    });
  });
  return ok;
}

void follow(ParticleStore<double>& loc, const ParticleStore<double>& ref) {
  for (index_t k = 0; k < loc.size(); ++k) {
    const auto id = static_cast<index_t>(loc.id[static_cast<std::size_t>(k)]);
    loc.x.col(k) = ref.x.col(id);
  }
}

/// Every check of one round.
void check_round(const std::string& what, const ParticleStore<double>& ref, const Store& all,
                 const std::map<std::pair<gid, gid>, index_t>& which,
                 const domain::Decomposition& d, const ParticleStore<double>& loc,
                 const mpi::RankBonds<Store>& bonds, const ParticleStore<double>& ghosts) {
  // the particles: exactly the owned ones, sorted
  std::vector<gid> want;
  for (index_t i = 0; i < ref.size(); ++i)
    if (d.owner(ref.x.col(i)) == me) want.push_back(ref.id[static_cast<std::size_t>(i)]);
  expect(loc.id == want, what + ": the owned particles (" + std::to_string(loc.size()) + " held, " +
                             std::to_string(want.size()) + " owned; first ids " +
                             (loc.id.empty() ? "-" : std::to_string(loc.id[0])) + " / " +
                             (want.empty() ? "-" : std::to_string(want[0])) + ")");
  int held = bonds.size(), total = 0;
  MPI_Allreduce(&held, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  expect(total == all.size(),
         what + ": " + std::to_string(total) + " bonds held, want " + std::to_string(all.size()));
  const index_t n = loc.size();
  auto id_at = [&](index_t j) {
    return j < n ? loc.id[static_cast<std::size_t>(j)] : ghosts.id[static_cast<std::size_t>(j - n)];
  };
  int bad_owner = 0, bad_state = 0, bad_ends = 0, unsorted = 0;
  for (index_t k = 0; k < bonds.size(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const gid ga = bonds.ga[ku], gb = bonds.gb[ku];
    bad_owner += d.owner(ref.x.col(static_cast<index_t>(ga))) != me;
    const auto it = which.find({ga, gb});
    if (it == which.end()) {
      ++bad_state;
      continue;
    }
    bad_state += !same_bond(bonds.store, k, all, it->second);
    bad_ends += id_at(bonds.store.a[ku]) != ga || id_at(bonds.store.b[ku]) != gb;
    if (k > 0) unsorted += std::pair{bonds.ga[ku - 1], bonds.gb[ku - 1]} >= std::pair{ga, gb};
  }
  expect(bad_owner == 0, what + ": " + std::to_string(bad_owner) + " bonds not on their owner");
  expect(bad_state == 0, what + ": " + std::to_string(bad_state) + " bonds differ");
  expect(bad_ends == 0, what + ": " + std::to_string(bad_ends) + " bond ends misresolved");
  expect(unsorted == 0, what + ": the bonds are not in (ga, gb) order");
}
}  // namespace

int main(int argc, char** argv) {
  mpi_check::start(argc, argv);
  const MPI_Comm comm = MPI_COMM_WORLD;
  int threw_thin = 0;
  try {
    auto [ref, all] = cluster();
    expect(all.size() == 672, "the cluster has " + std::to_string(all.size()) + " bonds");
    std::map<std::pair<gid, gid>, index_t> which;
    for (index_t k = 0; k < all.size(); ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const gid a = ref.id[static_cast<std::size_t>(all.a[ku])],
                b = ref.id[static_cast<std::size_t>(all.b[ku])];
      which[{std::min(a, b), std::max(a, b)}] = k;
    }
    const auto d = domain::Decomposition::rcb(ref.x, nranks);
    const domain::HaloNeeds needs{0.101, 0.1, 0.01};
    const double h = needs.width();
    domain::check_halo(h, needs);

    // a row of particles exactly on the first cut: shift the cluster so a lattice plane lies on it
    const auto [axis, cut] = nranks > 1 ? d.cuts().front() : std::pair<int, double>{0, 0.55};
    {
      double nearest = ref.x(axis, 0);
      for (index_t i = 0; i < ref.size(); ++i)
        if (std::abs(ref.x(axis, i) - cut) < std::abs(nearest - cut)) nearest = ref.x(axis, i);
      const double shift = cut - nearest;
      for (index_t i = 0; i < ref.size(); ++i) ref.x(axis, i) += shift;
      int on = 0;
      for (index_t i = 0; i < ref.size(); ++i) on += ref.x(axis, i) == cut;
      expect(on >= 24, "particles on the face: " + std::to_string(on));
    }
    auto loc = mpi_check::round_robin(ref);  // a share to start from; migrate sorts it out
    {
      // own_bonds picks this rank's share from the replicated list
      auto own = mpi::own_bonds(all, ref, d, me);
      mpi::migrate(loc, d, comm);
      mpi::Halo<double> halo;
      halo.build(loc, d, h, comm);
      mpi::resolve(own, loc, halo.ghosts, h, me);
      check_round("on the face", ref, all, which, d, loc, own, halo.ghosts);
    }
    auto bonds = mpi::own_bonds(all, ref, d, me);
    const Vec3<double> centre(0.6, 0.6, 0.0);
    const int rounds = 12;
    std::int64_t moved = 0;
    for (int r = 1; r <= rounds + 1; ++r) {
      // turn the cluster about its centroid and move it along a circle about the centre
      Vec3<double> c0 = ref.x.rowwise().mean();
      const double th = 2 * pi * r / rounds;
      Vec3<double> c1 = centre + Vec3<double>(0.7 * std::cos(th), 0.7 * std::sin(th), 0.0);
      if (r == rounds + 1)
        c1 = d.box(nranks - 1).lo.cwiseMax(Vec3<double>::Constant(-50)) +
             Vec3<double>(20.0, 20.0, 0.0);  // far inside the last one
      const Eigen::Matrix3d R = Eigen::AngleAxisd(0.35, Vec3<double>::UnitZ()).toRotationMatrix();
      for (index_t i = 0; i < ref.size(); ++i)
        ref.x.col(i) = c1 + R * (Vec3<double>(ref.x.col(i)) - c0);
      if (r == 3) {
        // the bonds whose ends now lie on different ranks break in this round, before they move
        int broken = 0;
        for (index_t k = 0; k < all.size(); ++k) {
          const auto ku = static_cast<std::size_t>(k);
          if (d.owner(ref.x.col(all.a[ku])) == d.owner(ref.x.col(all.b[ku]))) continue;
          ++broken;
          all.intact[ku] = 0;
          all.fn[k] = 0, all.mt[k] = 0;
          all.fs.col(k).setZero(), all.mb.col(k).setZero();
        }
        expect(nranks == 1 || broken >= 12, "bonds broken across faces: " + std::to_string(broken));
        for (index_t k = 0; k < bonds.size(); ++k) {
          const auto q = which.at(
              {bonds.ga[static_cast<std::size_t>(k)], bonds.gb[static_cast<std::size_t>(k)]});
          bonds.store.intact[static_cast<std::size_t>(k)] = all.intact[static_cast<std::size_t>(q)];
          bonds.store.fn[k] = all.fn[q], bonds.store.mt[k] = all.mt[q];
          bonds.store.fs.col(k) = all.fs.col(q), bonds.store.mb.col(k) = all.mb.col(q);
        }
      }
      follow(loc, ref);
      const auto t = mpi::migrate(loc, bonds, d, comm);
      moved += t.items_sent;
      mpi::Halo<double> halo;
      halo.build(loc, d, h, comm);
      mpi::resolve(bonds, loc, halo.ghosts, h, me);
      check_round("round " + std::to_string(r), ref, all, which, d, loc, bonds, halo.ghosts);
      // the gathered state hashes as the reference does, on every rank count
      const auto whole = mpi::own_bonds(all, ref, domain::Decomposition{}, 0);
      const std::uint64_t want = field::hash(whole.store, field::hash(ref, 1469598103934665603ull));
      expect(mpi::state_hash(loc, bonds, comm) == want,
             "round " + std::to_string(r) + ": state hash");
    }
    int empty = loc.size() == 0, empties = 0;
    MPI_Allreduce(&empty, &empties, 1, MPI_INT, MPI_SUM, comm);
    expect(empties == nranks - 1, "after the last move " + std::to_string(empties) +
                                      " ranks are empty, want " + std::to_string(nranks - 1));

    // a halo thinner than a bond: some rank's bond misses its far end, refused by name
    auto thin = mpi::own_bonds(all, ref, d, me);
    for (index_t i = 0; i < ref.size(); ++i)  // back across the faces
      ref.x.col(i) = centre + (Vec3<double>(ref.x.col(i)) - Vec3<double>(ref.x.rowwise().mean()));
    follow(loc, ref);
    thin = mpi::own_bonds(all, ref, d, me);
    mpi::migrate(loc, d, comm);
    mpi::Halo<double> halo;
    halo.build(loc, d, 0.05, comm);
    try {
      mpi::resolve(thin, loc, halo.ghosts, 0.05, me);
    } catch (const SimulationError& e) {
      threw_thin =
          std::strstr(e.what(), "is neither owned nor a ghost here; the halo (0.05 m)") != nullptr;
      if (!threw_thin) std::fprintf(stderr, "rank %d: unexpected message: %s\n", me, e.what());
    }
    if (me == 0)
      std::printf("ranks %d: %lld particles and bonds moved over %d rounds\n", nranks,
                  static_cast<long long>(moved), rounds + 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: exception: %s\n", me, e.what());
    MPI_Abort(comm, 3);
  }
  int threw_any = 0;
  MPI_Allreduce(&threw_thin, &threw_any, 1, MPI_INT, MPI_SUM, comm);
  expect(nranks == 1 || threw_any > 0, "a halo thinner than a bond was not refused");
  return mpi_check::finish();
}
