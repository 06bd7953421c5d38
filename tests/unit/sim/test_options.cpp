// SimulationOptions::validate (sim/options.hpp): the defaults pass, and each bad numeric option
// is refused with an InputError that names it.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/sim/options.hpp>
#include <limits>
#include <string>

using namespace icedem;

namespace {
// the refusal's message, or "" when validate() accepts
std::string refusal(const SimulationOptions& o) {
  try {
    o.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("SimulationOptions: defaults pass, bad values are refused by name", "[unit][sim]") {
  CHECK(refusal(SimulationOptions{}).empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* field;
    void (*set)(SimulationOptions&);
  };
  const Case cases[] = {
      {"checkpoint_every", [](SimulationOptions& o) { o.checkpoint_every = -1; }},
      {"checkpoint_path", [](SimulationOptions& o) { o.checkpoint_every = 10; }},
      {"timestep_safety", [](SimulationOptions& o) { o.timestep_safety = 0; }},
      {"timestep_safety", [](SimulationOptions& o) { o.timestep_safety = 1.5; }},
      {"contact_coordination", [](SimulationOptions& o) { o.contact_coordination = 0; }},
      {"contact_coordination", [](SimulationOptions& o) { o.contact_coordination = 65; }},
      {"skin", [](SimulationOptions& o) { o.skin = std::numeric_limits<double>::infinity(); }},
      {"guard_speed", [](SimulationOptions& o) { o.guard_speed = -1; }},
  };
  for (const auto& c : cases) {
    SimulationOptions o;
    c.set(o);
    const std::string m = refusal(o);
    INFO(c.field << ": " << m);
    CHECK(m.find(c.field) != std::string::npos);
  }
  SimulationOptions o;
  o.skin = nan;
  CHECK(refusal(o).find("skin") != std::string::npos);
  o = SimulationOptions{};
  o.guard_speed = nan;
  CHECK(refusal(o).find("guard_speed") != std::string::npos);
  // legitimate edge values
  o = SimulationOptions{};
  o.skin = 0, o.timestep_safety = 1, o.contact_coordination = 64;
  o.checkpoint_every = 5, o.checkpoint_path = "run.ckpt";
  CHECK(refusal(o).empty());
}
