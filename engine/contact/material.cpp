#include "engine/contact/material.hpp"

#include <cmath>
#include <numbers>

namespace aggfit {

double effective_youngs_modulus(const Material& a, const Material& b) {
  const double ia = (1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus;
  const double ib = (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus;
  return 1.0 / (ia + ib);
}

double effective_shear_modulus(const Material& a, const Material& b) {
  const double ia = 2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus;
  const double ib = 2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus;
  return 1.0 / (ia + ib);
}

double rayleigh_time(const Material& m, double radius) {
  return std::numbers::pi * radius * std::sqrt(m.density / m.shear_modulus()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

}  // namespace aggfit
