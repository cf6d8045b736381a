#pragma once
// The one progress throttle of both programs: a long run reports about every `seconds` of wall
// time, whatever its step rate, and never from the hot loop.
#include <chrono>

namespace fl {

class ProgressThrottle {
public:
  explicit ProgressThrottle(double seconds = 2.0) : period_(seconds), last_(clock::now()), start_(last_) {}
  // True (and restarts the period) when a report is due.
  bool due() {
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last_).count() < period_) return false;
    last_ = now;
    return true;
  }
  double elapsed() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

private:
  using clock = std::chrono::steady_clock;
  double period_;
  clock::time_point last_, start_;
};

}  // namespace fl
