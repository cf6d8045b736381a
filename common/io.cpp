#include "io.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <stdexcept>

namespace fl {

CsvWriter::CsvWriter(const std::string& path, std::vector<Column> columns)
    : path_(path), ncol_(columns.size()) {
  out_.open(path_ + ".tmp");
  if (!out_) throw std::runtime_error("cannot write '" + path_ + "'");
  for (std::size_t i = 0; i < columns.size(); ++i)
    out_ << (i ? "," : "") << columns[i].name << " [" << columns[i].unit << "]";
  out_ << '\n' << std::setprecision(12);
}

CsvWriter::~CsvWriter() {
  try { close(); } catch (...) {}
}
CsvWriter::CsvWriter(CsvWriter&& o) noexcept : path_(std::move(o.path_)), ncol_(o.ncol_), out_(std::move(o.out_)) {}
CsvWriter& CsvWriter::operator=(CsvWriter&& o) noexcept {
  if (this != &o) {
    try { close(); } catch (...) {}
    path_ = std::move(o.path_); ncol_ = o.ncol_; out_ = std::move(o.out_);
  }
  return *this;
}

void CsvWriter::row(const std::vector<double>& v) {
  if (v.size() != ncol_) throw std::logic_error("CsvWriter: row has the wrong number of columns");
  for (std::size_t i = 0; i < v.size(); ++i) out_ << (i ? "," : "") << v[i];
  out_ << '\n';
}
void CsvWriter::row(std::initializer_list<double> v) { row(std::vector<double>(v)); }

void CsvWriter::close() {
  if (!out_.is_open()) return;
  out_.close();
  if (!out_ || std::rename((path_ + ".tmp").c_str(), path_.c_str()) != 0)
    throw std::runtime_error("cannot finish writing '" + path_ + "'");
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write '" + path + "'");
    f << text;
    f.flush();
    if (!f) throw std::runtime_error("error writing '" + path + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename onto '" + path + "'");
}

std::string json_text(const json& j) { return j.dump(2) + "\n"; }

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

}  // namespace fl
