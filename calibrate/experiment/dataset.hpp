// Several cleaned curves put onto one normalized curve with its spread (MODEL.md §11, paper
// §3.3): each curve normalized (per-curve maxima, or fixed references that keep the absolute
// scale), each branch resampled onto a common grid of normalized displacement, mean and
// standard deviation per grid point, the energies of the mean, and outliers flagged.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calibrate/experiment/clean.hpp"
#include "calibrate/experiment/data_file.hpp"

namespace aggfit {

struct DatasetOptions {
  // "per-curve": h / h_max and F / F_max of each curve; "fixed-reference": h / h_ref and
  // F / F_ref, the same for every curve.
  std::string normalization = "per-curve";
  double reference_depth = 0;  // h_ref, m; 0: the mean h_max of the included curves
  double reference_force = 0;  // F_ref, N; 0: their mean F_max
  int grid_intervals = 100;    // grid points - 1, >= 4
  double outlier_limit = 3.5;  // robust z-score (median / MAD) beyond which a curve is flagged
};

// One curve on the grid, normalized; NaN where the branch does not reach.
struct GridCurve {
  std::vector<double> loading, unloading;
};

// Branch resampled onto `grid` (normalized displacement x = h / h_scale, value F / f_scale):
// a local straight-line fit over the points within one grid spacing of each grid point
// (averages noise over the samples of dense records), linear interpolation where fewer than
// three points fall in the window. NaN outside the branch's range, except below the end of an
// unloading branch that has lost contact (F <= 0), where the force is 0.
std::vector<double> resample_measured(const Branch& b, const std::vector<double>& grid,
                                      double h_scale, double f_scale, bool unloading);

// The mean curve (normalization, scales, grid, mean, SD and counts per grid point: what data.h5
// holds under /grid and /mean) and how it was made.
struct Dataset : MeanCurve {
  std::vector<std::size_t> included;  // indices into the input curves
  std::vector<GridCurve> curves;      // per input curve (empty for excluded ones)
  CurveEnergies mean_energies;        // of the mean curve, in units of h_ref F_ref
  // Per input curve: why it looks like an outlier (empty: it does not).
  std::vector<std::vector<std::string>> outliers;
};

// `excluded[k]` keeps curve k out of the references, the mean and the outlier statistics.
// Throws DataFormatError if no curve is left.
Dataset build_dataset(const std::vector<CleanedCurve>& curves, const std::vector<bool>& excluded,
                      const DatasetOptions& o);

}  // namespace aggfit
