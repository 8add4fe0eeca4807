// Random loose packings by random sequential addition in a box: non-overlapping spheres with
// diameters uniform in [diameter_min, diameter_max], reproducible from a seed. Used as the
// starting state of compression scenarios and benchmarks (MODEL.md §8 builds aggregates).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/vec3.hpp"

namespace aggfit {

struct PackingOptions {
  std::size_t count = 500;         // particles, >= 1
  double diameter_min = 400e-9;    // m, > 0
  double diameter_max = 400e-9;    // m, >= diameter_min
  Vec3 box_min{0, 0, 0};           // m
  Vec3 box_max{8e-6, 8e-6, 8e-6};  // m; every sphere lies fully inside
  double min_gap = 0.0;            // m, >= 0, surface gap kept between spheres
  double speed = 0.0;              // m/s, >= 0: random initial velocities of this magnitude
  std::uint64_t seed = 1;
  std::size_t max_attempts_per_particle = 20000;
};

struct PackedSphere {
  Vec3 position;
  double radius;
  Vec3 velocity;
};

// Spheres come out in spatial order (by cell), so IDs given in output order are spatially
// coherent. Throws std::runtime_error when the box is too small to place all spheres.
std::vector<PackedSphere> random_packing(const PackingOptions& options);

}  // namespace aggfit
