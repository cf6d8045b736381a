#pragma once
// The run loop: integrate a system with stopping rules (end time, step count, event count, a
// predicate such as "equilibrium reached") and observers that sample at their own interval.
// A run with no observers and no predicate goes straight to t_end: nothing is sampled or stored.
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "integrator.hpp"

namespace fl {

struct Observer {
  double interval = 0;  // > 0: sample at t0, t0 + interval, ...
  std::function<void(double t, const double* y)> sample;
};

struct StopRules {
  double t_end = std::numeric_limits<double>::infinity();
  long max_steps = 0;    // 0: unlimited (integrator steps)
  long max_events = 0;   // 0: unlimited
  std::function<bool(double t, const double* y)> until;  // stop when true ...
  double until_interval = 0;                               // ... checked every until_interval (> 0)
};

enum class StopReason { EndTime, MaxSteps, MaxEvents, EventStop, Predicate, Failure, Interrupted };  // Interrupted: SIGINT/SIGTERM (interrupt.hpp)
const char* to_string(StopReason r);

struct RunResult {
  double t = 0;
  StopReason reason = StopReason::EndTime;
  std::string message;  // integrator error text on Failure
  long events = 0;
  IntegratorStats stats;
};

// Integrates from (t, y) in place. The integrator is reset() at the start and after each event.
RunResult run(OdeSystem& sys, Integrator& integ, double& t, std::vector<double>& y,
              const StopRules& stop, std::span<Observer> observers = {});

}  // namespace fl
