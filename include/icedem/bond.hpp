#pragma once
// Forwarding header (the library is organised in folders by slot; docs/architecture.md).
#include "bond/breakage.hpp"
#include "bond/coloring.hpp"
#include "bond/concept.hpp"
#include "bond/crack_log.hpp"
#include "bond/kernel.hpp"
#include "bond/parallel_bond.hpp"
#include "bond/params.hpp"
#include "bond/store.hpp"
