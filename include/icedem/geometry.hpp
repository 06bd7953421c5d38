#pragma once
// Forwarding header (the library is organised in folders by slot; docs/architecture.md).
#include "geometry/primitives.hpp"
#include "geometry/profile.hpp"
