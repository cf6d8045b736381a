#include "number_list.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace fl {

namespace {
double strict_number(const std::string& item, const std::string& flag) {
  const char* b = item.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(b, &end);
  if (item.empty() || end == b || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw std::invalid_argument(flag + ": '" + item + "' is not a finite number");
  return v;
}
long strict_count(const std::string& item, const std::string& flag) {
  const char* b = item.c_str();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(b, &end, 10);
  if (item.empty() || end == b || *end != '\0' || errno == ERANGE)
    throw std::invalid_argument(flag + ": COUNT '" + item + "' is not a whole number");
  return v;
}
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream ss(s);
  while (std::getline(ss, item, sep)) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.push_back("");  // a trailing separator leaves an empty item
  return out;
}
}  // namespace

std::vector<double> parse_number_list(const std::string& text, const std::string& flag, const NumberListRules& rules) {
  std::vector<double> v;
  if (text.rfind("log:", 0) == 0) {
    const auto p = split(text.substr(4), ':');
    if (p.size() != 3) throw std::invalid_argument(flag + ": expected log:FROM:TO:COUNT, got '" + text + "'");
    const double a = strict_number(p[0], flag), b = strict_number(p[1], flag);
    const long n = strict_count(p[2], flag);
    if (!(a > 0) || !(b > 0)) throw std::invalid_argument(flag + ": log:FROM:TO:COUNT needs FROM > 0 and TO > 0");
    if (n < 1 || n > rules.max_count)
      throw std::invalid_argument(flag + ": COUNT must be in [1, " + std::to_string(rules.max_count) + "], got " + p[2]);
    for (long i = 0; i < n; ++i) v.push_back(n == 1 ? a : a * std::pow(b / a, double(i) / double(n - 1)));
    return v;
  }
  if (text.empty()) throw std::invalid_argument(flag + ": empty list");
  for (const auto& item : split(text, ',')) v.push_back(strict_number(item, flag));
  if (static_cast<long>(v.size()) > rules.max_count)
    throw std::invalid_argument(flag + ": more than " + std::to_string(rules.max_count) + " values");
  if (rules.positive)
    for (double x : v)
      if (!(x > 0)) throw std::invalid_argument(flag + ": values must be > 0");
  return v;
}

}  // namespace fl
