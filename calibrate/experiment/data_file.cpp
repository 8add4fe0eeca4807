#include "calibrate/experiment/data_file.hpp"

#include <cmath>
#include <string_view>

#include "calibrate/experiment/text_file.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/hdf5_file.hpp"

namespace aggfit {

std::string depth_unit(const MeanCurve& m) {
  return m.normalization == "fixed-reference" ? "h / h_ref" : "h / h_max";
}

std::string force_unit(const MeanCurve& m) {
  return m.normalization == "fixed-reference" ? "F / F_ref" : "F / F_max";
}

std::string energy_unit(const MeanCurve& m) {
  return m.normalization == "fixed-reference" ? "h_ref F_ref" : "h_max F_max";
}

void write_mean_curve(Hdf5File& f, const std::string& content, const MeanCurve& m) {
  f.write_attribute("/", "content", content);
  f.write_attribute("/", "layout_version", 1.0, "1");
  f.write_attribute("/", "normalization", m.normalization);
  f.write_attribute("/", "h_ref", m.h_ref, "m");
  f.write_attribute("/", "F_ref", m.f_ref, "N");
  f.write("/grid", m.grid, 1, depth_unit(m));
  f.create_group("/mean");
  f.write("/mean/loading", m.loading, 1, force_unit(m));
  f.write("/mean/loading_sd", m.loading_sd, 1, force_unit(m));
  f.write("/mean/loading_count", m.loading_count);
  f.write("/mean/unloading", m.unloading, 1, force_unit(m));
  f.write("/mean/unloading_sd", m.unloading_sd, 1, force_unit(m));
  f.write("/mean/unloading_count", m.unloading_count);
}

void write_averaged_names(Hdf5File& f, const std::vector<CurveFeatures>& averaged) {
  std::string names;
  for (const CurveFeatures& c : averaged) names += (names.empty() ? "" : ",") + c.name;
  f.write_attribute("/mean", "curves", names);
}

void write_curve_features(Hdf5File& f, const std::string& group, const CurveFeatures& c) {
  f.write_attribute(group, "F_max", c.f_max, "N");
  f.write_attribute(group, "E_el", c.e_el, "J");
  f.write_attribute(group, "E_pl", c.e_pl, "J");
  f.write_attribute(group, "breakage_force", c.breakage_force, "N");
}

namespace {

// What the file says must make a target: a calibration against NaN, 1e300 or a negative
// spread would give a null objective or a meaningless one (docs/testing.md, reliability).
void validate(const std::string& path, const TargetLayout& t) {
  const MeanCurve& m = t.mean;
  auto bad = [&](const std::string& what) { throw DataFormatError(path + ": " + what); };
  const std::size_t n = m.grid.size();
  if (n < 2) bad("/grid has fewer than two points");
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(m.grid[i]) || (i > 0 && !(m.grid[i] > m.grid[i - 1])))
      bad("/grid is not finite and increasing (at point " + std::to_string(i) + ")");
  if (!(m.h_ref > 0.0 && std::isfinite(m.h_ref)) || !(m.f_ref > 0.0 && std::isfinite(m.f_ref)))
    bad("h_ref and F_ref must be finite and > 0");
  auto curve = [&](const std::vector<double>& v, const std::vector<double>& sd,
                   const std::vector<std::int64_t>& count, const std::string& name) {
    if (v.size() != n || sd.size() != n || count.size() != n)
      bad("/mean/" + name + ": " + std::to_string(v.size()) + " values for a grid of " +
          std::to_string(n));
    for (std::size_t i = 0; i < n; ++i) {
      // A normalized force beyond 1e3 F_ref is no measured curve; NaN marks no data.
      if (count[i] < 0) bad("/mean/" + name + "_count is negative at point " + std::to_string(i));
      if (count[i] == 0) continue;
      if (!std::isfinite(v[i]) || std::fabs(v[i]) > 1e3)
        bad("/mean/" + name + " is not a finite normalized force at point " + std::to_string(i));
      // One curve has no spread (NaN); two or more have a finite one.
      if (count[i] >= 2 && !(sd[i] >= 0.0 && std::isfinite(sd[i])))
        bad("/mean/" + name + "_sd is negative or not finite at point " + std::to_string(i));
    }
  };
  curve(m.loading, m.loading_sd, m.loading_count, "loading");
  curve(m.unloading, m.unloading_sd, m.unloading_count, "unloading");
  for (const CurveFeatures& c : t.averaged)
    if (!std::isfinite(c.f_max) || !(c.f_max > 0.0) || !std::isfinite(c.e_el) ||
        !std::isfinite(c.e_pl))
      bad("/curves/" + c.name + "/clean: F_max, E_el and E_pl must be finite (F_max > 0)");
}

}  // namespace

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
  validate(path, t);
  return t;
}

}  // namespace aggfit
