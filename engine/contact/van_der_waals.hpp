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
  // Attractive force magnitude for a pair with effective radius r_eff at surface gap `gap`
  // (negative when overlapping), N.
  double force(double r_eff, double gap) const {
    if (!(gap < cutoff)) return 0.0;
    const double a = std::max(gap, min_separation);
    return hamaker * r_eff / (6.0 * a * a);
  }
  // Potential energy relative to infinite separation, continuous for gap >= z:
  // U = -A_H R* / (6 a) (beyond the cut-off 0: the cut-off step is a modelling choice). For
  // overlapping pairs the constant force continues: U = -A_H R*/(6 z) + F_z (z - gap).
  double energy(double r_eff, double gap) const {
    if (!(gap < cutoff)) return 0.0;
    if (gap >= min_separation) return -hamaker * r_eff / (6.0 * gap);
    const double fz = hamaker * r_eff / (6.0 * min_separation * min_separation);
    return -hamaker * r_eff / (6.0 * min_separation) - fz * (min_separation - gap);
  }
};

}  // namespace aggfit
