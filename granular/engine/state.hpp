#pragma once
// The engine's data, split as MuJoCo splits mjModel / mjData:
//   Model     - what is constant during a run: the contact law and the numerical options;
//   State     - everything a restart needs, and nothing else: the cell and its control targets,
//               grain positions, velocities, forces, accelerations, cell rates, stress, time,
//               steps. One definition serves the engine, the configuration file and checkpoints;
//   Workspace - derived and scratch data (neighbour list, predicted velocities, ...), private to
//               the engine (engine.hpp).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "granular/model/contact_memory.hpp"
#include "granular/model/hertz_contact.hpp"
#include "granular/model/lees_edwards_cell.hpp"
#include "granular/engine/backend.hpp"
#include "granular/kernels/pair_forces.hpp"

namespace fl::granular {

using Mat3 = Eigen::Matrix3d;

// How a stress-controlled cell degree of freedom x (epsilon_a = ln L_a, or gamma) follows the
// stress (engine.hpp gives the equations):
//   FirstOrder - dx/dt = (stress error) / (kappa P tau_c): an overdamped law scaled by the elastic
//                modulus (the historical law, kept for comparison);
//   Inertial   - W d2x/dt2 = V (stress error) - eta dx/dt with W = c_W N m L^2 and eta a fraction
//                zeta_c of the critical damping of the elastic breathing mode (Parrinello-Rahman /
//                Andersen type): a stationary state has <stress error> = 0 exactly.
enum class CellLaw { FirstOrder, Inertial };
CellLaw parse_cell_law(const std::string& s);  // "first-order" | "inertial"
const char* to_string(CellLaw l);

// How a stress-controlled shear (procedure S) follows sigma_12 + tau:
//   Cell  - as the axes (the CellLaw above; its first-order law is scaled by kappa);
//   Creep - first order in inertial-number units, gdot sqrt(m/(aP)) = I_S (sigma_12 + tau) / dtau_S,
//           |gdot| <= rate_max: a kappa-free creep law (a pack that flows at I carries
//           tau - I dtau_S / I_S, within dtau_S of tau at I = I_S; paper Eq. 6: the material's own
//           d mu*/dI is ~10-50 near the quasistatic limit, the law's dtau_S / I_S = 100 by default).
enum class ShearLaw { Cell, Creep };
ShearLaw parse_shear_law(const std::string& s);  // "cell" | "creep"
const char* to_string(ShearLaw l);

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
  double max_rate = 1e-3;                        // rate_max (both laws: |rate| <= rate_max)
  CellLaw law = CellLaw::FirstOrder;
  double mass = 0.01;                            // inertial: c_W in W = c_W N m L^2
  double damping = 0.05;                         // inertial: zeta_c, fraction of the critical damping
  ShearLaw shear_law = ShearLaw::Cell;           // law of a stress-controlled shear
  double creep_rate = 1e-4;                      // creep: I_S
  double creep_stress = 0.01;                    // creep: dtau_S [P]
  bool shear_inertial() const { return stress_shear && law == CellLaw::Inertial && shear_law == ShearLaw::Cell; }
};

// Throws std::invalid_argument naming a bad control parameter (non-positive, non-finite).
void check_control(const CellControl& c);

struct EngineOptions {
  double dt = 1e-3;
  double skin = 0.1;   // Verlet skin, in units of a (changes no result bit; 0.1 measured 3-5 % faster than 0.2)
  int threads = 1;
  long sort_interval = 1000;   // reorder grains along the bins every this many steps (cache locality); 0: never
  Backend backend;     // how the loops are compiled and scheduled (backend.hpp): never what they compute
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
  std::vector<GrainId> id; // each grain's identity, through sorts and files (empty: 0 .. N-1 in order)
  ContactMemory memory;    // per-contact values of a law with history (contact_memory.hpp); width 0: none
  double erate[3] = {0, 0, 0};  // cell strain rates d ln L_a / dt (at the end of the last step)
  double gdot = 0;              // shear rate
  double cell_acc[4] = {0, 0, 0, 0};  // inertial law: d2 ln L_a/dt2 (a = 0..2), d2 gamma/dt2 (3), of the last step
  Mat3 stress = Mat3::Zero();   // of the last step
  double time = 0;
  long steps = 0;
  // true when f, a, erate, gdot and stress belong to the positions (a restart continues exactly)
  bool has_dynamics = false;
};

}  // namespace fl::granular
