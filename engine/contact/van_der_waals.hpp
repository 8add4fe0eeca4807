// van der Waals attraction between unbonded spheres (MODEL.md §4, paper Eq. 16):
// F = A_H R* / (6 a'^2) with a' = max(a, z), for surface gaps a < a_cut, zero beyond.
// Continuous at a = z and constant through overlap (a' = z). For equal spheres of diameter x
// this is the paper's A_H x / (24 a^2). A wall is a sphere with R* = R_i.
#pragma once

#include <algorithm>

namespace aggfit {

struct VanDerWaals {
  double hamaker = 6.5e-20;        // A_H, J, >= 0 (0 switches it off)
  double min_separation = 0.4e-9;  // z, m, > 0
  double cutoff = 10e-9;           // a_cut, m, > z: zero at and beyond

  bool active() const { return hamaker > 0.0; }
  double range() const { return cutoff; }
  // Attractive force magnitude for a pair with effective radius r_eff at surface gap `gap`
  // (negative when overlapping), N.
  double force(double r_eff, double gap) const {
    if (!(gap < cutoff)) return 0.0;
    const double a = std::max(gap, min_separation);
    return hamaker * r_eff / (6.0 * a * a);
  }
  // Potential energy of the truncated force, zero at and beyond the cut-off so that it is
  // continuous everywhere (pairs crossing a_cut keep the energy budget closed):
  // U = -A_H R* / 6 (1/a - 1/a_cut) for z <= a < a_cut; for overlapping pairs the constant force
  // continues: U(z) - F_z (z - gap).
  double energy(double r_eff, double gap) const {
    if (!(gap < cutoff)) return 0.0;
    const double shift = 1.0 / cutoff;
    if (gap >= min_separation) return -hamaker * r_eff / 6.0 * (1.0 / gap - shift);
    const double fz = hamaker * r_eff / (6.0 * min_separation * min_separation);
    return -hamaker * r_eff / 6.0 * (1.0 / min_separation - shift) - fz * (min_separation - gap);
  }
};

}  // namespace aggfit
