#pragma once
// The single non-finite check of the integration layer: every run loop (fl::run, fl::drive) stops
// a run whose state stops being finite, with the same message.
#include <cmath>
#include <span>
#include <string>

namespace fl {

inline bool all_finite(std::span<const double> y) {
  double s = 0;
  for (double v : y) s += v * 0;  // NaN or inf anywhere makes s NaN; one branch at the end
  return s == 0;
}

inline std::string non_finite_message(const std::string& where) {
  return "non-finite state " + where + " (dt too large for the contact stiffness?)";
}

}  // namespace fl
