#pragma once
// Physical parameters of the slider (docs/slider.md, Methods).
#include <string>

namespace fl::slider {

enum class Drive { Static, Force, Piston };

struct SliderParams {
  double M = 1.0;    // mass
  double W = 1.0;    // weight M g
  double eta = 1.0;  // viscous coefficient along the surface (force = -eta v while in contact)
  double mu0 = 0.0;  // Coulomb friction at the surface contact
  double e = 0.0;    // normal restitution of surface impacts (piston and wall impacts: plastic)
  Drive drive = Drive::Piston;
  double F = 0.0;    // force drive: constant horizontal force
  double V = 0.0;    // piston drive: piston velocity
  double v_rest = 0; // speed below which a corner/landing impact sequence ends at rest (0: automatic)
  double omega0(double lambda) const;  // sqrt(W / (M lambda)), spec's damping scale
};

const char* to_string(Drive d);

}  // namespace fl::slider
