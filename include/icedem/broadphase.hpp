#pragma once
// Forwarding header (the library is organised in folders by slot; docs/architecture.md).
#include "broadphase/brute_force.hpp"
#include "broadphase/cell_list.hpp"
#include "broadphase/neighbor_list.hpp"
