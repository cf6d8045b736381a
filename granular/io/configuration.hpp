#pragma once
// Configuration files.
// - Our format (".cfg"): text, every number as a C99 hexadecimal float, so a restart reproduces
//   the run bit for bit (same binary and thread count); material, cell, control and dynamical
//   state are stored; written atomically (temporary file + rename).
// - LAMMPS data files (atom_style sphere, triclinic box with xy tilt, Velocities section), read
//   and written, so LAMMPS and OVITO can open our states and we can open theirs.
// - Extended XYZ trajectories (OVITO), one frame per call.
// Every format carries the grain ids (contact_memory.hpp): .cfg v2 an id column, LAMMPS and XYZ the
// atom id = grain id + 1.
#include <memory>
#include <optional>
#include <string>

#include "granular/engine/engine.hpp"

namespace fl::granular {

// A configuration file's content: the engine's State (state.hpp, one definition) plus the
// material and the seed of the pack.
struct Configuration : State {
  HertzContact contact;
  unsigned long long seed = 0;
  bool has_material = true;  // false for LAMMPS files (material from flags)
};

Configuration snapshot(const Engine& e, unsigned long long seed);
void write_configuration(const std::string& path, const Configuration& c);
Configuration read_configuration(const std::string& path);  // throws std::runtime_error with the reason

// The same grains at solid fraction phi (unit spheres: Phi = N pi / 6 / V): L2 rescaled, the scaled
// positions and peculiar velocities kept, forces to be recomputed (fixed-volume shear at a chosen Phi).
// Throws std::invalid_argument outside 0 < phi < 0.75.
void impose_solid_fraction(Configuration& c, double phi);

// Engine continuing a configuration of our format exactly (forces, accelerations, cell rates and
// stress restored), with time step dt (0: the material's default_dt) and OpenMP threads.
std::unique_ptr<Engine> continue_engine(const Configuration& c, double dt = 0, int threads = 1, const Backend& backend = Backend{});

// A configuration of either format ready for a procedure: ours as it is; a LAMMPS data file takes
// the material `lammps_material` and its lab velocities become peculiar ones for the shear rate
// `lammps_gdot` (v - gdot x2 e1). replicate > 1 tiles the cell R x R x R (benchmarks).
Configuration load_configuration(const std::string& path, const HertzContact& lammps_material, double lammps_gdot = 0,
                                 int replicate = 1);

void write_lammps_data(const std::string& path, const Configuration& c);
Configuration read_lammps_data(const std::string& path);
// Our format or LAMMPS, by content.
Configuration read_any(const std::string& path);

void append_xyz_frame(const std::string& path, const Engine& e, bool truncate);

}  // namespace fl::granular
