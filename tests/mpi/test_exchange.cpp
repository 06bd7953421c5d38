// Migration and halo exchange across MPI ranks (mpi/exchange.hpp), run with mpirun -np 2 and
// -np 4. Every rank builds the same global particle set (same seed) as the reference and holds
// a part of it; after each exchange a rank must hold exactly what the decomposition says (its
// owned particles, its ghosts), sorted by global id, every field equal bit for bit to the
// reference. Cases: a first migration from a round-robin scatter; particles displaced across
// faces (some across several sub-domains); a particle exactly on a cut face; ghosts chosen by
// the halo width and refreshed after a move; every particle gathered into one sub-domain (the
// other ranks hold nothing and must still take part).
//
// Collective throughout: a failed check is counted, never thrown, so that no rank leaves a
// collective call the others are in; the failures are summed over the ranks at the end.
#include <cstdio>
#include <cstring>
#include <icedem/core/random.hpp>
#include <icedem/mpi/exchange.hpp>
#include <string>
#include <vector>

#include "collective_check.hpp"

using namespace icedem;
using mpi_check::expect, mpi_check::me, mpi_check::nranks;

namespace {
template <class V>
bool same_bits(const V* a, const V* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(V)) == 0;
}

/// The reference set: n spheres with ids 0..n-1 in an 8 x 4 x 0.2 m sheet, orientations on.
ParticleStore<double> reference(int n) {
  ParticleStore<double> p;
  Rng rng(17);
  for (int i = 0; i < n; ++i)
    p.add({rng.uniform(0.0, 8.0), rng.uniform(-2.0, 2.0), rng.uniform(-0.1, 0.1)}, 0.05, 920.0, i);
  p.enable_orientation();
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      p.v(c, i) = rng.uniform(-1.0, 1.0);
      p.omega(c, i) = rng.uniform(-1.0, 1.0);
    }
    p.orientation[static_cast<std::size_t>(i)] =
        Eigen::Quaterniond(Eigen::AngleAxisd(rng.uniform(0.0, 3.0), Vec3<double>::UnitZ()));
  }
  p.set_fixed(5);
  return p;
}

/// Whether local particle k is reference particle id in every field.
bool equals(const ParticleStore<double>& loc, index_t k, const ParticleStore<double>& ref,
            index_t id) {
  bool ok = loc.id[static_cast<std::size_t>(k)] == ref.id[static_cast<std::size_t>(id)];
  ok = ok && same_bits(loc.x.col(k).data(), ref.x.col(id).data(), 3);
  ok = ok && same_bits(loc.v.col(k).data(), ref.v.col(id).data(), 3);
  ok = ok && same_bits(loc.omega.col(k).data(), ref.omega.col(id).data(), 3);
  ok = ok && same_bits(&loc.radius[k], &ref.radius[id], 1);
  ok = ok && same_bits(&loc.inv_mass[k], &ref.inv_mass[id], 1);
  ok = ok && loc.motion[static_cast<std::size_t>(k)] == ref.motion[static_cast<std::size_t>(id)];
  ok = ok && loc.orientation[static_cast<std::size_t>(k)].coeffs() ==
                 ref.orientation[static_cast<std::size_t>(id)].coeffs();
  return ok;
}

/// Checks that `loc` holds exactly the reference particles `want` (ascending ids), bitwise.
void holds_exactly(const ParticleStore<double>& loc, const std::vector<index_t>& want,
                   const ParticleStore<double>& ref, const std::string& what) {
  expect(
      loc.size() == static_cast<index_t>(want.size()),
      what + ": " + std::to_string(loc.size()) + " particles, want " + std::to_string(want.size()));
  if (loc.size() != static_cast<index_t>(want.size())) return;
  int bad = 0;
  for (std::size_t k = 0; k < want.size(); ++k)
    bad += !equals(loc, static_cast<index_t>(k), ref, want[k]);
  expect(bad == 0, what + ": " + std::to_string(bad) + " particles differ from the reference");
}

std::vector<index_t> owned_by(const ParticleStore<double>& ref, const domain::Decomposition& d,
                              int r) {
  std::vector<index_t> w;
  for (index_t i = 0; i < ref.size(); ++i)
    if (d.owner(ref.x.col(i)) == r) w.push_back(i);
  return w;
}

std::vector<index_t> ghosts_of(const ParticleStore<double>& ref, const domain::Decomposition& d,
                               int r, double h) {
  std::vector<index_t> w;
  for (index_t i = 0; i < ref.size(); ++i)
    if (d.owner(ref.x.col(i)) != r && d.box(r).distance(ref.x.col(i)) <= h) w.push_back(i);
  return w;
}

