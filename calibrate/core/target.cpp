#include "calibrate/core/target.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "calibrate/core/hash.hpp"
#include "calibrate/experiment/import.hpp"
#include "calibrate/experiment/text_file.hpp"
#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/hdf5_file.hpp"

namespace aggfit {

namespace fs = std::filesystem;

namespace {

double breakage_ratio(double breakage_force, double f_max) {
  // NaN (and the 0 or -1 of files before version 0.10) read as "no breakage".
  return breakage_force > 0 && f_max > 0 ? breakage_force / f_max : 1.0;
}

}  // namespace

MeasuredTarget target_from_import(const ImportResult& r, const std::string& source) {
  MeasuredTarget t;
  const Dataset& ds = r.dataset;
  t.source = source;
  t.normalization = ds.normalization;
  t.h_ref = ds.h_ref;
  t.f_ref = ds.f_ref;
  t.grid = ds.grid;
  t.loading = ds.mean_loading;
  t.loading_sd = ds.sd_loading;
  t.unloading = ds.mean_unloading;
  t.unloading_sd = ds.sd_unloading;
  t.loading_count = ds.count_loading;
  t.unloading_count = ds.count_unloading;
  for (std::size_t k : ds.included) {
    const CleanedCurve& c = r.cleaned[k];
    t.names.push_back(c.name);
    t.f_max.push_back(c.f_max);
    t.e_el.push_back(c.energies.elastic);
    t.e_pl.push_back(c.energies.plastic);
    t.breakage_ratio.push_back(breakage_ratio(c.breakage.found ? c.breakage.force : 0, c.f_max));
  }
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
  const std::string tmp = path + ".tmp";
  {
    Hdf5File f(tmp, Hdf5File::Mode::kCreate);
    f.write_attribute("/", "content", "aggfit calibration target: the measured mean curve fitted");
    f.write_attribute("/", "source", t.source);
    f.write_attribute("/", "normalization", t.normalization);
    f.write_attribute("/", "h_ref", t.h_ref);
    f.write_attribute("/", "F_ref", t.f_ref);
    f.write("/grid", t.grid);
    f.create_group("/mean");
    f.write("/mean/loading", t.loading);
    f.write("/mean/loading_sd", t.loading_sd);
    f.write("/mean/loading_count", t.loading_count);
    f.write("/mean/unloading", t.unloading);
    f.write("/mean/unloading_sd", t.unloading_sd);
    f.write("/mean/unloading_count", t.unloading_count);
    std::string names;
    for (std::size_t k = 0; k < t.curves(); ++k) {
      names += (k ? "," : "") + t.names[k];
      const std::string g = "/curves/" + t.names[k] + "/clean";
      f.create_group(g);
      f.write_attribute(g, "F_max", t.f_max[k]);
      f.write_attribute(g, "E_el", t.e_el[k]);
      f.write_attribute(g, "E_pl", t.e_pl[k]);
      // Ratio 1 stands for "no breakage" (a breakage at F_max itself scores the same), written
      // as NaN, the files' one sentinel for it (docs/file-formats.md).
      f.write_attribute(
          g, "breakage_force",
          t.breakage_ratio[k] < 1.0 ? t.breakage_ratio[k] * t.f_max[k] : std::nan(""));
    }
    f.write_attribute("/mean", "curves", names);
  }
  std::filesystem::rename(tmp, path);
}

MeasuredTarget read_target_file(const std::string& path) {
  MeasuredTarget t;
  t.source = path;
  try {
    Hdf5File f(path, Hdf5File::Mode::kRead);
    if (!f.exists("/mean/loading"))
      throw DataFormatError(path + ": not a data.h5 of aggfit import (no /mean/loading)");
    if (f.has_attribute("/", "source")) t.source = f.read_string_attribute("/", "source");
    t.normalization = f.read_string_attribute("/", "normalization");
    t.h_ref = f.read_double_attribute("/", "h_ref");
    t.f_ref = f.read_double_attribute("/", "F_ref");
    t.grid = f.read_doubles("/grid");
    t.loading = f.read_doubles("/mean/loading");
    t.loading_sd = f.read_doubles("/mean/loading_sd");
    t.unloading = f.read_doubles("/mean/unloading");
    t.unloading_sd = f.read_doubles("/mean/unloading_sd");
    t.loading_count = f.read_integers("/mean/loading_count");
    t.unloading_count = f.read_integers("/mean/unloading_count");
    const std::string names = f.read_string_attribute("/mean", "curves");
    for (std::string_view name : split_fields(names, ',')) {
      if (name.empty()) continue;
      const std::string g = "/curves/" + std::string(name) + "/clean";
      t.names.emplace_back(name);
      const double fm = f.read_double_attribute(g, "F_max");
      t.f_max.push_back(fm);
      t.e_el.push_back(f.read_double_attribute(g, "E_el"));
      t.e_pl.push_back(f.read_double_attribute(g, "E_pl"));
      t.breakage_ratio.push_back(breakage_ratio(f.read_double_attribute(g, "breakage_force"), fm));
    }
  } catch (const DataFormatError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw DataFormatError(e.what());
  }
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
