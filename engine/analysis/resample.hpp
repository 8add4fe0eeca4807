// Resampling of a branch onto a grid of normalized displacement h / h_max (MODEL.md §6 speed
// study, §11 averaging): linear interpolation, F / F_max, zero force outside the branch's range.
#pragma once

#include <vector>

#include "engine/analysis/curve.hpp"

namespace aggfit {

// F(h)/f_scale at h = grid_k h_scale, by linear interpolation along the branch's h (either
// direction); 0 where the branch does not reach (e.g. the punch has lost contact).
std::vector<double> resample(const Branch& b, const std::vector<double>& grid, double h_scale,
                             double f_scale);

// n + 1 equally spaced points on [0, 1].
std::vector<double> unit_grid(int n);

}  // namespace aggfit
