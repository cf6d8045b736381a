#pragma once
// The rigid, event-driven slider (spec "Equations" and "Non-smooth details"): a point of mass M on
// a rigid unilateral profile, pushed by a rigid unilateral piston (or a constant force F).
// Modes and their equations (s = sqrt(1 + h'^2), sigma = sliding direction):
//   Surface : M a = F_d - eta x' - N (h' + sigma mu0)/s,  N = (M h'' x'^2 + W + F_d h')/s
//   Pushed  : x' = V,  N = (M h'' V^2 + W + eta h' V) s/(1 - mu0 h'),  F_p = eta V + N (h' + mu0)/s
//   Flight  : M x'' = F_d, M y'' = -W (no viscous force in flight)
//   Rest    : at rest in a concave corner (or stuck by friction), waiting for the piston
// Transitions are events: F_p -> 0 (object runs ahead), N -> 0 (take-off), piston catches up
// (plastic impact), landing (restitution e), corners of piecewise profiles, x' -> 0 with friction.
// State y = [x, y, x', y', W_drive, E_diss, int y dt, int de dt] (de = M/2 ((x'-V)^2 + y'^2)).
#include <string>
#include <vector>

#include "common/ode_system.hpp"
#include "impact.hpp"
#include "profile.hpp"
#include "slider_params.hpp"

namespace fl::slider {

enum class Mode { Pushed, Surface, Flight, Rest };
const char* to_string(Mode m);

struct ModeTimes { double pushed = 0, surface = 0, flight = 0, rest = 0; };

class RigidSlider final : public OdeSystem {
public:
  enum : int { X, Y, VX, VY, WDRIVE, DISS, IY, IK, NSTATE };

  RigidSlider(const Profile& profile, const SliderParams& p);

  // Initial state: at rest at x0 on the surface; piston (if any) touching at t = 0.
  std::vector<double> initial_state(double x0);
  // Apply the t = 0 piston contact (an impact if the object is at rest).
  void start(double t0, std::vector<double>& y);

  std::size_t size() const override { return NSTATE; }
  void rhs(double t, const double* y, double* ydot) override;
  std::size_t num_events() const override { return events_.size(); }
  void events(double t, const double* y, double* g) override;
  int event_direction(std::size_t i) const override;
  EventAction on_event(double t, double* y, std::span<const int> fired) override;

  Mode mode() const { return mode_; }
  long facet() const { return facet_; }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  bool arrested() const { return arrested_; }

  // Contact forces in the current mode at (t, y): piston force F_p and normal force N.
  void contact_forces(double t, const double* y, double& Fp, double& N) const;
  double piston_position(double t) const { return xp0_ + p_.V * t; }
  double mechanical_energy(const double* y) const;

  // Bookkeeping
  double impact_loss() const { return impact_loss_; }       // >= 0 (kinetic energy lost at impacts)
  double impulsive_work() const { return impulsive_work_; } // V * piston impulses (in W_drive)
  long takeoffs() const { return takeoffs_; }
  long landings() const { return landings_; }
  long catches() const { return catches_; }
  long corner_impacts() const { return corner_impacts_; }
  ModeTimes mode_times(double t_now) const;

private:
  enum class Ev { PistonForce, NormalForce, FacetEnd, FacetBegin, CatchUp, Landing, VelocityZero, MissedLanding };
  void enter(Mode m, double t, double* y);
  void surface_accel(double t, const double* y, double& a, double& N) const;
  void pushed_forces(double x, double& Fp, double& N) const;
  bool piston_drive() const { return p_.drive == Drive::Piston; }
  double drive_force() const { return p_.drive == Drive::Force ? p_.F : 0.0; }
  // Resolve an impact with the given contacts, account energy, choose the next mode.
  void impact(double t, double* y, std::vector<Contact> contacts);
  void impact_and_choose_mode(double t, double* y, std::vector<Contact>& contacts, double& piston_impulse);
  Contact surface_contact(long k, double x) const;
  Contact piston_contact() const;
  Contact wall_contact() const;
  void fail(const std::string& msg) { if (error_.empty()) error_ = msg; }

  const Profile& prof_;
  SliderParams p_;
  double xp0_ = 0;
  Mode mode_ = Mode::Surface;
  long facet_ = 0;
  int sigma_ = 1;             // sliding direction for friction
  bool touching_ = false;     // flight: moving with the piston (x' = V, x = x_p)
  std::vector<Contact> rest_contacts_;
  std::vector<Ev> events_;
  std::string error_;
  bool arrested_ = false;
  double impact_loss_ = 0, impulsive_work_ = 0;
  long takeoffs_ = 0, landings_ = 0, catches_ = 0, corner_impacts_ = 0;
  ModeTimes times_;
  double t_mode_ = 0;
  double v_rest_;
};

}  // namespace fl::slider
