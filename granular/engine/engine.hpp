#pragma once
// The 3D bead-pack engine: N frictionless spheres (diameter a = 1, mass m = 1, reduced units with
// P = 1; paper Sec. II.A) in a LeesEdwardsCell whose four strain components (L1, L2, L3, gamma)
// are each held or driven to a target stress (paper Table I). The shared velocity-Verlet scheme
// (common/velocity_verlet.hpp) on the peculiar velocities u (relative to the affine field
// v_aff = G x, G = diag(e1, e2, e3) + gdot e1 e2):
//   s' = h^{-1} u,   m u' = F - m G u   (SLLOD term: kinetic energy of the fluctuations consistent
//   with the kinetic stress), cell h' = G h.
// Stress (paper Sec. II.B, compressive positive):
//   sigma = (1/V) [ sum_contacts F d n (x) n + sum_grains m u (x) u ].
// Cell control, for a stress-controlled axis with stress error s_a = sigma_aa - P_a and for a
// stress-controlled shear (procedure S) with s_12 = sigma_12 + tau (sigma_12 < 0 under positive
// shear in this sign convention: a too negative sigma_12 slows the shear, sigma_12 -> -tau):
//   first-order:  e_a = clamp( s_a / (kappa P tau_c), +-rate_max ),   gdot likewise with s_12;
//   inertial:     W_a de_a/dt = V s_a - eta_a e_a,   W_a = c_W N m L_a^2,
//                 eta_a = zeta_c 2 sqrt(W_a V M),   M = 0.4 kappa P (the elastic modulus of the
//                 breathing mode, B + 4G/3 ~ 0.25-0.5 kappa P), and the same for gamma with L_2;
//                 integrated with the grains by the velocity-Verlet stages (half kicks of e_a in
//                 kick_drift and control_cell, drift of ln L_a with the half-step rate), |e_a| <= rate_max.
// A stress-controlled shear may instead creep (ShearLaw::Creep, procedure S's default): gdot =
// clamp( I_S s_12 / dtau_S, +-rate_max ) in units sqrt(aP/m), the same for any kappa.
// First-order law: e_a = -rate_max while sigma_aa < P_a / 2 (a dilute gas is compressed at the
// largest rate, whatever kappa); the inertial law needs no such rule (a gas free-falls at the capped
// rate). tau_c and rate_max are in units of sqrt(m/(aP)).
#include <cstdint>
#include <string>
#include <vector>

#include "granular/model/contact_law.hpp"
#include "granular/kernels/neighbor_list.hpp"
#include "granular/engine/team_schedule.hpp"
#include "granular/kernels/grain_kernels.hpp"
#include "granular/kernels/pair_forces.hpp"
#include "granular/engine/state.hpp"

namespace fl::granular {

class Engine {
public:
  // Continues `state` under `model`. With state.has_dynamics (a restart file, a snapshot) the
  // stored forces, accelerations, rates and stress are taken as they are (bit-identical restart);
  // otherwise the rates start from the control's fixed values and the forces are computed.
  Engine(const Model& model, State state);
  // A fresh state from positions and velocities.
  Engine(const HertzContact& contact, const LeesEdwardsCell& cell, std::vector<Vec3> scaled_positions,
         std::vector<Vec3> peculiar_velocities, const CellControl& control, const EngineOptions& opt);

  // One time step, as named stages (engine.cpp).
  void step();
  // nsteps steps: step() after step() on one thread, or one thread team for all of them (threads > 1)
  void run(long nsteps);
  // Whether velocities, forces and the stress are all finite (checked by the step driver).
  bool finite() const;
  // Empty while the run is physical; else what blew up, with the advice (checked by the step
  // driver with finite()): a normal stress beyond 1e3 P or a kinetic energy beyond 1e2 P a^3 per
  // grain in a pack held at P - the signature of a time step too large for the contact.
  std::string blowup() const;

  // ---- model and state (the engine owns the invariants)
  const Model& model() const { return model_; }
  const State& state() const { return st_; }
  std::size_t size() const { return st_.s.size(); }
  const std::vector<Vec3>& scaled() const { return st_.s; }
  const std::vector<Vec3>& velocities() const { return st_.u; }   // peculiar velocities
  const std::vector<Vec3>& forces() const { return st_.f; }
  const std::vector<Vec3>& accelerations() const { return st_.a; }
  const std::vector<GrainId>& ids() const { return st_.id; }  // grain k's identity (contact_memory.hpp)
  const LeesEdwardsCell& cell() const { return st_.cell; }
  const HertzContact& contact() const { return model_.contact; }
  const EngineOptions& options() const { return model_.options; }
  const CellControl& control() const { return st_.control; }
  // Replace the control law: held axes and a held shear take their fixed rates now.
  void set_control(const CellControl& c);
  double time() const { return st_.time; }
  long steps() const { return st_.steps; }
  double strain_rate(int a) const { return st_.erate[a]; }
  double shear_rate() const { return st_.gdot; }

