#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace fl::slider {

json to_json(const RunSummary& s) {
  json j;
  j["profile"] = s.profile;
  j["H"] = s.H;
  j["lambda"] = s.lambda;
  j["drive"] = s.drive;
  j["V"] = number_or_null(s.V);
  j["I_s"] = number_or_null(s.I_s);
  j["F"] = number_or_null(s.F);
  j["mass"] = s.M;
  j["weight"] = s.W;
  j["damping"] = s.damping;
  j["friction"] = s.friction;
  j["restitution"] = s.restitution;
  j["mu_S"] = number_or_null(s.mu_S);
  j["psi_deg"] = number_or_null(s.psi_deg);
  j["phi_deg"] = number_or_null(s.phi_deg);
  j["mu_D"] = number_or_null(s.mu_D);
  j["mu_D_stderr"] = number_or_null(s.mu_D_stderr);
  j["height_drift"] = number_or_null(s.height_drift);
  j["mean_height"] = number_or_null(s.mean_height);
  j["delta_e"] = number_or_null(s.delta_e);
  j["delta_e_norm"] = number_or_null(s.delta_e_norm);
  j["energy_residual"] = number_or_null(s.energy_residual);
  j["impact_loss_fraction"] = number_or_null(s.impact_loss_fraction);
  j["arrested"] = s.drive == "force" ? json(s.arrested) : json(nullptr);
  j["mean_velocity"] = number_or_null(s.mean_velocity);
  j["fraction_pushed"] = number_or_null(s.fractions.pushed);
  j["fraction_surface"] = number_or_null(s.fractions.surface);
  j["fraction_flight"] = number_or_null(s.fractions.flight);
  j["fraction_rest"] = number_or_null(s.fractions.rest);
  j["takeoffs_per_period"] = number_or_null(s.takeoffs_per_period);
  j["periods"] = s.periods;
  j["transient"] = s.transient;
  j["method"] = s.method;
  j["integrator"] = s.integrator;
  j["stiffness"] = number_or_null(s.stiffness);
  j["dt"] = number_or_null(s.dt);
  j["steps"] = s.steps;
  j["rhs_evals"] = s.rhs_evals;
  j["events"] = s.events;
  j["wall_s"] = s.wall_s;
  return j;
}

void print_human(const RunSummary& s) {
  std::printf("slider: %s profile, H = %g, lambda = %g (H/lambda = %.6g), drive = %s, method = %s (%s)\n",
              s.profile.c_str(), s.H, s.lambda, s.H / s.lambda, s.drive.c_str(), s.method.c_str(), s.integrator.c_str());
  std::printf("  static friction  mu_S = max slope = %.10g  (psi = %.4g deg", s.mu_S, s.psi_deg);
  if (s.friction > 0) std::printf(", with mu0 = %g: phi = phi0 + psi = %.4g deg", s.friction, s.phi_deg);
  std::printf(")\n");
  if (s.drive == "piston") {
    std::printf("  piston V = %.6g, I_s = %.4g, damping zeta_s = %g, %d periods (%d discarded)\n", s.V, s.I_s,
                s.damping, s.periods, s.transient);
    std::printf("  dynamic friction mu_D = %.10g +- %.2g   (H/lambda = %.6g, mu_D/(H/lambda) = %.6f)\n", s.mu_D,
                s.mu_D_stderr, s.H / s.lambda, s.mu_D / (s.H / s.lambda));
    std::printf("  no dilatancy: mean height drift <y'>/V = %.3g, mean height = %.4g\n", s.height_drift, s.mean_height);
    std::printf("  fluctuation energy delta_e = %.4g = %.4g M V^2\n", s.delta_e, s.delta_e_norm);
    if (std::isfinite(s.fractions.pushed))
      std::printf("  time fractions: pushed %.3f, ahead on surface %.3f, flight %.3f, rest %.3f; take-offs/period %.3g\n",
                  s.fractions.pushed, s.fractions.surface, s.fractions.flight, s.fractions.rest, s.takeoffs_per_period);
    std::printf("  energy: impact losses %.3g of the piston work, residual %.2e (relative)\n", s.impact_loss_fraction,
                s.energy_residual);
  } else if (s.drive == "force") {
    std::printf("  force F = %g (F/W = %.6g): %s", s.F, s.F / s.W, s.arrested ? "arrested" : "slides");
    if (!s.arrested) std::printf(", mean velocity %.6g", s.mean_velocity);
    std::printf(" (final x = %.6g)\n", s.x_final);
  } else {
    std::printf("  quasistatic path: F/W = h'(x) from the lowest point up to S at x = %.6g; dilatancy angle psi = %.4g deg\n",
                s.x_S, s.psi_deg);
  }
  if (s.drive != "static")
    std::printf("  cost: %ld steps, %ld RHS evaluations, %ld events, %.3f s\n", s.steps, s.rhs_evals, s.events, s.wall_s);
}

int report_sweep(const std::vector<SweepPoint>& points, bool json_out, const std::string& sweep_out) {
  std::unique_ptr<CsvWriter> csv;
  if (!sweep_out.empty())
    csv = std::make_unique<CsvWriter>(sweep_out, std::vector<Column>{{"I_s", "1"}, {"V", "length/time"}, {"mu_D", "1"},
        {"mu_D_stderr", "1"}, {"mu_D_over_H_lambda", "1"}, {"delta_e_norm", "1"}, {"height_drift", "1"},
        {"fraction_pushed", "1"}, {"fraction_surface", "1"}, {"fraction_flight", "1"}, {"fraction_rest", "1"},
        {"takeoffs_per_period", "1"}, {"energy_residual", "1"}, {"wall", "s"}});
  json arr = json::array();
  if (!json_out)
    std::printf("%12s %14s %12s %10s %12s %8s %8s %8s %8s %9s\n", "I_s", "mu_D", "stderr", "mu_D/(H/l)", "dE/(MV^2)",
                "pushed", "ahead", "flight", "rest", "takeoffs");
  int failed = 0;
  for (const SweepPoint& p : points) {
    if (!p.error.empty()) {
      ++failed;
      if (!json_out) std::printf("%12.4g  failed: %s\n", p.I_s, p.error.c_str());
      arr.push_back({{"I_s", p.I_s}, {"error", p.error}});
      continue;
    }
    const RunSummary& s = p.summary;
    const double ratio = s.mu_D / (s.H / s.lambda);
    if (!json_out)
      std::printf("%12.4g %14.10f %12.2e %10.6f %12.4g %8.3f %8.3f %8.3f %8.3f %9.3g\n", s.I_s, s.mu_D, s.mu_D_stderr,
                  ratio, s.delta_e_norm, s.fractions.pushed, s.fractions.surface, s.fractions.flight, s.fractions.rest,
                  s.takeoffs_per_period);
    if (csv)
      csv->row({s.I_s, s.V, s.mu_D, s.mu_D_stderr, ratio, s.delta_e_norm, s.height_drift, s.fractions.pushed,
                s.fractions.surface, s.fractions.flight, s.fractions.rest, s.takeoffs_per_period, s.energy_residual,
                s.wall_s});
    arr.push_back(to_json(s));
  }
  OutputWrites writes;  // the table where it can be, the JSON in any case, then the failure
  if (csv) writes.attempt([&] { csv->close(); });
  if (json_out) std::cout << json_text(json{{"sweep", arr}});
  writes.raise();
  return failed;
}

}  // namespace fl::slider
