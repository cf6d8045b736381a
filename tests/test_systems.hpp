#pragma once
// Reference problems with known solutions for the integration-layer tests and benchmark.
#include <cmath>
#include <vector>

#include "common/ode_system.hpp"

namespace fl::testing {

// q'' = -omega^2 q, y = [q, v]; exact q = cos(omega t) for q(0) = 1, v(0) = 0.
struct HarmonicOscillator : OdeSystem {
  double omega = 1.0;
  std::size_t size() const override { return 2; }
  std::size_t second_order_dof() const override { return 1; }
  void rhs(double, const double* y, double* f) override { f[0] = y[1]; f[1] = -omega * omega * y[0]; }
  double energy(const double* y) const { return 0.5 * y[1] * y[1] + 0.5 * omega * omega * y[0] * y[0]; }
};

// A ball falling under gravity g onto a floor at y = 0, bouncing with restitution e.
// y = [height, velocity]; event: height crosses zero downwards; impact: v -> -e v.
struct BouncingBall : OdeSystem {
  double g = 1.0, e = 0.8;
  std::vector<double> impact_t, impact_v;
  std::size_t size() const override { return 2; }
  std::size_t second_order_dof() const override { return 1; }
  void rhs(double, const double* y, double* f) override { f[0] = y[1]; f[1] = -g; }
  std::size_t num_events() const override { return 1; }
  void events(double, const double* y, double* gv) override { gv[0] = y[0]; }
  int event_direction(std::size_t) const override { return -1; }
  EventAction on_event(double t, double* y, std::span<const int>) override {
    impact_t.push_back(t);
    impact_v.push_back(y[1]);
    y[0] = 0.0;
    y[1] = -e * y[1];
    return EventAction::Continue;
  }
  // Analytic k-th impact (k = 0, 1, ...) for a drop from rest at height h0 at t = 0.
  static void analytic(double g, double e, double h0, int k, double& t, double& v) {
    const double v1 = std::sqrt(2 * g * h0);
    t = std::sqrt(2 * h0 / g);
    for (int j = 1; j <= k; ++j) t += 2 * std::pow(e, j) * v1 / g;
    v = -std::pow(e, k) * v1;
  }
};

}  // namespace fl::testing
