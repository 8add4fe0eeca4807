// What a calibration fits: the measured normalized mean curve with its spread on the data's
// grid, and the per-curve features (MODEL.md §11–12). Read from the data.h5 of aggfit import,
// or imported on the fly from instrument files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace aggfit {

class Config;
struct ImportResult;

struct MeasuredTarget {
  std::string source;         // the file or directory it came from
  std::string normalization;  // "per-curve" or "fixed-reference"
  double h_ref = 0, f_ref = 0;
  std::vector<double> grid;
  std::vector<double> loading, loading_sd, unloading, unloading_sd;  // NaN: not measured
  std::vector<std::int64_t> loading_count, unloading_count;
  // The averaged curves: names and features (SI).
  std::vector<std::string> names;
  std::vector<double> f_max, e_el, e_pl, breakage_ratio;
  std::size_t curves() const { return names.size(); }
};

MeasuredTarget target_from_import(const ImportResult& r, const std::string& source);

// `path`: a data.h5, a directory of instrument files (.txt, .hld, .csv) or one such file,
// relative to `relative_to` (a directory) unless absolute. Throws DataFormatError /
// ConfigError naming the path.
MeasuredTarget load_target(const std::string& path, const std::string& relative_to,
                           const Config& config);

// The target as fitted, for reports (DIR/target.h5, written at the start of a calibration),
// in the data.h5 layout; read_target_file reads either.
void write_target_file(const std::string& path, const MeasuredTarget& t);
MeasuredTarget read_target_file(const std::string& path);

// A stable hash of the grid and normalization (part of every journal key).
std::uint64_t target_hash(const MeasuredTarget& t);

}  // namespace aggfit
