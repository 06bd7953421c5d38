// field::pack / unpack_append (core/field_pack.hpp): every field of the items packed arrives bit
// for bit in the order given, optional fields follow the sender, and a short or inconsistent
// message is refused naming the field.
#include <catch2/catch.hpp>
#include <cstring>
#include <icedem/core/field_pack.hpp>
#include <icedem/core/random.hpp>
#include <icedem/particles/particle_store.hpp>

using namespace icedem;

namespace {
ParticleStore<double> store(int n, bool orient) {
  ParticleStore<double> p;
  Rng rng(4);
  for (int i = 0; i < n; ++i)
    p.add({rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0)},
          rng.uniform(0.04, 0.06), 920.0, 100 + 3 * i);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      p.v(c, i) = rng.uniform(-1.0, 1.0);
      p.omega(c, i) = rng.uniform(-1.0, 1.0);
      p.f(c, i) = rng.uniform(-1.0, 1.0);
    }
  if (n > 1) p.set_fixed(1);
  if (orient) {
    p.enable_orientation();
    if (n > 2) p.orientation[2] = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3<double>::UnitY()));
  }
  return p;
}
template <class V>
bool same_bits(const V& a, const V& b) {
  return sizeof(a) == sizeof(b) && std::memcmp(&a, &b, sizeof(a)) == 0;
}
}  // namespace

TEST_CASE("field::pack: the items arrive bit for bit, in the order given", "[unit][core]") {
  for (const bool orient : {false, true}) {
    const auto p = store(20, orient);
    const std::vector<index_t> items{7, 2, 19, 1};
    std::vector<std::byte> msg;
    field::pack(p, items, msg);
    CHECK(msg.size() == field::packed_bytes(p, items.size()));
    auto q = store(3, orient);  // a receiver that already holds items
    const std::byte* in = msg.data();
    field::unpack_append(q, 3, items.size(), in, msg.data() + msg.size());
    CHECK(in == msg.data() + msg.size());
    REQUIRE(q.size() == 7);
    for (std::size_t k = 0; k < items.size(); ++k) {
      const index_t i = items[k], j = static_cast<index_t>(3 + k);
      CHECK(q.id[static_cast<std::size_t>(j)] == p.id[static_cast<std::size_t>(i)]);
      for (int c = 0; c < 3; ++c) {
        CHECK(same_bits(q.x(c, j), p.x(c, i)));
        CHECK(same_bits(q.v(c, j), p.v(c, i)));
        CHECK(same_bits(q.omega(c, j), p.omega(c, i)));
        CHECK(same_bits(q.f(c, j), p.f(c, i)));
      }
      CHECK(same_bits(q.inv_mass[j], p.inv_mass[i]));
      CHECK(q.motion[static_cast<std::size_t>(j)] == p.motion[static_cast<std::size_t>(i)]);
      if (orient)
        CHECK(q.orientation[static_cast<std::size_t>(j)].coeffs() ==
              p.orientation[static_cast<std::size_t>(i)].coeffs());
    }
    // an empty receiver takes the sender's optional fields
    ParticleStore<double> e;
    in = msg.data();
    field::unpack_append(e, 0, items.size(), in, msg.data() + msg.size());
    CHECK(e.size() == 4);
    CHECK(e.orientation.size() == (orient ? 4u : 0u));
  }
}

TEST_CASE("field::unpack_append refuses short and inconsistent messages by field",
          "[unit][core][validation]") {
  const auto p = store(5, true);
  std::vector<std::byte> msg;
  field::pack(p, std::vector<index_t>{0, 1}, msg);
  auto q = store(2, true);
  const std::byte* in = msg.data();
  CHECK_THROWS_WITH(field::unpack_append(q, 2, 2, in, msg.data() + msg.size() - 1),
                    Catch::Contains("ends inside field 'orientations'"));
  auto r = store(2, false);  // a receiver without orientations cannot take them
  in = msg.data();
  CHECK_THROWS_WITH(field::unpack_append(r, 2, 2, in, msg.data() + msg.size()),
                    Catch::Contains("field 'orientations' is in the message but holds 0 of 2"));
  std::vector<std::byte> bare;
  field::pack(store(5, false), std::vector<index_t>{3}, bare);
  auto s = store(2, true);  // a receiver with orientations cannot append items without them
  in = bare.data();
  CHECK_THROWS_WITH(field::unpack_append(s, 2, 1, in, bare.data() + bare.size()),
                    Catch::Contains("'orientations' is absent from the message but filled here"));
  CHECK_THROWS_WITH(field::pack(p, std::vector<index_t>{5}, msg),
                    Catch::Contains("item 5 out of range [0, 5)"));
}
