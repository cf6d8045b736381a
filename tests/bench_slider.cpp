// Slider work-precision benchmark (docs/slider.md, work-precision): mu_D at I_s = 1e-2, sine, 50
// periods, for each method and integrator over a range of tolerances / steps, against a tight
// reference (event method, ARKODE ERK, rtol = 1e-13). Prints the table and writes CSV.
// Usage: slider_bench [out.csv]
#include <cmath>
#include <cstdio>
#include <string>

#include "common/io.hpp"
#include "slider/slider_run.hpp"

using namespace fl;
using namespace fl::slider;

namespace {
RunConfig base() {
  RunConfig c;
  c.profile.kind = "sine";
  c.params.drive = Drive::Piston;
  c.I_s = 1e-2;
  c.damping = 1.0;
  c.periods = 50;
  c.transient = 2;
  return c;
}
double best_wall(RunConfig c, double* mu, long* rhs) {
  double w = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    RunSummary s = run_experiment(c);
    w = std::min(w, s.wall_s);
    *mu = s.mu_D;
    *rhs = s.rhs_evals;
  }
  return w;
}
}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "slider_work_precision.csv";
  RunConfig ref = base();
  ref.integ.method = "arkode-erk";
  ref.integ.rtol = 1e-13;
  ref.integ.atol = 1e-15;
  const double mu_ref = run_experiment(ref).mu_D;
  std::printf("reference mu_D = %.15f (event method, arkode-erk, rtol 1e-13)\n", mu_ref);
  CsvWriter csv(out, {{"series", "index"}, {"setting", "rtol, dt or kappa_s"}, {"wall", "s"}, {"rhs_evals", "1"},
                      {"rel_error", "1"}});
  const char* series[] = {"event/cvode-adams", "event/cvode-bdf", "event/arkode-erk", "event/rk4",
                          "soft/verlet (dt=Tc/50)", "soft/rk4 (dt=Tc/50)"};
  std::printf("%-24s %10s %10s %10s %12s\n", "method", "setting", "wall [s]", "rhs", "rel. error");
  for (int sidx = 0; sidx < 6; ++sidx) {
    std::vector<double> settings;
    if (sidx <= 2) settings = {1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
    else if (sidx == 3) settings = {0.2, 0.1, 0.05, 0.02, 0.01};
    else settings = {1e2, 1e3, 1e4, 1e5};
    for (double v : settings) {
      RunConfig c = base();
      if (sidx <= 2) {
        c.integ.method = sidx == 0 ? "cvode-adams" : sidx == 1 ? "cvode-bdf" : "arkode-erk";
        c.integ.rtol = v;
        c.integ.atol = v * 1e-2;
      } else if (sidx == 3) {
        c.integ.method = "rk4";
        c.integ.dt = v;
        c.dt_given = true;
      } else {
        c.method = "soft";
        c.integ.method = sidx == 4 ? "verlet" : "rk4";
        c.stiffness = v;
      }
      double mu;
      long rhs;
      double w;
      try {
        w = best_wall(c, &mu, &rhs);
      } catch (const std::exception& e) {
        std::printf("%-24s %10.1e  failed: %s\n", series[sidx], v, e.what());
        continue;
      }
      const double err = std::abs(mu - mu_ref) / mu_ref;
      std::printf("%-24s %10.1e %10.4f %10ld %12.3e\n", series[sidx], v, w, rhs, err);
      csv.row({double(sidx), v, w, double(rhs), err});
    }
  }
  csv.close();
  std::printf("wrote %s\n", out.c_str());
}
