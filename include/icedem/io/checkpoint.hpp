#pragma once
// Checkpoint container: the byte layout of a checkpoint file (docs/checkpoint.md), without
// knowing what a simulation puts into it. Simulation::save_checkpoint / load_checkpoint fill and
// read the sections.
//
// Layout (every integer and float little-endian on every host; IEEE 754 floats):
//   header, 32 bytes:
//     magic "ICEDEMCK" (8) | format version u32 | endianness marker u32 = 0x01020304 |
//     scalar size u32 (4: float, 8: double) | reserved u32 = 0 | FNV-1a 64 of the 24 bytes before
//   sections, each:
//     tag (4 ASCII) | payload length u64 | payload | FNV-1a 64 of tag, length and payload (u64)
//   the last section is "END " whose payload is the number of sections before it (u64); nothing
//   may follow it.
// Arrays inside a payload are a u64 element count followed by the elements.
//
// The reader holds the whole file in memory and checks every length against the bytes that
// remain before it allocates, so a corrupted count can never ask for more memory than the file
// size; every failure is a FormatError naming the file, the section, the offset, and what was
// expected against what was found.
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "../core/error.hpp"
#include "atomic_file.hpp"

namespace icedem::io::ckpt {

inline constexpr char magic[8] = {'I', 'C', 'E', 'D', 'E', 'M', 'C', 'K'};
/// 2: sections filled from the stores' field lists (core/fields.hpp), the configuration in META.
/// 4: the energy ledger's running sums gain carried_in (particles added and removed). Files of
/// version 3 are still read (their carried_in is 0).
/// 5: the neighbour list leaves out the pairs an intact bond joins, so a broken pair may have no
/// entry: its history follows the entries' histories, and its entry names that column. Files of
/// versions 3 and 4 are read as they are (every broken pair has an entry there).
/// 6: the BOND section says the size of the scalar the bond state is kept in (after the bond
/// count): a mixed-precision bond keeps its loads in float beside a double simulation. Files of
/// versions 3 to 5 hold the simulation's scalar there.
inline constexpr std::uint32_t format_version = 6;
inline constexpr std::uint32_t oldest_format_version = 3;
inline constexpr std::uint32_t endian_marker = 0x01020304u;
inline constexpr std::size_t header_bytes = 32;
/// Largest file the reader accepts (a guard against reading a wrong, huge file into memory).
inline constexpr std::uint64_t max_file_bytes = std::uint64_t{1} << 36;  // 64 GiB

/// The FNV-1a 64 offset basis (Fowler, Noll, Vo): "" hashes to it, "a" to 0xaf63dc4c8601ec8c.
inline constexpr std::uint64_t fnv1a_basis = 14695981039346656037ull;
/// FNV-1a, 64 bit. (Simulation::state_hash walks its fields the same way from another seed,
/// 1469598103934665603, kept so that state hashes stay comparable with earlier results.)
inline std::uint64_t fnv1a(const void* data, std::size_t n,
                           std::uint64_t h = fnv1a_basis) noexcept {
  const auto* c = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ c[k]) * 1099511628211ull;
  return h;
}

namespace detail {
template <class T>
using uint_of = std::conditional_t<
    sizeof(T) == 1, std::uint8_t,
    std::conditional_t<sizeof(T) == 2, std::uint16_t,
                       std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;

template <class T>
concept Plain = (std::is_arithmetic_v<T> || std::is_enum_v<T>)&&(sizeof(T) == 1 || sizeof(T) == 2 ||
                                                                 sizeof(T) == 4 || sizeof(T) == 8);

/// Appends n values as little-endian bytes.
template <Plain T>
void put(std::string& out, const T* v, std::size_t n) {
  const std::size_t at = out.size();
  out.resize(at + n * sizeof(T));
  char* dst = out.data() + at;
  if constexpr (std::endian::native == std::endian::little) {
    if (n) std::memcpy(dst, v, n * sizeof(T));
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      uint_of<T> u;
      std::memcpy(&u, v + k, sizeof(T));
      for (std::size_t b = 0; b < sizeof(T); ++b)
        dst[k * sizeof(T) + b] = static_cast<char>((u >> (8 * b)) & 0xffu);
    }
  }
}
/// Reads n little-endian values.
template <Plain T>
void get(const char* src, T* v, std::size_t n) {
  if constexpr (std::endian::native == std::endian::little) {
    if (n) std::memcpy(v, src, n * sizeof(T));
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      uint_of<T> u = 0;
      for (std::size_t b = 0; b < sizeof(T); ++b)
        u = static_cast<uint_of<T>>(
            u | (static_cast<uint_of<T>>(static_cast<unsigned char>(src[k * sizeof(T) + b]))
                 << (8 * b)));
      std::memcpy(v + k, &u, sizeof(T));
    }
  }
}
}  // namespace detail

