// Sensitivity estimators (MODEL.md §13) on plain arrays, so they are tested on analytic
// functions: Morris elementary effects (mu*, sigma) from r one-at-a-time trajectories, and
// Sobol first-order and total indices from the Saltelli sampling scheme with the Jansen
// estimators, with bootstrap percentile intervals.
#pragma once

#include <cstdint>
#include <vector>

#include "calibrate/core/design.hpp"

namespace aggfit {

// r Morris trajectories in [0, 1]^d on a grid of p levels: each of d + 1 points moves one
// coordinate by Delta = p / (2 (p - 1)); deterministic for a seed and prefix-stable (the first
// r trajectories of a larger r are the same).
Design morris_trajectories(int r, int dims, int levels, std::uint64_t seed);

struct MorrisIndices {
  std::vector<double> mu_star, sigma, mu;  // per input, in output units per unit-box step
};
// `y` holds f at the points of morris_trajectories (r (d + 1) values, in order).
MorrisIndices morris_indices(const Design& points, const std::vector<double>& y, int dims);

// The Saltelli (2010) points for n base samples: rows A_j, B_j, then A_B^(i)_j (A with column
// i from B) for i = 0..d-1, from a 2d-dimensional Sobol sequence (prefix-stable in n).
Design saltelli_points(int n, int dims);

struct SobolIndices {
  std::vector<double> first, total;                                  // per input
  std::vector<double> first_low, first_high, total_low, total_high;  // 95 % bootstrap
};
// `y` holds f at saltelli_points(n, dims), in order. Jansen estimators:
// V_i = V - mean((f(B) - f(A_B^i))^2) / 2, V_Ti = mean((f(A) - f(A_B^i))^2) / 2, V the variance
// of f over A and B together.
SobolIndices sobol_indices(const std::vector<double>& y, int n, int dims, int bootstrap,
                           std::uint64_t seed);

}  // namespace aggfit