/// Applies the reference's current fields to the particles this rank owns (the same ids).
void follow(ParticleStore<double>& loc, const ParticleStore<double>& ref) {
  for (index_t k = 0; k < loc.size(); ++k) {
    const auto id = static_cast<index_t>(loc.id[static_cast<std::size_t>(k)]);
    loc.x.col(k) = ref.x.col(id);
    loc.v.col(k) = ref.v.col(id);
    loc.omega.col(k) = ref.omega.col(id);
  }
}
}  // namespace

int main(int argc, char** argv) {
  mpi_check::start(argc, argv);
  const MPI_Comm comm = MPI_COMM_WORLD;
  try {
    const int n = 3000;
    auto ref = reference(n);
    const auto d = domain::Decomposition::rcb(ref.x, nranks);

    // 1. a round-robin scatter in reverse order migrates to the owners, sorted by id
    auto loc = mpi_check::round_robin(ref, true);
    const auto t1 = mpi::migrate(loc, d, comm);
    holds_exactly(loc, owned_by(ref, d, me), ref, "first migration");
    expect(loc.next_id() == n, "next id after migration = " + std::to_string(loc.next_id()));
    expect(nranks == 1 || t1.items_sent > 0, "first migration sent nothing");

    // 2. a particle exactly on the first cut face belongs to the upper side
    if (nranks > 1) {
      const auto [axis, cut] = d.cuts().front();
      ref.x(axis, 0) = cut;
      follow(loc, ref);
      mpi::migrate(loc, d, comm);
      holds_exactly(loc, owned_by(ref, d, me), ref, "a particle on a face");
      const int o = d.owner(ref.x.col(0));
      expect(d.box(o).lo[axis] == cut, "the particle on the face went to the lower side");
    }

    // 3. displacements across faces, a tenth of the particles across several sub-domains
    Rng rng(23);
    for (index_t i = 0; i < n; ++i) {
      const double s = i % 10 == 0 ? 4.0 : 0.3;
      ref.x(0, i) += rng.uniform(-s, s);
      ref.x(1, i) += rng.uniform(-s / 2, s / 2);
    }
    follow(loc, ref);
    const auto t3 = mpi::migrate(loc, d, comm);
    holds_exactly(loc, owned_by(ref, d, me), ref, "migration after a move");

    // 4. ghosts within the halo width, then refreshed after the owners moved
    const double h = 0.3;
    mpi::Halo<double> halo;
    const auto tb = halo.build(loc, d, h, comm);
    holds_exactly(halo.ghosts, ghosts_of(ref, d, me, h), ref, "halo build");
    for (index_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        ref.x(c, i) += 1e-3 * ref.v(c, i);
        ref.v(c, i) *= 0.9;
        ref.omega(c, i) += 0.01;
      }
    follow(loc, ref);
    const auto tr = halo.refresh(loc);
    {
      int bad = 0;
      for (index_t k = 0; k < halo.ghosts.size(); ++k) {
        const auto id = static_cast<index_t>(halo.ghosts.id[static_cast<std::size_t>(k)]);
        bad += !equals(halo.ghosts, k, ref, id);
      }
      expect(bad == 0, "halo refresh: " + std::to_string(bad) + " ghosts differ");
    }
    expect(tr.bytes_received == 72 * tr.items_received, "refresh: 72 bytes a ghost");

    // 5. everything in one sub-domain: the other ranks own nothing and still take part
    const Vec3<double> spot =
        ref.x.col(owned_by(ref, d, nranks - 1).empty() ? 0 : owned_by(ref, d, nranks - 1).front());
    for (index_t i = 0; i < n; ++i) ref.x.col(i) = spot + 1e-6 * Vec3<double>(i % 7, i % 5, i % 3);
    follow(loc, ref);
    mpi::migrate(loc, d, comm);
    const auto want = owned_by(ref, d, me);
    holds_exactly(loc, want, ref, "all in one sub-domain");
    mpi::Halo<double> h5;
    h5.build(loc, d, 0.1, comm);
    holds_exactly(h5.ghosts, ghosts_of(ref, d, me, 0.1), ref, "halo with empty ranks");
    h5.refresh(loc);
    int empty = loc.size() == 0, empties = 0;
    MPI_Allreduce(&empty, &empties, 1, MPI_INT, MPI_SUM, comm);
    expect(nranks == 1 || empties >= 1, "no rank ended up empty");

    if (me == 0)
      std::printf(
          "ranks %d: migration sent %lld + %lld particles, halo %lld ghosts "
          "(%lld bytes built, %lld bytes a refresh)\n",
          nranks, static_cast<long long>(t1.items_sent), static_cast<long long>(t3.items_sent),
          static_cast<long long>(tb.items_sent), static_cast<long long>(tb.bytes_sent),
          static_cast<long long>(tr.bytes_sent));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: exception: %s\n", me, e.what());
    MPI_Abort(comm, 3);
  }
  return mpi_check::finish();
}
