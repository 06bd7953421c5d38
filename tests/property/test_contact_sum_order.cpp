// The two orders in which a particle's contact loads are summed (SimulationOptions::
// contact_sum_order): the colour-ordered scatter and the by-pair gather. Both sum the same
// per-pair loads, so one step from the same state gives the same f and torque up to the
// reordering of each particle's sum. The by-pair order is a function of the contacts alone: the
// same bits whatever the skin (so whenever the list is rebuilt and whatever else it holds), on
// 1 and 2 threads, and across a checkpoint, with bonds breaking into contacts.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/packing.hpp>
#include <icedem/simulation.hpp>

#include "../common/scenes.hpp"

using namespace icedem;

namespace {
using Bond = ParallelBond<double, MohrCoulomb<double>>;
using Sim = Simulation<double, LinearContact<double>, Bond, CellList>;

constexpr double kn = 1e8, mu = 0.5;

/// A bonded simple cubic block of side^3 spheres (d = 0.1 m) with random velocities and spins
/// (seeded, up to 0.5 m/s) and weak bonds, so that pieces break off and collide: contacts with
/// friction, and (restitution < 1) dashpots reading the predicted velocity.
Sim block(int side, ContactSumOrder order, double restitution, double skin = -1) {
  auto p = scenes::moving_block(Vec3<double>::Constant(0.1 * side), 11, 0.5, 20.0);
  SimulationOptions opt;
  opt.contact_sum_order = order;
  opt.skin = skin;
  LinearContact<double>::params cp;
  cp.kn = kn, cp.ks = 2.5e7, cp.friction = mu, cp.restitution = restitution;
  Sim sim(std::move(p), LinearContact<double>(cp), scenes::block_bond(3e5), {}, {}, {}, {}, opt);
  sim.bond_touching();
  sim.initialize();
  return sim;
}
}  // namespace

TEST_CASE("contact sum orders: one step gives the same loads up to the summation order",
          "[property][contacts]") {
  set_threads(1);
  auto a = block(14, ContactSumOrder::colours, 1.0);  // 2744 spheres: above the threshold
  auto b = block(14, ContactSumOrder::by_pair, 1.0);
  const double dt = 1e-5;
  a.run(200, dt);
  // b restarts from a's state (a's list lacks the bonded pairs: b rebuilds it first)
  b.restore_checkpoint(a.checkpoint_bytes());
  a.step(dt);
  b.step(dt);
  REQUIRE(a.active_contacts() > 100);
  REQUIRE(a.active_contacts() == b.active_contacts());
  // the largest term of any particle's sum, and the most terms one has. Bonds: |F| <= |fn| +
  // |fs|, torque on an end <= |mt| + |mb| + (arm <= r) |F|. Contacts (linear, no dashpot at
  // restitution 1, Coulomb-capped tangential force): |F| <= kn delta (1 + mu), torque <= r |F|;
  // found by brute force over all pairs at the step's positions.
  const auto& st = a.bonds();
  const auto& p = a.particles();
  const index_t n = p.size();
  std::vector<int> terms(static_cast<std::size_t>(n), 0);
  double fmax = 0, tmax = 0;
  for (index_t k = 0; k < st.size(); ++k) {
    if (!st.intact[static_cast<std::size_t>(k)]) continue;
    const double F = std::abs(st.fn[k]) + st.fs.col(k).norm();
    fmax = std::max(fmax, F);
    tmax = std::max(tmax, std::abs(st.mt[k]) + st.mb.col(k).norm() + 0.05 * F);
    ++terms[static_cast<std::size_t>(st.a[static_cast<std::size_t>(k)])];
    ++terms[static_cast<std::size_t>(st.b[static_cast<std::size_t>(k)])];
  }
  for (index_t i = 0; i < n; ++i)
    for (index_t j = i + 1; j < n; ++j) {
      const double delta = p.radius[i] + p.radius[j] - (p.x.col(j) - p.x.col(i)).norm();
      if (delta <= 0) continue;
      const double F = kn * delta * (1 + mu);
      fmax = std::max(fmax, F);
      tmax = std::max(tmax, 0.05 * F);
      ++terms[static_cast<std::size_t>(i)], ++terms[static_cast<std::size_t>(j)];
    }
  const int m = *std::max_element(terms.begin(), terms.end()) + 1;  // + the zeroed load
  // a sum of m terms reordered: each partial sum is at most m x the largest term and each of
  // the m - 1 additions rounds by half an ulp of it, in either order
  const double eps = std::ldexp(1.0, -53);
  const double tol_f = 2.0 * m * m * eps * fmax, tol_t = 2.0 * m * m * eps * tmax;
  const auto& pb = b.particles();
  double df = 0, dtq = 0;
  int differ = 0;
  for (index_t i = 0; i < n; ++i) {
    df = std::max(df, (p.f.col(i) - pb.f.col(i)).cwiseAbs().maxCoeff());
    dtq = std::max(dtq, (p.torque.col(i) - pb.torque.col(i)).cwiseAbs().maxCoeff());
    differ += p.f.col(i) != pb.f.col(i);
  }
  INFO("max |df| " << df << " (bound " << tol_f << "), max |dtau| " << dtq << " (bound " << tol_t
                   << "), " << m - 1 << " terms at most, particles whose f differs: " << differ);
  CHECK(df <= tol_f);
  CHECK(dtq <= tol_t);
  set_threads(max_threads());
}

