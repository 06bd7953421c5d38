// Bad command lines of every example program, as data (tests/regression/bad_inputs.tsv): each
// row must end with its exit status (2) and exactly one stderr line that starts with the
// program's name and contains the row's fragment (the option it names), print nothing on
// stdout, write no summary, and be refused before anything runs: within a second (five in a
// sanitizer build, whose start-up and checks are slower). docs/stability.md's table is made
// from the same file (bad_inputs_table.py); the last case checks that the two agree.
#include <catch2/catch.hpp>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../common/example_run.hpp"

using namespace icedem::test;

namespace {

struct Row {
  std::string program, fragment;
  int status = 2;
  std::vector<std::string> args;
  std::size_t line = 0;
};

std::vector<Row> read_table() {
  const fs::path p = fs::path(ICEDEM_TEST_SOURCE_DIR) / "regression" / "bad_inputs.tsv";
  std::ifstream in(p);
  REQUIRE(in);
  std::vector<Row> rows;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::size_t b = 0;
    for (;;) {
      const std::size_t e = line.find('\t', b);
      f.push_back(line.substr(b, e == std::string::npos ? std::string::npos : e - b));
      if (e == std::string::npos) break;
      b = e + 1;
    }
    REQUIRE(f.size() >= 3);
    Row r;
    r.program = f[0];
    r.status = std::stoi(f[1]);
    r.fragment = f[2];
    r.args.assign(f.begin() + 3, f.end());
    r.line = n;
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string substitute(std::string a, const fs::path& file) {
  auto rep = [&](const std::string& key, const std::string& by) {
    for (std::size_t at; (at = a.find(key)) != std::string::npos;) a.replace(at, key.size(), by);
  };
  rep("@DATA@", ICEDEM_TEST_DATA_DIR);
  rep("@FILE@", file.string());
  return a;
}

#if defined(__SANITIZE_ADDRESS__) || defined(ICEDEM_SANITIZED)
constexpr double refusal_limit_s = 5.0;
#else
constexpr double refusal_limit_s = 1.0;
#endif

}  // namespace

TEST_CASE("bad command lines of every program: exit 2, one line naming the option, at once",
          "[regression][examples][bad_inputs]") {
  if (!have_bin_dir) {
    WARN("ICEDEM_BIN_DIR is not defined: the example binaries cannot be found");
    return;
  }
  const auto rows = read_table();
  REQUIRE(rows.size() >= 150);
  const fs::path dir = work_dir("bad_inputs");
  const fs::path file = dir / "a_file";
  std::ofstream(file) << "not a directory\n";
  double slowest = 0;
  std::string slowest_row;
  for (const auto& r : rows) {
    std::vector<std::string> args;
    for (const auto& a : r.args) args.push_back(substitute(a, file));
    const fs::path out = dir / ("row_" + std::to_string(r.line));
    fs::remove_all(out);
    bool has_out = false;
    for (const auto& a : r.args) has_out = has_out || a == "--out";
    if (!has_out && r.program != "quickstart") args.insert(args.end(), {"--out", out.string()});
    const auto t0 = std::chrono::steady_clock::now();
    const Result res = run_example(r.program, args, dir, "row_" + std::to_string(r.line));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s > slowest) slowest = s, slowest_row = std::to_string(r.line);
    INFO("bad_inputs.tsv line " << r.line << ": " << r.program << " ... -> exit " << res.rc
                                << ", stderr '" << res.err << "'");
    CHECK(res.rc == r.status);
    CHECK(count_lines(res.err) == 1);
    CHECK(res.err.rfind(r.program + ": ", 0) == 0);
    CHECK(res.err.find(r.fragment) != std::string::npos);
    CHECK(res.out.empty());
    CHECK(!fs::exists(out / "summary.json"));
    CHECK(s < refusal_limit_s);
  }
  WARN(rows.size() << " bad command lines refused; the slowest (line " << slowest_row << ") in "
                   << slowest << " s");
}

TEST_CASE("docs/stability.md's bad-input table is the table of bad_inputs.tsv",
          "[regression][examples][bad_inputs]") {
  const fs::path script = fs::path(ICEDEM_TEST_SOURCE_DIR) / "regression" / "bad_inputs_table.py";
  const std::string cmd = quote(ICEDEM_PYTHON) + " " + quote(script.string()) + " --check";
  CHECK(std::system(cmd.c_str()) == 0);
}
