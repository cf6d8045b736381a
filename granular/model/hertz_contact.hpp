#pragma once
// Normal contact law of the model material (paper Sec. II.A), reduced units a = m = P = 1.
//   elastic  F_e = (E~/3) sqrt(a) h^{3/2}                      (Eq. 1), E~ = P kappa^{3/2}
//   viscous  F_v = zeta sqrt(2 m K) hdot                       (Eq. 2)
// with K = K_N = dF_e/dh = (E~/2) sqrt(a) h^{1/2} (tangent: Eq. 2 as printed) or
// K = F_e/h = (2/3) K_N (secant: the reading that reproduces the e_N the paper quotes in
// Sec. III.B.3; docs/granular.md derives it). Both give F_v = c_v h^{1/4} hdot:
//   tangent c_v = zeta sqrt(m E~) a^{1/4},  secant c_v = zeta sqrt(2/3 m E~) a^{1/4}.
// The total force is not clamped at zero (unless clamp): a contact exists while h > 0.
#include <cmath>
#include <string>

#include "granular/model/contact_law.hpp"

namespace fl::granular {

enum class DampingConvention { Tangent, Secant };

struct HertzContact {
  double kappa = 8.4e3;   // stiffness number (E~/P)^{2/3}
  double zeta = 0.98;     // damping coefficient
  DampingConvention convention = DampingConvention::Secant;
  bool clamp = false;     // clamp F_e + F_v at >= 0

  double E() const { return std::pow(kappa, 1.5); }            // E~ / P
  double elastic_coeff() const { return E() / 3.0; }           // F_e = ke h^{3/2}
  double viscous_coeff() const {                               // F_v = cv h^{1/4} hdot
    const double f = convention == DampingConvention::Tangent ? 1.0 : std::sqrt(2.0 / 3.0);
    return zeta * f * std::sqrt(E());
  }
  ContactCoeffs coeffs() const { return {elastic_coeff(), viscous_coeff()}; }  // the law's form (contact_law.hpp)
  double elastic_force(double h) const { return normal_force(coeffs(), h, 0.0, false); }  // the law at rest (contact_law.hpp)
  double elastic_energy(double h) const { return 0.4 * elastic_coeff() * h * h * std::sqrt(h); }
  double tangent_stiffness(double h) const { return 1.5 * elastic_coeff() * std::sqrt(h); }
  // Overlap at which F_e = f (for the time-step choice).
  double overlap_at_force(double f) const { return std::pow(f / elastic_coeff(), 2.0 / 3.0); }
  // Period of the linearised two-grain oscillation (reduced mass m/2) at contact force f.
  double contact_period(double f) const {
    return 2 * M_PI / std::sqrt(2.0 * tangent_stiffness(overlap_at_force(f)));
  }
};

DampingConvention parse_convention(const std::string& s);  // "tangent" | "secant"
const char* to_string(DampingConvention c);

// Head-on collision of two grains (paper's e_N, Sec. III.B.3), integrated to high accuracy in
// the relative coordinate: (m/2) h'' = -F_e(h) - F_v(h, h'), h(0) = 0, h'(0) = v0.
struct CollisionResult {
  double e_N = 0;              // rebound / impact relative normal velocity; 0 when the pair sticks
  bool sticks = false;         // overlap decays to zero without separating
  double duration = 0;         // in units of sqrt(m/(aP)) (to separation, or to 1e-6 of the peak if it sticks)
  double duration_linear = 0;  // in units of the linearised period at the peak force
  double peak_overlap = 0;     // in units of a
  double peak_force = 0;
};
// Throws std::invalid_argument for a kappa or zeta outside the model's range.
void check_material(const HertzContact& c);
CollisionResult collide(const HertzContact& c, double v0 = 1.0);

// zeta giving a requested e_N in (0, 1) for the convention (bisection on collide()).
double zeta_for_restitution(double e_N, DampingConvention conv, double kappa = 8.4e3);

// Default time step: 1/40 of the linearised contact period at a contact force of 10 P a^2
// (docs/granular.md, time step study).
double default_dt(const HertzContact& c);
// The time step of a run asked for with `--dt dt`: dt itself, or default_dt(c) for 0; anything else
// (negative, NaN, infinite) throws naming --dt. The one place a "0: the default" dt is resolved.
double resolve_dt(double dt, const HertzContact& c);

}  // namespace fl::granular
