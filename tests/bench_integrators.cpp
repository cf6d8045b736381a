// Work-precision benchmark of the integration layer (docs/integration.md, work-precision diagram): for each integrator and a
// range of step sizes / tolerances, wall time, RHS evaluations and global error on
//   (a) the harmonic oscillator over 10 periods (error of the final state), and
//   (b) the bouncing ball, e = 0.8, 20 impacts (worst impact-time error).
// Usage: bench_integrators [out.csv]   (prints the table, writes CSV)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "common/integrator.hpp"
#include "common/io.hpp"
#include "common/run_loop.hpp"
#include "test_systems.hpp"

using namespace fl;
using clk = std::chrono::steady_clock;

namespace {
struct Sample { double err; long rhs; double wall; };

// Repeat one run until 50 ms have passed; wall = time per run. once() returns {error, rhs evals}.
template <class F>
Sample timed(F once) {
  Sample s{0, 0, 0};
  int reps = 0;
  auto t0 = clk::now();
  do {
    auto [err, rhs] = once();
    s.err = err;
    s.rhs = rhs;
    ++reps;
  } while (std::chrono::duration<double>(clk::now() - t0).count() < 0.05);
  s.wall = std::chrono::duration<double>(clk::now() - t0).count() / reps;
  return s;
}

Sample oscillator(const IntegratorOptions& opt) {
  const double T = 20 * M_PI;
  return timed([&] {
    fl::testing::HarmonicOscillator osc;
    auto integ = make_integrator(opt);
    std::vector<double> y{1, 0};
    double t = 0;
    StopRules stop; stop.t_end = T;
    RunResult r = run(osc, *integ, t, y, stop);
    return std::pair<double, long>{std::hypot(y[0] - std::cos(T), y[1] + std::sin(T)), r.stats.rhs_evals};
  });
}

Sample ball(const IntegratorOptions& opt) {
  return timed([&] {
    fl::testing::BouncingBall b;
    auto integ = make_integrator(opt);
    std::vector<double> y{1, 0};
    double t = 0;
    StopRules stop; stop.max_events = 20; stop.t_end = 100;
    RunResult r = run(b, *integ, t, y, stop);
    double worst = 0;
    for (int k = 0; k < (int)b.impact_t.size(); ++k) {
      double ta, va;
      fl::testing::BouncingBall::analytic(b.g, b.e, 1.0, k, ta, va);
      worst = std::max(worst, std::abs(b.impact_t[k] - ta));
    }
    return std::pair<double, long>{b.impact_t.size() == 20 ? worst : NAN, r.stats.rhs_evals};
  });
}
}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "work_precision.csv";
  CsvWriter csv(out, {{"problem", "0=oscillator,1=ball"}, {"method", "index"}, {"setting", "dt or rtol"},
                      {"wall", "s"}, {"rhs_evals", "1"}, {"error", "1"}});
  std::printf("%-12s %-12s %10s %12s %10s %12s\n", "problem", "method", "setting", "wall [s]", "rhs", "error");
  const auto& names = integrator_names();
  for (int prob = 0; prob < 2; ++prob) {
    for (std::size_t m = 0; m < names.size(); ++m) {
      IntegratorOptions opt;
      opt.method = names[m];
      std::vector<double> settings;
      if (is_fixed_step(names[m])) settings = {0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001, 0.0005};
      else settings = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11};
      for (double v : settings) {
        if (is_fixed_step(names[m])) opt.dt = v; else { opt.rtol = v; opt.atol = v * 1e-3; }
        opt.event_tol = 1e-13;
        Sample s = prob == 0 ? oscillator(opt) : ball(opt);
        std::printf("%-12s %-12s %10.1e %12.3e %10ld %12.3e\n", prob == 0 ? "oscillator" : "ball",
                    names[m].c_str(), v, s.wall, s.rhs, s.err);
        csv.row({double(prob), double(m), v, s.wall, double(s.rhs), s.err});
      }
    }
  }
  csv.close();
  std::printf("wrote %s (methods: 0=verlet 1=rk4 2=cvode-adams 3=cvode-bdf 4=arkode-erk)\n", out.c_str());
}
