#pragma once
// I/O helpers: CSV time series whose header names each column with its unit ("t [s]"),
// one-object JSON summaries, and atomic file writes (write to a temporary, then rename, so a
// crash never leaves a half-written file).
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace fl {

using json = nlohmann::ordered_json;

struct Column {
  std::string name, unit;  // unit "1" for dimensionless
};

class CsvWriter {
public:
  CsvWriter() = default;
  // Opens path.tmp; close() (or the destructor) renames it to path.
  CsvWriter(const std::string& path, std::vector<Column> columns);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  CsvWriter(CsvWriter&&) noexcept;
  CsvWriter& operator=(CsvWriter&&) noexcept;
  bool is_open() const { return out_.is_open(); }
  void row(std::initializer_list<double> values);
  void row(const std::vector<double>& values);
  void close();

private:
  std::string path_;
  std::size_t ncol_ = 0;
  std::ofstream out_;
};

// Write text atomically (throws std::runtime_error with the path on failure).
void write_file_atomic(const std::string& path, const std::string& text);
// Pretty JSON with a trailing newline; NaN/inf become null.
std::string json_text(const json& j);
// A finite number, or null (for "does not apply" / undefined).
json number_or_null(double x);

}  // namespace fl
