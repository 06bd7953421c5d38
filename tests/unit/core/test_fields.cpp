// Field lists (core/fields.hpp) on a store written here: resize skips the optional field, bytes
// is the exact count, hash is FNV-1a 64 over the bytes of the state fields only, in list order
// (checked against the hash computed by hand), permute moves every field and skips an empty
// optional one. The io side (io/field_io.hpp): write_fields / read_fields round-trip a store
// through a checkpoint section bit for bit, and read_fields refuses a wrong count, a NaN and a
// non-positive value in a positive field with a FormatError naming the field.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <icedem/core/fields.hpp>
#include <icedem/io/field_io.hpp>
#include <string>
#include <vector>

using namespace icedem;

namespace {

struct Toy {
  std::vector<int> tag;  ///< state
  ArrayX<double> len;    ///< positive, not state
  Mat3X<double> pos;     ///< state
  ArrayX<double> scale;  ///< optional (0 or n items)
  template <class Self, class V>
  static void fields(Self& s, V&& visit) {
    visit("tags", s.tag, field::state);
    visit("lengths", s.len, field::positive);
    visit("positions", s.pos, field::state);
    visit("scales", s.scale, field::optional);
  }
};

/// n items with distinct values (item k: tag 10 k - 3, length k + 0.5, position (k, -k, k/4)).
Toy make(std::size_t n, bool with_scale) {
  Toy t;
  field::resize(t, n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const double x = static_cast<double>(k);
    t.tag[k] = 10 * static_cast<int>(k) - 3;
    t.len[i] = x + 0.5;
    t.pos.col(i) = Vec3<double>(x, -x, x / 4);
  }
  if (with_scale) {
    t.scale.resize(static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k < n; ++k)
      t.scale[static_cast<Eigen::Index>(k)] = 1.0 + 0.1 * static_cast<double>(k);
  }
  return t;
}

/// FNV-1a 64, written out again here (offset basis 14695981039346656037, prime 1099511628211).
std::uint64_t fnv(const std::vector<unsigned char>& b, std::uint64_t h) {
  for (const unsigned char c : b) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

template <class T>
void append_bytes(std::vector<unsigned char>& b, const T& v) {
  unsigned char c[sizeof(T)];
  std::memcpy(c, &v, sizeof(T));
  b.insert(b.end(), c, c + sizeof(T));
}

constexpr std::uint64_t basis = 14695981039346656037ull;

std::string write(const Toy& t) {
  io::ckpt::Writer w(8);
  w.begin("TEST");
  io::ckpt::write_fields(w, t);
  w.end();
  return w.finish();
}

Toy read(const std::string& bytes, std::size_t n) {
  io::ckpt::Reader r(bytes, "memory", 8);
  auto sec = r.next("TEST");
  Toy t;
  io::ckpt::read_fields(sec, t, n);
  sec.expect_end();
  r.finish();
  return t;
}

}  // namespace

TEST_CASE("field::resize resizes every field but the optional one", "[unit][core][fields]") {
  auto t = make(3, true);
  field::resize(t, 5);
  CHECK(t.tag.size() == 5);
  CHECK(t.len.size() == 5);
  CHECK(t.pos.cols() == 5);
  CHECK(t.pos.rows() == 3);
  CHECK(t.scale.size() == 3);  // untouched: its owner fills it or not
  // the old items are kept (conservative resize)
  CHECK(t.tag[2] == 17);
  CHECK(t.len[2] == 2.5);
  CHECK(t.pos.col(2) == Vec3<double>(2, -2, 0.5));
  Toy e;
  field::resize(e, 4);
  CHECK(e.scale.size() == 0);
}

TEST_CASE("field::bytes is the exact byte count of the fields", "[unit][core][fields]") {
  const std::size_t n = 7;
  CHECK(field::bytes(make(n, false)) == n * sizeof(int) + n * 8 + 3 * n * 8);
  CHECK(field::bytes(make(n, true)) == n * sizeof(int) + n * 8 + 3 * n * 8 + n * 8);
  CHECK(field::bytes(Toy{}) == 0);
}

TEST_CASE("field::hash is FNV-1a over the state fields' bytes, in list order",
          "[unit][core][fields]") {
  const auto t = make(4, true);
  // by hand: the bytes of the tags, then of the positions (column-major: x0 y0 z0 x1 ...)
  std::vector<unsigned char> tags, pos;
  for (const int v : t.tag) append_bytes(tags, v);
  for (Eigen::Index k = 0; k < t.pos.size(); ++k) append_bytes(pos, t.pos.data()[k]);
  std::vector<unsigned char> all = tags;
  all.insert(all.end(), pos.begin(), pos.end());
  const std::uint64_t h = field::hash(t, basis);
  CHECK(h == fnv(all, basis));
  CHECK(h == io::ckpt::fnv1a(all.data(), all.size(), basis));  // the checkpoint's FNV agrees
  // the seed is the running hash: hashing from another start is the same walk from there
  CHECK(field::hash(t, 12345) == fnv(all, 12345));
  // the other order would be another hash: the order is part of the result
  std::vector<unsigned char> swapped = pos;
  swapped.insert(swapped.end(), tags.begin(), tags.end());
  CHECK(h != fnv(swapped, basis));
  // a non-state field (lengths) or the optional one (scales) leaves it
  auto u = t;
  u.len[1] = 99.0;
  u.scale[0] = -7.0;
  CHECK(field::hash(u, basis) == h);
  // a state field changes it: one bit of one position, one tag
  auto w = t;
  w.pos(2, 3) = std::nextafter(w.pos(2, 3), 10.0);
  CHECK(field::hash(w, basis) != h);
  auto z = t;
  z.tag[0] += 1;
  CHECK(field::hash(z, basis) != h);
}

TEST_CASE("field::permute moves every field, an empty optional field is skipped",
          "[unit][core][fields]") {
  const std::vector<index_t> perm = {2, 0, 3, 1};
  for (const bool with_scale : {true, false}) {
    const auto t = make(4, with_scale);
    auto p = t;
    field::permute(p, perm);
    for (std::size_t k = 0; k < 4; ++k) {
      const auto i = static_cast<Eigen::Index>(k), j = static_cast<Eigen::Index>(perm[k]);
      CHECK(p.tag[k] == t.tag[static_cast<std::size_t>(perm[k])]);
      CHECK(p.len[i] == t.len[j]);
      CHECK(p.pos.col(i) == t.pos.col(j));
      if (with_scale) CHECK(p.scale[i] == t.scale[j]);
    }
    CHECK(p.scale.size() == (with_scale ? 4 : 0));
    // the inverse permutation brings everything back
    std::vector<index_t> inv(4);
    for (std::size_t k = 0; k < 4; ++k) inv[static_cast<std::size_t>(perm[k])] = index_t(k);
    field::permute(p, inv);
    CHECK(p.tag == t.tag);
    CHECK((p.len == t.len).all());
    CHECK(p.pos == t.pos);
  }
}

TEST_CASE("write_fields / read_fields round-trip a store bit for bit", "[unit][io][fields]") {
  for (const bool with_scale : {true, false}) {
    const auto t = make(5, with_scale);
    const auto back = read(write(t), 5);
    CHECK(back.tag == t.tag);
    CHECK((back.len == t.len).all());
    CHECK(back.pos == t.pos);
    CHECK(back.scale.size() == (with_scale ? 5 : 0));
    if (with_scale) CHECK((back.scale == t.scale).all());
    CHECK(field::hash(back, basis) == field::hash(t, basis));
  }
}

TEST_CASE("read_fields refuses a wrong count, a NaN and a non-positive value",
          "[unit][io][fields]") {
  using Catch::Contains;
  SECTION("a wrong item count names the first field and both counts") {
    const auto bytes = write(make(3, false));
    CHECK_THROWS_AS(read(bytes, 4), FormatError);
    CHECK_THROWS_WITH(read(bytes, 4), Contains("tags") && Contains("expected 4 values") &&
                                          Contains("found 3") && Contains("'TEST'"));
  }
  SECTION("an optional field must have 0 or n items") {
    auto t = make(3, true);
    t.scale.conservativeResize(2);
    CHECK_THROWS_WITH(read(write(t), 3),
                      Contains("scales") && Contains("0 or 3 values") && Contains("found 2"));
  }
  SECTION("a NaN or an Inf in any floating-point field") {
    auto t = make(3, false);
    t.pos(1, 2) = std::nan("");
    CHECK_THROWS_AS(read(write(t), 3), FormatError);
    CHECK_THROWS_WITH(read(write(t), 3), Contains("positions") && Contains("finite"));
    auto u = make(3, false);
    u.len[0] = INFINITY;
    CHECK_THROWS_WITH(read(write(u), 3), Contains("lengths") && Contains("finite"));
  }
  SECTION("zero or a negative value in a positive field") {
    for (const double bad : {0.0, -1.0}) {
      auto t = make(3, false);
      t.len[2] = bad;
      CHECK_THROWS_WITH(read(write(t), 3), Contains("lengths") && Contains("values > 0"));
    }
    // the same value in a field without the flag is accepted
    auto u = make(3, false);
    u.pos(0, 0) = -1.0;
    CHECK(read(write(u), 3).pos(0, 0) == -1.0);
  }
}

TEST_CASE("io::ckpt::fnv1a's default seed is the FNV-1a 64 offset basis", "[unit][io][fields]") {
  // docs/checkpoint.md calls the checksums "FNV-1a 64"; the published test vectors of FNV-1a 64
  // (Fowler, Noll, Vo; draft-eastlake-fnv): "" -> 0xcbf29ce484222325 (the offset basis itself),
  // "a" -> 0xaf63dc4c8601ec8c (checkpoint format 1 started from 1469598103934665603, the basis
  // with its last digit dropped; format 2 uses the basis)
  CHECK(io::ckpt::fnv1a("", 0) == 0xcbf29ce484222325ull);
  CHECK(io::ckpt::fnv1a("a", 1) == 0xaf63dc4c8601ec8cull);
  // the walk itself is FNV-1a: from the right basis it gives the test vector
  CHECK(io::ckpt::fnv1a("a", 1, basis) == 0xaf63dc4c8601ec8cull);
}
