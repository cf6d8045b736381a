#pragma once
// The solver side: one interface for fixed-step (velocity Verlet, RK4) and adaptive SUNDIALS
// (CVODE Adams/BDF, ARKODE ERK) integrators. advance() integrates towards t_out and stops early at
// the first located event; the run loop (run_loop.hpp) then calls the system's on_event and
// reset()s the integrator, which restarts cleanly from the modified state.
#include <memory>
#include <string>
#include <vector>

#include "ode_system.hpp"

namespace fl {

struct IntegratorStats {
  long steps = 0;
  long rhs_evals = 0;
  long error_test_failures = 0;
  long nonlinear_failures = 0;
  long event_evals = 0;  // evaluations of the event functions
  long restarts = 0;     // resets after events
};

enum class AdvanceStatus { ReachedTime, Event, Failure };

struct IntegratorOptions {
  std::string method = "cvode-bdf";  // verlet | rk4 | cvode-adams | cvode-bdf | arkode-erk
  double dt = 1e-3;                  // fixed-step methods
  double rtol = 1e-8, atol = 1e-10;  // adaptive methods
  double event_tol = 1e-12;          // absolute time tolerance of event location (fixed-step)
  double max_step = 0;               // adaptive: 0 = unlimited
  long max_internal_steps = 1000000; // adaptive: per advance() call
};

class Integrator {
public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  // (Re)start from (t0, y0): after construction and after every event that changed the state.
  virtual void reset(OdeSystem& sys, double t0, const double* y0) = 0;
  // Integrate to t_out (or to the first event before it). On return t and y hold the state reached.
  virtual AdvanceStatus advance(double t_out, double& t, double* y) = 0;
  // Indices of the events that fired at the last AdvanceStatus::Event.
  const std::vector<int>& fired() const { return fired_; }
  const IntegratorStats& stats() const { return stats_; }
  const std::string& error_message() const { return error_; }
  // Fixed-step methods: the step; adaptive: 0.
  virtual double fixed_step() const { return 0.0; }
  // The run's end time, if known: adaptive methods size their first step from it rather than from
  // the first output time, so that sampling does not change the step sequence.
  virtual void set_horizon(double /*t_end*/) {}

protected:
  std::vector<int> fired_;
  IntegratorStats stats_;
  std::string error_;
};

// Names accepted by make_integrator (for --help texts and validation).
const std::vector<std::string>& integrator_names();
bool is_fixed_step(const std::string& method);
std::unique_ptr<Integrator> make_integrator(const IntegratorOptions& opt);

}  // namespace fl
