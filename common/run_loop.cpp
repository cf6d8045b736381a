#include "run_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "interrupt.hpp"

namespace fl {

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::EndTime: return "end time";
    case StopReason::MaxSteps: return "step limit";
    case StopReason::MaxEvents: return "event limit";
    case StopReason::EventStop: return "event";
    case StopReason::Predicate: return "stop condition";
    case StopReason::Interrupted: return "interrupted";
    default: return "failure";
  }
}

RunResult run(OdeSystem& sys, Integrator& integ, double& t, std::vector<double>& y,
              const StopRules& stop, std::span<Observer> observers) {
  if (y.size() != sys.size()) throw std::invalid_argument("run: state size does not match the system");
  if (stop.until && !(stop.until_interval > 0)) throw std::invalid_argument("run: until_interval must be > 0");
  const bool bounded = std::isfinite(stop.t_end) || stop.max_steps > 0 || stop.max_events > 0 || stop.until;
  if (!bounded) throw std::invalid_argument("run: no stopping rule (t_end, max_steps, max_events or until)");
  const double t0 = t;
  std::vector<long> k_obs(observers.size(), 0);
  for (auto& o : observers)
    if (!(o.interval > 0)) throw std::invalid_argument("run: observer interval must be > 0");
  long k_until = 1;
  RunResult res;
  integ.set_horizon(stop.t_end);
  integ.reset(sys, t, y.data());
  for (std::size_t i = 0; i < observers.size(); ++i) { observers[i].sample(t, y.data()); k_obs[i] = 1; }
  const double dt_fixed = integ.fixed_step();
  for (;;) {
    double target = stop.t_end;
    for (std::size_t i = 0; i < observers.size(); ++i)
      target = std::min(target, t0 + k_obs[i] * observers[i].interval);
    if (stop.until) target = std::min(target, t0 + k_until * stop.until_interval);
    if (stop.max_steps > 0 && dt_fixed > 0)
      target = std::min(target, t + (stop.max_steps - integ.stats().steps) * dt_fixed);
    if (!std::isfinite(target)) {
      // only step/event limits: advance in chunks
      target = t + (dt_fixed > 0 ? 1000 * dt_fixed : 1.0);
    }
    AdvanceStatus st = integ.advance(target, t, y.data());
    res.stats = integ.stats();
    if (st == AdvanceStatus::Failure) {
      res.reason = StopReason::Failure;
      res.message = integ.error_message();
      break;
    }
    if (st == AdvanceStatus::Event) {
      ++res.events;
      EventAction a = sys.on_event(t, y.data(), integ.fired());
      if (a == EventAction::Stop) { res.reason = StopReason::EventStop; break; }
      integ.reset(sys, t, y.data());
      if (stop.max_events > 0 && res.events >= stop.max_events) { res.reason = StopReason::MaxEvents; break; }
      continue;
    }
    const double eps = 1e-12 * std::max(1.0, std::abs(t));
    for (std::size_t i = 0; i < observers.size(); ++i) {
      if (t0 + k_obs[i] * observers[i].interval <= t + eps) {
        observers[i].sample(t, y.data());
        ++k_obs[i];
      }
    }
    if (stop.until && t0 + k_until * stop.until_interval <= t + eps) {
      ++k_until;
      if (stop.until(t, y.data())) { res.reason = StopReason::Predicate; break; }
    }
    if (t >= stop.t_end - eps) { res.reason = StopReason::EndTime; break; }
    if (interrupt_signal()) { res.reason = StopReason::Interrupted; break; }
    if (stop.max_steps > 0 && integ.stats().steps >= stop.max_steps) { res.reason = StopReason::MaxSteps; break; }
  }
  res.t = t;
  res.stats = integ.stats();
  return res;
}

}  // namespace fl
