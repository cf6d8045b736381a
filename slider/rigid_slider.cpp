#include "rigid_slider.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace fl::slider {

const char* to_string(Mode m) {
  switch (m) {
    case Mode::Pushed: return "pushed";
    case Mode::Surface: return "surface";
    case Mode::Flight: return "flight";
    default: return "rest";
  }
}
const char* to_string(Drive d) {
  switch (d) {
    case Drive::Static: return "static";
    case Drive::Force: return "force";
    default: return "piston";
  }
}
double SliderParams::omega0(double lambda) const { return std::sqrt(W / (M * lambda)); }

RigidSlider::RigidSlider(const Profile& profile, const SliderParams& p) : prof_(profile), p_(p) {
  const double vscale = std::sqrt(p.W * prof_.H() / p.M);
  // End of Zeno sequences (corner impacts, bounces): 1e-3 of the smaller of V and sqrt(W H / M);
  // the kinetic energy left is < 1e-6 M V^2, far below anything measured, and far above round-off.
  v_rest_ = p.v_rest > 0 ? p.v_rest : 1e-3 * (p.V > 0 ? std::min(p.V, vscale) : vscale);
}

std::vector<double> RigidSlider::initial_state(double x0) {
  std::vector<double> y(NSTATE, 0.0);
  facet_ = prof_.facet_of(x0);
  y[X] = x0;
  y[Y] = prof_.h(facet_, x0);
  xp0_ = x0;
  return y;
}

void RigidSlider::start(double t0, std::vector<double>& y) {
  t_mode_ = t0;
  times_ = {};
  if (piston_drive()) {
    xp0_ = y[X] - p_.V * t0;
    std::vector<Contact> cs{piston_contact(), surface_contact(facet_, y[X])};
    // a concave corner at the start point (triangle/sawtooth valley): the facet behind touches too
    if (prof_.piecewise() && std::abs(y[X] - prof_.facet_begin(facet_)) < 1e-12 * prof_.lambda()) {
      const Corner c = prof_.corner_after(facet_ - 1);
      if (c == Corner::Concave) cs.push_back(surface_contact(facet_ - 1, y[X]));
      if (c == Corner::Drop) cs.push_back(wall_contact());
    }
    mode_ = Mode::Rest;
    impact(t0, y.data(), cs);
  } else {
    sigma_ = 1;
    enter(Mode::Surface, t0, y.data());
  }
}

Contact RigidSlider::surface_contact(long k, double x) const {
  const double hp = prof_.dh(k, x), s = std::sqrt(1 + hp * hp);
  Contact c{ContactKind::Surface, -hp / s, 1.0 / s};
  c.e = p_.e;
  c.facet = k;
  return c;
}
Contact RigidSlider::piston_contact() const {
  Contact c{ContactKind::Piston, 1.0, 0.0};
  c.wx = p_.V;
  return c;
}
Contact RigidSlider::wall_contact() const { return Contact{ContactKind::Wall, 1.0, 0.0}; }

double RigidSlider::mechanical_energy(const double* y) const {
  return 0.5 * p_.M * (y[VX] * y[VX] + y[VY] * y[VY]) + p_.W * y[Y];
}

void RigidSlider::surface_accel(double, const double* y, double& a, double& N) const {
  const double x = y[X], vx = y[VX];
  const double hp = prof_.dh(facet_, x), hpp = prof_.d2h(facet_, x), s = std::sqrt(1 + hp * hp);
  const double Fd = drive_force();
  N = (p_.M * hpp * vx * vx + p_.W + hp * Fd) / s;
  a = (Fd - p_.eta * vx - N * (hp + sigma_ * p_.mu0) / s) / p_.M;
}

void RigidSlider::pushed_forces(double x, double& Fp, double& N) const {
  const double V = p_.V;
  const double hp = prof_.dh(facet_, x), hpp = prof_.d2h(facet_, x), s = std::sqrt(1 + hp * hp);
  N = (p_.M * hpp * V * V + p_.W + p_.eta * hp * V) * s / (1 - p_.mu0 * hp);
  Fp = p_.eta * V + N * (hp + p_.mu0) / s;
}

