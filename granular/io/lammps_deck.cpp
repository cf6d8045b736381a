#include "granular/io/lammps_deck.hpp"

#include <algorithm>
#include <cmath>
#include <string>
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

namespace {
// Procedure D in LAMMPS, as the peer deck the states of scripts/peer/ were sheared with: one run (fix deform's variable
// styles take the box at the start of the run as their reference), the xy tilt driven at gdot L2 and
// L2 by the rate law, flip yes for long strains.
std::string shear_part(const Configuration& c, const LammpsDeckOptions& o, double dt) {
  if (!(o.strain > 0)) throw std::invalid_argument("--strain must be > 0 for a sheared deck");
  if (!(o.sample_strain > 0) || o.sample_strain > o.strain) throw std::invalid_argument("--sample-strain must be in (0, strain]");
  const double gdot = o.shear_I;  // units a = m = P = 1: I = gdot sqrt(m/(aP))
  const double steps_d = o.strain / (gdot * dt);
  if (!(steps_d < 1e12)) throw std::invalid_argument("the sheared deck would need more than 1e12 steps");
  const long steps = std::max(1L, std::lround(steps_d));
  const long every = std::max(1L, std::lround(o.sample_strain / (gdot * dt)));
  const double cap = std::max(o.max_rate, o.shear_I);
  const double B = c.contact.kappa;  // the elastic modulus scale kappa P of the first-order law
  char law[160] = "0.0";
  if (o.control_sigma22) std::snprintf(law, sizeof law, "(f_pav-1.0)/(%.17g*%.17g)", B, o.relax_time);
  char b[6000];
  std::snprintf(b, sizeof b,
                "# procedure D: Lees-Edwards shear at I = %.17g for a strain of %.17g (%ld steps), %s\n"
                "velocity        all ramp vx 0.0 %.17g y 0.0 %.17g sum yes units box\n"
                "compute         tdef all temp/deform\n"
                "compute         pst all pressure tdef\n"
                "variable        N equal count(all)\n"
                "variable        phi equal v_N*PI/6.0/vol\n"
                "variable        syy equal c_pst[2]\n"
                "variable        sxy equal c_pst[4]\n"
                "variable        mu equal abs(c_pst[4])/c_pst[2]\n"
                "variable        step0 equal $(step)\n"
                "variable        strain equal (step-v_step0)*dt*%.17g\n"
                "fix             pav all ave/time 1 1 1 c_pst[2] ave window 50\n"
                "variable        rl equal %s\n"
                "variable        r1 equal 0.5*(v_rl+%.17g-abs(v_rl-%.17g))\n"
                "variable        ry equal 0.5*(v_r1-%.17g+abs(v_r1+%.17g))\n"
                "variable        Lsy equal $(ly)\n"
                "variable        Lsxy equal $(xy)\n"
                "variable        dly equal ly-v_Lsy+ly*v_ry*dt\n"
                "variable        rly equal ly*v_ry\n"
                "variable        dxy equal xy-v_Lsxy+%.17g*ly*dt\n"
                "variable        rxy equal %.17g*ly\n"
                "fix             dfm all deform 1 xy variable v_dxy v_rxy y variable v_dly v_rly remap v flip yes\n"
                "fix             ts all ave/time %ld 1 %ld v_strain v_phi v_syy v_sxy v_mu file %s format \" %%.12g\"\n"
                "thermo_style    custom step v_strain v_phi v_syy v_sxy v_mu ly xy\n"
                "thermo_modify   norm no flush yes\n"
                "thermo          %ld\n"
                "run             %ld\n",
                o.shear_I, o.strain, steps,
                o.control_sigma22 ? "sigma_yy held at P by the first-order rate law" : "fixed volume",
                (gdot - c.gdot) * c.cell.L2, c.cell.L2, gdot,
                law,
                cap, cap, cap, cap, gdot, gdot, every, every, o.series_file.c_str(), std::max(1L, steps / 20), steps);
  return b;
}
}  // namespace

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
                "# Peyneau & Roux's contact law, reduced units a = m = P = 1 (docs/granular.md, granular/io/lammps_deck.hpp)\n"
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
                "fix             nve all nve\n",
                h.kappa, h.zeta, to_string(h.convention), alpha, o.data_file.c_str(), kn, tsuji_cor(alpha), o.skin, dt);
  std::string deck = b;
  if (o.shear_I > 0) return deck + shear_part(c, o, dt);
  std::snprintf(b, sizeof b,
                "compute         pv all pressure NULL virial\n"
                "compute         cn all contact/atom\n"
                "compute         zsum all reduce sum c_cn\n"
                "thermo_style    custom step pe c_zsum c_pv[1] c_pv[2] c_pv[3] c_pv[4] c_pv[5] c_pv[6]\n"
                "thermo_modify   format float %%.17g\n"
                "thermo          %d\n"
                "run             %ld\n",
                o.thermo_every, o.steps);
  return deck + b;
}

}  // namespace fl::granular
