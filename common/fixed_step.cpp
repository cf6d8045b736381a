#include "fixed_step.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "finite.hpp"
#include "root_bracket.hpp"
#include "velocity_verlet.hpp"

namespace fl {

FixedStepIntegrator::FixedStepIntegrator(const IntegratorOptions& opt)
    : dt_(opt.dt), event_tol_(opt.event_tol) {
  if (!(dt_ > 0) || !std::isfinite(dt_)) throw std::invalid_argument("fixed-step integrator: --dt must be > 0 and finite");
  if (!(event_tol_ > 0)) throw std::invalid_argument("fixed-step integrator: event_tol must be > 0");
}

void FixedStepIntegrator::reset(OdeSystem& sys, double t0, const double* y0) {
  if (sys_) ++stats_.restarts;
  sys_ = &sys;
  n_ = sys.size();
  t_ = t0;
  y_.assign(y0, y0 + n_);
  ytry_.resize(n_);
  yev_.resize(n_);
  f0_.resize(n_);
  std::size_t m = sys.num_events();
  g0_.resize(m); g1_.resize(m); gtmp_.resize(m);
  dir_.resize(m);
  for (std::size_t i = 0; i < m; ++i) dir_[i] = sys.event_direction(i);
  sys.rhs(t_, y_.data(), f0_.data());
  ++stats_.rhs_evals;
  f0_valid_ = true;
  on_reset();
  theta_lo_ = 0;
  if (m) {
    sys.events(t_, y_.data(), g0_.data());
    ++stats_.event_evals;
    if (stats_.restarts > 0) {
      // probe the sign of g just after the restart point
      theta_lo_ = 1e-3;
      step(t_, y_.data(), theta_lo_ * dt_, yev_.data());
      sys.events(t_ + theta_lo_ * dt_, yev_.data(), g0_.data());
      ++stats_.event_evals;
    }
  }
}

static bool crossed(double ga, double gb, int dir) {
  if (dir >= 0 && ga < 0 && gb >= 0) return true;
  if (dir <= 0 && ga > 0 && gb <= 0) return true;
  return false;
}

AdvanceStatus FixedStepIntegrator::advance(double t_out, double& t, double* y) {
  fired_.clear();
  const std::size_t m = g0_.size();
  // The last step is shortened to land on t_out exactly; "tiny" avoids a useless sliver step.
  const double tiny = 1e-12 * std::max(1.0, std::abs(t_out));
  while (t_ < t_out - tiny) {
    double h = std::min(dt_, t_out - t_);
    if (t_out - (t_ + h) < tiny) h = t_out - t_;
    const double lo = theta_lo_ * dt_ < h ? theta_lo_ * dt_ / h : 0.0;
    step(t_, y_.data(), h, ytry_.data());
    ++stats_.steps;
    if (!all_finite(ytry_)) {
      error_ = non_finite_message("after a step at t = " + std::to_string(t_));
      t = t_; std::copy(y_.begin(), y_.end(), y);
      return AdvanceStatus::Failure;
    }
    if (m) {
      sys_->events(t_ + h, ytry_.data(), g1_.data());
      ++stats_.event_evals;
      double theta_min = 2.0;
      for (std::size_t i = 0; i < m; ++i) {
        if (!crossed(g0_[i], g1_[i], dir_[i])) continue;
        // g_i along the trial step of length theta*h from the step start.
        auto gi = [&](double theta) {
          step(t_, y_.data(), theta * h, yev_.data());
          sys_->events(t_ + theta * h, yev_.data(), gtmp_.data());
          ++stats_.event_evals;
          return gtmp_[i];
        };
        Bracket b = illinois(gi, lo, 1.0, g0_[i], g1_[i], event_tol_ / h);
        theta_min = std::min(theta_min, b.hi);
      }
      if (theta_min <= 1.0) {
        step(t_, y_.data(), theta_min * h, yev_.data());
        sys_->events(t_ + theta_min * h, yev_.data(), gtmp_.data());
        ++stats_.event_evals;
        for (std::size_t i = 0; i < m; ++i)
          if (crossed(g0_[i], gtmp_[i], dir_[i])) fired_.push_back(static_cast<int>(i));
        if (fired_.empty()) {
          // root found at the bracket edge with g exactly on the boundary: report the earliest
          for (std::size_t i = 0; i < m; ++i)
            if (crossed(g0_[i], g1_[i], dir_[i])) { fired_.push_back(static_cast<int>(i)); break; }
        }
        t_ += theta_min * h;
        y_ = yev_;
        f0_valid_ = false;
        t = t_; std::copy(y_.begin(), y_.end(), y);
        return AdvanceStatus::Event;
      }
      g0_.swap(g1_);
    }
    theta_lo_ = 0;
    t_ += h;
    y_.swap(ytry_);
    accepted();
  }
  t = t_;
  std::copy(y_.begin(), y_.end(), y);
  return AdvanceStatus::ReachedTime;
}

// ---------------------------------------------------------------- velocity Verlet
void VelocityVerlet::on_reset() {
  if (sys_->second_order_dof() == 0 || 2 * sys_->second_order_dof() > n_)
    throw std::invalid_argument("velocity Verlet needs a second-order system (q, v, aux)");
  f1_.resize(n_);
  vh_.resize(sys_->second_order_dof());
}

namespace {
// An OdeSystem y = [q (d), v (d), aux] seen as a mechanical system for the shared scheme
// (velocity_verlet.hpp); auxiliary components (energy accumulators) by the trapezoidal rule.
struct FlatMechanicalSystem {
  OdeSystem& sys;
  double t;
  const double* y;        // state at the step start
  const double* f0;       // derivative at the step start
  double* yo;             // state at the end (holds v~ between kick_drift and kick)
  double* f1;             // derivative at the end
  double* vh;             // v_half (scratch, d)
  std::size_t d, n;
  double h = 0;
  void kick_drift(double hh) {
    h = hh;
    const double* a0 = f0 + d;
    for (std::size_t k = 0; k < d; ++k) {
      vh[k] = y[d + k] + 0.5 * h * a0[k];
      yo[k] = y[k] + h * vh[k];
      yo[d + k] = vh[k] + 0.5 * h * a0[k];  // predictor v~ for velocity-dependent forces
    }
    for (std::size_t k = 2 * d; k < n; ++k) yo[k] = y[k];
  }
  void forces() { sys.rhs(t + h, yo, f1); }
  void kick(double hh) {
    // v' = v_half + h/2 a', written as v + h/2 (a + a') (the same value; the historical rounding)
    for (std::size_t k = 0; k < d; ++k) yo[d + k] = y[d + k] + 0.5 * hh * (f0[d + k] + f1[d + k]);
    for (std::size_t k = 2 * d; k < n; ++k) yo[k] = y[k] + 0.5 * hh * (f0[k] + f1[k]);
  }
};
}  // namespace

void VelocityVerlet::step(double t, const double* y, double h, double* y_out) {
  if (!f0_valid_) { sys_->rhs(t, y, f0_.data()); ++stats_.rhs_evals; f0_valid_ = true; }
  const std::size_t d = sys_->second_order_dof();
  FlatMechanicalSystem m{*sys_, t, y, f0_.data(), y_out, f1_.data(), vh_.data(), d, n_};
  velocity_verlet_step(m, h);
  ++stats_.rhs_evals;
}

void VelocityVerlet::accepted() { f0_.swap(f1_); f0_valid_ = true; }

// ---------------------------------------------------------------- RK4
void RungeKutta4::on_reset() {
  k1_.resize(n_); k2_.resize(n_); k3_.resize(n_); k4_.resize(n_); tmp_.resize(n_);
}

void RungeKutta4::step(double t, const double* y, double h, double* y_out) {
  if (!f0_valid_) { sys_->rhs(t, y, f0_.data()); ++stats_.rhs_evals; f0_valid_ = true; }
  const double* k1 = f0_.data();
  for (std::size_t k = 0; k < n_; ++k) tmp_[k] = y[k] + 0.5 * h * k1[k];
  sys_->rhs(t + 0.5 * h, tmp_.data(), k2_.data());
  for (std::size_t k = 0; k < n_; ++k) tmp_[k] = y[k] + 0.5 * h * k2_[k];
  sys_->rhs(t + 0.5 * h, tmp_.data(), k3_.data());
  for (std::size_t k = 0; k < n_; ++k) tmp_[k] = y[k] + h * k3_[k];
  sys_->rhs(t + h, tmp_.data(), k4_.data());
  stats_.rhs_evals += 3;
  for (std::size_t k = 0; k < n_; ++k)
    y_out[k] = y[k] + h / 6.0 * (k1[k] + 2 * k2_[k] + 2 * k3_[k] + k4_[k]);
}

}  // namespace fl
