#pragma once
// Forwarding header (the library is organised in folders by slot; docs/architecture.md).
#include "analysis/ice_load.hpp"
