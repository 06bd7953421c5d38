// io/record_bytes.hpp: the byte form of the recorders' states round-trips, and a cut or
// corrupted record is refused with an InputError naming it, never read past its end.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <icedem/io/record_bytes.hpp>
#include <limits>

using namespace icedem;
using Catch::Matchers::Contains;

namespace {
std::string sample() {
  io::RecordWriter w;
  w.value(std::uint64_t{3});
  w.vec({1.5, -2.25, std::numeric_limits<double>::denorm_min()});
  w.vec({});
  w.value(-0.0);
  w.bytes("row 1\nrow 2\n");
  return w.str();
}
}  // namespace

TEST_CASE("record bytes: values, vectors and byte strings round-trip exactly",
          "[unit][io][record_bytes]") {
  const std::string b = sample();
  // u64 + (u64 + 3 doubles) + u64 + double + (u64 + 12 bytes)
  CHECK(b.size() == 8 + 32 + 8 + 8 + 8 + 12);
  io::RecordReader r(b, "test record");
  std::uint64_t k = 0;
  std::vector<double> v, e{7.0};
  double z = 1;
  r.value(k);
  r.vec(v);
  r.vec(e);
  r.value(z);
  std::uint64_t len = 0;
  r.value(len);
  const std::string s = r.bytes(static_cast<std::size_t>(len));
  CHECK(k == 3);
  CHECK(v == std::vector<double>{1.5, -2.25, std::numeric_limits<double>::denorm_min()});
  CHECK(e.empty());
  CHECK(std::signbit(z));
  CHECK(s == "row 1\nrow 2\n");
  CHECK(r.left() == 0);
  CHECK_NOTHROW(r.expect_end());
}

TEST_CASE("record bytes: every cut of a record and a huge count are refused by name",
          "[unit][io][record_bytes]") {
  const std::string b = sample();
  for (std::size_t n = 0; n < b.size(); ++n) {
    INFO("cut at " << n);
    const std::string cut = b.substr(0, n);
    io::RecordReader r(cut, "test record");
    auto read_all = [&] {
      std::uint64_t k = 0, len = 0;
      std::vector<double> v;
      double z = 0;
      r.value(k);
      r.vec(v);
      r.vec(v);
      r.value(z);
      r.value(len);
      (void)r.bytes(static_cast<std::size_t>(len));
    };
    CHECK_THROWS_WITH(read_all(), Contains("test record: truncated"));
  }
  // a count that claims more doubles than the bytes hold: refused before any allocation
  io::RecordWriter w;
  w.value(std::numeric_limits<std::uint64_t>::max());
  const std::string huge = w.str();
  io::RecordReader r(huge, "test record");
  std::vector<double> v;
  CHECK_THROWS_WITH(r.vec(v), Contains("test record: truncated"));
  // bytes left over
  const std::string longer = b + "x";
  io::RecordReader extra(longer, "test record");
  std::uint64_t k = 0;
  extra.value(k);
  CHECK_THROWS_WITH(extra.expect_end(), Contains("test record: bytes left over"));
}
