// io/csv.hpp: CsvWriter and read_csv round-trip doubles bitwise (max_digits10 significant
// digits round-trip every double, IEEE 754 5.12.2), write on close atomically, and reject
// malformed files naming the line.
#include "io_helpers.hpp"

using namespace icedem::test_io;

TEST_CASE("io::CsvWriter and read_csv round-trip doubles bitwise", "[unit][io]") {
  const fs::path dir = io_fresh_dir("csv_round_trip");
  const fs::path file = dir / "series.csv";
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<double>> rows = {
      {0.0, 1e-300, -0.0},
      {1.0 / 3.0, -2.5e10, 0.1 + 0.2},
      {std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
       std::numeric_limits<double>::max()},
      {inf, -inf, -1.0 / 7.0},
      {3.14159265358979323846, 6.02214076e23, -1e-17},
  };
  {
    io::CsvWriter w(file, {{"time", "s"}, {"force_x", "N"}, {"torque_z", "N m"}});
    for (const auto& r : rows) w.row(r);
    CHECK(w.rows() == rows.size());
    CHECK(w.path() == file);
  }  // the destructor closes the writer and writes the file

  const io::CsvTable t = io::read_csv(file);
  CHECK(t.names == std::vector<std::string>{"time", "force_x", "torque_z"});
  CHECK(t.units == std::vector<std::string>{"s", "N", "N m"});
  REQUIRE(t.rows.size() == rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    REQUIRE(t.rows[i].size() == 3);
    for (std::size_t k = 0; k < 3; ++k) {
      INFO("row " << i << " column " << k << ": wrote " << rows[i][k] << ", read " << t.rows[i][k]);
      CHECK(bits(t.rows[i][k]) == bits(rows[i][k]));
    }
  }
  CHECK(std::signbit(t.rows[0][2]));  // -0.0 keeps its sign
  CHECK(t.column("force_x") == 1);
  CHECK(t.column("torque_z") == 2);
  CHECK_THROWS_AS(t.column("force_y"), icedem::InputError);

  // NaN has no bitwise identity to keep, but stays a NaN
  {
    io::CsvWriter w(dir / "nan.csv", {{"e", "J"}});
    w.row({std::numeric_limits<double>::quiet_NaN()});
    w.close();
  }
  const auto tn = io::read_csv(dir / "nan.csv");
  REQUIRE(tn.rows.size() == 1);
  CHECK(std::isnan(tn.rows[0][0]));
  CHECK(tn.units == std::vector<std::string>{"J"});
}

TEST_CASE("io::CsvWriter writes the file only on close, atomically", "[unit][io]") {
  const fs::path dir = io_fresh_dir("csv_close");
  const fs::path file = dir / "out.csv";
  io::CsvWriter w(file, {{"step", "-"}, {"energy", "J"}});
  w.row({1, 2.5});
  CHECK_FALSE(fs::exists(file));  // nothing half-written is visible before close
  w.flush();
  REQUIRE(fs::exists(file));
  CHECK(io::read_csv(file).rows.size() == 1);
  w.row({2, 3.5});
  w.close();
  const auto t = io::read_csv(file);
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[1] == std::vector<double>{2, 3.5});
  CHECK(io_slurp(file).substr(0, 20) == "step [-],energy [J]\n");
  w.close();  // a second close is a no-op
  CHECK(io_temp_leftovers(dir).empty());

  CHECK_THROWS_AS(w.row({1.0}), icedem::InputError);  // wrong number of values
  CHECK_THROWS_AS(io::CsvWriter(dir / "none.csv", {}), icedem::InputError);
}

TEST_CASE("io::CsvWriter abandoned before its first row keeps the user's file", "[unit][io]") {
  // a program that fails in its set-up (a refused --restart) destroys its writers unwinding: the
  // records of the earlier run must survive, not become a bare header
  const fs::path dir = io_fresh_dir("csv_abandoned");
  const fs::path file = dir / "loads.csv";
  {
    io::CsvWriter w(file, {{"time", "s"}});
    w.row({1.0});
    w.row({2.0});
  }
  REQUIRE(io::read_csv(file).rows.size() == 2);
  try {
    io::CsvWriter w(file, {{"time", "s"}});
    throw std::runtime_error("set-up failed");
  } catch (const std::runtime_error&) {
  }
  CHECK(io::read_csv(file).rows.size() == 2);  // untouched
  {
    io::CsvWriter w(dir / "empty.csv", {{"time", "s"}});
    w.close();  // an explicit close writes the empty table
  }
  CHECK(io::read_csv(dir / "empty.csv").rows.empty());
  CHECK(io_temp_leftovers(dir).empty());
}

TEST_CASE("io::read_csv rejects malformed files naming the line", "[unit][io]") {
  const fs::path dir = io_fresh_dir("csv_malformed");
  auto msg = [&](const std::string& text) {
    const fs::path f = dir / "bad.csv";
    io_spit(f, text);
    return io_message_of<icedem::FormatError>([&] { (void)io::read_csv(f); });
  };
  const std::string header = "time [s],force [N]\n";
  CHECK_THAT(msg(header + "1,2\n1,abc\n"), Catch::Contains("line 3") && Catch::Contains("abc"));
  CHECK_THAT(msg(header + "1,2,3\n"), Catch::Contains("line 2") && Catch::Contains("3 values"));
  CHECK_THAT(msg(header + "1,2\n5\n"), Catch::Contains("line 3") && Catch::Contains("1 values"));
  CHECK_THAT(msg(header + "1.5e3junk,2\n"), Catch::Contains("line 2"));
  CHECK_THAT(msg(header + "1,,2\n"), Catch::Contains("line 2"));
  CHECK_THAT(msg(header + "1e999,2\n"), Catch::Contains("line 2"));     // overflow is not a number
  CHECK_THAT(msg(header + "1,2\n\n3,x\n"), Catch::Contains("line 4"));  // blank lines count
  CHECK_THAT(msg("time,force [N]\n1,2\n"), Catch::Contains("header") && Catch::Contains("time"));
  CHECK_THAT(msg(""), Catch::Contains("empty"));
  CHECK_THAT(io_message_of<icedem::FormatError>([&] { (void)io::read_csv(dir / "missing.csv"); }),
             Catch::Contains("missing.csv"));
  // the error names the file too
  CHECK_THAT(msg(header + "x,1\n"), Catch::Contains("bad.csv"));

  // well-formed neighbours of the cases above are accepted (blank lines skipped)
  io_spit(dir / "good.csv", header + "1,2\n\n-3.5e-2,4E+2\n");
  const auto t = io::read_csv(dir / "good.csv");
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[1] == std::vector<double>{-3.5e-2, 4e2});
}