void RigidSlider::contact_forces(double t, const double* y, double& Fp, double& N) const {
  Fp = 0; N = 0;
  if (mode_ == Mode::Pushed) {
    pushed_forces(y[X], Fp, N);
  } else if (mode_ == Mode::Surface) {
    double a;
    surface_accel(t, y, a, N);
  } else if (mode_ == Mode::Rest) {
    N = p_.W;
  }
}

void RigidSlider::rhs(double t, const double* y, double* f) {
  const double M = p_.M, W = p_.W, V = p_.V, eta = p_.eta;
  std::fill(f, f + NSTATE, 0.0);
  switch (mode_) {
    case Mode::Pushed: {
      const double x = y[X];
      const double hp = prof_.dh(facet_, x), hpp = prof_.d2h(facet_, x), s2 = 1 + hp * hp, s = std::sqrt(s2);
      double Fp, N;
      contact_forces(t, y, Fp, N);
      f[X] = V;
      f[Y] = hp * V;
      f[VY] = hpp * V * V;
      f[WDRIVE] = Fp * V;
      f[DISS] = eta * s2 * V * V + p_.mu0 * N * s * V;
      break;
    }
    case Mode::Surface: {
      const double x = y[X], vx = y[VX];
      const double hp = prof_.dh(facet_, x), hpp = prof_.d2h(facet_, x), s2 = 1 + hp * hp, s = std::sqrt(s2);
      double a, N;
      surface_accel(t, y, a, N);
      f[X] = vx;
      f[VX] = a;
      f[Y] = hp * vx;
      f[VY] = hpp * vx * vx + hp * a;
      f[WDRIVE] = drive_force() * vx;
      f[DISS] = eta * s2 * vx * vx + p_.mu0 * std::abs(N) * s * std::abs(vx);
      break;
    }
    case Mode::Flight:
      f[X] = y[VX];
      f[Y] = y[VY];
      f[VX] = drive_force() / M;
      f[VY] = -W / M;
      f[WDRIVE] = drive_force() * y[VX];
      break;
    case Mode::Rest:
      break;
  }
  f[IY] = y[Y];
  const double dvx = y[VX] - V;
  f[IK] = 0.5 * M * (dvx * dvx + y[VY] * y[VY]);
}

void RigidSlider::events(double t, const double* y, double* g) {
  for (std::size_t i = 0; i < events_.size(); ++i) {
    switch (events_[i]) {
      case Ev::PistonForce: { double Fp, N; contact_forces(t, y, Fp, N); g[i] = Fp; break; }
      case Ev::NormalForce: { double Fp, N; contact_forces(t, y, Fp, N); g[i] = N; break; }
      case Ev::FacetEnd: g[i] = y[X] - prof_.facet_end(facet_); break;
      case Ev::FacetBegin: g[i] = y[X] - prof_.facet_begin(facet_); break;
      case Ev::CatchUp: g[i] = y[X] - piston_position(t); break;
      // landing when the penetration reaches 1e-12 H: round-off in y - h(x) right after a
      // tangential take-off (~1e-17) must not look like a landing
      case Ev::Landing: g[i] = y[Y] - prof_.h(facet_, y[X]) + 1e-12 * prof_.H(); break;
      case Ev::VelocityZero: g[i] = y[VX]; break;
      case Ev::MissedLanding: g[i] = y[Y] - prof_.h(facet_, y[X]) + 0.5 * prof_.H(); break;
    }
  }
}

int RigidSlider::event_direction(std::size_t i) const {
  switch (events_[i]) {
    case Ev::FacetEnd: return +1;
    case Ev::VelocityZero: return 0;
    default: return -1;
  }
}

ModeTimes RigidSlider::mode_times(double t_now) const {
  ModeTimes m = times_;
  const double d = t_now - t_mode_;
  switch (mode_) {
    case Mode::Pushed: m.pushed += d; break;
    case Mode::Surface: m.surface += d; break;
    case Mode::Flight: m.flight += d; break;
    case Mode::Rest: m.rest += d; break;
  }
  return m;
}

