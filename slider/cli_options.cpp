#include "cli_options.hpp"

#include "common/option_scope.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace fl::slider {

void add_options(CLI::App& app, SliderArgs& a) {
  RunConfig& c = a.c;
  c.integ.rtol = 1e-10;
  c.integ.atol = 1e-12;
  c.integ.event_tol = 1e-12;
  c.integ.dt = 0.01;
  app.add_option("--profile", c.profile.kind, "surface profile: sine | sawtooth | triangle | fourier | table");
  app.add_option("--H", c.profile.H, "peak-to-peak height H [length]");
  app.add_option("--lambda", c.profile.lambda, "wavelength lambda [length]");
  app.add_option("--rise-fraction", c.profile.rise_fraction, "triangle: fraction r of lambda over which the profile rises");
  app.add_option("--harmonics", a.harmonics, "fourier: harmonics 'n:amplitude[:phase],...' (normalised to peak-to-peak H)");
  a.table_opt = app.add_option("--table", c.profile.table_file, "table: CSV file of x,h over one period (last h = first h)");
  app.add_flag("--rescale-table", c.profile.rescale_table, "table: rescale the table to --H and --lambda");
  app.add_option("--drive", a.drive, "static (quasistatic force ramp) | force (constant F) | piston (velocity V)");
  a.V_opt = app.add_option("--V", c.params.V, "piston velocity V [length/time] (default: from --I)");
  auto* I_opt = app.add_option("--I", c.I_s, "inertial-number analog I_s = (V/lambda) sqrt(M H / W); sets V")->excludes(a.V_opt);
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
  app.add_option("--integrator", a.integrator,
                 "auto | verlet | rk4 | cvode-adams | cvode-bdf | arkode-erk (auto: cvode-adams for event, verlet for soft)");
  app.add_option("--rtol", c.integ.rtol, "relative tolerance (adaptive integrators)");
  app.add_option("--atol", c.integ.atol, "absolute tolerance (adaptive integrators)");
  a.dt_opt = app.add_option("--dt", c.integ.dt, "time step [time] (fixed-step integrators; soft method default: contact period / 50)");
  app.add_option("--event-tol", c.integ.event_tol, "time tolerance of event location (fixed-step integrators)");
  app.add_option("--stiffness", c.stiffness, "soft method: stiffness number kappa_s = k H / W (deflection H / kappa_s)");
  app.add_option("--contact-damping", c.contact_damping, "soft method: contact damping ratio zeta_n (c = 2 zeta_n sqrt(k M))");
  app.add_flag("--clamp-force", c.clamp, "soft method: clamp contact forces at zero (contacts end when the force vanishes)");
  app.add_option("--timeseries", c.timeseries, "write the trajectory (t, x, y, vx, vy, x_piston and F_piston with the piston drive, N, mode) to this CSV");
  app.add_option("--samples-per-period", c.samples_per_period, "time-series samples per period lambda/V");
  app.add_option("--sweep-I", a.sweep, "sweep the piston drive over I_s: 'a,b,c' or 'log:FROM:TO:COUNT'; prints a table");
  app.add_option("--sweep-out", a.sweep_out, "sweep: also write the table to this CSV");
  app.add_option("--threads", a.threads, "sweep: parallel runs (0: all cores)");
  app.add_flag("--json", a.json_out, "print exactly one JSON object on stdout instead of the human summary");
}

namespace {
// Which options a run uses: each group applies only where `applies` holds, `where` says when.
void refuse_unused(const CLI::App& app, const SliderArgs& a) {
  const RunConfig& c = a.c;
  const std::string& kind = c.profile.kind;
  const bool piston = c.params.drive == Drive::Piston, force = c.params.drive == Drive::Force,
             statik = c.params.drive == Drive::Static, sweep = !a.sweep.empty(),
             fixed_step = c.integ.method == "verlet" || c.integ.method == "rk4";
  refuse_unused_options(app, {
      {{"--rise-fraction"}, kind == "triangle", "--profile triangle (the profile is '" + kind + "')"},
      {{"--harmonics"}, kind == "fourier", "--profile fourier (the profile is '" + kind + "')"},
      {{"--table", "--rescale-table"}, kind == "table", "--profile table (the profile is '" + kind + "')"},
      {{"--F"}, force, "--drive force (the drive is '" + a.drive + "')"},
      {{"--V", "--I"}, piston && !sweep, sweep ? "a single run (--sweep-I sets I_s per point)" : "--drive piston (the drive is '" + a.drive + "')"},
      {{"--mass", "--weight", "--damping", "--restitution", "--periods", "--transient", "--method", "--integrator",
        "--samples-per-period"},
       !statik, "the force and piston drives (the static drive is computed from the profile alone)"},
      {{"--stiffness", "--contact-damping", "--clamp-force"}, c.method == "soft", "--method soft (the method is '" + c.method + "')"},
      {{"--rtol", "--atol"}, !statik && !fixed_step, "the adaptive integrators cvode-adams, cvode-bdf, arkode-erk (the integrator is '" + c.integ.method + "')"},
      {{"--dt", "--event-tol"}, !statik && fixed_step, "the fixed-step integrators verlet, rk4 (the integrator is '" + c.integ.method + "')"},
      {{"--timeseries"}, !sweep, "a single run (a sweep writes its table: --sweep-out)"},
      {{"--samples-per-period"}, !c.timeseries.empty(), "--timeseries"},
      {{"--sweep-out", "--threads"}, sweep, "--sweep-I"},
  });
}
}  // namespace

void resolve(const CLI::App& app, SliderArgs& a) {
  RunConfig& c = a.c;
  const std::string& drive = a.drive;
  if (drive == "static") c.params.drive = Drive::Static;
  else if (drive == "force") c.params.drive = Drive::Force;
  else if (drive == "piston") c.params.drive = Drive::Piston;
  else throw std::invalid_argument("unknown --drive '" + drive + "' (choose static, force or piston)");
  if (a.V_opt->count()) c.I_s = -1;
  if (!a.harmonics.empty()) c.profile.harmonics = parse_harmonics(a.harmonics);
  c.dt_given = a.dt_opt->count() > 0;
  c.integ.method = a.integrator == "auto" ? (c.method == "soft" ? "verlet" : "cvode-adams") : a.integrator;
  if (std::find(integrator_names().begin(), integrator_names().end(), c.integ.method) == integrator_names().end())
    throw std::invalid_argument("unknown --integrator '" + a.integrator + "'");
  if (c.method == "event" && c.integ.method == "verlet")
    throw std::invalid_argument("--integrator verlet needs --method soft (the rigid modes are first-order systems with constraints)");
  refuse_unused(app, a);

}

}  // namespace fl::slider
