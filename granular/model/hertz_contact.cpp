#include "granular/model/hertz_contact.hpp"

#include <algorithm>
#include <stdexcept>

#include "common/integrator.hpp"
#include "common/interrupt.hpp"
#include "common/run_loop.hpp"

namespace fl::granular {

DampingConvention parse_convention(const std::string& s) {
  if (s == "tangent") return DampingConvention::Tangent;
  if (s == "secant") return DampingConvention::Secant;
  throw std::invalid_argument("damping convention must be 'tangent' or 'secant', got '" + s + "'");
}
const char* to_string(DampingConvention c) { return c == DampingConvention::Tangent ? "tangent" : "secant"; }

namespace {
// y = [h, hdot]; event: h crosses 0 downwards (separation); stop.
struct PairCollision final : OdeSystem {
  const HertzContact& c;
  double hmax = 0;
  const ContactCoeffs k;
  explicit PairCollision(const HertzContact& cc) : c(cc), k(cc.coeffs()) {}
  std::size_t size() const override { return 2; }
  void rhs(double, const double* y, double* f) override {
    const double F = normal_force(k, std::max(y[0], 0.0), y[1], c.clamp);  // the engine's law (contact_law.hpp)
    f[0] = y[1];
    f[1] = -2.0 * F;  // reduced mass m/2 = 1/2
  }
  std::size_t num_events() const override { return 2; }
  void events(double, const double* y, double* g) override {
    g[0] = y[0];   // separation
    g[1] = y[1];   // maximum compression
  }
  int event_direction(std::size_t i) const override { return i == 0 ? -1 : -1; }
  EventAction on_event(double, double* y, std::span<const int> fired) override {
    for (int i : fired) {
      if (i == 1) { hmax = std::max(hmax, y[0]); return EventAction::Continue; }
    }
    return EventAction::Stop;
  }
};
}  // namespace

void check_material(const HertzContact& c) {
  if (!(c.kappa > 0) || !std::isfinite(c.kappa)) throw std::invalid_argument("kappa must be > 0 and finite");
  if (!(c.zeta >= 0) || !(c.zeta <= 1e3)) throw std::invalid_argument("zeta must be in [0, 1e3] (1 is about critical)");
}

CollisionResult collide(const HertzContact& c, double v0) {
  check_material(c);
  if (!(v0 > 0) || !std::isfinite(v0)) throw std::invalid_argument("--v0 (the impact velocity) must be > 0 and finite");
  PairCollision sys(c);
  // time scale: Hertz collision time ~ (m^2 / (E~^2 a v0))^{1/5}
  const double tc = std::pow(1.0 / (c.E() * c.E() * v0), 0.2);
  IntegratorOptions opt;
  opt.method = "cvode-adams";
  opt.rtol = 1e-12;
  opt.atol = 1e-16 * v0 * tc;
  opt.max_step = 0.01 * tc;
  auto integ = make_integrator(opt);
  std::vector<double> y{0.0, v0};
  double t = 0;
  StopRules stop;
  stop.t_end = 200 * tc;  // a sticking pair never separates: give up after 200 collision times
  RunResult r = run(sys, *integ, t, y, stop);
  if (r.reason == StopReason::Interrupted) throw Interrupted(interrupt_signal(), "collide stopped mid-collision; nothing was written");
  CollisionResult res;
  res.peak_overlap = sys.hmax;
  res.peak_force = c.elastic_force(sys.hmax);
  if (r.reason == StopReason::EventStop) {
    res.e_N = -y[1] / v0;
    res.duration = t;
  } else {
    // the overlap decays to zero without crossing it: the pair sticks, e_N = 0
    res.sticks = true;
    res.e_N = 0;
    res.duration = t;
  }
  res.duration_linear = res.duration / c.contact_period(std::max(res.peak_force, 1e-300));
  return res;
}

double zeta_for_restitution(double e_N, DampingConvention conv, double kappa) {
  if (!(e_N > 0 && e_N < 1)) throw std::invalid_argument("restitution coefficient must be in (0, 1)");
  HertzContact c;
  c.kappa = kappa;
  c.convention = conv;
  double lo = 0, hi = 2;
  for (int it = 0; it < 60; ++it) {
    c.zeta = 0.5 * (lo + hi);
    const double e = collide(c).e_N;
    if (e > e_N) lo = c.zeta; else hi = c.zeta;
  }
  return 0.5 * (lo + hi);
}

double default_dt(const HertzContact& c) { return c.contact_period(10.0) / 40.0; }

double resolve_dt(double dt, const HertzContact& c) {
  if (!(dt >= 0) || !std::isfinite(dt)) throw std::invalid_argument("--dt must be >= 0 and finite (0: the material's default)");
  return dt > 0 ? dt : default_dt(c);
}

}  // namespace fl::granular
