#pragma once
// Energy ledger: state energies and the running sums of work in and energy out.
namespace icedem {

/// All figures in joules. Balance: kinetic + elastic + potential - work_in + dissipated -
/// carried_in = const.
struct EnergyLedger {
  // state functions (evaluated on demand)
  double kinetic_translational = 0;
  double kinetic_rotational = 0;
  double contact_elastic = 0;
  double bond_elastic = 0;
  double potential = 0;          ///< conservative body forces (gravity; buoyancy where modelled)
  double structure_kinetic = 0;  ///< compliant mounts: 1/2 m |v|^2 of the moving structures
  double structure_elastic = 0;  ///< compliant mounts: 1/2 k u^2 of their springs
  // running sums since the start
  double work_driven = 0;          ///< by velocity-driven particles
  double work_structures = 0;      ///< by moving structures
  double work_body = 0;            ///< by non-conservative body forces (drag)
  double dissipated_damping = 0;   ///< numerical damping (local / viscous)
  double dissipated_viscous = 0;   ///< contact dashpots
  double dissipated_friction = 0;  ///< Coulomb slip
  double released_by_breaks =
      0;  ///< bonds' strain energy at their breaks, less their new contacts'
  double dissipated_structure = 0;  ///< the dashpots of compliant mounts
  /// Energy brought in by particles added between steps, less that carried out by particles
  /// removed (an inflow or outflow boundary: Simulation::add_particles, remove_particles):
  /// their kinetic and potential energy and the elastic energy of their bonds and contacts.
  double carried_in = 0;

  [[nodiscard]] double kinetic() const { return kinetic_translational + kinetic_rotational; }
  [[nodiscard]] double stored() const {
    return kinetic() + contact_elastic + bond_elastic + potential + structure_kinetic +
           structure_elastic;
  }
  [[nodiscard]] double work_in() const { return work_driven + work_structures + work_body; }
  [[nodiscard]] double dissipated() const {
    return dissipated_damping + dissipated_viscous + dissipated_friction + released_by_breaks +
           dissipated_structure;
  }
  /// stored + dissipated - work_in - carried_in: constant in time when the books balance.
  [[nodiscard]] double total() const { return stored() + dissipated() - work_in() - carried_in; }
};

/// The running sums of e (its state functions zero).
[[nodiscard]] inline EnergyLedger running(const EnergyLedger& e) {
  EnergyLedger r;
  r.work_driven = e.work_driven, r.work_structures = e.work_structures, r.work_body = e.work_body;
  r.dissipated_damping = e.dissipated_damping, r.dissipated_viscous = e.dissipated_viscous;
  r.dissipated_friction = e.dissipated_friction, r.released_by_breaks = e.released_by_breaks;
  r.dissipated_structure = e.dissipated_structure, r.carried_in = e.carried_in;
  return r;
}
/// The running sums of a and b added (a's state functions kept).
[[nodiscard]] inline EnergyLedger add_running(EnergyLedger a, const EnergyLedger& b) {
  a.work_driven += b.work_driven, a.work_structures += b.work_structures;
  a.work_body += b.work_body, a.dissipated_damping += b.dissipated_damping;
  a.dissipated_viscous += b.dissipated_viscous, a.dissipated_friction += b.dissipated_friction;
  a.released_by_breaks += b.released_by_breaks;
  a.dissipated_structure += b.dissipated_structure, a.carried_in += b.carried_in;
  return a;
}

}  // namespace icedem
