// Readers of instrument exports (MODEL.md §11): Hysitron TriboScan quasi-static .txt, Hysitron
// .hld raw files and generic CSV/TSV with units in the header. Each returns the curve in SI;
// malformed input raises DataFormatError naming the file and line (docs/file-formats.md lists
// the layouts).
#pragma once

#include <string>

#include "calibrate/experiment/measured_curve.hpp"

namespace aggfit {

// Stable names: "auto", "hysitron-txt", "hysitron-hld", "csv".
enum class ImportFormat { kAuto, kHysitronTxt, kHysitronHld, kCsv };
const char* ImportFormatToString(ImportFormat f);
bool StringToImportFormat(const std::string& s, ImportFormat* f);

// Which columns are depth, force and time, for files whose header does not make it plain.
// Empty names: found by name (depth, displacement, disp, h / load, force, F, P / time, t)
// among columns whose unit has the right dimension. Units apply to columns without one.
struct ColumnOptions {
  std::string depth, force, time;
  std::string depth_unit, force_unit, time_unit;
  // "auto" (decimal comma when fields look like "1,5" and the separator is not ','),
  // "point" or "comma".
  std::string decimal = "auto";
};

MeasuredCurve read_measured_curve(const std::string& path, ImportFormat format,
                                  const ColumnOptions& columns = {});

// The same on a file's bytes already in memory (`path` names it; fuzzing, tests).
MeasuredCurve parse_measured_curve(std::string bytes, const std::string& path, ImportFormat format,
                                   const ColumnOptions& columns = {});

}  // namespace aggfit
