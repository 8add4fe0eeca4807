// Elastic materials and the effective moduli of a pair (MODEL.md §1).
#pragma once

namespace aggfit {

struct Material {
  double youngs_modulus = 7.254e10;  // Pa, > 0 (silica: E = 2 G (1 + nu))
  double poisson_ratio = 0.17;       // [0, 0.5)
  double density = 2200.0;           // kg/m^3, > 0 (walls: unused)

  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

// 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2.
double effective_youngs_modulus(const Material& a, const Material& b);
// 1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2.
double effective_shear_modulus(const Material& a, const Material& b);

// Rayleigh time of a sphere of radius r, pi r sqrt(rho / G) / (0.1631 nu + 0.8766), s
// (MODEL.md §6): the time a Rayleigh wave takes across it, the scale of the contact step.
double rayleigh_time(const Material& m, double radius);

}  // namespace aggfit
