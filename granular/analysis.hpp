#pragma once
// Packing analysis (paper Sec. IV.A): contacts, coordination number z = 2 N_c / N, rattlers
// (grains left with fewer than 4 force-carrying contacts after recursive removal) and the
// backbone coordination z_backbone = 2 N_c' / (N - N_rattlers), isostatic value 6 for
// frictionless spheres.
#include <vector>

#include "engine.hpp"

namespace fl::granular {

struct PackingStats {
  std::size_t N = 0, contacts = 0, backbone_contacts = 0, rattlers = 0;
  double phi = 0, z = 0, z_backbone = 0, rattler_fraction = 0;
  double max_force_residual = 0, kinetic_energy_per_grain = 0, mean_force = 0;
  Mat3 sigma = Mat3::Zero(), sigma_contact = Mat3::Zero();
  double pressure = 0;
  std::vector<char> is_rattler;
};

PackingStats analyze(const Engine& e);

}  // namespace fl::granular
