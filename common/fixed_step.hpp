#pragma once
// Fixed-step integrators: velocity Verlet (symplectic, 2nd order; the 3D engine's scheme) and
// classic Runge-Kutta 4. Events are located by re-stepping from the start of the step with a
// fraction theta*dt of the step and solving g(theta) = 0 to event_tol (Illinois), so the state at
// the event is a genuine solution of the scheme, as accurate as a full step.
#include <vector>

#include "integrator.hpp"

namespace fl {

class FixedStepIntegrator : public Integrator {
public:
  explicit FixedStepIntegrator(const IntegratorOptions& opt);
  void reset(OdeSystem& sys, double t0, const double* y0) override;
  AdvanceStatus advance(double t_out, double& t, double* y) override;
  double fixed_step() const override { return dt_; }

protected:
  // One step of length h from (t, y) to y_out; may use the cached derivative f0_ at (t, y).
  virtual void step(double t, const double* y, double h, double* y_out) = 0;
  virtual void on_reset() {}
  // Called after a step is accepted, with the new state (FSAL caches refresh here).
  virtual void accepted() { f0_valid_ = false; }

  OdeSystem* sys_ = nullptr;
  std::size_t n_ = 0;
  double dt_, event_tol_;
  double t_ = 0;
  std::vector<double> y_, ytry_, yev_, g0_, g1_, gtmp_, f0_;
  std::vector<int> dir_;
  bool f0_valid_ = false;
  // Left end of the event bracket in the current step: after a restart at a root, the first step
  // brackets from theta = 1e-3 (the root just handled is not found again; SUNDIALS does likewise).
  double theta_lo_ = 0;
};

// Velocity Verlet for y = [q, v, aux]: the shared scheme of velocity_verlet.hpp (the one the bead
// pack runs) on a flat OdeSystem. One force evaluation per step (the force at the end is reused at
// the next start).
class VelocityVerlet final : public FixedStepIntegrator {
public:
  using FixedStepIntegrator::FixedStepIntegrator;
  std::string name() const override { return "verlet"; }

private:
  void step(double t, const double* y, double h, double* y_out) override;
  void on_reset() override;
  void accepted() override;
  std::vector<double> f1_;  // derivative at the end of the last trial step
  std::vector<double> vh_;  // half-step velocities (scratch)
};

class RungeKutta4 final : public FixedStepIntegrator {
public:
  using FixedStepIntegrator::FixedStepIntegrator;
  std::string name() const override { return "rk4"; }

private:
  void step(double t, const double* y, double h, double* y_out) override;
  void on_reset() override;
  std::vector<double> k1_, k2_, k3_, k4_, tmp_;
};

}  // namespace fl
