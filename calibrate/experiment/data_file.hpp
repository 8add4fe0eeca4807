// The data.h5 layout (docs/file-formats.md), written and read in one place. aggfit import's
// data.h5 and a calibration's target.h5 share its core: the normalized mean curve with its
// spread (root attributes, /grid, /mean/*) and each averaged curve's features
// (/curves/NAME/clean attributes F_max, E_el, E_pl, breakage_force). data.h5 adds the raw
// records and the cleaning of every curve (calibrate/experiment/import.cpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace aggfit {

class Hdf5File;

// A set of curves on one normalized grid: the mean and its spread per grid point.
struct MeanCurve {
  std::string normalization;    // "per-curve" or "fixed-reference"
  double h_ref = 0, f_ref = 0;  // the scales of the normalized mean (per-curve: mean maxima)
  std::vector<double> grid;     // normalized displacement
  std::vector<double> loading, loading_sd, unloading, unloading_sd;  // NaN: not measured
  std::vector<std::int64_t> loading_count, unloading_count;          // curves contributing
};

// What /curves/NAME/clean says of an averaged curve (SI). NaN breakage force: no breakage,
// the files' one sentinel for it (docs/decisions.md 46).
struct CurveFeatures {
  std::string name;
  double f_max = 0, e_el = 0, e_pl = 0;
  double breakage_force = std::nan("");
};

// Root attributes content, layout_version, normalization, h_ref, F_ref; /grid and /mean/*.
void write_mean_curve(Hdf5File& f, const std::string& content, const MeanCurve& m);
// The units of a mean curve's grid, forces and energies as its files record them: "h / h_max",
// "F / F_max", "h_max F_max" per curve; "h / h_ref", "F / F_ref", "h_ref F_ref" fixed-reference.
std::string depth_unit(const MeanCurve& m);
std::string force_unit(const MeanCurve& m);
std::string energy_unit(const MeanCurve& m);
// /mean's `curves` attribute: the names averaged, in order.
void write_averaged_names(Hdf5File& f, const std::vector<CurveFeatures>& averaged);
// The feature attributes on `group` (an existing /curves/NAME/clean).
void write_curve_features(Hdf5File& f, const std::string& group, const CurveFeatures& c);

// The shared core of a data.h5 or target.h5. Throws DataFormatError naming the path if it is
// not one.
struct TargetLayout {
  std::string source;  // the root attribute `source` if present (target.h5), else empty
  MeanCurve mean;
  std::vector<CurveFeatures> averaged;
};
TargetLayout read_target_layout(const std::string& path);

}  // namespace aggfit
