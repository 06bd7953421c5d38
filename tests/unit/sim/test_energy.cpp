// The energy ledger's bookkeeping (sim/energy.hpp): kinetic, stored, work in, dissipated and the
// balance total() = stored + dissipated - work in, on values that are exact in binary (so the
// checks are equalities). The ledger's physics (that a simulation's books balance) is
// tests/property/test_energy.cpp.
#include <catch2/catch.hpp>
#include <icedem/sim/energy.hpp>

using namespace icedem;

TEST_CASE("energy ledger: the sums and the balance", "[unit][energy]") {
  EnergyLedger e;
  CHECK(e.total() == 0.0);
  e.kinetic_translational = 1.5, e.kinetic_rotational = 0.25;
  e.contact_elastic = 2.0, e.bond_elastic = 4.0, e.potential = -8.0;
  e.work_driven = 16.0, e.work_structures = 0.5, e.work_body = -0.125;
  e.dissipated_damping = 1.0, e.dissipated_viscous = 0.0625, e.dissipated_friction = 3.0;
  e.released_by_breaks = 0.75;
  CHECK(e.kinetic() == 1.75);
  CHECK(e.stored() == 1.75 + 2.0 + 4.0 - 8.0);
  CHECK(e.work_in() == 16.0 + 0.5 - 0.125);
  CHECK(e.dissipated() == 1.0 + 0.0625 + 3.0 + 0.75);
  CHECK(e.total() == e.stored() + e.dissipated() - e.work_in());
  // work done on the system and dissipated again leaves the total unchanged
  const double before = e.total();
  e.work_driven += 2.0, e.dissipated_friction += 2.0;
  CHECK(e.total() == before);
}
