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
  // Opens a temporary next to path (a name unique to this process and writer); close() or the
  // destructor renames it to path - except while an exception unwinds the stack: a run that
  // failed leaves no partial table in place (the temporary is removed).
  CsvWriter(const std::string& path, std::vector<Column> columns);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  CsvWriter(CsvWriter&&) noexcept;
  CsvWriter& operator=(CsvWriter&&) noexcept;
  bool is_open() const { return fd_ >= 0; }
  // Call close() when the table is complete: it throws when the data did not reach the disk (a full
  // disk shows only there); the destructor can only report such an error on stderr.
  void row(std::initializer_list<double> values);
  void row(const std::vector<double>& values);
  void close();

private:
  void drain();  // the buffer to the file (POSIX write: its errno names a failure)
  std::string path_, tmp_;
  std::size_t ncol_ = 0;
  int fd_ = -1;
  std::string buf_;
  int error_ = 0;      // the first write's errno (0: none)
  int unwinding_ = 0;  // std::uncaught_exceptions() at construction
};

// The text of a TOML file (a scene, a campaign plan), checked to be UTF-8 as TOML requires: a
// byte sequence that is not is an error naming the line, before the parser sees it (toml11 3.7
// reads past its buffer on some invalid sequences: found by fuzzing, tests/fuzz).
std::string read_toml_text(const std::string& path);
// A parser's error message cut to its first `max_chars` (toml11 quotes the offending line with a
// caret: a line of a megabyte would make a megabyte of message).
std::string short_message(const std::string& what, std::size_t max_chars = 600);

// Throws std::invalid_argument naming `what` (e.g. "--out") when `path` cannot be written: it is a
// directory, or its directory is missing or not writable. Called before the work starts.
void check_writable(const std::string& path, const std::string& what);
// Throws std::invalid_argument naming both flags when two of a run's outputs, or an output and an
// input, are one file (the same path once made absolute, or the same inode where the file exists):
// one result would be written over the other, or over the run's own input. Empty paths are skipped.
// Each item: {path, flag}.
void check_distinct_files(const std::vector<std::pair<std::string, std::string>>& outputs,
                          const std::vector<std::pair<std::string, std::string>>& inputs = {});
// A temporary file name next to path, unique to this process and call (two runs writing the same
// file never share a temporary).
std::string temporary_name(const std::string& path);

// A double as a C99 hex float ("%a"): exact, for restart files.
std::string hex_float(double x);
// Write text atomically: a temporary_name, flushed to the disk (fsync: a checkpoint survives a crash
// of the machine), then renamed onto path. Throws std::runtime_error with the path and the system's
// reason (ENOSPC: "No space left on device") on failure; the temporary is removed.
void write_file_atomic(const std::string& path, const std::string& text);

// The outputs of a finished run, each written where it can be: attempt() runs one write and keeps
// its error instead of stopping at it, so that one full disk or vanished directory does not lose the
// others (nor the JSON on stdout, printed after them); raise() then throws one std::runtime_error
// naming every output that failed, for a non-zero exit.
class OutputWrites {
public:
  template <class Write>
  void attempt(Write&& write) {
    try {
      write();
    } catch (const std::exception& e) {
      failed_.push_back(e.what());
    }
  }
  bool ok() const { return failed_.empty(); }
  void raise() const;

private:
  std::vector<std::string> failed_;
};
// Pretty JSON with a trailing newline; NaN/inf become null. An object gets a "provenance" entry
// (provenance.hpp: version, command line, start time) unless it has one.
std::string json_text(const json& j);
// A finite number, or null (for "does not apply" / undefined).
json number_or_null(double x);

}  // namespace fl
