// scene/inflow.hpp: level ice entering upstream and leaving downstream of a drifting sheet.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/scene/inflow.hpp>
#include <icedem/scene/level_ice.hpp>

using namespace icedem;

namespace {

using Sim = scene::IceSim<NoDamping>;

/// A floating sheet 1.2 m long and 0.6 m wide drifting at 0.8 m/s, no structure. E_b is softened
/// to 1e7 Pa (as in the floating-plate tests) so that 3 s of drift are ~20 000 steps.
struct Drift {
  scene::LevelIce s;
  std::unique_ptr<Sim> sim;
  scene::SheetInflow in;
  scene::SheetOutflow out;
  double dt = 0;
  explicit Drift(pack::Lattice lattice = pack::Lattice::simple_cubic) {
    s.sheet.lattice = lattice;
    s.bp.bond_modulus = 1e7;
    s.bp.stiffness_ratio = 1;
    const MatchedStiffness ks = bond_matched_contact(s.bp, 0.5 * s.d);
    s.ice_ice.kn = ks.kn;
    s.ice_ice.ks = ks.ks;
    s.so.track_energy = true;
    auto ps = scene::floating_sheet(s, 0.0, 0.0, 1.2, 0.6);
    sim = scene::make_ice_sim(s, std::move(ps), NoDamping{});
    in = scene::SheetInflow::of(*sim, lattice, s.d, s.v);
    out.x_out = 0.0;  // the sheet's initial downstream edge
    dt = 0.5 * sim->timestep_limit().dt_crit;
  }
  /// Steps to time t, the boundaries between steps (open) or none; the largest and smallest
  /// particle count.
  std::pair<index_t, index_t> run_to(double t, bool open = true) {
    index_t lo = sim->particles().size(), hi = lo;
    while (sim->time() < t) {
      sim->step(dt);
      if (open) {
        in.apply(*sim);
        out.apply(*sim);
      }
      lo = std::min(lo, sim->particles().size());
      hi = std::max(hi, sim->particles().size());
    }
    return {lo, hi};
  }
  /// The largest |v_z| and |v_x - v| of the spheres now.
  [[nodiscard]] std::pair<double, double> unrest() const {
    const auto& p = sim->particles();
    double vz = 0, dvx = 0;
    for (index_t i = 0; i < p.size(); ++i) {
      vz = std::max(vz, std::abs(p.v(2, i)));
      dvx = std::max(dvx, std::abs(p.v(0, i) - s.v));
    }
    return {vz, dvx};
  }
};

index_t column(const ParticleStore<double>& p, double xe, double period) {
  index_t n = 0;
  for (index_t i = 0; i < p.size(); ++i)
    if (p.x(0, i) < xe + period - 1e-6) ++n;
  return n;
}

}  // namespace

