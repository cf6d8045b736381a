#pragma once
// Configuration files.
// - Our format (".cfg"): text, every number as a C99 hexadecimal float, so a restart reproduces
//   the run bit for bit (same binary and thread count); material, cell, control and dynamical
//   state are stored; written atomically (temporary file + rename).
// - LAMMPS data files (atom_style sphere, triclinic box with xy tilt, Velocities section), read
//   and written, so LAMMPS and OVITO can open our states and we can open theirs.
// - Extended XYZ trajectories (OVITO), one frame per call.
#include <memory>
#include <optional>
#include <string>

#include "engine.hpp"

namespace fl::granular {

struct Configuration {
  HertzContact contact;
  LeesEdwardsCell cell;
  CellControl control;
  std::vector<Vec3> s, u;  // scaled positions, peculiar velocities
  std::vector<Vec3> f;     // forces of the last step (our format; empty otherwise)
  std::vector<Vec3> a;     // accelerations of the last step (our format; empty otherwise)
  double time = 0;
  long steps = 0;
  double erate[3] = {0, 0, 0};
  double gdot = 0;
  Mat3 stress = Mat3::Zero();
  unsigned long long seed = 0;
  bool has_material = true;  // false for LAMMPS files (material from flags)
  bool has_dynamics = false; // erate/gdot/stress/time valid (our format)
};

Configuration snapshot(const Engine& e, unsigned long long seed);
void write_configuration(const std::string& path, const Configuration& c);
Configuration read_configuration(const std::string& path);  // throws std::runtime_error with the reason

// Engine continuing a configuration of our format exactly (forces, accelerations, cell rates and
// stress restored), with time step dt (0: the material's default_dt) and OpenMP threads.
std::unique_ptr<Engine> continue_engine(const Configuration& c, double dt = 0, int threads = 1);

void write_lammps_data(const std::string& path, const Configuration& c);
Configuration read_lammps_data(const std::string& path);
// Our format or LAMMPS, by content.
Configuration read_any(const std::string& path);

void append_xyz_frame(const std::string& path, const Engine& e, bool truncate);

}  // namespace fl::granular
