#pragma once
// Packing items of a store into bytes and back, through its field list (core/fields.hpp): what
// moves a particle (or a bond) to another process carries every field the store declares, bit
// for bit, so nothing a restart or the state hash knows can be left behind. Used by the MPI
// layer (mpi/exchange.hpp) for migration and ghosts; MPI-free, so it is tested serially.
//
// Message layout, field by field in field-list order: one presence byte (0: an optional field
// the sending store does not fill, 1: filled), then the items' values in the order given, each
// item's per_item scalars together.
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "error.hpp"
#include "fields.hpp"

namespace icedem::field {

/// Appends items[0], items[1], ... of every field of `s` to `out` (see the layout above).
template <class Store, class Index>
void pack(const Store& s, const std::vector<Index>& items, std::vector<std::byte>& out) {
  Store::fields(s, [&](const char*, const auto& f, unsigned flags) {
    using T = traits<decltype(f)>;
    using V = typename T::value;
    const std::size_t w = T::per_item, n = T::items(f);
    const bool present = (flags & optional) == 0 || n > 0;
    out.push_back(static_cast<std::byte>(present ? 1 : 0));
    if (!present) return;
    const std::size_t o = out.size(), item_bytes = w * sizeof(V);
    out.resize(o + items.size() * item_bytes);
    const V* d = T::data(f);
    for (std::size_t k = 0; k < items.size(); ++k) {
      const auto i = static_cast<std::size_t>(items[k]);
      if (i >= n)
        throw InputError("field::pack: item " + std::to_string(i) + " out of range [0, " +
                         std::to_string(n) + ")");
      std::memcpy(out.data() + o + k * item_bytes, d + i * w, item_bytes);
    }
  });
}

/// Bytes pack() writes for `count` items of a store whose filled fields are those of `s`.
template <class Store>
std::size_t packed_bytes(const Store& s, std::size_t count) {
  std::size_t b = 0;
  Store::fields(s, [&](const char*, const auto& f, unsigned flags) {
    using T = traits<decltype(f)>;
    b += 1;
    if ((flags & optional) == 0 || T::items(f) > 0)
      b += count * T::per_item * sizeof(typename T::value);
  });
  return b;
}

/// Appends `count` items that pack() wrote (from a store of the same type) to `s`, which holds
/// n items, reading from `in` and advancing it; `end` bounds the message. Refused with a
/// FormatError naming the field when the bytes run out, or when an optional field is filled on
/// one side and not on the other (a store with no items takes the sender's choice); on a refusal
/// `s` may hold a partial append and should be discarded.
template <class Store>
void unpack_append(Store& s, std::size_t n, std::size_t count, const std::byte*& in,
                   const std::byte* end) {
  Store::fields(s, [&](const char* name, auto& f, unsigned flags) {
    using T = traits<decltype(f)>;
    using V = typename T::value;
    const std::size_t w = T::per_item, item_bytes = w * sizeof(V);
    if (in >= end)
      throw FormatError(std::string("field::unpack_append: the message ends before field '") +
                        name + "'");
    const bool present = *in++ != std::byte{0};
    const std::size_t have = T::items(f);
    if (!present) {
      if ((flags & optional) == 0 || (have > 0 && count > 0))
        throw FormatError(std::string("field::unpack_append: field '") + name +
                          "' is absent from the message but filled here");
      return;
    }
    const std::size_t len = count * item_bytes;
    if (static_cast<std::size_t>(end - in) < len)
      throw FormatError(std::string("field::unpack_append: the message ends inside field '") +
                        name + "'");
    if (count == 0) return;
    if (have != n)
      throw FormatError(std::string("field::unpack_append: field '") + name +
                        "' is in the message but holds " + std::to_string(have) + " of " +
                        std::to_string(n) + " items here");
    T::resize(f, n + count);
    if (len > 0) std::memcpy(T::data(f) + n * w, in, len);
    in += len;
  });
}

}  // namespace icedem::field
