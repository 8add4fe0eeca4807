// Structure of an aggregate (MODEL.md §8): diameter, porosity inside a concentric probe sphere
// with exact sphere–sphere intersection volumes, bond coordination number.
#pragma once

#include <cstddef>
#include <vector>

#include "engine/core/vec3.hpp"

namespace aggfit {

// Volume of the intersection of spheres of radii r1, r2 whose centres are d apart (exact lens
// formula; the smaller sphere when one contains the other), m^3.
double sphere_intersection_volume(double r1, double r2, double d);

struct AggregateStructure {
  std::size_t particle_count = 0;
  Vec3 centre;                     // centroid of the centres
  double diameter = 0;             // 2 x max (centre distance from the centroid + radius)
  double particle_diameter = 0;    // mean primary particle diameter x
  double porosity = 0;             // 1 - solid fraction in the probe sphere
  double probe_radius = 0;         // 0.75 x aggregate radius
  std::size_t bond_count = 0;      // pairs within create_gap of touching
  double coordination_number = 0;  // 2 bonds / particles
};

AggregateStructure measure_structure(const std::vector<Vec3>& position,
                                     const std::vector<double>& radius, double create_gap);

}  // namespace aggfit
