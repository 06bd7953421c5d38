// The crack log of bond/crack_log.hpp: events kept in commit order, counts per mode and per
// dominant term, clear(). Exact integer and equality checks: nothing here is computed.
#include <catch2/catch.hpp>
#include <icedem/bond/crack_log.hpp>

using namespace icedem;

namespace {
CrackEvent event(std::int64_t step, BreakMode mode, BreakTerm term) {
  return {1e-3 * static_cast<double>(step),
          step,
          step,
          step + 1,
          Vec3<double>(0, 0, 0),
          mode,
          term,
          1.0,
          0.5};
}
}  // namespace

TEST_CASE("crack log: commit order, counts per mode and per term, clear", "[unit][bond]") {
  CrackLog log;
  CHECK(log.size() == 0);
  log.add(event(3, BreakMode::tensile, BreakTerm::bending));
  log.add(event(1, BreakMode::shear, BreakTerm::twist));
  log.add(event(2, BreakMode::tensile, BreakTerm::normal_force));
  log.add(event(2, BreakMode::tensile, BreakTerm::bending));
  REQUIRE(log.size() == 4);
  // the order of add(), not of time: the simulation commits breaks in bond order within a step
  CHECK(log.events()[0].step == 3);
  CHECK(log.events()[1].step == 1);
  CHECK(log.events()[3].term == BreakTerm::bending);
  CHECK(log.tensile() == 3);
  CHECK(log.shear() == 1);
  CHECK(log.tensile() + log.shear() == log.size());
  CHECK(log.count(BreakTerm::bending) == 2);
  CHECK(log.count(BreakTerm::twist) == 1);
  CHECK(log.count(BreakTerm::shear_force) == 0);
  log.clear();
  CHECK(log.size() == 0);
  CHECK(log.tensile() == 0);
  CHECK(log.shear() == 0);
  CHECK(log.count(BreakTerm::bending) == 0);
}
