#pragma once
// One slider experiment: configuration -> summary (spec, "Quantities the model exists to show").
#include <string>
#include <vector>

#include "common/integrator.hpp"
#include "profile.hpp"
#include "slider_params.hpp"

namespace fl::slider {

struct RunConfig {
  ProfileSpec profile;
  SliderParams params;       // eta is set from `damping` by prepare()
  double damping = 1.0;      // zeta_s = eta / (M omega0), omega0 = sqrt(W / (M lambda))
  double I_s = -1;           // if > 0, sets V = I_s lambda / sqrt(M H / W)
  std::string method = "event";  // event | soft
  IntegratorOptions integ;   // method name: integrator
  bool dt_given = false;     // soft method: otherwise dt = contact period / 50
  int periods = 20;
  int transient = 2;         // periods discarded before averaging
  double stiffness = 1e4;    // soft: kappa_s = k H / W
  double contact_damping = 1.0;  // soft: zeta_n
  bool clamp = false;        // soft: clamp contact forces at zero
  std::string timeseries;    // CSV file, empty: none
  int samples_per_period = 200;
  double max_time = 0;       // force drive: give up after this time (0: automatic)
};

struct ModeFractions { double pushed = 0, surface = 0, flight = 0, rest = 0; };

struct RunSummary {
  std::string output_error;  // an output that could not be written (the result is still reported; exit non-zero)
  // echo of the configuration
  std::string profile, drive, method, integrator;
  double H = 0, lambda = 0, V = 0, I_s = 0, damping = 0, friction = 0, restitution = 0, M = 0, W = 0, F = 0;
  int periods = 0, transient = 0;
  // results (NaN where they do not apply)
  double mu_S = 0, psi_deg = 0, phi_deg = 0;   // static: max slope, dilatancy angle, static angle
  double x_S = 0;
  double mu_D = 0, mu_D_stderr = 0;
  double height_drift = 0, mean_height = 0;
  double delta_e = 0, delta_e_norm = 0;
  double energy_residual = 0;                   // relative to the drive work
  double impact_loss_fraction = 0;              // of the drive work over the run
  double mean_velocity = 0;                     // force drive
  bool arrested = false;
  double x_final = 0;
  ModeFractions fractions;
  double takeoffs_per_period = 0;
  long steps = 0, rhs_evals = 0, events = 0;
  double stiffness = 0, dt = 0;                 // soft method
  double wall_s = 0;
  std::vector<double> mu_per_period;
};

// Fill derived parameters (eta, V), validate; throws std::invalid_argument with a clear message.
void prepare(RunConfig& cfg, const Profile& prof);
RunSummary run_experiment(RunConfig cfg);

}  // namespace fl::slider
