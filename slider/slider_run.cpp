#include "slider_run.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "common/interrupt.hpp"
#include "common/io.hpp"
#include "common/run_loop.hpp"
#include "common/statistics.hpp"
#include "rigid_slider.hpp"
#include "soft_slider.hpp"

namespace fl::slider {

namespace {
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

void require(bool ok, const std::string& msg) {
  if (!ok) throw std::invalid_argument(msg);
}
bool finite_pos(double x) { return std::isfinite(x) && x > 0; }
}  // namespace

void prepare(RunConfig& c, const Profile& prof) {
  SliderParams& p = c.params;
  require(finite_pos(p.M), "--mass must be a positive number");
  require(finite_pos(p.W), "--weight must be a positive number");
  require(std::isfinite(c.damping) && c.damping >= 0, "--damping must be >= 0");
  require(std::isfinite(p.mu0) && p.mu0 >= 0, "--friction must be >= 0");
  require(std::isfinite(p.e) && p.e >= 0 && p.e <= 1, "--restitution must be in [0, 1]");
  require(c.periods >= 1 && c.periods <= 100000000, "--periods must be >= 1");
  require(c.transient >= 0 && c.transient < c.periods, "--transient must be in [0, periods)");
  require(c.method == "event" || c.method == "soft", "--method must be 'event' or 'soft'");
  p.eta = c.damping * p.M * p.omega0(prof.lambda());
  if (p.drive == Drive::Piston) {
    if (c.I_s > 0) {
      require(std::isfinite(c.I_s), "--I must be a finite positive number");
      p.V = c.I_s * prof.lambda() / std::sqrt(p.M * prof.H() / p.W);
    }
    require(finite_pos(p.V), "piston drive needs --V > 0 or --I > 0");
    c.I_s = p.V / prof.lambda() * std::sqrt(p.M * prof.H() / p.W);
  }
  if (p.drive == Drive::Force) require(std::isfinite(p.F) && p.F >= 0, "--F must be a finite number >= 0");
  if (c.method == "soft") {
    require(p.mu0 == 0, "--friction is only available with --method event");
    require(prof.name() != "sawtooth", "the soft method cannot represent the sawtooth's vertical drop; use --method event");
    require(p.drive != Drive::Static, "the static drive is computed from the profile; --method does not apply");
  }
  require(c.samples_per_period >= 1, "--samples-per-period must be >= 1");
}

namespace {

// Static drive: the quasistatic equilibrium path F/W = h'(x) (frictionless) from the lowest
// point to the point S of maximum slope; with friction the static angle is phi0 + psi.
RunSummary static_drive(const RunConfig& c, const Profile& prof, RunSummary s) {
  double xS;
  const double smax = prof.max_slope(&xS);
  s.mu_S = smax;
  s.x_S = xS;
  const double psi = std::atan(smax), phi0 = std::atan(c.params.mu0);
  s.psi_deg = psi * 180 / M_PI;
  s.phi_deg = (psi + phi0) * 180 / M_PI;
  if (c.params.mu0 > 0) s.mu_S = (psi + phi0 < M_PI / 2) ? std::tan(psi + phi0) : std::numeric_limits<double>::infinity();
  if (!c.timeseries.empty()) {
    CsvWriter w(c.timeseries, {{"F_over_W", "1"}, {"x", "length"}, {"y", "length"}, {"dilatancy_dy_dx", "1"}});
    double x0 = prof.lowest_point();
    double x1 = xS;
    while (x1 < x0) x1 += prof.lambda();
    const int n = 400;
    for (int i = 0; i <= n; ++i) {
      const double x = x0 + (x1 - x0) * i / n;
      const double hp = prof.dh(x);
      const double FW = c.params.mu0 > 0 ? std::tan(std::atan(hp) + phi0) : hp;
      w.row({FW, x, prof.h(x), hp});
    }
    w.close();
  }
  s.mu_D = s.mu_D_stderr = s.height_drift = s.mean_height = s.delta_e = s.delta_e_norm = NaN;
  s.energy_residual = s.impact_loss_fraction = s.mean_velocity = s.x_final = NaN;
  s.takeoffs_per_period = NaN;
  return s;
}

struct PeriodRecord { double t, wdrive, diss, iy, ik, y; ModeTimes modes; double ke = 0; };

}  // namespace

RunSummary run_experiment(RunConfig c) {
  auto t_start = std::chrono::steady_clock::now();
  auto prof = make_profile(c.profile);
  prepare(c, *prof);
  const SliderParams& p = c.params;
  RunSummary s;
  s.profile = prof->name();
  s.drive = to_string(p.drive);
  s.method = p.drive == Drive::Static ? "analytic" : c.method;
  s.integrator = p.drive == Drive::Static ? "none" : c.integ.method;
  s.H = prof->H(); s.lambda = prof->lambda();
  s.V = p.drive == Drive::Piston ? p.V : NaN;
  s.I_s = p.drive == Drive::Piston ? c.I_s : NaN;
  s.damping = c.damping; s.friction = p.mu0; s.restitution = p.e; s.M = p.M; s.W = p.W;
  s.F = p.drive == Drive::Force ? p.F : NaN;
  s.periods = c.periods; s.transient = c.transient;
  s.mu_S = prof->max_slope(&s.x_S);
  s.psi_deg = std::atan(s.mu_S) * 180 / M_PI;
  s.phi_deg = (std::atan(s.mu_S) + std::atan(p.mu0)) * 180 / M_PI;
  s.stiffness = c.method == "soft" ? c.stiffness : NaN;
  s.dt = NaN;
  if (p.drive == Drive::Static) {
    s = static_drive(c, *prof, s);
    s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return s;
  }

  // ---- dynamic drives
  const double lambda = prof->lambda();
  const double x0 = prof->lowest_point();
  std::unique_ptr<OdeSystem> sys;
  RigidSlider* rigid = nullptr;
  SoftSlider* soft = nullptr;
  std::vector<double> y;
  double t = 0;
  IntegratorOptions io = c.integ;
  double E0 = 0;  // mechanical energy before the first piston contact
  if (c.method == "event") {
    auto r = std::make_unique<RigidSlider>(*prof, p);
    y = r->initial_state(x0);
    E0 = r->mechanical_energy(y.data());
    r->start(0.0, y);
    rigid = r.get();
    sys = std::move(r);
  } else {
    auto so = std::make_unique<SoftSlider>(*prof, p, c.stiffness, c.contact_damping, c.clamp);
    so->set_piston_origin(x0);
    y.assign(SoftSlider::NSTATE, 0.0);
    y[SoftSlider::X] = x0;
    y[SoftSlider::Y] = prof->h(x0) - p.W / so->stiffness();  // static deflection
    E0 = so->total_energy(0.0, y.data());
    if (!c.dt_given) io.dt = so->contact_period() / 50;
    s.dt = io.dt;
    soft = so.get();
    sys = std::move(so);
  }
  auto integ = make_integrator(io);
  auto energy = [&](double tt, const double* yy) {
    return rigid ? rigid->mechanical_energy(yy) : soft->total_energy(tt, yy);
  };
  auto forces = [&](double tt, const double* yy, double& Fp, double& N) {
    if (rigid) rigid->contact_forces(tt, yy, Fp, N); else soft->contact_forces(tt, yy, Fp, N);
  };
  const int IX = 0, IYP = 1, IVX = 2, IVY = 3, IWD = 4, IDS = 5, IIY = 6, IIK = 7;

  std::vector<Observer> obs;
  std::vector<PeriodRecord> rec;
  std::unique_ptr<CsvWriter> ts;
  StopRules stop;
  double T = 0;  // period of the piston
  if (p.drive == Drive::Piston) {
    T = lambda / p.V;
    stop.t_end = c.periods * T;
    obs.push_back({T, [&](double tt, const double* yy) {
      rec.push_back({tt, yy[IWD], yy[IDS], yy[IIY], yy[IIK], yy[IYP], rigid ? rigid->mode_times(tt) : ModeTimes{}});
    }});
  } else {
    // force drive: run until the object has travelled `periods` wavelengths, or is arrested
    const double tau = std::sqrt(p.M * lambda / p.W);
    const double vmax = 1e3 * std::sqrt(p.W * lambda / p.M);
    stop.t_end = c.max_time > 0 ? c.max_time : 1e4 * c.periods * tau;
    stop.until_interval = 0.05 * tau;
    stop.until = [&, x0, vmax](double, const double* yy) {
      if (std::hypot(yy[IVX], yy[IVY]) > vmax) return true;
      if (yy[IX] >= x0 + c.periods * lambda) return true;
      if (rigid && rigid->mode() == Mode::Surface && p.mu0 == 0) {
        const double hp = prof->dh(yy[IX]);
        if (std::abs(yy[IVX]) < 1e-9 * std::sqrt(p.W * lambda / p.M) && std::abs(p.F - p.W * hp) < 1e-7 * p.W) return true;
      }
      return false;
    };
    obs.push_back({0.5 * tau, [&](double tt, const double* yy) {
      rec.push_back({tt, yy[IWD], yy[IDS], yy[IIY], yy[IIK], yy[IX], ModeTimes{},
                     0.5 * p.M * (yy[IVX] * yy[IVX] + yy[IVY] * yy[IVY])});
    }});
  }
  // a fixed step must resolve the motion, and the run must end in a bounded number of steps
  const bool fixed_step = io.method == "verlet" || io.method == "rk4";
  if (fixed_step) {
    const double t_scale = p.drive == Drive::Piston ? T : std::sqrt(p.M * lambda / p.W);  // one period, or the free-fall time
    if (!(io.dt > 0) || !std::isfinite(io.dt)) throw std::invalid_argument("--dt must be a positive number");
    if (io.dt > t_scale / 20) {
      char b[200];
      std::snprintf(b, sizeof b, "--dt %.3g does not resolve the motion: it must be <= 1/20 of %s = %.3g", io.dt,
                    p.drive == Drive::Piston ? "the piston period lambda/V" : "the time sqrt(M lambda/W)", t_scale / 20);
      throw std::invalid_argument(b);
    }
    const double nsteps = stop.t_end / io.dt;
    if (nsteps > 1e10) {
      char b[240];
      std::snprintf(b, sizeof b, "the run would take %.3g steps of dt = %.3g (more than 1e10)%s", nsteps, io.dt,
                    soft ? ": lower --stiffness (the soft contact's period sets dt) or give a larger --dt" : ": give a larger --dt");
      throw std::invalid_argument(b);
    }
  }
  if (!c.timeseries.empty()) {
    // a column that does not apply to the run is absent, never NaN or 0 (the force drive has no piston)
    const bool piston = p.drive == Drive::Piston;
    std::vector<Column> cols{{"t", "time"}, {"x", "length"}, {"y", "length"}, {"vx", "length/time"}, {"vy", "length/time"}};
    if (piston) cols.insert(cols.end(), {{"x_piston", "length"}, {"F_piston", "force"}});
    cols.insert(cols.end(), {{"N", "force"}, {"mode", "0=pushed,1=surface,2=flight,3=rest,-1=soft"}});
    ts = std::make_unique<CsvWriter>(c.timeseries, cols);
    const double dt_out = (p.drive == Drive::Piston ? T : std::sqrt(p.M * lambda / p.W)) / c.samples_per_period;
    obs.push_back({dt_out, [&, piston](double tt, const double* yy) {  // piston by value: the block ends before the run
      double Fp, N;
      forces(tt, yy, Fp, N);
      const double mode = rigid ? double(static_cast<int>(rigid->mode())) : -1.0;
      if (piston)
        ts->row({tt, yy[IX], yy[IYP], yy[IVX], yy[IVY], rigid ? rigid->piston_position(tt) : soft->piston_position(tt), Fp, N, mode});
      else
        ts->row({tt, yy[IX], yy[IYP], yy[IVX], yy[IVY], N, mode});
    }});
  }
  RunResult rr = run(*sys, *integ, t, y, stop, obs);
  // a failed run leaves no time series in place (the writer discards it while the error unwinds)
  if (rigid && rigid->failed()) throw std::runtime_error(rigid->error());
  if (rr.reason == StopReason::Failure) throw std::runtime_error("integration failed: " + rr.message);
  if (rr.reason == StopReason::Interrupted)
    throw Interrupted(interrupt_signal(), "the run stopped at t = " + std::to_string(t) +
                                              "; nothing was written (a slider run takes seconds: start it again)");
  for (double v : y)
    if (!std::isfinite(v)) throw std::runtime_error("the state became non-finite (try a smaller --dt or --rtol)");
  s.steps = rr.stats.steps;
  s.rhs_evals = rr.stats.rhs_evals;
  s.events = rr.events;
  const double Wd = y[IWD];
  const double loss = rigid ? rigid->impact_loss() : 0.0;
  const double dE = energy(t, y.data()) - E0;
  const double residual = Wd - y[IDS] - loss - dE;
  const double scale = std::max({std::abs(Wd), p.W * prof->H(), 1e-300});
  s.energy_residual = residual / scale;
  // the energy balance is the run's own accuracy check: beyond 1 % the numbers are not the model's
  // (the event method closes it to ~1e-10, the soft one to ~1e-4 at the default dt)
  if (!(std::abs(s.energy_residual) <= 1e-2)) {
    char b[200];
    std::snprintf(b, sizeof b, "the energy balance is violated by %.3g of the piston work: the integration is "
                  "inaccurate (try a smaller --dt, --rtol or --event-tol)", s.energy_residual);
    throw std::runtime_error(b);
  }
  s.impact_loss_fraction = Wd > 0 ? loss / Wd : NaN;
  s.x_final = y[IX];

  if (p.drive == Drive::Piston) {
    // rec[k] at t = k T, k = 0..periods
    const std::size_t n = rec.size();
    if (n < static_cast<std::size_t>(c.periods) + 1)
      throw std::runtime_error("run ended early at t = " + std::to_string(t) + " (" + to_string(rr.reason) + ")");
    const std::size_t k0 = static_cast<std::size_t>(c.transient);
    for (std::size_t k = k0; k + 1 < n; ++k) s.mu_per_period.push_back((rec[k + 1].wdrive - rec[k].wdrive) / (p.W * lambda));
    RunningStats st;
    for (double m : s.mu_per_period) st.add(m);
    s.mu_D = st.mean();
    s.mu_D_stderr = s.mu_per_period.size() >= 2 ? blocking_error(s.mu_per_period).error : NaN;
    const PeriodRecord& a = rec[k0];
    const PeriodRecord& b = rec[n - 1];
    const double dt = b.t - a.t;
    s.height_drift = (b.y - a.y) / (p.V * dt);
    s.mean_height = (b.iy - a.iy) / dt;
    s.delta_e = (b.ik - a.ik) / dt;
    s.delta_e_norm = s.delta_e / (p.M * p.V * p.V);
    if (rigid) {
      ModeTimes ma = a.modes, mb = b.modes;
      s.fractions = {(mb.pushed - ma.pushed) / dt, (mb.surface - ma.surface) / dt, (mb.flight - ma.flight) / dt,
                     (mb.rest - ma.rest) / dt};
      s.takeoffs_per_period = double(rigid->takeoffs()) / c.periods;
    } else {
      s.fractions = {NaN, NaN, NaN, NaN};
      s.takeoffs_per_period = NaN;
    }
    s.mean_velocity = NaN;
    s.arrested = false;
  } else {
    const double vmax = 1e3 * std::sqrt(p.W * lambda / p.M);
    if (std::hypot(y[IVX], y[IVY]) > vmax)
      throw std::runtime_error("the object runs away (speed > 1000 sqrt(W lambda / M)): F is too large for the damping to balance");
    s.arrested = y[IX] < x0 + c.periods * lambda;
    if (s.arrested && rr.reason == StopReason::EndTime)
      throw std::runtime_error("neither arrested nor through " + std::to_string(c.periods) + " periods by t = " + std::to_string(t));
    s.mu_D = s.mu_D_stderr = NaN;
    // steady sliding: mean velocity over the part after the transient distance
    s.mean_velocity = 0;
    if (!s.arrested) {
      const double x_tr = x0 + c.transient * lambda;
      std::size_t k = 0;
      while (k < rec.size() && rec[k].y < x_tr) ++k;  // rec.y holds x for the force drive
      if (k < rec.size() && t > rec[k].t) {
        s.mean_velocity = (y[IX] - rec[k].y) / (t - rec[k].t);
        // steady sliding dissipates the drive work; a runaway stores it as kinetic energy
        const double ke_end = 0.5 * p.M * (y[IVX] * y[IVX] + y[IVY] * y[IVY]);
        const double work = y[IWD] - rec[k].wdrive;
        if (work > 0 && (ke_end - rec[k].ke) > 0.5 * work)
          throw std::runtime_error("the object runs away: over the last " + std::to_string(c.periods - c.transient) +
                                   " wavelengths " + std::to_string(int(100 * (ke_end - rec[k].ke) / work)) +
                                   "% of the drive work went into kinetic energy (F too large for the damping)");
      }
    }
    s.height_drift = NaN;
    s.mean_height = NaN;
    s.delta_e = s.delta_e_norm = NaN;
    s.fractions = {NaN, NaN, NaN, NaN};
    s.takeoffs_per_period = NaN;
  }
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  // only now: a run that failed a check above leaves no file under the final name; a failed write
  // is kept for the caller, which reports the run first
  if (ts) {
    try {
      ts->close();
    } catch (const std::exception& e) {
      s.output_error = e.what();
    }
  }
  return s;
}

}  // namespace fl::slider
