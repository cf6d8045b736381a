// I/O helpers: CSV with units in the header, JSON summaries with null for undefined numbers.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/io.hpp"

using namespace fl;

TEST_CASE("CSV time series name each column with its unit and appear only when complete") {
  const std::string path = (std::filesystem::temp_directory_path() / "fl_test_series.csv").string();
  std::filesystem::remove(path);
  {
    CsvWriter w(path, {{"t", "s"}, {"x", "m"}});
    w.row({0.0, 1.5});
    w.row({0.5, 2.5});
    CHECK_FALSE(std::filesystem::exists(path));  // still being written (path.tmp)
    CHECK_THROWS(w.row({1.0}));
  }
  std::ifstream f(path);
  std::stringstream ss; ss << f.rdbuf();
  CHECK(ss.str() == "t [s],x [m]\n0,1.5\n0.5,2.5\n");
  std::filesystem::remove(path);
}

TEST_CASE("JSON summaries write undefined numbers as null") {
  json j;
  j["a"] = 1.5;
  j["b"] = number_or_null(std::nan(""));
  j["c"] = number_or_null(INFINITY);
  const std::string s = json_text(j);
  auto back = json::parse(s);
  CHECK(back["a"] == 1.5);
  CHECK(back["b"].is_null());
  CHECK(back["c"].is_null());
  CHECK(s.back() == '\n');
}

TEST_CASE("atomic writes report unwritable paths") {
  CHECK_THROWS_WITH(write_file_atomic("/nonexistent-dir/x.json", "{}"), Catch::Contains("/nonexistent-dir/x.json"));
}
