#pragma once
// Forwarding header (the library is organised in folders by slot; docs/architecture.md).
#include "contact/contact_law.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/linear.hpp"
