#pragma once
// Soft-contact slider: the surface and the piston become stiff unilateral springs with viscous
// damping (the analog of the beads' Hertz stiffness number kappa and damping zeta, Sec. II.A),
// integrated with the shared fixed-step integrators. Vertical penetration d = h(x) - y > 0:
//   contact force  F = (k d + c d') (-h', 1)       (d' = h' x' - y'; potential k d^2 / 2)
//   tangential viscous force -eta v_t while d > 0 (as in the rigid model)
// Piston penetration d_p = x_p(t) - x > 0: F_p = k d_p + c (V - x').
// k = kappa_s W / H (static deflection H / kappa_s), c = 2 zeta_n sqrt(k M).
// As for the beads (docs/granular.md, contact law), the total force is NOT clamped at zero by default: a contact lasts
// while the penetration is positive, and with zeta_n >= 1 (critical damping) an impact never
// rebounds (e = 0), so the model converges to the plastic rigid model as kappa_s grows. Clamping
// (clamp = true) makes a contact end when its force vanishes; a critically damped contact then
// rebounds with e = exp(-2) ~ 0.135 and the rigid limit is a different (non-plastic) model.
// State y = [x, y, x', y', W_drive, E_diss, int y dt, int de dt] as in RigidSlider.
#include "common/ode_system.hpp"
#include "profile.hpp"
#include "slider_params.hpp"

namespace fl::slider {

class SoftSlider final : public OdeSystem {
public:
  enum : int { X, Y, VX, VY, WDRIVE, DISS, IY, IK, NSTATE };
  SoftSlider(const Profile& prof, const SliderParams& p, double kappa_s, double zeta_n, bool clamp = false);
  std::size_t size() const override { return NSTATE; }
  std::size_t second_order_dof() const override { return 2; }
  void rhs(double t, const double* y, double* f) override;

  double stiffness() const { return k_; }
  double contact_period() const;  // 2 pi sqrt(M / k)
  double piston_position(double t) const { return xp0_ + p_.V * t; }
  void set_piston_origin(double xp0) { xp0_ = xp0; }
  // Kinetic + potential (gravity and both springs).
  double total_energy(double t, const double* y) const;
  void contact_forces(double t, const double* y, double& Fp, double& N) const;

private:
  const Profile& prof_;
  SliderParams p_;
  double k_, c_, xp0_ = 0;
  bool clamp_ = false;
};

}  // namespace fl::slider
