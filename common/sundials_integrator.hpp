#pragma once
// One adapter for SUNDIALS 6.4: CVODE (Adams with fixed-point iteration, or BDF with a dense
// Newton solver) and ARKODE's explicit Runge-Kutta stepper (ERKStep). Tolerances, statistics and
// root finding (with directions) are forwarded; reset() re-initialises after an event.
#include <memory>
#include <vector>

#include "integrator.hpp"

namespace fl {

class SundialsIntegrator final : public Integrator {
public:
  enum class Kind { CvodeAdams, CvodeBdf, ArkodeErk };
  SundialsIntegrator(Kind kind, const IntegratorOptions& opt);
  ~SundialsIntegrator() override;
  SundialsIntegrator(const SundialsIntegrator&) = delete;
  SundialsIntegrator& operator=(const SundialsIntegrator&) = delete;

  std::string name() const override;
  void reset(OdeSystem& sys, double t0, const double* y0) override;
  AdvanceStatus advance(double t_out, double& t, double* y) override;
  void set_horizon(double t_end) override { horizon_ = t_end; }

  struct Impl;  // SUNDIALS handles (public for the C callbacks in the .cpp)

private:
  void harvest_stats();
  Kind kind_;
  IntegratorOptions opt_;
  std::unique_ptr<Impl> impl_;
  IntegratorStats base_;  // counters of earlier (re-initialised) segments
  double horizon_ = 0;    // 0 or non-finite: unknown
  // The solver steps in one-step mode and interpolates to output times; a root found past the
  // current output time is kept until the run reaches it.
  double t_internal_ = 0;
  bool pending_root_ = false;
  double t_root_ = 0;
  std::vector<double> y_root_;
  std::vector<int> fired_root_;
};

}  // namespace fl