TEST_CASE("contact sum order by_pair: the same bits whenever the list is rebuilt",
          "[property][determinism][contacts]") {
  // skin 0 rebuilds every step, 2 mm every ~ 1 mm of motion, the default (0.2 r = 1 cm) once:
  // lists of other lengths and other colourings, rebuilt at other steps: the contacts' loads
  // must not see it
  set_threads(1);
  struct Run {
    std::uint64_t hash;
    index_t intact;
    std::int64_t rebuilds;
  };
  auto run = [](double skin) {
    auto sim = block(10, ContactSumOrder::by_pair, 0.5, skin);
    index_t most = 0;
    for (int k = 0; k < 30; ++k) {
      sim.run(10, 1e-5);
      most = std::max(most, sim.active_contacts());
    }
    REQUIRE(most > 20);  // contacts acted
    return Run{sim.state_hash(), sim.bonds().count_intact(), sim.rebuilds()};
  };
  const Run r0 = run(0), r1 = run(0.002), r3 = run(-1);
  set_threads(max_threads());
  INFO("rebuilds " << r0.rebuilds << ", " << r1.rebuilds << ", " << r3.rebuilds << "; intact "
                   << r0.intact << " of 2700");
  REQUIRE(r0.intact < 2700);  // bonds broke into contacts
  REQUIRE(r0.rebuilds > r1.rebuilds);
  REQUIRE(r1.rebuilds > r3.rebuilds);
  CHECK(r0.intact == r1.intact);
  CHECK(r0.hash == r1.hash);
  CHECK(r1.hash == r3.hash);
}

TEST_CASE("contact sum order by_pair: the same bits on 1 and 2 threads and across a checkpoint",
          "[property][determinism][contacts]") {
  const double dt = 1e-5;
  auto run = [&](int threads) {
    set_threads(threads);
    auto sim = block(14, ContactSumOrder::by_pair, 0.5);
    sim.run(300, dt);
    return sim.state_hash();
  };
  const auto h1 = run(1), h2 = run(2);
  CHECK(h1 == h2);
  // 150 steps, a checkpoint, a fresh simulation restored from it, 150 more: the restored list
  // holds the bonded pairs (no extra rebuild), and the run continues bit for bit
  set_threads(2);
  auto a = block(14, ContactSumOrder::by_pair, 0.5);
  a.run(150, dt);
  const std::string bytes = a.checkpoint_bytes();
  auto b = block(14, ContactSumOrder::by_pair, 0.5);
  b.restore_checkpoint(bytes);
  a.run(150, dt);
  b.run(150, dt);
  set_threads(max_threads());
  CHECK(b.rebuilds() == a.rebuilds());  // the counter is restored: no rebuild was added
  CHECK(a.state_hash() == h1);
  CHECK(b.state_hash() == h1);
}

TEST_CASE("a contact beside a bond: once the bond breaks, its contact acts once",
          "[contacts][bonds]") {
  // two spheres overlapping by delta, bonded with a compression contact beside the bond, the
  // bond so weak that it breaks in the first step (their tangential motion shears it). From
  // then on the pair is an ordinary contact: normal force kn delta, counted once (the broken
  // pair's entry is active already; it was computed twice before the fix), in both orders.
  for (const auto order : {ContactSumOrder::colours, ContactSumOrder::by_pair}) {
    ParticleStore<double> p;
    const double r = 0.05, delta = 1e-4;
    p.append(std::vector<Vec3<double>>{Vec3<double>(0, 0, 0), Vec3<double>(2 * r - delta, 0, 0)},
             std::vector<double>{r, r}, 920.0);
    p.v.col(1) << 0, 0.01, 0;
    auto bond = scenes::block_bond(1.0);
    bond.p.keep_compression_contact = true;
    LinearContact<double>::params cp;
    cp.kn = kn, cp.ks = 0, cp.friction = 0, cp.restitution = 1;
    SimulationOptions opt;
    opt.contact_sum_order = order;
    opt.check_timestep = false;
    Sim sim(std::move(p), LinearContact<double>(cp), bond, {}, {}, {}, {}, opt);
    REQUIRE(sim.bond_touching() == 1);
    sim.initialize();
    const double dt = 1e-7;
    sim.step(dt);
    REQUIRE(sim.bonds().count_intact() == 0);
    sim.step(dt);
    const auto& q = sim.particles();
    const Vec3<double> d = q.x.col(1) - q.x.col(0);
    const double overlap = 2 * r - d.norm();
    // the normal component of the load on sphere 1: kn x overlap, to rounding (the overlap is
    // 1e-4 of 0.1: its own rounding 1e-17 / 1e-4 relative)
    const double fn = q.f.col(1).dot(d.normalized());
    INFO((order == ContactSumOrder::by_pair ? "by_pair" : "colours"));
    CHECK(sim.active_contacts() == 1);
    CHECK(fn == Approx(kn * overlap).epsilon(1e-9));
  }
}
