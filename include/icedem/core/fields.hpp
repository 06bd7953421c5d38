#pragma once
// Field lists: a store (particles, bonds, a contact list) declares its per-item arrays once, in
// one static function
//
//     template <class Self, class V> static void fields(Self& s, V&& visit) {
//       visit("position", s.x, field::state);
//       visit("radius", s.radius, field::positive);
//       ...
//     }
//
// and everything that walks the arrays goes through it: resize, memory accounting (bytes), the
// state hash and the checkpoint (io/field_io.hpp). A new field is one line; it cannot be
// forgotten by the restart or the hash. The order of the list is the order of the hash and of
// the checkpoint.
//
// A field is a per-item array of one of three kinds: std::vector<T> (T plain: an integer, an
// enum, a float), ArrayX<S> (one scalar per item) or Mat3X<S> (three scalars per item, one
// column each).
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "types.hpp"

namespace icedem {

namespace field {
/// What a field is, as flags.
enum Flags : unsigned {
  none = 0,
  state = 1u << 0,         ///< dynamic state: mixed into the state hash
  optional = 1u << 1,      ///< 0 or n items (e.g. strength scales that a scene may not draw)
  positive = 1u << 2,      ///< every value finite and > 0 (lengths, radii, stiffnesses)
  non_negative = 1u << 3,  ///< every value finite and >= 0 (inverse masses: 0 when not free)
};

template <class F>
struct Traits;
template <class T>
struct Traits<std::vector<T>> {
  using value = T;
  static constexpr std::size_t per_item = 1;
  static std::size_t items(const std::vector<T>& f) { return f.size(); }
  static void resize(std::vector<T>& f, std::size_t n) {
    // tells GCC 12 at -O3 what the vector guarantees (size <= max_size); without it, resize's
    // relocation raises a false -Wstringop-overflow on a copy of "2^63 bytes or more"
#if defined(__GNUC__)
    if (f.size() > f.max_size()) __builtin_unreachable();
#endif
    f.resize(n);
  }
  static T* data(std::vector<T>& f) { return f.data(); }
  static const T* data(const std::vector<T>& f) { return f.data(); }
};
template <class S>
struct Traits<ArrayX<S>> {
  using value = S;
  static constexpr std::size_t per_item = 1;
  static std::size_t items(const ArrayX<S>& f) { return static_cast<std::size_t>(f.size()); }
  static void resize(ArrayX<S>& f, std::size_t n) {
    f.conservativeResize(static_cast<Eigen::Index>(n));
  }
  static S* data(ArrayX<S>& f) { return f.data(); }
  static const S* data(const ArrayX<S>& f) { return f.data(); }
};
template <class S>
struct Traits<Mat3X<S>> {
  using value = S;
  static constexpr std::size_t per_item = 3;
  static std::size_t items(const Mat3X<S>& f) { return static_cast<std::size_t>(f.cols()); }
  static void resize(Mat3X<S>& f, std::size_t n) {
    f.conservativeResize(3, static_cast<Eigen::Index>(n));
  }
  static S* data(Mat3X<S>& f) { return f.data(); }
  static const S* data(const Mat3X<S>& f) { return f.data(); }
};
/// Orientation quaternions: four scalars (x, y, z, w) per item, stored contiguously.
template <class S>
struct Traits<std::vector<Eigen::Quaternion<S>>> {
  using value = S;
  static constexpr std::size_t per_item = 4;
  static_assert(sizeof(Eigen::Quaternion<S>) == 4 * sizeof(S));
  static std::size_t items(const std::vector<Eigen::Quaternion<S>>& f) { return f.size(); }
  static void resize(std::vector<Eigen::Quaternion<S>>& f, std::size_t n) {
    f.resize(n, Eigen::Quaternion<S>::Identity());
  }
  static S* data(std::vector<Eigen::Quaternion<S>>& f) {
    return f.empty() ? nullptr : f.data()->coeffs().data();
  }
  static const S* data(const std::vector<Eigen::Quaternion<S>>& f) {
    return f.empty() ? nullptr : f.data()->coeffs().data();
  }
};
template <class F>
using traits = Traits<std::remove_cvref_t<F>>;

/// Resizes every non-optional field of a store to n items (new items uninitialised for the
/// Eigen fields, value-initialised for the vectors): the caller sets them.
template <class Store>
void resize(Store& s, std::size_t n) {
  Store::fields(s, [n](const char*, auto& f, unsigned flags) {
    if (!(flags & optional)) traits<decltype(f)>::resize(f, n);
  });
}

/// Reorders every field: new item k holds old item perm[k] (optional fields too, when filled).
template <class Store, class Index>
void permute(Store& s, const std::vector<Index>& perm) {
  Store::fields(s, [&perm](const char*, auto& f, unsigned) {
    using T = traits<decltype(f)>;
    const std::size_t n = perm.size(), w = T::per_item;
    if (T::items(f) != n) return;  // an empty optional field
    std::vector<typename T::value> t(n * w);
    const auto* d = T::data(f);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t c = 0; c < w; ++c)
        t[k * w + c] = d[static_cast<std::size_t>(perm[k]) * w + c];
    auto* o = T::data(f);
    for (std::size_t k = 0; k < n * w; ++k) o[k] = t[k];
  });
}

/// Keeps the items keep[0], keep[1], ... (ascending old indices) and drops the rest: new item k
/// holds old item keep[k]. Fields with n_old items shrink (optional fields too, when filled); an
/// empty optional field stays empty.
template <class Store, class Index>
void select(Store& s, const std::vector<Index>& keep, std::size_t n_old) {
  Store::fields(s, [&keep, n_old](const char*, auto& f, unsigned) {
    using T = traits<decltype(f)>;
    if (T::items(f) != n_old) return;  // an empty optional field
    const std::size_t w = T::per_item;
    auto* d = T::data(f);
    // in place: keep is ascending, so item keep[k] >= k is read before item k is written
    for (std::size_t k = 0; k < keep.size(); ++k)
      for (std::size_t c = 0; c < w; ++c)
        d[k * w + c] = d[static_cast<std::size_t>(keep[k]) * w + c];
    T::resize(f, keep.size());
  });
}

/// Appends the items of `more` to `s` (the same store type), field by field. A field filled in
/// one store and empty in the other (an optional field) is left as it is in `s`: the caller
/// fills or clears it.
template <class Store>
void append(Store& s, const Store& more, std::size_t n_s, std::size_t n_more) {
  struct Slot {
    const void* data;
    std::size_t items;
  };
  std::vector<Slot> src;
  Store::fields(more, [&src](const char*, const auto& f, unsigned) {
    using T = traits<decltype(f)>;
    src.push_back({T::data(f), T::items(f)});
  });
  std::size_t q = 0;
  Store::fields(s, [&](const char*, auto& f, unsigned) {
    using T = traits<decltype(f)>;
    const Slot from = src[q++];
    if (T::items(f) != n_s || from.items != n_more) return;
    const std::size_t w = T::per_item;
    T::resize(f, n_s + n_more);
    const auto* m = static_cast<const typename T::value*>(from.data);
    auto* d = T::data(f);
    for (std::size_t k = 0; k < n_more * w; ++k) d[n_s * w + k] = m[k];
  });
}

/// Bytes held by the fields of a store.
template <class Store>
std::size_t bytes(const Store& s) {
  std::size_t b = 0;
  Store::fields(s, [&b](const char*, const auto& f, unsigned) {
    using T = traits<decltype(f)>;
    b += T::items(f) * T::per_item * sizeof(typename T::value);
  });
  return b;
}

/// FNV-1a over the bytes of the state fields, in list order.
template <class Store>
std::uint64_t hash(const Store& s, std::uint64_t h) {
  Store::fields(s, [&h](const char*, const auto& f, unsigned flags) {
    if (!(flags & state)) return;
    using T = traits<decltype(f)>;
    const auto* c = reinterpret_cast<const unsigned char*>(T::data(f));
    const std::size_t n = T::items(f) * T::per_item * sizeof(typename T::value);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ c[k]) * 1099511628211ull;
  });
  return h;
}
}  // namespace field

}  // namespace icedem
