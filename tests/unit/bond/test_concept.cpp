// The bond slot's contract (bond/concept.hpp): a second bond law plugs into Simulation without
// touching it. CentralSpring, defined only here, is a central spring that breaks at a length;
// it passes the closed forms of a two-sphere oscillator (frequency, break time, the speed left
// after the break) and the guard sees its stiffness. The models the library ships satisfy the
// contract; what a missing member says is shown by tests/compile_fail.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/bond/concept.hpp>
#include <icedem/bond/parallel_bond.hpp>
#include <icedem/broadphase/neighbor_list.hpp>
#include <icedem/contact/contact_law.hpp>
#include <icedem/sim/simulation.hpp>

using namespace icedem;

namespace {

/// Per-bond state of the central spring: the bond list, the rest length, the force.
template <class S>
struct SpringStore {
  std::vector<index_t> a, b;
  std::vector<std::uint8_t> intact;
  ArrayX<S> L0, fn;
  [[nodiscard]] index_t size() const { return static_cast<index_t>(a.size()); }
  template <class Self, class V>
  static void fields(Self& s, V&& visit) {
    visit("spring ends a", s.a, field::none);
    visit("spring ends b", s.b, field::none);
    visit("spring rest length", s.L0, field::positive);
    visit("spring force", s.fn, field::state);
    visit("spring intact flags", s.intact, field::state);
  }
};

/// A central spring of stiffness k [N/m] that breaks once stretched by more than break_strain.
template <class S>
struct CentralSpring {
  using store_type = SpringStore<S>;
  static constexpr bool has_bonds = true, can_break = true;
  double k = 1e5, break_strain = 0.01;

  [[nodiscard]] BondCreationLimits creation() const { return {0.01, 0.05}; }
  [[nodiscard]] bool keep_compression_contact() const { return false; }
  void init(store_type& st, const ParticleStore<S>& p, index_t q) const {
    const auto u = static_cast<std::size_t>(q);
    st.L0[q] = (p.x.col(st.b[u]) - p.x.col(st.a[u])).norm();
    st.fn[q] = 0;
    st.intact[u] = 1;
  }
  void prepare(store_type&) const {}
  index_t update(store_type& st, ParticleStore<S>& p, index_t k0, index_t k1, S,
                 std::uint8_t* pend) const {
    index_t broken = 0;
    for (index_t q = k0; q < k1; ++q) {
      const auto u = static_cast<std::size_t>(q);
      pend[u] = 0;
      if (!st.intact[u]) continue;
      const Vec3<S> d = p.x.col(st.b[u]) - p.x.col(st.a[u]);
      const S L = d.norm();
      st.fn[q] = static_cast<S>(k) * (L - st.L0[q]);  // tension > 0
      const Vec3<S> f = st.fn[q] * d / L;             // on a, towards b when stretched
      p.f.col(st.a[u]) += f;
      p.f.col(st.b[u]) -= f;
      if (L > st.L0[q] * static_cast<S>(1 + break_strain)) {
        pend[u] = static_cast<std::uint8_t>(BreakMode::tensile);
        ++broken;
      }
    }
    return broken;
  }
  [[nodiscard]] BondBreak on_break(const store_type& st, const ParticleStore<S>& p,
                                   index_t q) const {
    const auto u = static_cast<std::size_t>(q);
    const double L = static_cast<double>((p.x.col(st.b[u]) - p.x.col(st.a[u])).norm());
    return {BreakMode::tensile, BreakTerm::normal_force,
            L / (static_cast<double>(st.L0[q]) * (1 + break_strain)), energy(st, q)};
  }
  void release(store_type& st, index_t q) const { st.fn[q] = 0; }
  [[nodiscard]] double energy(const store_type& st, index_t q) const {
    const double f = static_cast<double>(st.fn[q]);
    return 0.5 * f * f / k;
  }
  [[nodiscard]] LinkStiffness stiffness(const store_type&, index_t) const { return {k, 0, 0, 0}; }
  [[nodiscard]] bool finite(const store_type& st, index_t q) const {
    return std::isfinite(st.fn[q]);
  }
};

static_assert(BondModel<CentralSpring<double>, double>);
static_assert(check_bond_model<CentralSpring<double>, double>());
static_assert(BondModel<ParallelBond<double, MohrCoulomb<double>>, double>);
static_assert(BondModel<ParallelBond<float, NeverBreak<float>>, float>);
static_assert(BondModel<NoBonds, double>);
static_assert(!BondModel<int, double>);

using SpringSim = Simulation<double, NoContact<double>, CentralSpring<double>, NoBroadphase>;

/// Two spheres of mass m at rest, touching; sphere 1 starts at v0 away from sphere 0.
SpringSim pair(double v0, CentralSpring<double> law, SimulationOptions opt = {}) {
  ParticleStore<double> ps;
  ps.add({0, 0, 0}, 0.05, 920);
  ps.add({0.1, 0, 0}, 0.05, 920);
  ps.v(0, 1) = v0;
  opt.track_energy = true;
  SpringSim sim(std::move(ps), {}, law, {}, {}, {}, {}, opt);
  sim.bond_touching();
  return sim;
}

}  // namespace

