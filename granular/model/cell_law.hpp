#pragma once
// The inertial cell law's two half kicks (engine.hpp gives the equations), for one controlled
// degree of freedom x (ln L_a, or gamma) with rate x' and acceleration x'':
//   start of the step:  x'_{1/2} = x' + h/2 x''                      (cell_first_kick)
//   drift:              x += h x'_{1/2}  (ln L_a: L_a *= exp(h x'_{1/2}); the engine's advance_cell)
//   end of the step:    x'' = (V s - eta x'~) / W,  x'~ = x'_{1/2} + h/2 x''_old  (predicted, as the
//                       grains' dashpots see their velocities);  x' = x'_{1/2} + h/2 x''   (cell_second_kick)
// with |x'| <= cap. The same velocity-Verlet stages as the grains, so with a linear stress error
// s = -K x the pair is a damped oscillator integrated to second order (tests/test_granular.cpp).
#include <algorithm>

namespace fl::granular {

inline double cell_first_kick(double rate, double acc, double h, double cap) {
  return std::clamp(rate + 0.5 * h * acc, -cap, cap);
}

inline double cell_second_kick(double rate_half, double& acc, double V, double s, double W, double eta, double h,
                               double cap) {
  const double predicted = rate_half + 0.5 * h * acc;
  acc = (V * s - eta * predicted) / W;
  return std::clamp(rate_half + 0.5 * h * acc, -cap, cap);
}

}  // namespace fl::granular
