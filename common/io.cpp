#include "io.hpp"

#include "provenance.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <stdexcept>

namespace fl {

namespace {
// The last step of every atomic write: the finished temporary replaces path, or is removed and the
// failure names the path and the system's reason.
// Writes all n bytes to fd (retrying short writes and EINTR); 0, or the errno of the failure.
int write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return w < 0 ? errno : EIO;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

void commit_temporary(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename the finished file onto '" + path + "': " + why);
  }
}
}  // namespace

void check_distinct_files(const std::vector<std::pair<std::string, std::string>>& outputs,
                          const std::vector<std::pair<std::string, std::string>>& inputs) {
  namespace fs = std::filesystem;
  auto same = [](const std::string& a, const std::string& b) {
    std::error_code ec;
    if (fs::weakly_canonical(fs::absolute(a), ec) == fs::weakly_canonical(fs::absolute(b), ec)) return true;
    return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
  };
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].first.empty()) continue;
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
      if (!outputs[j].first.empty() && same(outputs[i].first, outputs[j].first))
        throw std::invalid_argument(outputs[i].second + " and " + outputs[j].second + " name the same file '" +
                                    outputs[i].first + "': each output needs a file of its own");
    for (const auto& [in, flag] : inputs)
      if (!in.empty() && same(outputs[i].first, in))
        throw std::invalid_argument(outputs[i].second + " names the input of " + flag + " ('" + in +
                                    "'): the run would write over its own input");
  }
}

void check_writable(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  if (path.empty()) throw std::invalid_argument(what + ": empty file name");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw std::invalid_argument(what + " '" + path + "' is a directory, not a file");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec))
    throw std::invalid_argument(what + " '" + path + "': the directory '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw std::invalid_argument(what + " '" + path + "': the directory '" + dir.string() + "' is not writable");
  // the writers' temporary beside the file, made and removed now: a directory that refuses new files
  // (/proc, a read-only mount) or a name too long is found before the work, not after it
  const std::string probe = temporary_name(path);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0)
    throw std::invalid_argument(what + " '" + path + "': cannot create a file there (" + std::strerror(errno) + ")");
  ::close(fd);
  ::unlink(probe.c_str());
}

std::string hex_float(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%a", x);
  return b;
}

std::string temporary_name(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

CsvWriter::CsvWriter(const std::string& path, std::vector<Column> columns)
    : path_(path), tmp_(temporary_name(path)), ncol_(columns.size()), unwinding_(std::uncaught_exceptions()) {
  check_writable(path_, "output file");
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
  for (std::size_t i = 0; i < columns.size(); ++i)
    buf_ += (i ? "," : "") + columns[i].name + " [" + columns[i].unit + "]";
  buf_ += '\n';
}

CsvWriter::~CsvWriter() {
  if (fd_ >= 0 && std::uncaught_exceptions() > unwinding_) {  // the run failed: no partial table
    ::close(fd_);
    fd_ = -1;
    std::remove(tmp_.c_str());
    return;
  }
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());  // never silent; the callers close() first to exit non-zero
  }
}
CsvWriter::CsvWriter(CsvWriter&& o) noexcept
    : path_(std::move(o.path_)), tmp_(std::move(o.tmp_)), ncol_(o.ncol_), fd_(o.fd_), buf_(std::move(o.buf_)),
      error_(o.error_), unwinding_(o.unwinding_) {
  o.fd_ = -1;
}
CsvWriter& CsvWriter::operator=(CsvWriter&& o) noexcept {
  if (this != &o) {
    try { close(); } catch (...) {}
    path_ = std::move(o.path_); tmp_ = std::move(o.tmp_); ncol_ = o.ncol_; fd_ = o.fd_; buf_ = std::move(o.buf_);
    error_ = o.error_; unwinding_ = o.unwinding_;
    o.fd_ = -1;
  }
  return *this;
}

void CsvWriter::drain() {
  if (error_ == 0) error_ = write_all(fd_, buf_.data(), buf_.size());
  buf_.clear();
}

void CsvWriter::row(const std::vector<double>& v) {
  if (v.size() != ncol_) throw std::logic_error("CsvWriter: row has the wrong number of columns");
  char b[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(b, sizeof b, "%.12g", v[i]);  // 12 significant digits, as an ostream at precision 12
    if (i) buf_ += ',';
    buf_ += b;
  }
  buf_ += '\n';
  if (buf_.size() >= (1u << 16)) drain();
}
void CsvWriter::row(std::initializer_list<double> v) { row(std::vector<double>(v)); }

void CsvWriter::close() {
  if (fd_ < 0) return;
  drain();
  if (::close(fd_) != 0 && error_ == 0) error_ = errno;
  fd_ = -1;
  if (error_ != 0) {
    std::remove(tmp_.c_str());
    throw std::runtime_error("error writing '" + path_ + "': " + std::strerror(error_));
  }
  commit_temporary(tmp_, path_);
}

void OutputWrites::raise() const {
  if (failed_.empty()) return;
  std::string m = failed_.size() == 1 ? failed_[0] : std::to_string(failed_.size()) + " outputs failed: ";
  if (failed_.size() > 1)
    for (std::size_t k = 0; k < failed_.size(); ++k) m += (k ? "; " : "") + failed_[k];
  throw std::runtime_error(m);
}

void write_file_atomic(const std::string& path, const std::string& text) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw std::runtime_error("cannot write '" + path + "': it is a directory");
  const std::string tmp = temporary_name(path);
  {
    // POSIX I/O: fsync and errno need the descriptor
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
    int err = write_all(fd, text.data(), text.size());
    if (err == 0 && ::fsync(fd) != 0) err = errno;
    if (::close(fd) != 0 && err == 0) err = errno;
    if (err != 0) {
      std::remove(tmp.c_str());
      throw std::runtime_error("error writing '" + path + "': " + std::strerror(err));
    }
  }
  commit_temporary(tmp, path);
}

std::string json_text(const json& j) {
  if (!j.is_object() || j.contains("provenance")) return j.dump(2) + "\n";
  json k = j;
  k["provenance"] = provenance();
  return k.dump(2) + "\n";
}

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

std::string read_toml_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::invalid_argument("cannot read '" + path + "'");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  long line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = n > 0 && i + n <= text.size();
    for (std::size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (ok && n == 2) ok = c >= 0xC2;                                             // no overlong form
    if (ok && n == 3) {
      const auto d = static_cast<unsigned char>(text[i + 1]);
      ok = !(c == 0xE0 && d < 0xA0) && !(c == 0xED && d >= 0xA0);               // overlong, surrogates
    }
    if (ok && n == 4) {
      const auto d = static_cast<unsigned char>(text[i + 1]);
      ok = c <= 0xF4 && !(c == 0xF0 && d < 0x90) && !(c == 0xF4 && d >= 0x90);   // overlong, > U+10FFFF
    }
    if (!ok)
      throw std::invalid_argument("cannot parse '" + path + "': line " + std::to_string(line) +
                                  " is not UTF-8 text (TOML files must be)");
    i += n;
  }
  return text;
}

std::string short_message(const std::string& what, std::size_t max_chars) {
  if (what.size() <= max_chars) return what;
  return what.substr(0, max_chars) + " ... (" + std::to_string(what.size() - max_chars) + " more characters)";
}

}  // namespace fl