/// Builds a checkpoint in memory: header, then sections.
class Writer {
 public:
  explicit Writer(std::uint32_t scalar_bytes) {
    buf_.append(magic, sizeof magic);
    const std::uint32_t h[4] = {format_version, endian_marker, scalar_bytes, 0};
    detail::put(buf_, h, 4);
    const std::uint64_t sum = fnv1a(buf_.data(), buf_.size());
    detail::put(buf_, &sum, 1);
  }
  /// Starts a section with a four-character tag.
  void begin(std::string_view tag) {
    if (tag.size() != 4 || open_) throw std::logic_error("checkpoint: bad section tag");
    open_ = true;
    start_ = buf_.size();
    buf_.append(tag.data(), 4);
    const std::uint64_t len = 0;  // patched by end()
    detail::put(buf_, &len, 1);
  }
  void end() {
    if (!open_) throw std::logic_error("checkpoint: end() without begin()");
    open_ = false;
    const std::uint64_t len = buf_.size() - start_ - 12;
    std::string l;
    detail::put(l, &len, 1);
    std::memcpy(buf_.data() + start_ + 4, l.data(), 8);
    const std::uint64_t sum = fnv1a(buf_.data() + start_, buf_.size() - start_);
    detail::put(buf_, &sum, 1);
    ++sections_;
  }
  template <detail::Plain T>
  void value(T v) {
    detail::put(buf_, &v, 1);
  }
  template <detail::Plain T>
  void array(const T* v, std::size_t n) {
    const auto c = static_cast<std::uint64_t>(n);
    detail::put(buf_, &c, 1);
    detail::put(buf_, v, n);
  }
  template <detail::Plain T>
  void array(const std::vector<T>& v) {
    array(v.data(), v.size());
  }
  void string(std::string_view s) {
    const auto c = static_cast<std::uint64_t>(s.size());
    detail::put(buf_, &c, 1);
    buf_.append(s.data(), s.size());
  }
  /// Closes the file with the END section and returns the bytes.
  std::string finish() {
    const std::uint64_t n = sections_;
    begin("END ");
    value(n);
    end();
    return std::move(buf_);
  }

 private:
  std::string buf_;
  std::size_t start_ = 0;
  std::uint64_t sections_ = 0;
  bool open_ = false;
};

/// Reads the payload of one section; every read is bounds-checked.
class Section {
 public:
  Section(std::string_view source, std::string tag, std::string_view payload, std::size_t offset)
      : source_(source), tag_(std::move(tag)), d_(payload), offset_(offset) {}

  [[nodiscard]] const std::string& tag() const noexcept { return tag_; }
  [[nodiscard]] std::size_t remaining() const noexcept { return d_.size() - pos_; }

