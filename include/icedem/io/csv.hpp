#pragma once
// CSV time series: a header row of "name [unit]" columns, then rows of numbers written with
// round-trip precision. The file appears atomically when the writer is closed (or destroyed).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "atomic_file.hpp"

namespace icedem::io {

struct Column {
  std::string name;  ///< snake_case
  std::string unit;  ///< SI unit, "-" for dimensionless
};

/// Buffers rows in memory and writes the file atomically on close().
class CsvWriter {
 public:
  CsvWriter(std::filesystem::path path, std::vector<Column> columns)
      : path_(std::move(path)), cols_(std::move(columns)) {
    if (cols_.empty()) throw InputError("csv: no columns");
    for (std::size_t k = 0; k < cols_.size(); ++k) {
      if (k) buf_ << ',';
      buf_ << cols_[k].name << " [" << cols_[k].unit << ']';
    }
    buf_ << '\n';
    header_bytes_ = buf_.str().size();
    buf_.precision(std::numeric_limits<double>::max_digits10);
  }
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  /// Closes the writer, unless it never got a row: a writer abandoned before its first row (an
  /// exception in the set-up, e.g. a refused restart) leaves the file the user has in place
  /// instead of replacing it with a bare header. close() writes an empty table.
  ~CsvWriter() {
    try {
      if (rows_ > 0) close();
    } catch (...) {
    }
  }
  void row(const std::vector<double>& values) {
    if (values.size() != cols_.size())
      throw InputError("csv row has " + std::to_string(values.size()) + " values, header has " +
                       std::to_string(cols_.size()));
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (k) buf_ << ',';
      buf_ << values[k];
    }
    buf_ << '\n';
    ++rows_;
  }
  /// Writes everything so far (atomically); the writer stays usable and rewrites on next flush.
  void flush() { write_atomic(path_, buf_.str()); }
  void close() {
    if (closed_) return;
    closed_ = true;
    flush();
  }
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }
  /// The rows so far as text (no header): what a restarted run appends with append_rows() to
  /// go on with the same file, byte for byte.
  [[nodiscard]] std::string body() const { return buf_.str().substr(header_bytes_); }
  void append_rows(const std::string& body, std::size_t rows) {
    buf_ << body;
    rows_ += rows;
  }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
  std::vector<Column> cols_;
  std::ostringstream buf_;
  std::size_t rows_ = 0, header_bytes_ = 0;
  bool closed_ = false;
};

/// A CSV file read back: header names (without units), units and numeric rows.
struct CsvTable {
  std::vector<std::string> names, units;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return k;
    throw InputError("csv: no column " + name);
  }
};

/// Reads a file written by CsvWriter. Throws FormatError naming the line on malformed input.
inline CsvTable read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw FormatError("cannot open " + path.string());
  CsvTable t;
  std::string line;
  if (!std::getline(in, line)) throw FormatError(path.string() + ": empty file");
  std::stringstream hs(line);
  std::string cell;
  while (std::getline(hs, cell, ',')) {
    const auto lb = cell.find(" [");
    if (lb == std::string::npos || cell.back() != ']')
      throw FormatError(path.string() + ": header cell '" + cell + "' has no [unit]");
    t.names.push_back(cell.substr(0, lb));
    t.units.push_back(cell.substr(lb + 2, cell.size() - lb - 3));
  }
  std::size_t ln = 1;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    std::vector<double> r;
    std::stringstream ls(line);
    while (std::getline(ls, cell, ',')) {
      // strtod, not stod: stod throws out_of_range for subnormal values (glibc sets ERANGE on
      // underflow), which CsvWriter writes and must read back; overflow stays an error
      errno = 0;
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      const bool overflow = errno == ERANGE && std::isinf(v);
      if (cell.empty() || end != cell.c_str() + cell.size() || overflow)
        throw FormatError(path.string() + ": line " + std::to_string(ln) + ": not a number '" +
                          cell + "'");
      r.push_back(v);
    }
    if (r.size() != t.names.size())
      throw FormatError(path.string() + ": line " + std::to_string(ln) + " has " +
                        std::to_string(r.size()) + " values");
    t.rows.push_back(std::move(r));
  }
  return t;
}

}  // namespace icedem::io
