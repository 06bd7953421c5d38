// The library's refusals (core/error.hpp): "<field> = <value>: must be <what>", the value in its
// shortest round-trip form, and NaN/Inf refused by every require_*. Exact string checks.
#include <catch2/catch.hpp>
#include <cmath>
#include <icedem/core/error.hpp>
#include <limits>
#include <string>

using namespace icedem;

namespace {
std::string message_of(void (*f)()) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}
}  // namespace

TEST_CASE("require: the message names the field, the shortest value and the rule",
          "[unit][core][error]") {
  CHECK(detail::fmt_value(0.2) == "0.2");
  CHECK(detail::fmt_value(1e-300) == "1e-300");
  CHECK(detail::fmt_value(-3.0) == "-3");
  CHECK(std::stod(detail::fmt_value(0.1 + 0.2)) == 0.1 + 0.2);  // round-trips exactly
  CHECK(message_of([] { require_positive("bond radius", -0.5); }) ==
        "bond radius = -0.5: must be finite and > 0");
  CHECK(message_of([] { require_in("jitter", 0.3, 0, 0.2, "in [0, 0.2]"); }) ==
        "jitter = 0.3: must be in [0, 0.2]");
  CHECK_NOTHROW(require_non_negative("gap", 0.0));
  CHECK_NOTHROW(require_in("jitter", 0.2, 0, 0.2, "in [0, 0.2]"));
}

TEST_CASE("require_*: NaN and infinities are refused", "[unit][core][error]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double v : {nan, inf, -inf}) {
    INFO(v);
    CHECK_THROWS_AS(require_finite("x", v), InputError);
    CHECK_THROWS_AS(require_positive("x", v), InputError);
    CHECK_THROWS_AS(require_non_negative("x", v), InputError);
    CHECK_THROWS_AS(require_in("x", v, -1e308, 1e308, "in range"), InputError);
  }
}
