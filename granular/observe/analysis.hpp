#pragma once
// Packing analysis (paper Sec. IV.A): contacts, coordination number z = 2 N_c / N, rattlers
// (grains left with fewer than 4 force-carrying contacts after recursive removal) and the
// backbone coordination z_backbone = 2 N_c' / (N - N_rattlers), isostatic value 6 for
// frictionless spheres.
#include <vector>

#include "common/io.hpp"
#include "granular/engine/engine.hpp"

namespace fl::granular {

struct PackingStats {
  std::size_t N = 0, contacts = 0, backbone_contacts = 0, rattlers = 0;
  double phi = 0, z = 0, z_backbone = 0, rattler_fraction = 0;
  double no_contact_fraction = 0;  // grains without any force-carrying contact (the p0 of sheared states)
  double max_force_residual = 0, kinetic_energy_per_grain = 0, mean_force = 0;
  Mat3 sigma = Mat3::Zero(), sigma_contact = Mat3::Zero();
  double pressure = 0;
  std::vector<char> is_rattler;
};

PackingStats analyze(const Engine& e);
// The same from e.contacts() already at hand (one walk of the neighbour list serves every measurement).
PackingStats analyze(const Engine& e, const std::vector<Engine::ContactRecord>& contacts);

// Fabric tensor F = <n (x) n> over the force-carrying contacts (paper Eq. 20) and their mean force.
struct Fabric {
  Mat3 F = Mat3::Zero();
  long contacts = 0;
  double mean_force = 0;
};
Fabric fabric(const std::vector<Engine::ContactRecord>& contacts);

// p(f), f = F_N / <F_N> over the force-carrying contacts (paper Sec. IV.B): a histogram of `bins`
// bins on [0, fmax), normalised as a density (sum p * width = fraction of contacts below fmax).
std::vector<double> force_distribution(const std::vector<Engine::ContactRecord>& contacts, int bins, double fmax = 6.0);

}  // namespace fl::granular

namespace fl::granular {

// Local bond-order parameters Q4, Q6 (Steinhardt; paper Appendix, after refs. [VCKB02, ASS05]) of
// each grain from its neighbours closer than rc, and the fractions of grains whose (Q4, Q6) lies
// within 0.05 of the fcc (0.191, 0.574) or hcp (0.097, 0.485) values.
struct BondOrder {
  std::vector<double> Q4, Q6;
  double mean_Q4 = 0, mean_Q6 = 0, fcc_fraction = 0, hcp_fraction = 0;
  // A sample counts as shear-ordered (a crystal) when over 30 % of its grains are fcc- or hcp-like
  // (RCP states: 12-16 %, docs/validation.md).
  bool ordered() const { return fcc_fraction + hcp_fraction > 0.3; }
};
BondOrder bond_order(const Engine& e, double rc = 1.2);
// The JSON keys of every command that reports bond order: Q4, Q6, fcc_fraction, hcp_fraction, ordered.
json bond_order_summary(const BondOrder& bo);

}  // namespace fl::granular
