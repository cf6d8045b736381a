#pragma once
// The engine's data, split as MuJoCo splits mjModel / mjData:
//   Model     - what is constant during a run: the contact law and the numerical options;
//   State     - everything a restart needs, and nothing else: the cell and its control targets,
//               grain positions, velocities, forces, accelerations, cell rates, stress, time,
//               steps. One definition serves the engine, the configuration file and checkpoints;
//   Workspace - derived and scratch data (neighbour list, predicted velocities, ...), private to
//               the engine (engine.hpp).
#include <Eigen/Dense>
#include <vector>

#include "hertz_contact.hpp"
#include "lees_edwards_cell.hpp"

namespace fl::granular {

using Mat3 = Eigen::Matrix3d;

// Targets of the cell control (paper Table I): each axis and the shear are either held at a
// fixed rate or driven to a target stress. Procedures change them between stages (set_control),
// so they belong to the state, like mjData's controls.
struct CellControl {
  bool stress_axis[3] = {false, false, false};  // true: sigma_aa driven to target_axis[a]
  double target_axis[3] = {1.0, 1.0, 1.0};
  double rate_axis[3] = {0.0, 0.0, 0.0};         // fixed strain rates of held axes (usually 0)
  bool stress_shear = false;                     // true: sigma_12 driven to -tau (shear stress tau >= 0)
  double shear_rate = 0.0;                       // fixed gdot when !stress_shear
  double tau = 0.0;
  double relax_time = 0.1;                       // tau_c of the first-order law
  double max_rate = 1e-3;                        // rate_max
};

struct EngineOptions {
  double dt = 1e-3;
  double skin = 0.2;   // Verlet skin, in units of a
  int threads = 1;
  bool always_stress = false;  // compute the stress every step even if no control needs it
  long sort_interval = 1000;   // reorder grains along the bins every this many steps (cache locality); 0: never
};

struct Model {
  HertzContact contact;
  EngineOptions options;
};

struct State {
  LeesEdwardsCell cell;
  CellControl control;
  std::vector<Vec3> s, u;  // scaled positions, peculiar velocities
  std::vector<Vec3> f, a;  // forces and accelerations of the last step (empty: not known, recomputed)
  double erate[3] = {0, 0, 0};  // cell strain rates d ln L_a / dt
  double gdot = 0;              // shear rate
  Mat3 stress = Mat3::Zero();   // of the last step
  double time = 0;
  long steps = 0;
  // true when f, a, erate, gdot and stress belong to the positions (a restart continues exactly)
  bool has_dynamics = false;
};

}  // namespace fl::granular
