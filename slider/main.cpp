// slider: the paper's toy model (Peyneau & Roux 2008, Sec. III.E; shared/spec/slider-model.md).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/io.hpp"
#include "slider_run.hpp"

using namespace fl;
using namespace fl::slider;

namespace {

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

std::vector<double> parse_list(const std::string& text) {
  std::vector<double> v;
  if (text.rfind("log:", 0) == 0) {
    double a, b;
    int n;
    char c1, c2;
    std::stringstream ss(text.substr(4));
    if (!(ss >> a >> c1 >> b >> c2 >> n) || c1 != ':' || c2 != ':' || !(a > 0) || !(b > 0) || n < 1)
      throw std::invalid_argument("--sweep-I: expected log:FROM:TO:COUNT (positive bounds), got '" + text + "'");
    for (int i = 0; i < n; ++i) v.push_back(n == 1 ? a : a * std::pow(b / a, double(i) / (n - 1)));
    return v;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t pos;
      double x = std::stod(item, &pos);
      if (pos != item.size() || !(x > 0) || !std::isfinite(x)) throw std::invalid_argument("");
      v.push_back(x);
    } catch (...) {
      throw std::invalid_argument("--sweep-I: '" + item + "' is not a positive number");
    }
  }
  if (v.empty()) throw std::invalid_argument("--sweep-I: empty list");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"slider: an object pushed over a periodic bumpy profile (Peyneau & Roux 2008, Sec. III.E).\n"
               "Static friction mu_S = max slope; dynamic friction mu_D -> H/lambda in the slow limit; no net dilatancy.\n"
               "Units: any consistent set (defaults: lambda = M = W = 1). Docs: docs/slider.md"};
  app.option_defaults()->always_capture_default();
  RunConfig c;
  c.integ.rtol = 1e-10;
  c.integ.atol = 1e-12;
  c.integ.event_tol = 1e-12;
  c.integ.dt = 0.01;
  std::string drive = "piston", integrator = "auto", harmonics, sweep, sweep_out;
  bool json_out = false;
  int threads = 0;
  app.add_option("--profile", c.profile.kind, "surface profile: sine | sawtooth | triangle | fourier | table");
  app.add_option("--H", c.profile.H, "peak-to-peak height H [length]");
  app.add_option("--lambda", c.profile.lambda, "wavelength lambda [length]");
  app.add_option("--rise-fraction", c.profile.rise_fraction, "triangle: fraction r of lambda over which the profile rises");
  app.add_option("--harmonics", harmonics, "fourier: harmonics 'n:amplitude[:phase],...' (normalised to peak-to-peak H)");
  auto* table_opt = app.add_option("--table", c.profile.table_file, "table: CSV file of x,h over one period (last h = first h)");
  app.add_flag("--rescale-table", c.profile.rescale_table, "table: rescale the table to --H and --lambda");
  app.add_option("--drive", drive, "static (quasistatic force ramp) | force (constant F) | piston (velocity V)");
  auto* V_opt = app.add_option("--V", c.params.V, "piston velocity V [length/time] (default: from --I)");
  auto* I_opt = app.add_option("--I", c.I_s, "inertial-number analog I_s = (V/lambda) sqrt(M H / W); sets V")->excludes(V_opt);
  c.I_s = 1e-2;
  I_opt->default_str("0.01");
  app.add_option("--F", c.params.F, "force drive: horizontal force F [force]");
  app.add_option("--mass", c.params.M, "mass M [mass]");
  app.add_option("--weight", c.params.W, "weight W = M g [force]");
  app.add_option("--damping", c.damping, "dimensionless viscous damping zeta_s = eta / (M omega0), omega0 = sqrt(W/(M lambda))");
  app.add_option("--friction", c.params.mu0, "Coulomb friction coefficient mu0 at the surface (event method)");
  app.add_option("--restitution", c.params.e, "normal restitution e of landings on the surface (0: plastic)");
  app.add_option("--periods", c.periods, "number of periods lambda / V to run (force drive: wavelengths to travel)");
  app.add_option("--transient", c.transient, "initial periods discarded before averaging");
  app.add_option("--method", c.method, "event (rigid contacts, event-driven) | soft (stiff spring contacts)");
  app.add_option("--integrator", integrator,
                 "auto | verlet | rk4 | cvode-adams | cvode-bdf | arkode-erk (auto: cvode-adams for event, verlet for soft)");
  app.add_option("--rtol", c.integ.rtol, "relative tolerance (adaptive integrators)");
  app.add_option("--atol", c.integ.atol, "absolute tolerance (adaptive integrators)");
  auto* dt_opt = app.add_option("--dt", c.integ.dt, "time step [time] (fixed-step integrators; soft method default: contact period / 50)");
  app.add_option("--event-tol", c.integ.event_tol, "time tolerance of event location (fixed-step integrators)");
  app.add_option("--stiffness", c.stiffness, "soft method: stiffness number kappa_s = k H / W (deflection H / kappa_s)");
  app.add_option("--contact-damping", c.contact_damping, "soft method: contact damping ratio zeta_n (c = 2 zeta_n sqrt(k M))");
  app.add_flag("--clamp-force", c.clamp, "soft method: clamp contact forces at zero (contacts end when the force vanishes)");
  app.add_option("--timeseries", c.timeseries, "write the trajectory (t, x, y, vx, vy, x_piston, F_piston, N, mode) to this CSV");
  app.add_option("--samples-per-period", c.samples_per_period, "time-series samples per period lambda/V");
  app.add_option("--sweep-I", sweep, "sweep the piston drive over I_s: 'a,b,c' or 'log:FROM:TO:COUNT'; prints a table");
  app.add_option("--sweep-out", sweep_out, "sweep: also write the table to this CSV");
  app.add_option("--threads", threads, "sweep: parallel runs (0: all cores)");
  app.add_flag("--json", json_out, "print exactly one JSON object on stdout instead of the human summary");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (drive == "static") c.params.drive = Drive::Static;
    else if (drive == "force") c.params.drive = Drive::Force;
    else if (drive == "piston") c.params.drive = Drive::Piston;
    else throw std::invalid_argument("unknown --drive '" + drive + "' (choose static, force or piston)");
    if (V_opt->count()) c.I_s = -1;
    if (!harmonics.empty()) c.profile.harmonics = parse_harmonics(harmonics);
    if (table_opt->count() && c.profile.kind != "table")
      throw std::invalid_argument("--table given but --profile is '" + c.profile.kind + "' (use --profile table)");
    c.dt_given = dt_opt->count() > 0;
    c.integ.method = integrator == "auto" ? (c.method == "soft" ? "verlet" : "cvode-adams") : integrator;
    if (std::find(integrator_names().begin(), integrator_names().end(), c.integ.method) == integrator_names().end())
      throw std::invalid_argument("unknown --integrator '" + integrator + "'");
    if (c.method == "event" && c.integ.method == "verlet")
      throw std::invalid_argument("--integrator verlet needs --method soft (the rigid modes are first-order systems with constraints)");

    if (!sweep.empty()) {
      if (c.params.drive != Drive::Piston) throw std::invalid_argument("--sweep-I needs --drive piston");
      const std::vector<double> Is = parse_list(sweep);
      std::vector<RunSummary> res(Is.size());
      std::vector<std::string> err(Is.size());
      unsigned nt = threads > 0 ? unsigned(threads) : std::max(1u, std::thread::hardware_concurrency());
      nt = std::min<unsigned>(nt, unsigned(Is.size()));
      std::atomic<std::size_t> next{0};
      std::mutex io_mutex;
      std::vector<std::thread> pool;
      for (unsigned w = 0; w < nt; ++w)
        pool.emplace_back([&] {
          for (std::size_t i; (i = next++) < Is.size();) {
            RunConfig ci = c;
            ci.I_s = Is[i];
            ci.params.V = 0;
            ci.timeseries.clear();
            try { res[i] = run_experiment(ci); } catch (const std::exception& e) { err[i] = e.what(); }
            std::lock_guard<std::mutex> lk(io_mutex);
            std::fprintf(stderr, "[sweep] I_s = %.4g done (%zu/%zu)\n", Is[i], i + 1, Is.size());
          }
        });
      for (auto& th : pool) th.join();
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
      for (std::size_t i = 0; i < Is.size(); ++i) {
        if (!err[i].empty()) {
          if (!json_out) std::printf("%12.4g  failed: %s\n", Is[i], err[i].c_str());
          arr.push_back({{"I_s", Is[i]}, {"error", err[i]}});
          continue;
        }
        const RunSummary& s = res[i];
        const double ratio = s.mu_D / (s.H / s.lambda);
        if (!json_out)
          std::printf("%12.4g %14.10f %12.2e %10.6f %12.4g %8.3f %8.3f %8.3f %8.3f %9.3g\n", s.I_s, s.mu_D, s.mu_D_stderr,
                      ratio, s.delta_e_norm, s.fractions.pushed, s.fractions.surface, s.fractions.flight,
                      s.fractions.rest, s.takeoffs_per_period);
        if (csv)
          csv->row({s.I_s, s.V, s.mu_D, s.mu_D_stderr, ratio, s.delta_e_norm, s.height_drift, s.fractions.pushed,
                    s.fractions.surface, s.fractions.flight, s.fractions.rest, s.takeoffs_per_period, s.energy_residual,
                    s.wall_s});
        arr.push_back(to_json(s));
      }
      if (csv) csv->close();
      if (json_out) std::cout << json_text(json{{"sweep", arr}});
      for (const auto& e : err) if (!e.empty()) return 1;
      return 0;
    }

    RunSummary s = run_experiment(c);
    if (json_out) std::cout << json_text(to_json(s));
    else print_human(s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slider: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