  template <detail::Plain T>
  T value(std::string_view what) {
    need(sizeof(T), what);
    T v;
    detail::get(d_.data() + pos_, &v, 1);
    pos_ += sizeof(T);
    return v;
  }
  /// An element count, checked against the bytes left (elem_bytes each) and against max.
  std::size_t count(std::string_view what, std::size_t elem_bytes, std::uint64_t max) {
    const auto n = value<std::uint64_t>(what);
    if (n > max) fail(what, "count at most " + std::to_string(max), std::to_string(n));
    if (elem_bytes > 0 && n > remaining() / elem_bytes)
      fail(what, "at most " + std::to_string(remaining() / elem_bytes) + " elements",
           std::to_string(n) + " (past the end of the section)");
    return static_cast<std::size_t>(n);
  }
  /// An array whose length must be `expect` (or anything up to max when expect < 0).
  template <detail::Plain T>
  void array(std::string_view what, T* dst, std::size_t n) {
    need_bytes(n, sizeof(T), what);
    detail::get(d_.data() + pos_, dst, n);
    pos_ += n * sizeof(T);
  }
  template <detail::Plain T>
  std::vector<T> vector(std::string_view what, std::uint64_t max) {
    const std::size_t n = count(what, sizeof(T), max);
    std::vector<T> v(n);
    array(what, v.data(), n);
    return v;
  }
  /// An array of exactly n elements (the count in the file must equal n).
  template <detail::Plain T>
  void exact(std::string_view what, T* dst, std::size_t n) {
    const std::size_t c = count(what, sizeof(T), std::numeric_limits<std::uint64_t>::max());
    if (c != n) fail(what, std::to_string(n) + " elements", std::to_string(c));
    array(what, dst, n);
  }
  std::string string(std::string_view what, std::uint64_t max) {
    const std::size_t n = count(what, 1, max);
    std::string s(d_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  /// The payload must be used up exactly.
  void expect_end() {
    if (remaining() != 0)
      fail("end of section", "no bytes left", std::to_string(remaining()) + " bytes left");
  }
  [[noreturn]] void fail(std::string_view what, const std::string& expected,
                         const std::string& found) const {
    // what a file holds (a name, a configuration value) is shown printable, on one line
    auto printable = [](std::string_view t) {
      std::string r;
      for (char c : t) r += (static_cast<unsigned char>(c) >= 32 && c != 127) ? c : '?';
      return r;
    };
    throw FormatError("checkpoint " + std::string(source_) + ": section '" + tag_ + "' at offset " +
                      std::to_string(offset_ + 12 + pos_) + ": " + printable(what) + ": expected " +
                      printable(expected) + ", found " + printable(found));
  }

 private:
  void need(std::size_t bytes, std::string_view what) {
    if (bytes > remaining())
      fail(what, std::to_string(bytes) + " more bytes",
           std::to_string(remaining()) + " (section too short)");
  }
  void need_bytes(std::size_t n, std::size_t elem, std::string_view what) {
    if (elem > 0 && n > remaining() / elem)
      fail(what, std::to_string(n) + " elements",
           "room for " + std::to_string(remaining() / elem) + " (section too short)");
  }
  std::string_view source_;
  std::string tag_;
  std::string_view d_;
  std::size_t offset_, pos_ = 0;
};

/// Splits a checkpoint into verified sections.
class Reader {
 public:
  /// Checks the header: magic, version, byte order, scalar size and the header checksum.
  Reader(std::string data, std::string source, std::uint32_t scalar_bytes)
      : data_(std::move(data)), source_(std::move(source)) {
    if (data_.size() < header_bytes)
      fail(0, "header", std::to_string(header_bytes) + " bytes",
           std::to_string(data_.size()) + " bytes (truncated file)");
    if (std::memcmp(data_.data(), magic, sizeof magic) != 0)
      fail(0, "magic", "\"ICEDEMCK\"", "other bytes (not an icedem checkpoint)");
    std::uint32_t h[4];
    detail::get(data_.data() + 8, h, 4);
    std::uint64_t sum;
    detail::get(data_.data() + 24, &sum, 1);
    if (h[1] != endian_marker) {
      if (h[1] == 0x04030201u)
        fail(12, "byte order marker", "0x01020304 (little-endian file)",
             "0x04030201 (a byte-swapped file; this version reads little-endian files only)");
      fail(12, "byte order marker", "0x01020304", hex(h[1]) + " (corrupted header)");
    }
    if (sum != fnv1a(data_.data(), 24))
      fail(24, "header checksum", hex(fnv1a(data_.data(), 24)), hex(sum) + " (corrupted header)");
    if (h[0] < oldest_format_version || h[0] > format_version)
      fail(8, "format version",
           std::to_string(oldest_format_version) + " to " + std::to_string(format_version),
           std::to_string(h[0]));
    version_ = h[0];
    if (h[2] != scalar_bytes)
      fail(16, "scalar size", std::to_string(scalar_bytes) + " bytes (this simulation's scalar)",
           std::to_string(h[2]) + " bytes (written by a " + (h[2] == 4 ? "float" : "double") +
               " build)");
    if (h[3] != 0) fail(20, "reserved word", "0", std::to_string(h[3]));
    pos_ = header_bytes;
  }

  /// The next section, which must carry `tag`; checks its length and checksum.
  Section next(std::string_view tag) {
    const std::size_t at = pos_;
    if (data_.size() - pos_ < 12)
      fail(at, "section '" + std::string(tag) + "'", "a 12-byte section head",
           std::to_string(data_.size() - pos_) + " bytes (truncated file)");
    const std::string t(data_.data() + pos_, 4);
    if (t != tag) fail(at, "section tag", quoted(tag), quoted(printable(t)));
    std::uint64_t len;
    detail::get(data_.data() + pos_ + 4, &len, 1);
    const std::size_t left = data_.size() - pos_ - 12;
    if (left < 8 || len > left - 8)
      fail(at, "section '" + t + "' length",
           "at most " + std::to_string(left < 8 ? 0 : left - 8) + " bytes",
           std::to_string(len) + " (truncated file or corrupted length)");
    const auto n = static_cast<std::size_t>(len);
    std::uint64_t sum;
    detail::get(data_.data() + pos_ + 12 + n, &sum, 1);
    const std::uint64_t want = fnv1a(data_.data() + pos_, 12 + n);
    if (sum != want)
      fail(at, "section '" + t + "' checksum", hex(want), hex(sum) + " (corrupted data)");
    pos_ += 12 + n + 8;
    ++sections_;
    return Section(source_, t, std::string_view(data_).substr(at + 12, n), at);
  }
  /// Reads the END section and checks that nothing follows it.
  void finish() {
    const std::uint64_t before = sections_;
    Section e = next("END ");
    const auto n = e.value<std::uint64_t>("section count");
    e.expect_end();
    if (n != before) e.fail("section count", std::to_string(before), std::to_string(n));
    if (pos_ != data_.size())
      fail(pos_, "end of file", "no bytes after the END section",
           std::to_string(data_.size() - pos_) + " bytes");
  }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// The file's format version (oldest_format_version .. format_version).
  [[nodiscard]] std::uint32_t version() const noexcept { return version_; }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& what, const std::string& expected,
                         const std::string& found) const {
    throw FormatError("checkpoint " + source_ + ": at offset " + std::to_string(at) + ": " + what +
                      ": expected " + expected + ", found " + found);
  }
  static std::string hex(std::uint64_t v) {
    static const char* d = "0123456789abcdef";
    std::string s = "0x";
    bool lead = true;
    for (int k = 60; k >= 0; k -= 4) {
      const auto c = static_cast<std::size_t>((v >> k) & 0xfu);
      if (lead && c == 0 && k > 0) continue;
      lead = false;
      s += d[c];
    }
    return s;
  }
  // 'text', built by appending (GCC 12 warns, falsely, of an overflow in "'" + std::string(t))
  static std::string quoted(std::string_view t) {
    std::string s;
    s.reserve(t.size() + 2);
    s.push_back('\'');
    s.append(t);
    s.push_back('\'');
    return s;
  }
  static std::string printable(const std::string& t) {
    std::string s;
    for (char c : t) s += (c >= 32 && c < 127) ? c : '?';
    return s;
  }
  std::string data_;
  std::string source_;
  std::uint32_t version_ = format_version;
  std::size_t pos_ = 0;
  std::uint64_t sections_ = 0;
};

/// Reads a whole file (FormatError if it cannot be opened or is absurdly large).
inline std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw FormatError("checkpoint " + path.string() + ": cannot open: " + ec.message());
  if (size > max_file_bytes)
    throw FormatError("checkpoint " + path.string() + ": " + std::to_string(size) +
                      " bytes: larger than the " + std::to_string(max_file_bytes) + "-byte limit");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError("checkpoint " + path.string() + ": cannot open for reading");
  std::string s(static_cast<std::size_t>(size), '\0');
  in.read(s.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw FormatError("checkpoint " + path.string() + ": read " + std::to_string(in.gcount()) +
                      " of " + std::to_string(size) + " bytes");
  return s;
}

}  // namespace icedem::io::ckpt
