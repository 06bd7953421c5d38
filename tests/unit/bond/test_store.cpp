// The parallel bond's store (bond/store.hpp): its size, intact count, per-bond loads, byte count
// from the field list, and the one consistency rule the field checks cannot see. Exact checks:
// integers, and doubles copied without arithmetic.
#include <catch2/catch.hpp>
#include <icedem/bond/store.hpp>

using namespace icedem;

TEST_CASE("bond store: size, intact count, loads of one bond, bytes, consistency", "[unit][bond]") {
  BondStore<double> s;
  field::resize(s, 3);
  REQUIRE(s.size() == 3);
  s.a = {0, 1, 2};
  s.b = {1, 2, 3};
  s.intact = {1, 0, 1};
  CHECK(s.count_intact() == 2);

  s.fn << 1.0, -2.0, 3.0;
  s.fs.setZero();
  s.fs.col(1) << 0.25, 0.5, 0.75;
  s.mb.setZero();
  s.mb.col(1) << -1.0, 0.0, 1.0;
  s.mt << 0.0, 7.0, 0.0;
  const BondLoads<double> l = s.loads(1);
  CHECK(l.fn == -2.0);
  CHECK(l.fs == Vec3<double>(0.25, 0.5, 0.75));
  CHECK(l.mb == Vec3<double>(-1.0, 0.0, 1.0));
  CHECK(l.mt == 7.0);

  // bytes: two index vectors, one flag vector, 6 scalar arrays and 3 columns x 3 matrices
  // (the optional strength scales are empty)
  const std::size_t expect =
      2 * 3 * sizeof(index_t) + 3 * sizeof(std::uint8_t) + (6 + 3 * 3) * 3 * sizeof(double);
  CHECK(s.scale_n.size() == 0);
  CHECK(s.bytes() == expect);

  CHECK(s.inconsistency() == nullptr);
  s.scale_n = ArrayX<double>::Ones(3);
  CHECK(s.inconsistency() != nullptr);  // one scale without the other
  s.scale_s = ArrayX<double>::Ones(3);
  CHECK(s.inconsistency() == nullptr);
  CHECK(s.bytes() == expect + 2 * 3 * sizeof(double));
}
