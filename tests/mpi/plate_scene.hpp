#pragma once
// The MPI tests' plate (test_contact_run.cpp, fault_restart.cpp): the benchmark plate at
// 24 x 16 spheres, its indenter at 5 m/s, so that bonds break into frictional, damped contacts
// within ~1 000 steps; the energy ledger kept (its running sums do not change the state).
#include <icedem/scene/plate.hpp>

namespace mpi_scenes {
using PlateSim = icedem::scene::plate::PlateSimulation<icedem::LocalDamping>;
inline icedem::scene::plate::Spec plate_spec() {
  icedem::scene::plate::Spec s;
  s.nx = 24, s.ny = 16, s.nz = 1;
  s.indenter_speed = 5;
  return s;
}
/// The plate's simulation of particles p (bonds: the caller's).
inline PlateSim make_plate(icedem::ParticleStore<double> p) {
  using namespace icedem;
  const auto s = plate_spec();
  SimulationOptions o;
  o.track_energy = true;
  return PlateSim(std::move(p), scene::plate::contact_law(s), scene::plate::bond_policy(s),
                  CellList{}, NoBodyForce<double>{}, LocalDamping(s.damping), VelocityVerlet{}, o);
}
}  // namespace mpi_scenes
