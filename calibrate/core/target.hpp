// What a calibration fits: the measured normalized mean curve with its spread on the data's
// grid, and the per-curve features (MODEL.md §11–12). Read from the data.h5 of aggfit import,
// or imported on the fly from instrument files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calibrate/experiment/data_file.hpp"

namespace aggfit {

class Config;
struct ImportResult;

// The mean curve as data.h5 holds it (calibrate/experiment/data_file.hpp), and the averaged
// curves' features as the objective uses them.
struct MeasuredTarget : MeanCurve {
  std::string source;  // the file or directory it came from
  // The averaged curves: names and features (SI); breakage as a ratio to F_max, 1 for none,
  // and as the force (NaN for none: a breakage at F_max has ratio 1 too).
  std::vector<std::string> names;
  std::vector<double> f_max, e_el, e_pl, breakage_ratio, breakage_force;
  std::size_t curves() const { return names.size(); }
  // Whether curve k broke: its breakage force, or where a target was built without forces,
  // a ratio below 1.
  bool broke(std::size_t k) const {
    return breakage_force.size() == names.size() ? breakage_force[k] == breakage_force[k]
                                                 : breakage_ratio[k] < 1.0;
  }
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
