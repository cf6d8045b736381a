#pragma once
// FIRE, the fast inertial relaxation engine (Bitzek, Koskinen, Gähler, Moseler, Gumbsch,
// PRL 97, 170201 (2006)), as an observer of the engine's own velocity-Verlet steps: after each step
//   P = F~ . v~;  P > 0:  v~ <- (1 - alpha) v~ + alpha |v~| F~/|F~|, and after n_min such steps in a
//                          row alpha <- f_alpha alpha;
//                 P <= 0: v~ <- 0, alpha <- alpha_start.
// With the inertial cell law (damping 0) on stress-controlled axes and shear, the descent minimises
// the enthalpy at fixed stress, H = E_Hertz + sum_a P_a V eps_a - tau V gamma (the cell's
// generalised forces are V (sigma - target)), over grains and cell together: a protocol-free
// reference for procedure S. The time step stays the engine's (the contact's stability limit).
#include "granular/engine/engine.hpp"

namespace fl::granular {

struct FireParameters {
  double alpha_start = 0.1, f_alpha = 0.99;
  int n_min = 5;
};

class Fire {
public:
  explicit Fire(const FireParameters& p = {}) : p_(p), alpha_(p.alpha_start) {}
  // after each engine step
  void operator()(Engine& e) {
    const Engine::FireSums s = e.fire_sums();
    if (s.power > 0) {
      e.fire_mix(alpha_, s);
      if (++n_pos_ > p_.n_min) alpha_ *= p_.f_alpha;
    } else {
      e.fire_freeze();
      alpha_ = p_.alpha_start;
      n_pos_ = 0;
      ++freezes_;
    }
  }
  long freezes() const { return freezes_; }

private:
  FireParameters p_;
  double alpha_;
  long n_pos_ = 0, freezes_ = 0;
};

}  // namespace fl::granular
