// io/atomic_file.hpp: write_atomic replaces a file through a temporary and rename, leaves no
// temporaries, and touches nothing when the target cannot be written.
#include "io_helpers.hpp"

using namespace icedem::test_io;

TEST_CASE("io::write_atomic replaces an existing file and leaves no temporaries", "[unit][io]") {
  const fs::path dir = io_fresh_dir("atomic_replace");
  const fs::path file = dir / "result.txt";
  io_spit(file, "old content that is longer than the new one\n");
  io::write_atomic(file, "new\n");
  CHECK(io_slurp(file) == "new\n");  // replaced, not overwritten in place (no stale tail)
  io::write_atomic(file, std::string(100000, 'x'));
  CHECK(io_slurp(file).size() == 100000);
  io::write_atomic(file, "");
  CHECK(fs::exists(file));
  CHECK(fs::file_size(file) == 0);
  CHECK(io_temp_leftovers(dir).empty());

  // missing parent directories are created
  const fs::path deep = dir / "a" / "b" / "c.txt";
  io::write_atomic(deep, "deep");
  CHECK(io_slurp(deep) == "deep");
  CHECK(io_temp_leftovers(dir).empty());

  // exactly the expected files are in the directory
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{"a", "result.txt"});
}

TEST_CASE("io::write_atomic to an unwritable target throws and touches nothing else",
          "[unit][io]") {
  const fs::path dir = io_fresh_dir("atomic_unwritable");
  const fs::path keep = dir / "keep.txt", plain = dir / "plain_file";
  io_spit(keep, "precious\n");
  io_spit(plain, "a regular file\n");

  // a path under a regular file cannot be created (works for root too, unlike permissions)
  const fs::path under_file = plain / "sub" / "out.txt";
  CHECK_THAT(io_message_of<std::runtime_error>([&] { io::write_atomic(under_file, "x"); }),
             Catch::Contains("plain_file"));
  const fs::path directly_under = plain / "out.txt";
  CHECK_THROWS_AS(io::write_atomic(directly_under, "x"), std::runtime_error);

  // a target that is an existing directory: the rename fails and the temporary is removed
  const fs::path subdir = dir / "is_a_dir";
  fs::create_directories(subdir);
  CHECK_THAT(io_message_of<std::runtime_error>([&] { io::write_atomic(subdir, "x"); }),
             Catch::Contains("is_a_dir"));
  CHECK(fs::is_directory(subdir));

  CHECK(io_slurp(keep) == "precious\n");
  CHECK(io_slurp(plain) == "a regular file\n");
  CHECK(io_temp_leftovers(dir).empty());

  // a CSV writer aimed there reports the failure on an explicit close
  io::CsvWriter w(under_file, {{"t", "s"}});
  w.row({1.0});
  CHECK_THROWS_AS(w.close(), std::runtime_error);
  CHECK(io_slurp(keep) == "precious\n");
}