void RigidSlider::enter(Mode m, double t, double* y) {
  times_ = mode_times(t);
  t_mode_ = t;
  if (m == Mode::Flight && mode_ != Mode::Flight) ++takeoffs_;
  mode_ = m;
  events_.clear();
  const bool pw = prof_.piecewise();
  switch (m) {
    case Mode::Pushed:
      y[VX] = p_.V;
      y[Y] = prof_.h(facet_, y[X]);
      y[VY] = prof_.dh(facet_, y[X]) * p_.V;
      if (p_.mu0 * prof_.dh(facet_, y[X]) >= 1)
        fail("the piston wedges the object: mu0 * slope >= 1 (friction angle + slope angle >= 90 deg)");
      events_ = {Ev::PistonForce, Ev::NormalForce};
      if (pw) events_.push_back(Ev::FacetEnd);
      break;
    case Mode::Surface:
      y[Y] = prof_.h(facet_, y[X]);
      y[VY] = prof_.dh(facet_, y[X]) * y[VX];
      if (y[VX] != 0) sigma_ = y[VX] > 0 ? 1 : -1;
      events_ = {Ev::NormalForce};
      if (piston_drive()) events_.push_back(Ev::CatchUp);
      if (pw) { events_.push_back(Ev::FacetEnd); events_.push_back(Ev::FacetBegin); }
      if (p_.mu0 > 0) events_.push_back(Ev::VelocityZero);
      break;
    case Mode::Flight:
      events_ = {Ev::Landing, Ev::MissedLanding};
      if (pw) { events_.push_back(Ev::FacetEnd); events_.push_back(Ev::FacetBegin); }
      if (piston_drive() && !touching_) events_.push_back(Ev::CatchUp);
      break;
    case Mode::Rest:
      y[VX] = 0; y[VY] = 0;
      if (piston_drive()) events_.push_back(Ev::CatchUp);
      break;
  }
}

void RigidSlider::impact(double t, double* y, std::vector<Contact> cs) {
  const double E0 = mechanical_energy(y);
  double Pp = 0;
  impact_and_choose_mode(t, y, cs, Pp);
  // Energy lost: everything the impulses and the choice of the next mode (a slowly separating
  // contact below v_rest kept closed, Zeno sequences ended at rest) took away.
  impact_loss_ += E0 + p_.V * Pp - mechanical_energy(y);
}

