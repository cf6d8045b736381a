#pragma once
// The step driver: advances a fixed-step system under stop rules and observers counted in steps -
// the fixed-step counterpart of run_loop.hpp (same StopReason, progress throttle and non-finite
// check). Procedures O, D and S of the bead pack run through it:
//   O: until(equilibrium) every check_interval steps, max_steps, a series observer;
//   D: a sample observer and a checkpoint observer, max_steps = the strain's steps;
//   S: until(equilibrium) at each tau, max_steps = the budget.
// Intervals are counted from `origin` (an absolute step count), so a resumed run samples at the
// same steps as the uninterrupted one.
#include <algorithm>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

#include "finite.hpp"
#include "interrupt.hpp"
#include "progress.hpp"
#include "run_loop.hpp"

namespace fl {

// What the driver needs of a system: run(n) advances n steps, steps() counts them, finite() says
// whether the state is still finite (called at the driver's ticks, never per step).
template <class S>
concept FixedStepper = requires(S& s, const S& cs, long n) {
  s.run(n);
  { cs.steps() } -> std::convertible_to<long>;
  { cs.finite() } -> std::convertible_to<bool>;
};

struct StepObserver {
  long every = 0;            // > 0: sample whenever (steps - origin) is a multiple of every
  bool at_origin = true;     // also at steps == origin (and at the drive's start if it is a multiple)
  std::function<void(long step)> sample;
};

struct StepRules {
  long origin = 0;           // step count intervals are counted from
  long max_steps = 0;        // stop after this many steps of this drive (0: no limit)
  long until_every = 0;      // > 0: check `until` whenever (steps - origin) is a multiple of it
  std::function<bool()> until;
  long finite_every = 100;   // non-finite check at least this often
  std::function<void()> progress;  // called at a tick when the throttle says a report is due
  double progress_seconds = 2.0;
};

struct DriveResult {
  StopReason reason = StopReason::MaxSteps;
  long steps = 0;            // steps taken in this drive
  std::string message;       // on Failure
};

namespace detail {
// The smallest multiple of every above k (k may be negative: a drive may start before its origin).
inline long next_multiple(long k, long every) { return k >= 0 ? (k / every + 1) * every : -((-k - 1) / every) * every; }
}  // namespace detail

namespace detail {
template <class S> const S& cs_of(const S& s) { return s; }
}  // namespace detail
using detail::cs_of;

template <FixedStepper S>
DriveResult drive(S& s, const StepRules& r, std::span<StepObserver> observers = {}) {
  if (r.max_steps <= 0 && !r.until) throw std::invalid_argument("drive: no stopping rule (max_steps or until)");
  if (r.until && r.until_every <= 0) throw std::invalid_argument("drive: until_every must be > 0");
  for (const auto& o : observers)
    if (o.every <= 0) throw std::invalid_argument("drive: observer interval must be > 0");
  const long start = s.steps();
  const long finite_every = std::max<long>(1, r.finite_every);
  ProgressThrottle throttle(r.progress_seconds);
  DriveResult res;
  auto observe = [&](long k) {  // k = steps - origin
    for (auto& o : observers)
      if (k % o.every == 0 && (k > 0 || o.at_origin)) o.sample(s.steps());
  };
  observe(start - r.origin);
  for (;;) {
    const long k = s.steps() - r.origin;
    const long done = s.steps() - start;
    if (r.max_steps > 0 && done >= r.max_steps) { res.reason = StopReason::MaxSteps; break; }
    long next = detail::next_multiple(k, finite_every);
    for (const auto& o : observers) next = std::min(next, detail::next_multiple(k, o.every));
    if (r.until) next = std::min(next, detail::next_multiple(k, r.until_every));
    if (r.max_steps > 0) next = std::min(next, k + (r.max_steps - done));
    s.run(next - k);
    const long kn = s.steps() - r.origin;
    if (!s.finite()) {
      res.reason = StopReason::Failure;
      res.message = non_finite_message("at step " + std::to_string(s.steps()));
      break;
    }
    // a stepper that can tell a blow-up before it turns non-finite (S::blowup(): empty when healthy)
    if constexpr (requires { { cs_of(s).blowup() } -> std::convertible_to<std::string>; }) {
      if (const std::string why = s.blowup(); !why.empty()) {
        res.reason = StopReason::Failure;
        res.message = "blow-up at step " + std::to_string(s.steps()) + ": " + why;
        break;
      }
    }
    observe(kn);
    if (r.until && kn % r.until_every == 0 && r.until()) { res.reason = StopReason::Predicate; break; }
    if (interrupt_signal()) { res.reason = StopReason::Interrupted; break; }  // the state is whole: the caller saves it
    if (r.progress && throttle.due()) r.progress();
  }
  res.steps = s.steps() - start;
  return res;
}

}  // namespace fl