  // ---- observables
  const Mat3& stress() const { return st_.stress; }  // as of the last step (if computed; whole after run() returns)
  // Whether stress() is updated every step (a stress control needs it).
  bool stress_every_step() const { return need_stress(); }
  // the cell law reads sigma_22 alone (procedure D): run()'s inner steps sum only that component
  bool only_sigma22_controlled() const;
  Mat3 compute_stress(Mat3* contact_part = nullptr) const;  // recomputed from the current state
  double kinetic_energy() const;                             // sum m u^2 / 2
  double cell_kinetic_energy() const;                        // inertial law: sum W x'^2 / 2 over controlled dofs
  double max_force_residual() const;                         // max_i |F_i| (contact forces)
  double solid_fraction() const;
  double potential_energy() const;                           // sum of Hertz energies
  long neighbor_builds() const { return ws_.nl.builds(); }
  // Pairs with a positive overlap at the last force evaluation (counted in the force loop: free).
  long overlapping_pairs() const { return ws_.overlapping_pairs; }
  std::size_t neighbor_pairs() const { return ws_.nl.pairs(); }
  // Contacts (pairs with overlap > 0): i, j, normal force (elastic + viscous), overlap.
  struct ContactRecord { int i, j; double force, overlap; Vec3 n; };
  std::vector<ContactRecord> contacts() const;
  // compute_stress from contacts() already at hand (saves walking the neighbour list again).
  Mat3 compute_stress(const std::vector<ContactRecord>& contacts, Mat3* contact_part = nullptr) const;
  Vec3 momentum() const;  // total (peculiar)

  // ---- per-contact memory (contact_memory.hpp): width doubles per listed pair, keyed by the grain ids
  // Keep `width` doubles per pair from now on (a law with history asks for it; 0 = none). A restart
  // state that carries memory keeps it; asking again for its width changes nothing.
  void keep_contact_memory(int width);
  int contact_memory_width() const { return st_.memory.width; }
  // The values of the listed pair of grains i and j (indices now), oriented from the lower id to the
  // higher; nullptr when the pair is not listed (farther than a + skin at the last build).
  double* contact_memory(int i, int j);
  // Recompute the forces, accelerations and stress of the positions now (no integration step).
  void refresh_forces();

  // ---- FIRE minimisation (Bitzek et al., PRL 97, 170201 (2006); granular/protocols/fire.hpp drives it) over
  // the grains' peculiar velocities and the inertial cell's controlled rates, in mass-weighted
  // coordinates v~ = sqrt(M) v, F~ = F / sqrt(M) (grains M = m = 1, F = f; cell dof M = W, F = W x'').
  struct FireSums { double power, v2, f2; };         // F~.v~, |v~|^2, |F~|^2
  FireSums fire_sums() const;
  void fire_mix(double alpha, const FireSums& sums);  // v~ <- (1 - alpha) v~ + alpha |v~| F~ / |F~|
  void fire_freeze();                                 // v~ = 0 (the motion went uphill)

private:
  // derived and scratch data: never part of a restart
  struct Workspace {
    NeighborList nl;
    LeesEdwardsCell cell_at_build;
    std::vector<Vec3> upred, disp;                 // predicted velocities, displacement since the list build
    std::vector<double> rows_store;                // its packed grain rows (pair_forces.hpp) ...
    double* rows = nullptr;                        // ... 64-byte aligned in rows_store
    bool rows_fresh = false;                       // kick_drift packed them with this step's s, u_pred
    bool sigma22_only = false;                     // this step sums only sigma_22 of the contact stress (run())
    bool advance_next = false;                     // run(): this step's kick also takes the next velocity half (not the last step)
    bool advanced = false;                         // the last kick did (and zeroed f): the drift moves the positions only
    std::vector<std::vector<ForeignForce>> foreign;  // per thread
    std::vector<int> part;                         // threads > 1: thread t's grains [part[t], part[t+1]), equal pair counts
    TeamSchedule team;                             // threads > 1: together or solo, from their measured times
    Mat3 contact_stress_sum = Mat3::Zero();        // sum F d n n of the last force evaluation
    long overlapping_pairs = 0;
    double dmax2 = 0;                              // largest squared displacement since the build
    bool flipped = false;                          // the cell flipped in this step
    bool list_stale = false;                       // grains reordered since the list was built (a thread team's sort)
  };
  // the three stages of common/velocity_verlet.hpp, for the grains and the cell together
  struct VerletStages {
    Engine& e;
    void kick_drift(double h) { e.kick_drift(h); }
    void forces() { e.contact_forces(); }
    void kick(double h) { e.kick_and_measure(h); }
  };
  void canonical_bookkeeping(bool list_after_sort = false);
  void run_team(long nsteps);
  void partition();
  DriftStage begin_drift(double dt);
  KickStage kick_stage(double dt);
  void set_stress(const double* k6);
  bool needs_rebuild(double max_disp2) const;
  bool needs_rebuild(double max_disp2, const LeesEdwardsCell& built) const;
  void pair_loop(int i0, int i1, int jsplit, std::vector<ForeignForce>* foreign, const Vec3* u, const double* rows,
                 double* S);
  void kick_drift(double h);
  void contact_forces();
  void kick_and_measure(double h);
  void control_cell();
  void compute_forces(const std::vector<Vec3>& u_for_damping);
  void accelerations_from_forces();
  void pack_rows(const std::vector<Vec3>& u_for_damping);
  void pack_rows(const std::vector<Vec3>& u_for_damping, int i0, int i1);
  void advance_cell(double dt);
  void maybe_rebuild(double max_disp2);
  void rebuild();                    // begin_rebuild(1), the list's rows, finish_rebuild()
  void begin_rebuild(int parts);     // bin the grains for a list built in parts (one per thread)
  void finish_rebuild();             // assemble the list; reset displacements, buffers, partition
  void list_built();                 // the build's cell, the partition (threads > 1), the sort's list no longer stale
  void memory_follows_list();        // per-contact memory onto the new list's entries (width > 0 only)
  void wrap_positions();
  void spatial_sort();
  void reorder();
  bool need_stress() const;
  CellFrame frame() const;
  double cell_inertia(int dof) const;  // W of axis 0..2 or of the shear (3)
  double cell_damping_coeff(int dof) const;

  Model model_;
  State st_;
  Workspace ws_;
  ContactCoeffs k_;
};

}  // namespace fl::granular