TEST_CASE("a central spring plugs into the bond slot: oscillation of a pair = closed form",
          "[unit][bond][concept]") {
  CentralSpring<double> law;
  law.break_strain = 1e9;  // never breaks here
  const double v0 = 0.01;
  auto sim = pair(v0, law);
  REQUIRE(sim.bonds().size() == 1);
  const double m = static_cast<double>(sim.particles().mass[0]), mu = m / 2;
  const double w = std::sqrt(law.k / mu);
  // the guard sees the spring: a free-free pair, dt_crit = 2 / w exactly (Gershgorin is exact
  // for one link), so the limit is the closed form to round-off
  const auto lim = sim.timestep_limit();
  CHECK(lim.dt_crit == Approx(2 / w).epsilon(1e-12));
  CHECK(lim.mode == "bond axial");
  // relative extension u(t) = (v0 / w) sin(w t); velocity Verlet's phase error is
  // (w dt)^2 / 24 per radian: at w dt = 0.01 and 2.25 periods (w t = 14.1) it moves the zero
  // crossing by 6e-5 of a radian, so a 2e-4 relative tolerance on u at the peak holds
  const double dt = 0.01 / w;
  const auto n = static_cast<std::int64_t>(std::llround(2.25 * 2 * pi / w / dt));
  sim.run(n, dt);
  const double u = sim.particles().x(0, 1) - sim.particles().x(0, 0) - 0.1;
  const double t = sim.time();
  CHECK(u == Approx(v0 / w * std::sin(w * t)).epsilon(2e-4));
  // Newton's third law: the momentum of the pair is the initial one to round-off
  const double p = m * (sim.particles().v(0, 0) + sim.particles().v(0, 1));
  CHECK(p == Approx(m * v0).epsilon(1e-12));
  // energy: kinetic + spring (the model's energy()) conserved to O((w dt)^2) = 1e-4
  const auto e = sim.energy();
  CHECK(e.kinetic() + e.bond_elastic == Approx(0.5 * m * v0 * v0).epsilon(1e-4));
}

TEST_CASE("a central spring breaks at its length: break time and speed after it = closed form",
          "[unit][bond][concept]") {
  CentralSpring<double> law;
  law.break_strain = 0.001;  // u_b = 1e-4 m, 0.64 of the amplitude v0 / w
  const double v0 = 0.1;
  auto sim = pair(v0, law);
  const double m = static_cast<double>(sim.particles().mass[0]), mu = m / 2;
  const double w = std::sqrt(law.k / mu), ub = law.break_strain * 0.1;
  REQUIRE(ub < v0 / w);  // the spring is stretched past its break length
  const double dt = 0.002 / w;
  sim.run(200000, dt, [](const auto& s) { return s.cracks().size() == 0; });
  REQUIRE(sim.cracks().size() == 1);
  // u(t_b) = u_b: t_b = asin(u_b w / v0) / w; the break is found at the first step past it
  // and committed in that step, so t_b is known to one step
  const double tb = std::asin(ub * w / v0) / w;
  CHECK(std::abs(sim.cracks().events()[0].time - tb) <= 1.01 * dt);
  CHECK(sim.cracks().events()[0].mode == BreakMode::tensile);
  // afterwards the pair flies apart at the relative speed energy conservation leaves:
  // mu v^2 / 2 = mu v0^2 / 2 - k u_b^2 / 2 (one step of overshoot: O(w dt) = 2e-3 of the energy)
  sim.run(100, dt);
  const double vrel = sim.particles().v(0, 1) - sim.particles().v(0, 0);
  CHECK(vrel == Approx(std::sqrt(v0 * v0 - law.k * ub * ub / mu)).epsilon(3e-3));
  CHECK(sim.bonds().intact[0] == 0);
  CHECK(sim.bonds().fn[0] == 0);
  // the ledger books what the spring held when it broke
  CHECK(sim.energy().released_by_breaks == Approx(0.5 * law.k * ub * ub).epsilon(1e-2));
}

TEST_CASE("a central spring's state is checkpointed and hashed through its field list",
          "[unit][bond][concept]") {
  CentralSpring<double> law;
  law.break_strain = 0.001;
  const double dt = 1e-5;
  auto a = pair(0.1, law), b = pair(0.1, law);
  a.run(700, dt);  // the spring breaks after ~110 steps
  REQUIRE(a.cracks().size() == 1);
  b.run(50, dt);
  auto c = pair(0.1, law);
  c.restore_checkpoint(b.checkpoint_bytes());
  c.run(650, dt);
  CHECK(c.state_hash() == a.state_hash());
  CHECK(c.cracks().size() == a.cracks().size());
  CHECK(c.bonds().fn[0] == a.bonds().fn[0]);
}

TEST_CASE("bond_sum_order = by_bond with a model that has no update_loads() is refused by name",
          "[unit][bonds][validation]") {
  SimulationOptions opt;
  opt.bond_sum_order = BondSumOrder::by_bond;
  auto sim = pair(0.0, CentralSpring<double>{}, opt);
  CHECK_THROWS_WITH(sim.step(1e-6), Catch::Contains("bond_sum_order = by_bond") &&
                                        Catch::Contains("update_loads()"));
  CHECK(sim.steps() == 0);  // refused before the step: nothing moved
}
