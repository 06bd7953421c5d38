#pragma once
// Forwarding header (the library is organised in folders by slot; docs/architecture.md).
#include "forces/body_forces.hpp"
