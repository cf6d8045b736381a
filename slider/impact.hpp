#pragma once
// Impulsive contact problem of the slider (spec, "Non-smooth details"): the contacts active at an
// instant (surface facets, piston, the vertical wall of a drop) receive impulses P_i >= 0 along
// their normals n_i. With relative normal velocities u_i = n_i . (v - w_i) (w_i: velocity of the
// body touched; V e_x for the piston), the post-impact state satisfies, for every contact,
//   u_i+ + e_i u_i- >= 0,  P_i >= 0,  P_i (u_i+ + e_i u_i-) = 0        (a small LCP),
// solved exactly by enumerating the active sets (at most 3 contacts here).
#include <array>
#include <vector>

namespace fl::slider {

enum class ContactKind { Surface, Piston, Wall };

struct Contact {
  ContactKind kind;
  double nx, ny;       // unit normal, pointing from the obstacle to the object
  double wx = 0;       // obstacle velocity (x); piston: V
  double e = 0;        // restitution
  long facet = 0;      // Surface: the facet index
  // outputs
  double impulse = 0;
  double u_after = 0;
};

struct ImpactResult {
  double vx = 0, vy = 0;
  bool solved = false;
};

// v = (vx, vy) before; M the mass. Returns the velocity after and fills impulses.
ImpactResult resolve_impact(double M, double vx, double vy, std::vector<Contact>& contacts);

}  // namespace fl::slider
