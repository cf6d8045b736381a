#include "lammps_deck.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace fl::granular {

namespace {
constexpr double kTsuji[7] = {1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218};
}

double tsuji_alpha(double cor) {
  double v = 0, p = 1;
  for (double c : kTsuji) { v += c * p; p *= cor; }
  return v;
}

double tsuji_cor(double alpha) {
  double e = 0.5;
  for (int it = 0; it < 100; ++it) {
    double d = 0, p = 1;
    for (int k = 1; k < 7; ++k) { d += k * kTsuji[k] * p; p *= e; }
    const double step = (tsuji_alpha(e) - alpha) / d;
    e -= step;
    if (!std::isfinite(e) || std::abs(e) > 1.5) break;
    if (std::abs(step) < 1e-15) break;
  }
  if (!(e > -1 && e < 1) || std::abs(tsuji_alpha(e) - alpha) > 1e-12 * std::max(1.0, alpha))
    throw std::invalid_argument("no LAMMPS tsuji cor gives alpha = " + std::to_string(alpha) + " (zeta too large for LAMMPS' polynomial)");
  return e;
}

std::string lammps_input_deck(const Configuration& c, const LammpsDeckOptions& o) {
  const HertzContact& h = c.contact;
  check_material(h);
  const double f = h.convention == DampingConvention::Tangent ? 1.0 : std::sqrt(2.0 / 3.0);
  const double alpha = std::sqrt(6.0) * f * h.zeta;
  const double kn = 2.0 * h.E() / 3.0;
  const double dt = resolve_dt(o.dt, h);
  char b[4096];
  std::snprintf(b, sizeof b,
                "# LAMMPS deck written by `granular export-lammps` (frictionless): the state of the data file with\n"
                "# Peyneau & Roux's contact law, reduced units a = m = P = 1 (docs/granular.md, granular/lammps_deck.hpp)\n"
                "# kappa = %.17g, zeta = %.17g (%s reading of Eq. 2): kn = 2 E~/3, tsuji alpha = %.17g\n"
                "units           lj\n"
                "atom_style      sphere\n"
                "atom_modify     map array\n"
                "boundary        p p p\n"
                "comm_modify     vel yes\n"
                "newton          on\n"
                "read_data       %s\n"
                "pair_style      granular\n"
                "pair_coeff      * * hertz %.17g %.17g tangential linear_nohistory 0.0 0.0 damping tsuji\n"
                "neighbor        %.17g bin\n"
                "neigh_modify    delay 0 every 1 check yes\n"
                "timestep        %.17g\n"
                "fix             nve all nve\n"
                "compute         pv all pressure NULL virial\n"
                "compute         cn all contact/atom\n"
                "compute         zsum all reduce sum c_cn\n"
                "thermo_style    custom step pe c_zsum c_pv[1] c_pv[2] c_pv[3] c_pv[4] c_pv[5] c_pv[6]\n"
                "thermo_modify   format float %%.17g\n"
                "thermo          %d\n"
                "run             %ld\n",
                h.kappa, h.zeta, to_string(h.convention), alpha, o.data_file.c_str(), kn, tsuji_cor(alpha), o.skin, dt,
                o.thermo_every, o.steps);
  return b;
}

}  // namespace fl::granular
