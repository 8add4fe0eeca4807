#include "calibrate/experiment/data_file.hpp"

#include <string_view>

#include "calibrate/experiment/text_file.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/hdf5_file.hpp"

namespace aggfit {

void write_mean_curve(Hdf5File& f, const std::string& content, const MeanCurve& m) {
  f.write_attribute("/", "content", content);
  f.write_attribute("/", "layout_version", 1.0);
  f.write_attribute("/", "normalization", m.normalization);
  f.write_attribute("/", "h_ref", m.h_ref);
  f.write_attribute("/", "F_ref", m.f_ref);
  f.write("/grid", m.grid, 1, "h/h_ref");
  f.create_group("/mean");
  f.write("/mean/loading", m.loading);
  f.write("/mean/loading_sd", m.loading_sd);
  f.write("/mean/loading_count", m.loading_count);
  f.write("/mean/unloading", m.unloading);
  f.write("/mean/unloading_sd", m.unloading_sd);
  f.write("/mean/unloading_count", m.unloading_count);
}

void write_averaged_names(Hdf5File& f, const std::vector<CurveFeatures>& averaged) {
  std::string names;
  for (const CurveFeatures& c : averaged) names += (names.empty() ? "" : ",") + c.name;
  f.write_attribute("/mean", "curves", names);
}

void write_curve_features(Hdf5File& f, const std::string& group, const CurveFeatures& c) {
  f.write_attribute(group, "F_max", c.f_max);
  f.write_attribute(group, "E_el", c.e_el);
  f.write_attribute(group, "E_pl", c.e_pl);
  f.write_attribute(group, "breakage_force", c.breakage_force);
}

TargetLayout read_target_layout(const std::string& path) {
  TargetLayout t;
  try {
    Hdf5File f(path, Hdf5File::Mode::kRead);
    if (!f.exists("/mean/loading"))
      throw DataFormatError(path + ": not a data.h5 of aggfit import (no /mean/loading)");
    if (f.has_attribute("/", "source")) t.source = f.read_string_attribute("/", "source");
    MeanCurve& m = t.mean;
    m.normalization = f.read_string_attribute("/", "normalization");
    m.h_ref = f.read_double_attribute("/", "h_ref");
    m.f_ref = f.read_double_attribute("/", "F_ref");
    m.grid = f.read_doubles("/grid");
    m.loading = f.read_doubles("/mean/loading");
    m.loading_sd = f.read_doubles("/mean/loading_sd");
    m.unloading = f.read_doubles("/mean/unloading");
    m.unloading_sd = f.read_doubles("/mean/unloading_sd");
    m.loading_count = f.read_integers("/mean/loading_count");
    m.unloading_count = f.read_integers("/mean/unloading_count");
    const std::string names = f.read_string_attribute("/mean", "curves");
    for (std::string_view name : split_fields(names, ',')) {
      if (name.empty()) continue;
      const std::string g = "/curves/" + std::string(name) + "/clean";
      CurveFeatures c;
      c.name = name;
      c.f_max = f.read_double_attribute(g, "F_max");
      c.e_el = f.read_double_attribute(g, "E_el");
      c.e_pl = f.read_double_attribute(g, "E_pl");
      c.breakage_force = f.read_double_attribute(g, "breakage_force");
      t.averaged.push_back(std::move(c));
    }
  } catch (const DataFormatError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw DataFormatError(e.what());
  }
  return t;
}

}  // namespace aggfit
