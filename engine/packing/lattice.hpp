// Crystalline packings: balls cut from FCC or HCP lattices of equal spheres whose nearest
// neighbors sit at centre distance `diameter + gap` (porosity 0.26 and coordination 12 in the
// bulk, MODEL.md §8). Output is in spatial order.
#pragma once

#include <vector>

#include "engine/core/vec3.hpp"

namespace aggfit {

enum class Lattice { kFcc, kHcp };

struct LatticeOptions {
  Lattice lattice = Lattice::kFcc;
  double diameter = 400e-9;   // m, > 0
  double gap = 1e-9;          // m, >= 0, surface gap between nearest neighbors
  double ball_radius = 2e-6;  // m: keep centres within this distance of `centre`
  Vec3 centre;                // m
};

// Centres of the lattice sites inside the ball, sorted by z, then y, then x.
std::vector<Vec3> lattice_ball(const LatticeOptions& options);

}  // namespace aggfit
