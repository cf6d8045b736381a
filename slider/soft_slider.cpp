#include "soft_slider.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fl::slider {

SoftSlider::SoftSlider(const Profile& prof, const SliderParams& p, double kappa_s, double zeta_n, bool clamp)
    : prof_(prof), p_(p), clamp_(clamp) {
  if (!(kappa_s > 0)) throw std::invalid_argument("--stiffness must be > 0");
  if (!(zeta_n >= 0)) throw std::invalid_argument("--contact-damping must be >= 0");
  k_ = kappa_s * p.W / prof.H();
  c_ = 2 * zeta_n * std::sqrt(k_ * p.M);
}

double SoftSlider::contact_period() const { return 2 * M_PI * std::sqrt(p_.M / k_); }

void SoftSlider::contact_forces(double t, const double* y, double& Fp, double& N) const {
  Fp = 0; N = 0;
  const double x = y[X];
  const double d = prof_.h(x) - y[Y];
  if (d > 0) {
    const double hp = prof_.dh(x);
    N = (k_ * d + c_ * (hp * y[VX] - y[VY])) * std::sqrt(1 + hp * hp);
    if (clamp_) N = std::max(0.0, N);
  }
  if (p_.drive == Drive::Piston) {
    const double dp = piston_position(t) - x;
    if (dp > 0) Fp = k_ * dp + c_ * (p_.V - y[VX]);
    if (clamp_) Fp = std::max(0.0, Fp);
  }
}

void SoftSlider::rhs(double t, const double* y, double* f) {
  const double M = p_.M, x = y[X], vx = y[VX], vy = y[VY];
  double fx = p_.drive == Drive::Force ? p_.F : 0.0, fy = -p_.W;
  double diss = 0, wdrive = p_.drive == Drive::Force ? p_.F * vx : 0.0;
  const double d = prof_.h(x) - y[Y];
  if (d > 0) {
    const double hp = prof_.dh(x);
    const double dd = hp * vx - vy;
    double Fm = k_ * d + c_ * dd;
    if (clamp_) Fm = std::max(0.0, Fm);
    fx += -Fm * hp;
    fy += Fm;
    diss += (Fm - k_ * d) * dd;
    const double s = std::sqrt(1 + hp * hp);
    const double vt = (vx + hp * vy) / s;  // tangential velocity
    fx += -p_.eta * vt / s;
    fy += -p_.eta * vt * hp / s;
    diss += p_.eta * vt * vt;
  }
  if (p_.drive == Drive::Piston) {
    const double dp = piston_position(t) - x;
    if (dp > 0) {
      const double ddp = p_.V - vx;
      double Fp = k_ * dp + c_ * ddp;
      if (clamp_) Fp = std::max(0.0, Fp);
      fx += Fp;
      wdrive += Fp * p_.V;
      diss += (Fp - k_ * dp) * ddp;
    }
  }
  f[X] = vx;
  f[Y] = vy;
  f[VX] = fx / M;
  f[VY] = fy / M;
  f[WDRIVE] = wdrive;
  f[DISS] = diss;
  f[IY] = y[Y];
  const double dv = vx - p_.V;
  f[IK] = 0.5 * M * (dv * dv + vy * vy);
}

double SoftSlider::total_energy(double t, const double* y) const {
  double E = 0.5 * p_.M * (y[VX] * y[VX] + y[VY] * y[VY]) + p_.W * y[Y];
  const double d = prof_.h(y[X]) - y[Y];
  if (d > 0) E += 0.5 * k_ * d * d;
  if (p_.drive == Drive::Piston) {
    const double dp = piston_position(t) - y[X];
    if (dp > 0) E += 0.5 * k_ * dp * dp;
  }
  return E;
}

}  // namespace fl::slider
