#pragma once
// A store's field list (core/fields.hpp) in a checkpoint section: written in list order, each
// field an array; read back with every count checked against the item count the section
// declared (optional fields: 0 or that count) and every floating-point value checked finite
// (and > 0 for positive fields). Reading fills a fresh store: on any FormatError nothing of the
// simulation has been touched.
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "../core/fields.hpp"
#include "checkpoint.hpp"

namespace icedem::io::ckpt {

/// Writes every field of s, in list order.
template <class Store>
void write_fields(Writer& w, const Store& s) {
  Store::fields(s, [&w](const char*, const auto& f, unsigned) {
    using T = field::traits<decltype(f)>;
    w.array(T::data(f), T::items(f) * T::per_item);
  });
}

/// Reads every field of s (n items each) in list order and checks the values.
template <class Store>
void read_fields(Section& sec, Store& s, std::size_t n) {
  Store::fields(s, [&sec, n](const char* name, auto& f, unsigned flags) {
    using T = field::traits<decltype(f)>;
    using V = typename T::value;
    const std::size_t c = sec.count(name, sizeof(V), std::numeric_limits<std::uint64_t>::max());
    const std::size_t want = n * T::per_item;
    if (c != want && !((flags & field::optional) && c == 0))
      sec.fail(name, ((flags & field::optional) ? "0 or " : "") + std::to_string(want) + " values",
               std::to_string(c));
    T::resize(f, c / T::per_item);
    sec.array(name, T::data(f), c);
    if constexpr (std::is_floating_point_v<V>) {
      const V* d = T::data(f);
      for (std::size_t k = 0; k < c; ++k) {
        if (!std::isfinite(d[k])) sec.fail(name, "finite values", "a NaN or Inf");
        if ((flags & field::positive) && !(d[k] > V(0)))
          sec.fail(name, "values > 0", "a non-physical value");
        if ((flags & field::non_negative) && d[k] < V(0))
          sec.fail(name, "values >= 0", "a negative value");
      }
    }
  });
}

}  // namespace icedem::io::ckpt
