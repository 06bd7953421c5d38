#pragma once
// Forwarding header (the library is organised in folders by slot; docs/architecture.md): the
// simulation and every policy it was shipped with before the split.
#include "body_forces.hpp"
#include "bond.hpp"
#include "broadphase.hpp"
#include "contact.hpp"
#include "damping.hpp"
#include "energy.hpp"
#include "integrators.hpp"
#include "packing.hpp"
#include "particles.hpp"
#include "sim/simulation.hpp"
#include "structure.hpp"
#include "timestep.hpp"
