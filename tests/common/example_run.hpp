#pragma once
// Running an example program from a test: the command line quoted for the shell, stdout and
// stderr captured in files of a work directory, the exit status, the summary JSON (the last
// stdout line, equal to summary.json). The binaries are looked up in ICEDEM_BIN_DIR (a compile
// definition: the directory holding the example executables); without it have_bin_dir is
// false and the cases only warn.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../../examples/common/cli.hpp"
#include "shell.hpp"

namespace icedem::test {

namespace fs = std::filesystem;

struct Result {
  int rc = -1;
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A directory for the outputs of one test file (created).
inline fs::path work_dir(const std::string& name) {
#ifdef ICEDEM_TEST_OUTPUT_DIR
  fs::path d = fs::path(ICEDEM_TEST_OUTPUT_DIR) / name;
#else
  fs::path d = fs::temp_directory_path() / ("icedem_" + name);
#endif
  fs::create_directories(d);
  return d;
}

#ifdef ICEDEM_BIN_DIR
inline constexpr bool have_bin_dir = true;
inline fs::path binary(const std::string& name) { return fs::path(ICEDEM_BIN_DIR) / name; }
#else
inline constexpr bool have_bin_dir = false;
inline fs::path binary(const std::string& name) { return fs::path(name); }
#endif

/// Runs example `name` with args; its stdout and stderr go to <dir>/<tag>.stdout / .stderr.
inline Result run_example(const std::string& name, const std::vector<std::string>& args,
                          const fs::path& dir, const std::string& tag) {
  const fs::path o = dir / (tag + ".stdout"), e = dir / (tag + ".stderr");
  std::vector<std::string> words{binary(name).string()};
  words.insert(words.end(), args.begin(), args.end());
  const std::string cmd =
      command_line(words) + " > " + quote(o.string()) + " 2> " + quote(e.string()) + " < /dev/null";
  Result r;
  r.rc = exit_status(cmd);
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

inline std::string last_line(const std::string& s) {
  std::string t = s;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  const auto k = t.rfind('\n');
  return k == std::string::npos ? t : t.substr(k + 1);
}

inline std::size_t count_lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

/// A successful run: status 0, a parsable summary as the last stdout line, equal to
/// <out>/summary.json, holding every key in keys.
inline std::map<std::string, std::string> check_summary(const Result& r, const fs::path& out,
                                                        const std::vector<std::string>& keys = {}) {
  INFO("stderr: " << r.err);
  REQUIRE(r.rc == 0);
  const std::string line = last_line(r.out);
  REQUIRE(!line.empty());
  REQUIRE(line.front() == '{');
  std::map<std::string, std::string> j;
  REQUIRE_NOTHROW(j = icedem::cli::Json::parse_flat(line, "last stdout line"));
  for (const auto& k : keys) {
    INFO("key " << k);
    CHECK(j.count(k) == 1);
  }
  REQUIRE(fs::exists(out / "summary.json"));
  CHECK(last_line(slurp(out / "summary.json")) == line);
  return j;
}

/// The options of a tiny ice scene for cone_ice and multi_leg: D = 0.6 m cones (neck 0.2 m,
/// 0.3 m below the waterline, a 0.5 m leg), 0.1 m ice of 0.1 m spheres (one layer, the
/// calibrated h0.1_d0.1 bonds), the edge 2 cm from the (first) cone, quiet, no plot.
inline std::vector<std::string> tiny_ice_scene(const fs::path& out, const std::string& duration,
                                               const std::string& threads) {
  return {"--waterline-diameter",
          "0.6",
          "--neck-diameter",
          "0.2",
          "--cone-depth",
          "0.3",
          "--leg-height",
          "0.5",
          "--ice-thickness",
          "0.1",
          "--particle-diameter",
          "0.1",
          "--gap",
          "0.02",
          "--duration",
          duration,
          "--threads",
          threads,
          "--quiet",
          "--no-plot",
          "--out",
          out.string()};
}

}  // namespace icedem::test