TEST_CASE("sheet inflow: level ice enters unstrained, the count stays bounded, the books close",
          "[unit][scene][inflow]") {
  const auto lattice =
      GENERATE(pack::Lattice::simple_cubic, pack::Lattice::fcc, pack::Lattice::hcp);
  Drift d(lattice);
  auto& sim = *d.sim;
  const index_t n0 = sim.particles().size();
  const index_t slab = column(sim.particles(), d.in.x_in, d.in.period);
  const double L0 = sim.particles().x.row(0).maxCoeff() - sim.particles().x.row(0).minCoeff();
  const auto e0 = sim.energy();
  const double z0 = sim.particles().x.row(2).mean();
  // 2 s of drift: 1.6 m, 1.3 sheet lengths; every sphere there now leaves
  const auto [lo, hi] = d.run_to(2.0);
  const auto& p = sim.particles();
  INFO(pack::to_string(lattice) << ": " << n0 << " spheres, " << slab << " per period; count " << lo
                                << " .. " << hi << " over the run");
  // bounded: one period's spheres enter at a time and leave as they pass x_out
  CHECK(hi <= n0 + slab);
  CHECK(lo >= n0 - 2 * slab);
  CHECK(p.id.front() >= static_cast<icedem::id_t>(n0));  // none of the first sheet is left
  // the sheet's extent along the drift stays that of the start (to one period either way)
  const double L = p.x.row(0).maxCoeff() - p.x.row(0).minCoeff();
  CHECK(std::abs(L - L0) <= d.in.period + 1e-9);
  // the edge is where it started, to one period
  CHECK(scene::SheetInflow::edge(p) >= d.in.x_in - 1e-9);
  CHECK(scene::SheetInflow::edge(p) < d.in.x_in + d.in.period);
  // nothing breaks, the ice drifts at v and floats level as a sheet without the boundaries
  // does: the new ice entered unstrained and in the edge's floating equilibrium. (Neither is at
  // rest: without damping, the drag on the sheet's front face, ~0.15 m/s^2 of deceleration
  // against the pushed edge, rings as elastic waves of ~1e-3 v.)
  CHECK(sim.cracks().size() == 0);
  CHECK(sim.bonds().count_intact() == sim.bonds().size());
  Drift closed(lattice);
  const double ec0 = closed.sim->energy().total();
  double vz = 0, dvx = 0, vz_c = 0, dvx_c = 0;
  for (double t = 0.25; t <= 1.0 + 1e-9; t += 0.25) {  // the closed sheet, sampled
    closed.run_to(t, false);
    vz_c = std::max(vz_c, closed.unrest().first);
    dvx_c = std::max(dvx_c, closed.unrest().second);
  }
  for (int k = 0; k < 4; ++k) {  // the open one, sampled likewise over 1 s more
    d.run_to(2.25 + 0.25 * k);
    vz = std::max(vz, d.unrest().first);
    dvx = std::max(dvx, d.unrest().second);
  }
  INFO("open: |v_z| " << vz << ", |v_x - v| " << dvx << " m/s; closed: " << vz_c << ", " << dvx_c);
  // each period that enters or leaves releases the edge's share of that compression (~1e-3 v
  // too), undamped: the open sheet rings up to ~3 times as much as the closed one
  CHECK(vz < 4 * vz_c);
  CHECK(dvx < 4 * dvx_c);
  // and floats where it did: the mean height of its spheres within 1e-3 h of the start's (the
  // ringing heaves it by ~vz / omega = 0.4 mm at the foundation's omega = 7.3 rad/s)
  const double z = sim.particles().x.row(2).mean();
  INFO("mean height " << z << " m, at the start " << z0 << " m");
  CHECK(std::abs(z - z0) < 1e-3 * d.s.h);
  // the ledger: what entered and left is booked (kinetic 0.5 m v^2 and potential of each
  // period), and the books close within the 1 % of the turnover
  const auto e = sim.energy();
  const double turnover = e.dissipated() + std::abs(e.work_in()) + std::abs(e.carried_in);
  const auto ec = closed.sim->energy();
  const double turnover_c = ec.dissipated() + std::abs(ec.work_in());
  INFO("carried_in " << e.carried_in << " J, turnover " << turnover << " J, error "
                     << e.total() - e0.total() << " J; closed: error " << ec.total() - ec0 << " of "
                     << turnover_c);
  CHECK(std::abs(e.total() - e0.total()) < 1e-2 * turnover);
}

TEST_CASE("sheet inflow: a checkpoint mid-drift restarts bitwise", "[unit][scene][inflow]") {
  Drift a, b;
  a.run_to(0.8);
  const std::string bytes = a.sim->checkpoint_bytes();
  b.sim->restore_checkpoint(bytes, "drift.ickp");
  a.run_to(2.0);
  b.run_to(2.0);
  CHECK(b.sim->particles().size() == a.sim->particles().size());
  CHECK(b.sim->state_hash() == a.sim->state_hash());
}

TEST_CASE("sheet inflow: a sheet without a guided edge is refused", "[unit][scene][inflow]") {
  scene::LevelIce s;
  auto ps = scene::floating_sheet(s, 0.0, 0.0, 1.0, 0.5);
  for (index_t i = 0; i < ps.size(); ++i) ps.set_free(i);
  auto sim = scene::make_ice_sim(s, std::move(ps), NoDamping{});
  CHECK_THROWS_WITH(scene::SheetInflow::of(*sim, pack::Lattice::simple_cubic, s.d, s.v),
                    Catch::Matchers::Contains("no guided column"));
}
