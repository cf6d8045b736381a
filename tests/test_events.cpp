// Event location with every integrator: the bouncing ball (docs/integration.md).
#include <catch2/catch.hpp>
#include <cmath>

#include "common/integrator.hpp"
#include "common/run_loop.hpp"
#include "test_systems.hpp"

using namespace fl;
using fl::testing::BouncingBall;

TEST_CASE("bouncing ball: 20 impact times and velocities match the analytic sequence to 1e-8") {
  for (const std::string& method : integrator_names()) {
    BouncingBall ball;
    ball.e = 0.8;
    IntegratorOptions opt;
    opt.method = method; opt.dt = 1e-2; opt.rtol = 1e-12; opt.atol = 1e-14; opt.event_tol = 1e-13;
    auto integ = make_integrator(opt);
    std::vector<double> y{1.0, 0.0};
    double t = 0;
    StopRules stop; stop.max_events = 20; stop.t_end = 100;
    RunResult r = run(ball, *integ, t, y, stop);
    INFO(method);
    REQUIRE(r.reason == StopReason::MaxEvents);
    REQUIRE(ball.impact_t.size() == 20);
    double worst_t = 0, worst_v = 0;
    for (int k = 0; k < 20; ++k) {
      double ta, va;
      BouncingBall::analytic(ball.g, ball.e, 1.0, k, ta, va);
      worst_t = std::max(worst_t, std::abs(ball.impact_t[k] - ta));
      worst_v = std::max(worst_v, std::abs(ball.impact_v[k] - va));
    }
    INFO("worst time error " << worst_t << ", worst velocity error " << worst_v);
    CHECK(worst_t < 1e-8);
    CHECK(worst_v < 1e-8);
  }
}

TEST_CASE("an event callback returning Stop ends the run at the event") {
  struct StopAtFloor : fl::testing::BouncingBall {
    EventAction on_event(double t, double* y, std::span<const int> f) override {
      BouncingBall::on_event(t, y, f);
      return EventAction::Stop;
    }
  } ball;
  for (const std::string& method : integrator_names()) {
    ball.impact_t.clear();
    IntegratorOptions opt; opt.method = method; opt.dt = 1e-2; opt.rtol = 1e-10; opt.atol = 1e-12;
    auto integ = make_integrator(opt);
    std::vector<double> y{0.5, 0.0};
    double t = 0;
    StopRules stop; stop.t_end = 10;
    RunResult r = run(ball, *integ, t, y, stop);
    CHECK(r.reason == StopReason::EventStop);
    CHECK(t == Approx(1.0).margin(1e-8));  // sqrt(2 * 0.5 / 1)
  }
}
