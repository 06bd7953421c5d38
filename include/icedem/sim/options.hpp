#pragma once
// Run-time options of a simulation: the numerics (the policies carry the physics).
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "../core/error.hpp"

namespace icedem {

/// The order in which a particle's bond loads are summed. Both give the same bits on every
/// thread count; they differ from each other in the last bits of f and torque.
enum class BondSumOrder {
  /// Chunks of the bond list, coloured so that no two of a colour share a particle, scattered
  /// colour by colour (a function of the whole bond list's colouring; the faster on one
  /// machine, docs/distributed.md).
  colours,
  /// Each bond's loads into a per-bond buffer, then each particle sums its bonds in ascending
  /// bond index: an order that no colouring and no split of the list changes (what a domain
  /// decomposition must keep to be bitwise identical on any rank count).
  by_bond
};

/// The order in which a particle's contact loads are summed (sphere-sphere contacts). Both give
/// the same bits on every thread count; they differ from each other in the last bits.
enum class ContactSumOrder {
  /// The active pairs coloured so that no two of a colour share a particle, scattered colour by
  /// colour, then the pairs whose bond broke since the last rebuild in break order (a function
  /// of the list, so of when it was rebuilt; the faster on one machine).
  colours,
  /// Each pair's loads into a per-pair buffer, then each particle sums its pairs in ascending
  /// index of the other sphere, whenever the list was rebuilt and whatever else it holds: the
  /// order a domain decomposition keeps on any rank count (docs/distributed.md). The list then
  /// keeps the bonded pairs in reach too (inactive until their bond breaks), so a pair whose
  /// bond breaks has its place in that order at once.
  by_pair
};

/// Run-time options of a simulation (policies carry the physics; these carry the numerics).
struct SimulationOptions {
  bool check_timestep = true;    ///< refuse a step above safety * dt_crit (explicit opt-out)
  double timestep_safety = 1.0;  ///< fraction of the guard's limit a step may reach
  int contact_coordination = 6;  ///< contacts per sphere the guard assumes for unbonded contact
  double skin = -1;              ///< Verlet skin [m]; < 0: 0.2 r_max; 0: rebuild every step
  /// The particle speed the guard must cover for speed-dependent loads (drag) [m/s]; it takes
  /// the larger of this and the fastest particle now.
  double guard_speed = 0;
  bool track_energy = false;  ///< keep the energy ledger's running sums (costs a little)
  bool check_finite = true;   ///< non-finite watchdog after every step
  BondSumOrder bond_sum_order = BondSumOrder::colours;           ///< see BondSumOrder
  ContactSumOrder contact_sum_order = ContactSumOrder::colours;  ///< see ContactSumOrder
  /// Write a checkpoint every this many steps (0: never) to checkpoint_path, atomically, after
  /// the step has passed the watchdog: the file on disk is always the last good state.
  std::int64_t checkpoint_every = 0;
  std::string checkpoint_path;  ///< file the periodic checkpoint replaces
  /// The scene's configuration as "key = value" lines (what built the state: sizes, packing,
  /// materials, speeds, structures). A checkpoint carries it; restoring a checkpoint whose
  /// configuration differs from this one is refused, naming the first key that differs. Empty:
  /// no check (a program that builds the scene from code alone).
  std::string configuration;
  /// The program's own state to carry across a restart (e.g. the history its results are
  /// computed from), written into every checkpoint; after a restore, Simulation::
  /// restored_payload() holds what the checkpoint carried. Empty: none.
  std::function<std::string()> checkpoint_payload;
  void validate() const {
    require(checkpoint_every >= 0, "checkpoint_every", static_cast<double>(checkpoint_every),
            ">= 0");
    if (checkpoint_every > 0 && checkpoint_path.empty())
      throw InputError("checkpoint_path is empty: a path is needed when checkpoint_every = " +
                       std::to_string(checkpoint_every));
    require(std::isfinite(timestep_safety) && timestep_safety > 0 && timestep_safety <= 1,
            "timestep_safety", timestep_safety, "in (0, 1]");
    require(contact_coordination >= 1 && contact_coordination <= 64, "contact_coordination",
            contact_coordination, "in [1, 64]");
    require(!std::isnan(skin) && std::isfinite(skin), "skin", skin, "finite");
    require(std::isfinite(guard_speed) && guard_speed >= 0, "guard_speed", guard_speed, ">= 0");
  }
};

}  // namespace icedem
