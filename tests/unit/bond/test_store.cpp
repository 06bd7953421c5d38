// The parallel bond's store (bond/store.hpp): its size, intact count, per-bond loads, byte count
// from the field list, and the one consistency rule the field checks cannot see. Exact checks:
// integers, and doubles copied without arithmetic.
#include <catch2/catch.hpp>
#include <icedem/bond/store.hpp>
#include <limits>

using namespace icedem;

TEST_CASE("bond store: size, intact count, loads of one bond, bytes, consistency", "[unit][bond]") {
  BondStore<double> s;
  field::resize(s, 3);
  REQUIRE(s.size() == 3);
  s.a = {0, 1, 2};
  s.b = {1, 2, 3};
  s.intact = {1, 0, 1};
  CHECK(s.count_intact() == 2);
  for (index_t k = 0; k < 3; ++k) s.set_section(k, 0.05, 1e10, 4e9);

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

  // bytes: two index vectors, one flag vector, 3 scalar arrays and 3 columns x 3 matrices, the
  // shared section (3 scalars; the per-bond section and the strength scales are empty)
  const std::size_t expect = 2 * 3 * sizeof(index_t) + 3 * sizeof(std::uint8_t) +
                             (3 + 3 * 3) * 3 * sizeof(double) + 3 * sizeof(double);
  CHECK(s.scale_n.size() == 0);
  CHECK(!s.per_bond_section());
  CHECK(s.bytes() == expect);

  CHECK(s.inconsistency() == nullptr);
  s.scale_n = ArrayX<double>::Ones(3);
  CHECK(s.inconsistency() != nullptr);  // one scale without the other
  s.scale_s = ArrayX<double>::Ones(3);
  CHECK(s.inconsistency() == nullptr);
  CHECK(s.bytes() == expect + 2 * 3 * sizeof(double));
}

TEST_CASE(
    "bond store: one shared section while all bonds have it, per bond from the first that "
    "differs",
    "[unit][bond]") {
  BondStore<double> s;
  field::resize(s, 4);
  for (index_t k = 0; k < 4; ++k)
    s.a[static_cast<std::size_t>(k)] = k, s.b[static_cast<std::size_t>(k)] = k + 1;
  for (index_t k = 0; k < 3; ++k) s.set_section(k, 0.05, 1e10, 4e9);
  CHECK(!s.per_bond_section());
  CHECK(s.rbar_of(2) == 0.05);
  CHECK(s.knbar_of(1) == 1e10);
  CHECK(s.ksbar_of(0) == 4e9);
  const std::size_t shared_bytes = s.bytes();
  // the fourth bond differs (a smaller sphere): every bond gets its own, the first three keep
  // theirs exactly
  s.set_section(3, 0.04, 1.1e10, 4.4e9);
  REQUIRE(s.per_bond_section());
  CHECK(s.rbar.size() == 4);
  for (index_t k = 0; k < 3; ++k) {
    CHECK(s.rbar_of(k) == 0.05);
    CHECK(s.knbar_of(k) == 1e10);
    CHECK(s.ksbar_of(k) == 4e9);
  }
  CHECK(s.rbar_of(3) == 0.04);
  CHECK(s.knbar_of(3) == 1.1e10);
  CHECK(s.ksbar_of(3) == 4.4e9);
  CHECK(s.bytes() == shared_bytes + 3 * 4 * sizeof(double));
  CHECK(s.inconsistency() == nullptr);
  // a bond appended later grows the per-bond fields
  field::resize(s, 5);
  s.a[4] = 4, s.b[4] = 5;
  s.set_section(4, 0.05, 1e10, 4e9);
  CHECK(s.rbar.size() == 5);
  CHECK(s.rbar_of(4) == 0.05);
  CHECK(s.knbar_of(3) == 1.1e10);
  // what the checks see: a shared section that is not positive, fields of different lengths
  BondStore<double> t;
  field::resize(t, 2);
  CHECK(t.inconsistency() != nullptr);  // bonds without a section
  t.set_section(0, 0.05, 1e10, 4e9);
  t.set_section(1, 0.05, 1e10, 4e9);
  CHECK(t.inconsistency() == nullptr);
  t.shared[2] = std::numeric_limits<double>::infinity();
  CHECK(t.inconsistency() != nullptr);
  s.knbar.conservativeResize(4);
  CHECK(s.inconsistency() != nullptr);
}
