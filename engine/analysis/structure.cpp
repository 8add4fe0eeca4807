#include "engine/analysis/structure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/bonds/bond_table.hpp"

namespace aggfit {

double sphere_intersection_volume(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  const double small = std::min(r1, r2);
  if (d <= std::fabs(r1 - r2)) return 4.0 / 3.0 * std::numbers::pi * small * small * small;
  // Lens of two spheres: pi (r1 + r2 - d)^2 (d^2 + 2 d r2 - 3 r2^2 + 2 d r1 + 6 r1 r2 - 3 r1^2)
  // / (12 d).
  const double h = r1 + r2 - d;
  return std::numbers::pi * h * h *
         (d * d + 2.0 * d * (r1 + r2) - 3.0 * (r1 * r1 + r2 * r2) + 6.0 * r1 * r2) / (12.0 * d);
}

AggregateStructure measure_structure(const std::vector<Vec3>& position,
                                     const std::vector<double>& radius, double create_gap) {
  AggregateStructure s;
  const std::size_t n = position.size();
  s.particle_count = n;
  if (n == 0) return s;
  Vec3 c;
  for (const Vec3& x : position) c += x;
  c *= 1.0 / static_cast<double>(n);
  s.centre = c;
  double outer = 0.0;
  for (double r : radius) s.particle_diameter += 2.0 * r / static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) outer = std::max(outer, norm(position[k] - c) + radius[k]);
  s.diameter = 2.0 * outer;
  s.probe_radius = 0.75 * outer;
  double solid = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    solid += sphere_intersection_volume(radius[k], s.probe_radius, norm(position[k] - c));
  const double probe = 4.0 / 3.0 * std::numbers::pi * std::pow(s.probe_radius, 3);
  s.porosity = 1.0 - solid / probe;

  Particles p;
  for (std::size_t k = 0; k < n; ++k)
    p.add(static_cast<ParticleId>(k), position[k], radius[k], 1.0);
  BondTable bonds;
  s.bond_count = bonds.create(p, create_gap, 0);
  s.coordination_number = 2.0 * static_cast<double>(s.bond_count) / static_cast<double>(n);
  return s;
}

}  // namespace aggfit
