#pragma once
// The one strict parser of number lists on both command lines (--I, --strain, --sweep-I):
//   "a,b,c"            the values as written;
//   "log:FROM:TO:N"    N values spaced evenly in log from FROM to TO (both > 0; N = 1: FROM).
// Every item must be a whole number literal ("1e-2x", "", "nan" are errors that quote the item);
// `flag` names the option in the messages.
#include <string>
#include <vector>

namespace fl {

struct NumberListRules {
  bool positive = true;  // every value > 0
  long max_count = 100000;
};

std::vector<double> parse_number_list(const std::string& text, const std::string& flag, const NumberListRules& rules = {});

}  // namespace fl