void RigidSlider::impact_and_choose_mode(double t, double* y, std::vector<Contact>& cs, double& Pp) {
  const double M = p_.M, V = p_.V;
  ImpactResult r = resolve_impact(M, y[VX], y[VY], cs);
  if (!r.solved) { fail("impact problem without solution at t = " + std::to_string(t)); return; }
  Pp = 0;
  for (const auto& c : cs) if (c.kind == ContactKind::Piston) Pp += c.impulse;
  y[WDRIVE] += V * Pp;
  impulsive_work_ += V * Pp;
  y[VX] = r.vx;
  y[VY] = r.vy;
  const double tol = v_rest_;
  // which contacts persist after the impact
  std::vector<Contact> fixed;
  bool piston_on = false;
  long surf_facet = std::numeric_limits<long>::min();
  // the piston stays on only if the object is not faster than it (it cannot pull)
  const double tol_piston = 1e-12 * (std::abs(r.vx) + V);
  for (const auto& c : cs) {
    if (c.u_after > (c.kind == ContactKind::Piston ? tol_piston : tol)) continue;  // separating
    if (c.kind == ContactKind::Piston) piston_on = true;
    else {
      fixed.push_back(c);
      if (c.kind == ContactKind::Surface) {
        // prefer the facet ahead (larger index) when two facets touch
        surf_facet = std::max(surf_facet, c.facet);
      }
    }
  }
  const double speed = std::hypot(r.vx, r.vy);
  const bool corner = std::count_if(cs.begin(), cs.end(), [](const Contact& c) { return c.kind != ContactKind::Piston; }) >= 2;
  if (fixed.size() >= 2 || (corner && fixed.size() == 1 && speed <= tol && !piston_on)) {
    // at rest in a concave corner (or the end of a Zeno sequence of corner impacts)
    rest_contacts_ = fixed;
    if (rest_contacts_.size() == 1 && corner)
      for (const auto& c : cs) if (c.kind != ContactKind::Piston && c.facet != fixed[0].facet) rest_contacts_.push_back(c);
    if (p_.drive == Drive::Force) {
      const long ahead = surf_facet;
      const double hp = prof_.dh(ahead, y[X]);
      if (p_.F - p_.W * hp > p_.mu0 * (p_.W + p_.F * hp)) {  // pushed up the facet ahead
        facet_ = ahead; y[VX] = 0; y[VY] = 0; sigma_ = 1;
        enter(Mode::Surface, t, y);
        return;
      }
      arrested_ = true;
    }
    enter(Mode::Rest, t, y);
    return;
  }
  if (fixed.size() == 1 && fixed[0].kind == ContactKind::Surface) {
    facet_ = fixed[0].facet;
    Mode m = Mode::Surface;
    if (piston_on) {
      double Fp, N;
      pushed_forces(y[X], Fp, N);
      if (Fp > 0) m = Mode::Pushed;
    }
    touching_ = false;
    if (m == Mode::Surface && p_.mu0 > 0 && std::abs(y[VX]) <= tol) {
      // at rest on a slope with friction: stuck if the friction cone holds the applied forces
      const double hp = prof_.dh(facet_, y[X]), Fd = drive_force();
      const double Ft = Fd - p_.W * hp, Nn = p_.W + Fd * hp;
      if (std::abs(Ft) <= p_.mu0 * Nn) {
        rest_contacts_ = {fixed[0]};
        if (p_.drive == Drive::Force) arrested_ = true;
        enter(Mode::Rest, t, y);
        return;
      }
      sigma_ = Ft > 0 ? 1 : -1;
    }
    enter(m, t, y);
    double Fp, N;
    contact_forces(t, y, Fp, N);
    if (N < 0) {
      if (m == Mode::Pushed && prof_.dh(facet_, y[X]) < 0) {
        fail("pushed down a slope, the object would need a negative normal force, and flight is not consistent "
             "either (viscous lift exceeds the weight): reduce --damping or the piston velocity");
        return;
      }
      touching_ = piston_on;
      enter(Mode::Flight, t, y);
    }
    return;
  }
  // no fixed contact (or only the wall): flight
  touching_ = piston_on;
  if (touching_) y[VX] = V;
  enter(Mode::Flight, t, y);
}

