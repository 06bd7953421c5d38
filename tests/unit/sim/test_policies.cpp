// Null policies compile to nothing: they are empty types and take no room in a Simulation
// ([[no_unique_address]]); each policy satisfies its concept.
#include <catch2/catch.hpp>
#include <icedem/simulation.hpp>

using namespace icedem;

using D = double;
template <class Contact, class Body, class Damping>
using Sim = Simulation<D, Contact, NoBonds, NoBroadphase, Body, Damping, VelocityVerlet>;

TEST_CASE("null policies are empty and occupy no storage", "[unit][policies]") {
  STATIC_REQUIRE(std::is_empty_v<NoContact<D>>);
  STATIC_REQUIRE(std::is_empty_v<NoBonds>);
  STATIC_REQUIRE(std::is_empty_v<NoBroadphase>);
  STATIC_REQUIRE(std::is_empty_v<NoBodyForce<D>>);
  STATIC_REQUIRE(std::is_empty_v<NoDamping>);
  STATIC_REQUIRE(std::is_empty_v<VelocityVerlet>);
  STATIC_REQUIRE(std::is_empty_v<Leapfrog>);
  STATIC_REQUIRE(std::is_empty_v<NeverBreak<D>>);
  STATIC_REQUIRE(std::is_empty_v<NoBondStore>);
  // replacing a null policy by a real one grows the simulation by exactly the real one's size:
  // so the null one took zero bytes
  using Null = Sim<NoContact<D>, NoBodyForce<D>, NoDamping>;
  STATIC_REQUIRE(sizeof(Sim<NoContact<D>, NoBodyForce<D>, LocalDamping>) ==
                 sizeof(Null) + sizeof(LocalDamping));
  STATIC_REQUIRE(sizeof(Sim<NoContact<D>, Gravity<D>, NoDamping>) ==
                 sizeof(Null) + sizeof(Gravity<D>));
  STATIC_REQUIRE(sizeof(Simulation<D, NoContact<D>, NoBonds, NoBroadphase, NoBodyForce<D>,
                                   NoDamping, Leapfrog>) == sizeof(Null));
  // a bonded simulation carries the bond store; an unbonded one does not
  STATIC_REQUIRE(
      sizeof(Simulation<D, NoContact<D>, ParallelBond<D, NeverBreak<D>>, NoBroadphase>) >=
      sizeof(Null) + sizeof(BondStore<D>));
}

TEST_CASE("policies satisfy their concepts", "[unit][policies]") {
  STATIC_REQUIRE(ContactLaw<LinearContact<D>, D>);
  STATIC_REQUIRE(ContactLaw<HertzMindlin<D>, D>);
  STATIC_REQUIRE(BroadphaseFor<CellList, D>);
  STATIC_REQUIRE(BroadphaseFor<BruteForce, D>);
  STATIC_REQUIRE(IntegratorFor<VelocityVerlet, D>);
  STATIC_REQUIRE(IntegratorFor<Leapfrog, D>);
  STATIC_REQUIRE(DampingPolicy<LocalDamping, D>);
  STATIC_REQUIRE(DampingPolicy<ViscousDamping, D>);
  STATIC_REQUIRE(BreakagePolicy<MohrCoulomb<D>, D>);
  STATIC_REQUIRE(BreakagePolicy<TensionShear<D>, D>);
  STATIC_REQUIRE(BodyForcePolicy<BodyForces<D, Gravity<D>>, D>);
  STATIC_REQUIRE(!ContactLaw<int, D>);
  STATIC_REQUIRE(!IntegratorFor<LocalDamping, D>);
}

TEST_CASE("float builds compile and run", "[unit][policies]") {
  ParticleStore<float> ps;
  ps.add({0, 0, 0}, 0.05f, 920.f);
  ps.add({0.1f, 0, 0}, 0.05f, 920.f);
  ps.v(0, 1) = -0.1f;
  Simulation<float, LinearContact<float>, ParallelBond<float, MohrCoulomb<float>>, CellList> sim(
      std::move(ps), LinearContact<float>({1e6f, 4e5f, 0.3f, 0.5f}),
      ParallelBond<float, MohrCoulomb<float>>({}, MohrCoulomb<float>({0.6e6f, 0.6e6f, 0.3f})));
  sim.bond_touching();
  sim.run(100, 1e-6f);
  CHECK(sim.bonds().fn[0] < 0);  // compressed
}
