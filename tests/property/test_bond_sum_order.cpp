// The two orders in which a particle's bond loads are summed (SimulationOptions::bond_sum_order):
// the colour-ordered scatter and the by-bond gather. Both are sums of the same per-bond loads,
// so one step from the same state gives the same f and torque up to the reordering of each
// particle's sum; each is bitwise the same on 1 and 2 threads, with breaks.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/packing.hpp>
#include <icedem/simulation.hpp>

#include "../common/scenes.hpp"

using namespace icedem;

namespace {
using Bond = ParallelBond<double, MohrCoulomb<double>>;
using Sim = Simulation<double, NoContact<double>, Bond, NoBroadphase>;

/// A bonded simple cubic block of side^3 spheres (d = 0.1 m) with random velocities and spins
/// (seeded), bonds of strength `strength` [Pa].
Sim block(int side, double strength, BondSumOrder order) {
  auto p = scenes::moving_block(Vec3<double>::Constant(0.1 * side), 5);
  SimulationOptions opt;
  opt.bond_sum_order = order;
  Sim sim(std::move(p), {}, scenes::block_bond(strength), {}, {}, {}, {}, opt);
  sim.bond_touching();
  sim.initialize();
  return sim;
}
}  // namespace

TEST_CASE("bond sum orders: one step gives the same loads up to the summation order",
          "[property][bonds]") {
  set_threads(1);
  // 12^3 = 1728 spheres, 4752 bonds: above the parallel threshold (2048 bonds)
  auto a = block(12, 1e12, BondSumOrder::colours);
  auto b = block(12, 1e12, BondSumOrder::by_bond);
  const double dt = 1e-5;
  a.run(20, dt);  // the bonds carry loads (shear, bending, twist) before the compared step
  b.run(20, dt);
  // the state after 20 steps may differ in the last bits already; restart b from a's state so
  // the compared step starts from the same bits
  b.restore_checkpoint(a.checkpoint_bytes());
  a.step(dt);
  b.step(dt);
  const auto& st = a.bonds();
  // the largest term any particle's sum has: a bond's force |F| <= |fn| + |fs|, its torque on
  // an end <= |mt| + |mb| + (arm <= r) |F|
  double fmax = 0, tmax = 0;
  for (index_t k = 0; k < st.size(); ++k) {
    const double F = std::abs(st.fn[k]) + st.fs.col(k).norm();
    fmax = std::max(fmax, F);
    tmax = std::max(tmax, std::abs(st.mt[k]) + st.mb.col(k).norm() + 0.05 * F);
  }
  REQUIRE(fmax > 1.0);  // the bonds are loaded (N)
  // a sum of at most 6 terms (a simple cubic sphere's bonds), reordered: each partial sum is
  // at most 6 x the largest term, and each of the 5 additions rounds by half an ulp of it, so
  // the two orders differ by at most 2 x 5 x 6 x 2^-53 x the largest term (+ one for the add to
  // the zeroed load)
  const double eps = std::ldexp(1.0, -53);
  const double tol_f = 2 * 6 * 6 * eps * fmax, tol_t = 2 * 6 * 6 * eps * tmax;
  const auto& pa = a.particles();
  const auto& pb = b.particles();
  double df = 0, dtq = 0;
  int differ = 0;
  for (index_t i = 0; i < pa.size(); ++i) {
    df = std::max(df, (pa.f.col(i) - pb.f.col(i)).cwiseAbs().maxCoeff());
    dtq = std::max(dtq, (pa.torque.col(i) - pb.torque.col(i)).cwiseAbs().maxCoeff());
    differ += pa.f.col(i) != pb.f.col(i);
  }
  INFO("max |df| " << df << " (bound " << tol_f << "), max |dtau| " << dtq << " (bound " << tol_t
                   << "), particles whose f differs in any bit: " << differ);
  CHECK(df <= tol_f);
  CHECK(dtq <= tol_t);
  set_threads(max_threads());
}

TEST_CASE("bond sum order by_bond: the same bits on 1 and 2 threads, with breaks",
          "[property][determinism][bonds]") {
  auto run = [](int threads) {
    set_threads(threads);
    // strengths low enough that the random motion breaks about 45 % of the bonds in the run
    auto sim = block(12, 6e4, BondSumOrder::by_bond);
    sim.run(300, 1e-5);
    return std::pair{sim.state_hash(), sim.bonds().count_intact()};
  };
  const auto [h1, n1] = run(1);
  const auto [h2, n2] = run(2);
  set_threads(max_threads());
  INFO("intact " << n1 << " and " << n2 << " of 4752");
  REQUIRE(n1 < 4752);  // bonds broke
  REQUIRE(n1 > 0);
  CHECK(n1 == n2);
  CHECK(h1 == h2);
}
