// `aggfit import` as a library call: read instrument files, clean each curve, build the
// normalized dataset, write data.h5 (docs/file-formats.md). Step 5's calibration reads data.h5
// or calls `import_curves` on raw files itself.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "calibrate/experiment/clean.hpp"
#include "calibrate/experiment/dataset.hpp"
#include "calibrate/experiment/readers.hpp"

namespace aggfit {

class Config;
struct SchemaNode;

struct ImportOptions {
  ImportFormat format = ImportFormat::kAuto;
  ColumnOptions columns;
  CleanOptions clean;
  DatasetOptions dataset;
  std::vector<std::pair<std::string, double>> contact_overrides;  // curve name, depth (m)
  std::vector<std::string> exclude;                               // curve names
};

// The `import.*` keys (and breakage.drop_fraction) of a config.
ImportOptions import_options_from_config(const Config& c);

// The experiment layer's config sections, `import` and `synthetic` (study sections;
// calibrate/schema.hpp puts them into aggfit_schema()).
SchemaNode import_schema_section();
SchemaNode synthetic_schema_section();

struct ImportResult {
  std::vector<MeasuredCurve> raw;
  std::vector<CleanedCurve> cleaned;
  std::vector<bool> excluded;
  Dataset dataset;
};

// Reads, cleans and averages `files`. Throws DataFormatError naming the file (and line) for
// bad input, ConfigError for an --exclude or override that names no curve, or two files
// with the same curve name.
ImportResult import_curves(const std::vector<std::string>& files, const ImportOptions& o);

// A cleaned curve's features as data.h5 writes them (NaN breakage force: none).
CurveFeatures features_of(const CleanedCurve& c);

// Writes the result as an HDF5 file at `path` (the caller stages it).
void write_data_file(const std::string& path, const ImportResult& r);

}  // namespace aggfit