EventAction RigidSlider::on_event(double t, double* y, std::span<const int> fired) {
  // priority: geometry first, then impacts, then force thresholds
  static constexpr Ev order[] = {Ev::FacetEnd, Ev::FacetBegin, Ev::CatchUp, Ev::Landing,
                                 Ev::NormalForce, Ev::PistonForce, Ev::VelocityZero};
  Ev ev = events_[fired[0]];
  for (Ev cand : order) {
    bool found = false;
    for (int i : fired) if (events_[i] == cand) { ev = cand; found = true; break; }
    if (found) break;
  }
  const Mode m = mode_;
  const bool contact = (m == Mode::Pushed || m == Mode::Surface);
  // Spurious roots from round-off (a slow object sitting on a corner, x - x_c flickering around 0):
  // a crossing against the direction of motion is not a crossing.
  const bool approaching_surface = [&] {
    const Contact c = surface_contact(facet_, y[X]);
    return c.nx * y[VX] + c.ny * y[VY] < 0;
  }();
  const bool spurious = (ev == Ev::FacetEnd && y[VX] <= 0) || (ev == Ev::FacetBegin && y[VX] >= 0) ||
                        (ev == Ev::CatchUp && y[VX] >= p_.V) || (ev == Ev::Landing && !approaching_surface);
  if (spurious) return EventAction::Continue;
  if (ev == Ev::MissedLanding) {
    fail("at t = " + std::to_string(t) + " the object is H/2 below the surface: a landing was missed "
         "(integration too coarse: reduce --dt or --rtol)");
    return EventAction::Stop;
  }
  // remove the integration drift of the constrained coordinates before any transition
  if (contact) {
    if (m == Mode::Pushed) y[VX] = p_.V;
    y[Y] = prof_.h(facet_, y[X]);
    y[VY] = prof_.dh(facet_, y[X]) * y[VX];
  } else if (m == Mode::Rest) {
    y[VX] = 0;
    y[VY] = 0;
  }
  switch (ev) {
    case Ev::PistonForce:
      enter(Mode::Surface, t, y);
      break;
    case Ev::NormalForce:
      if (m == Mode::Pushed) {
        const double hp = prof_.dh(facet_, y[X]);
        if (p_.eta * hp * p_.V < 0) {  // flight gap acceleration eta h' V / M < 0: flight inconsistent
          fail("at t = " + std::to_string(t) + " the pushed object would need a negative normal force on a "
               "descending slope and flight is not consistent either (viscous lift exceeds the weight): "
               "reduce --damping or the piston velocity");
          return EventAction::Stop;
        }
      }
      touching_ = (m == Mode::Pushed);
      enter(Mode::Flight, t, y);
      break;
    case Ev::FacetEnd: {
      const double xc = prof_.facet_end(facet_);
      const Corner c = prof_.corner_after(facet_);
      if (!contact) { ++facet_; enter(m, t, y); break; }  // flight over a corner
      y[X] = xc;
      y[Y] = prof_.h(facet_, xc);
      if (c == Corner::Convex || c == Corner::Drop) {
        ++facet_;
        touching_ = (m == Mode::Pushed);
          enter(Mode::Flight, t, y);
      } else if (c == Corner::Concave) {
        ++corner_impacts_;
        std::vector<Contact> cs{surface_contact(facet_ + 1, xc), surface_contact(facet_, xc)};
        if (m == Mode::Pushed) cs.push_back(piston_contact());
        impact(t, y, cs);
      } else {
        ++facet_;
        enter(m, t, y);
      }
      break;
    }
    case Ev::FacetBegin: {
      const double xc = prof_.facet_begin(facet_);
      const Corner c = prof_.corner_after(facet_ - 1);
      if (!contact) {  // flight backwards over a facet boundary
        if (c == Corner::Drop && y[Y] < prof_.h(facet_ - 1, xc)) {
          y[X] = xc;
          impact(t, y, {wall_contact()});
        } else {
          --facet_;
          enter(m, t, y);
        }
        break;
      }
      y[X] = xc;
      y[Y] = prof_.h(facet_, xc);
      if (c == Corner::Convex) {
        --facet_;
        touching_ = false;
          enter(Mode::Flight, t, y);
      } else if (c == Corner::Concave) {
        ++corner_impacts_;
        impact(t, y, {surface_contact(facet_ - 1, xc), surface_contact(facet_, xc)});
      } else if (c == Corner::Drop) {
        ++corner_impacts_;
        impact(t, y, {wall_contact(), surface_contact(facet_, xc)});
      } else {
        --facet_;
        enter(m, t, y);
      }
      break;
    }
    case Ev::CatchUp: {
      ++catches_;
      y[X] = piston_position(t);
      std::vector<Contact> cs{piston_contact()};
      if (m == Mode::Surface) cs.push_back(surface_contact(facet_, y[X]));
      if (m == Mode::Rest) for (const auto& c : rest_contacts_) cs.push_back(c);
      impact(t, y, cs);
      break;
    }
    case Ev::Landing: {
      ++landings_;
      std::vector<Contact> cs{surface_contact(facet_, y[X])};
      if (touching_) cs.push_back(piston_contact());
      y[Y] = prof_.h(facet_, y[X]);
      impact(t, y, cs);
      break;
    }
    case Ev::VelocityZero: {
      const double hp = prof_.dh(facet_, y[X]), Fd = drive_force();
      const double Ft = Fd - p_.W * hp, Nn = p_.W + Fd * hp;
      y[VX] = 0;
      if (std::abs(Ft) <= p_.mu0 * Nn) {
        rest_contacts_ = {surface_contact(facet_, y[X])};
        if (p_.drive == Drive::Force) { arrested_ = true; enter(Mode::Rest, t, y); return EventAction::Stop; }
        enter(Mode::Rest, t, y);
      } else {
        sigma_ = Ft > 0 ? 1 : -1;
        enter(Mode::Surface, t, y);
      }
      break;
    }
    case Ev::MissedLanding:
      break;  // handled before the switch (the run stops)
  }
  if (failed()) return EventAction::Stop;
  if (arrested_ && p_.drive == Drive::Force) return EventAction::Stop;
  return EventAction::Continue;
}

}  // namespace fl::slider
