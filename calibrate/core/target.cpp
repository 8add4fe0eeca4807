#include "calibrate/core/target.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "calibrate/experiment/import.hpp"
#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/hash.hpp"
#include "engine/io/hdf5_file.hpp"

namespace aggfit {

namespace fs = std::filesystem;

namespace {

double breakage_ratio(double breakage_force, double f_max) {
  // NaN (and the 0 or -1 of files before version 0.10) read as "no breakage".
  return breakage_force > 0 && f_max > 0 ? breakage_force / f_max : 1.0;
}

// One averaged curve into the target, as the file states it.
void add_curve(MeasuredTarget& t, const CurveFeatures& c) {
  t.names.push_back(c.name);
  t.f_max.push_back(c.f_max);
  t.e_el.push_back(c.e_el);
  t.e_pl.push_back(c.e_pl);
  t.breakage_ratio.push_back(breakage_ratio(c.breakage_force, c.f_max));
  t.breakage_force.push_back(c.breakage_force > 0 ? c.breakage_force : std::nan(""));
}

}  // namespace

MeasuredTarget target_from_import(const ImportResult& r, const std::string& source) {
  MeasuredTarget t;
  const Dataset& ds = r.dataset;
  t.source = source;
  static_cast<MeanCurve&>(t) = ds;
  for (std::size_t k : ds.included) add_curve(t, features_of(r.cleaned[k]));
  return t;
}

MeasuredTarget load_target(const std::string& path, const std::string& relative_to,
                           const Config& config) {
  if (path.empty())
    throw ConfigError("calibration.data: empty; give a data.h5 or instrument files");
  fs::path p(path);
  if (p.is_relative() && !relative_to.empty()) p = fs::path(relative_to) / p;
  if (!fs::exists(p)) throw ConfigError("calibration.data: " + p.string() + " does not exist");
  if (p.extension() == ".h5") return read_target_file(p.string());
  std::vector<std::string> files;
  if (fs::is_directory(p)) {
    for (const auto& e : fs::directory_iterator(p)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".txt" || ext == ".hld" || ext == ".csv" || ext == ".tsv"))
        files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    if (files.empty())
      throw ConfigError("calibration.data: " + p.string() +
                        " holds no .txt, .hld, .csv or .tsv file");
  } else {
    files.push_back(p.string());
  }
  const ImportResult r = import_curves(files, import_options_from_config(config));
  return target_from_import(r, p.string());
}

// Both data.h5 (aggfit import) and a calibration's target.h5 hold the fitted target in one
// layout: root attributes, /grid, /mean/* and per averaged curve /curves/NAME/clean
// attributes (docs/file-formats.md). target.h5 is that subset, so one reader serves both.
void write_target_file(const std::string& path, const MeasuredTarget& t) {
  {
    Hdf5File f(path, Hdf5File::Mode::kCreate);  // replaces the file at close()
    write_mean_curve(f, "aggfit calibration target: the measured mean curve fitted", t);
    f.write_attribute("/", "source", t.source);
    std::vector<CurveFeatures> averaged(t.curves());
    for (std::size_t k = 0; k < t.curves(); ++k) {
      // The breakage force as measured (a breakage at F_max is one, with ratio 1).
      const double force = t.breakage_force.size() == t.curves()
                               ? t.breakage_force[k]
                               : (t.broke(k) ? t.breakage_ratio[k] * t.f_max[k] : std::nan(""));
      averaged[k] = {t.names[k], t.f_max[k], t.e_el[k], t.e_pl[k], force};
      const std::string g = "/curves/" + t.names[k] + "/clean";
      f.create_group(g);
      write_curve_features(f, g, averaged[k]);
    }
    write_averaged_names(f, averaged);
    f.close();
  }
}

MeasuredTarget read_target_file(const std::string& path) {
  const TargetLayout layout = read_target_layout(path);
  MeasuredTarget t;
  static_cast<MeanCurve&>(t) = layout.mean;
  t.source = layout.source.empty() ? path : layout.source;
  for (const CurveFeatures& c : layout.averaged) add_curve(t, c);
  return t;
}

std::uint64_t target_hash(const MeasuredTarget& t) {
  Fnv1a h;
  h.add(t.normalization);
  h.add(t.h_ref);
  h.add(t.f_ref);
  for (double g : t.grid) h.add(g);
  return h.value();
}

}  // namespace aggfit
