#pragma once
// The byte form of a recorder's state (the load and response recorders, a lab test's history):
// what a program's checkpoint payload carries so that a restarted run reports the whole run.
// Plain values in host byte order and length-prefixed vectors of doubles; the reader checks
// every length against the bytes left and throws InputError("<what>: truncated") instead of
// reading past the end.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "../core/error.hpp"

namespace icedem::io {

/// Appends values and vectors to a byte string.
class RecordWriter {
 public:
  void raw(const void* d, std::size_t n) {
    if (n > 0) b_.append(static_cast<const char*>(d), n);
  }
  template <class T>
  void value(const T& v) {
    raw(&v, sizeof v);
  }
  /// A u64 count, then the doubles.
  void vec(const std::vector<double>& v) {
    value(static_cast<std::uint64_t>(v.size()));
    raw(v.data(), v.size() * sizeof(double));
  }
  /// A u64 length, then the bytes.
  void bytes(std::string_view s) {
    value(static_cast<std::uint64_t>(s.size()));
    b_.append(s.data(), s.size());
  }
  [[nodiscard]] const std::string& str() const noexcept { return b_; }

 private:
  std::string b_;
};

/// Reads what a RecordWriter wrote; `what` names the record in the messages. b must outlive the
/// reader (it is read in place).
class RecordReader {
 public:
  RecordReader(const std::string& b, std::string what) : b_(b), what_(std::move(what)) {}
  /// Not from a temporary: the reader reads the bytes in place.
  RecordReader(std::string&&, std::string) = delete;
  void raw(void* d, std::size_t n) {
    if (left() < n) fail("truncated");
    if (n > 0) std::memcpy(d, b_.data() + at_, n);  // (an empty vector's data() may be null)
    at_ += n;
  }
  template <class T>
  void value(T& v) {
    raw(&v, sizeof v);
  }
  void vec(std::vector<double>& v) {
    std::uint64_t n = 0;
    value(n);
    if (n > left() / sizeof(double)) fail("truncated");
    v.resize(static_cast<std::size_t>(n));
    raw(v.data(), v.size() * sizeof(double));
  }
  /// n bytes as they are.
  std::string bytes(std::size_t n) {
    if (left() < n) fail("truncated");
    std::string s = b_.substr(at_, n);
    at_ += n;
    return s;
  }
  [[nodiscard]] std::size_t left() const noexcept { return b_.size() - at_; }
  /// InputError("<what>: <why>").
  [[noreturn]] void fail(const std::string& why) const { throw InputError(what_ + ": " + why); }
  /// Fails unless every byte was read.
  void expect_end(const char* why = "bytes left over") const {
    if (left() != 0) fail(why);
  }

 private:
  const std::string& b_;
  std::string what_;
  std::size_t at_ = 0;
};

}  // namespace icedem::io
