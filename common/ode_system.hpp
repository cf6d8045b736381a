#pragma once
// The problem side of the integration layer (SUNDIALS' separation of problem from solver):
// a system supplies its state size, the right-hand side y' = f(t, y), optional event functions
// g_i(t, y) whose roots (with a direction) are located by every integrator, and the callback
// that acts on an event (impact, take-off, mode change) before the integrator restarts.
#include <cstddef>
#include <span>

namespace fl {

enum class EventAction { Continue, Stop };

class OdeSystem {
public:
  virtual ~OdeSystem() = default;

  virtual std::size_t size() const = 0;
  virtual void rhs(double t, const double* y, double* ydot) = 0;

  // Mechanical structure for velocity Verlet: y = [q (n), v (n), aux (rest)], with q' = v and
  // v' = a(t, q, v). Auxiliary components (energy accumulators, ...) are integrated by the
  // trapezoidal rule. n = 0 means "no such structure" (Verlet refuses the system).
  virtual std::size_t second_order_dof() const { return 0; }

  // Events: g_i(t, y) = 0. direction(i) = +1: only upward crossings, -1: only downward, 0: both.
  // The count may change after on_event (a mode change); integrators re-query it on reset.
  virtual std::size_t num_events() const { return 0; }
  virtual void events(double /*t*/, const double* /*y*/, double* /*g*/) {}
  virtual int event_direction(std::size_t /*i*/) const { return 0; }
  // Called at a located root with the indices that fired; may change y and the system's mode.
  virtual EventAction on_event(double /*t*/, double* /*y*/, std::span<const int> /*fired*/) {
    return EventAction::Stop;
  }
};

}  // namespace fl
