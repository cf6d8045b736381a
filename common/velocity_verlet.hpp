#pragma once
// The velocity-Verlet scheme, written once for every mechanical system of the suite: the slider's
// soft contact (through the OdeSystem adapter of fixed_step.cpp), the two models' tests, and the 3D
// bead pack (granular/engine/engine.cpp, grains and cell together). With a velocity predictor for
// dissipative forces (dashpots depend on velocities):
//   v_half = v + h/2 a(q, v)                 } kick_drift: one pass over the degrees of freedom
//   q'     = q + h v_half                    }
//   v~     = v_half + h/2 a(q, v)            } (predicted end-of-step velocity)
//   a'     = a(q', v~)                       forces
//   v'     = v_half + h/2 a'                 kick
// One force evaluation per step: a' is reused as a(q, v) by the next step. Second order, symplectic
// for conservative forces (docs/integration.md).
//
// A system exposes the three stages; there is no virtual call, and the system lays out its data as
// its hot loop needs (flat arrays for an OdeSystem, per-grain Vec3 arrays for the bead pack).
#include <concepts>

namespace fl {

template <class S>
concept MechanicalSystem = requires(S& s, double h) {
  s.kick_drift(h);  // v += h/2 a; v~ = v + h/2 a; q += h v   (a: the accelerations of the last forces())
  s.forces();       // a = a(q, v~)
  s.kick(h);        // v += h/2 a
};

template <MechanicalSystem S>
inline void velocity_verlet_step(S& s, double h) {
  s.kick_drift(h);
  s.forces();
  s.kick(h);
}

}  // namespace fl
