#pragma once
// The 3D bead-pack engine: N frictionless spheres (diameter a = 1, mass m = 1, reduced units with
// P = 1; paper Sec. II.A) in a LeesEdwardsCell whose four strain components (L1, L2, L3, gamma)
// are each held or driven to a target stress (paper Table I). Velocity Verlet on the peculiar
// velocities u (relative to the affine field v_aff = G x, G = diag(e1, e2, e3) + gdot e1 e2):
//   s' = h^{-1} u,   m u' = F - m G u   (SLLOD term: kinetic energy of the fluctuations consistent
//   with the kinetic stress), cell h' = G h.
// Stress (paper Sec. II.B, compressive positive):
//   sigma = (1/V) [ sum_contacts F d n (x) n + sum_grains m u (x) u ].
// Cell control (first-order, overdamped): for a stress-controlled axis
//   e_a = clamp( (sigma_aa - P_a) / (kappa P tau_c), +-rate_max ),  and e_a = -rate_max while
//   sigma_aa < P_a / 2 (a dilute gas is compressed at the largest rate, whatever kappa),
// and for a stress-controlled shear (procedure S) gdot = clamp( (sigma_12 + tau) / (kappa P tau_c), ... ):
// sigma_12 < 0 under positive shear with this sign convention, so a too negative sigma_12 (more shear
// stress than tau) slows the shear down, and sigma_12 -> -tau. tau_c and rate_max are in units
// of sqrt(m/(aP)); docs/granular.md shows the results do not depend on them.
#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "hertz_contact.hpp"
#include "lees_edwards_cell.hpp"
#include "neighbor_list.hpp"

namespace fl::granular {

using Mat3 = Eigen::Matrix3d;

struct ForeignForce { int j; double fx, fy, fz; };  // a force on another thread's grain

struct CellControl {
  bool stress_axis[3] = {false, false, false};  // true: sigma_aa driven to target_axis[a]
  double target_axis[3] = {1.0, 1.0, 1.0};
  double rate_axis[3] = {0.0, 0.0, 0.0};         // fixed strain rates of held axes (usually 0)
  bool stress_shear = false;                     // true: sigma_12 driven to -tau (shear stress tau >= 0)
  double shear_rate = 0.0;                       // fixed gdot when !stress_shear
  double tau = 0.0;
  double relax_time = 0.1;                       // tau_c
  double max_rate = 1e-3;                        // rate_max
};

struct EngineOptions {
  double dt = 1e-3;
  double skin = 0.2;   // Verlet skin, in units of a
  int threads = 1;
  bool always_stress = false;  // compute the stress every step even if no control needs it
  long sort_interval = 1000;   // reorder grains along the bins every this many steps (cache locality); 0: never
};

class Engine {
public:
  Engine(const HertzContact& contact, const LeesEdwardsCell& cell, std::vector<Vec3> scaled_positions,
         std::vector<Vec3> peculiar_velocities, const CellControl& control, const EngineOptions& opt);

  void step();
  void run(long nsteps) { for (long k = 0; k < nsteps; ++k) step(); }

  // ---- state (public for I/O, analysis and tests; the engine owns the invariants)
  std::size_t size() const { return s_.size(); }
  const std::vector<Vec3>& scaled() const { return s_; }
  const std::vector<Vec3>& velocities() const { return u_; }   // peculiar velocities
  const std::vector<Vec3>& forces() const { return f_; }
  const LeesEdwardsCell& cell() const { return cell_; }
  const HertzContact& contact() const { return contact_; }
  CellControl& control() { return control_; }
  // Replace the control law: held axes and a held shear take their fixed rates now.
  void set_control(const CellControl& c);
  const CellControl& control() const { return control_; }
  const EngineOptions& options() const { return opt_; }
  double time() const { return time_; }
  long steps() const { return steps_; }
  double strain_rate(int a) const { return erate_[a]; }
  double shear_rate() const { return gdot_; }
  // Restore dynamical state exactly (restart files).
  void restore(double time, long steps, const double erate[3], double gdot, const Mat3& stress,
               const std::vector<Vec3>* forces = nullptr, const std::vector<Vec3>* accelerations = nullptr);
  const std::vector<Vec3>& accelerations() const { return a_; }

  // ---- observables
  const Mat3& stress() const { return stress_; }  // as of the last step (if computed)
  // Whether stress() is updated every step (a stress control or always_stress needs it).
  bool stress_every_step() const { return need_stress(); }
  Mat3 compute_stress(Mat3* contact_part = nullptr) const;  // recomputed from the current state
  double kinetic_energy() const;                             // sum m u^2 / 2
  double max_force_residual() const;                         // max_i |F_i| (contact forces)
  double solid_fraction() const;
  double potential_energy() const;                           // sum of Hertz energies
  long neighbor_builds() const { return nl_.builds(); }
  // Pairs with a positive overlap at the last force evaluation (counted in the force loop: free).
  long overlapping_pairs() const { return overlapping_pairs_; }
  std::size_t neighbor_pairs() const { return nl_.pairs(); }
  // Contacts (pairs with overlap > 0): i, j, normal force (elastic + viscous), overlap.
  struct ContactRecord { int i, j; double force, overlap; Vec3 n; };
  std::vector<ContactRecord> contacts() const;
  // compute_stress from contacts() already at hand (saves walking the neighbour list again).
  Mat3 compute_stress(const std::vector<ContactRecord>& contacts, Mat3* contact_part = nullptr) const;
  Vec3 real_position(std::size_t i) const { return cell_.to_real(s_[i]); }
  // Original index (order of the input) of each grain in engine order.
  const std::vector<long>& ids() const { return id_; }
  // Total momentum (peculiar).
  Vec3 momentum() const;
  // For tests: recompute forces now (no integration step).
  void refresh_forces();

private:
  void compute_forces(const std::vector<Vec3>& u_for_damping);
  void accelerations_from_forces();
  void update_cell(double dt);
  void maybe_rebuild(double max_disp2);
  void rebuild();
  void wrap_positions();
  void spatial_sort();
  bool need_stress() const;

  HertzContact contact_;
  LeesEdwardsCell cell_;
  CellControl control_;
  EngineOptions opt_;
  std::vector<Vec3> s_, u_, f_, a_, upred_, disp_;
  std::vector<std::vector<ForeignForce>> foreign_;  // per thread
  std::vector<long> id_;  // original index of each grain (the engine reorders them)
  NeighborList nl_;
  LeesEdwardsCell cell_at_build_;
  double erate_[3] = {0, 0, 0};
  double gdot_ = 0;
  Mat3 stress_ = Mat3::Zero();
  Mat3 contact_stress_sum_ = Mat3::Zero();  // sum F d n n of the last force evaluation
  double time_ = 0;
  long overlapping_pairs_ = 0;
  long steps_ = 0;
  double ke_coef_, cv_coef_;
};

}  // namespace fl::granular
