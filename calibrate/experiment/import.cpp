#include "calibrate/experiment/import.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "calibrate/experiment/data_file.hpp"
#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/hdf5_file.hpp"

namespace aggfit {

ImportOptions import_options_from_config(const Config& c) {
  ImportOptions o;
  StringToImportFormat(c.text("import.format"), &o.format);
  o.columns.depth = c.text("import.columns.depth");
  o.columns.force = c.text("import.columns.force");
  o.columns.time = c.text("import.columns.time");
  o.columns.depth_unit = c.text("import.columns.depth_unit");
  o.columns.force_unit = c.text("import.columns.force_unit");
  o.columns.time_unit = c.text("import.columns.time_unit");
  o.columns.decimal = c.text("import.columns.decimal");
  ContactOptions& k = o.clean.contact;
  k.method = c.text("import.contact.method");
  k.baseline_points = static_cast<int>(c.integer("import.contact.baseline_points"));
  k.sigma_factor = c.number("import.contact.sigma_factor");
  k.persist_points = static_cast<int>(c.integer("import.contact.persist_points"));
  k.fit_fraction = c.number("import.contact.fit_fraction");
  k.power_law_exponent = c.number("import.contact.power_law_exponent");
  if (k.power_law_exponent > 0 && k.power_law_exponent < 1)
    throw ConfigError("import.contact.power_law_exponent: " + std::to_string(k.power_law_exponent) +
                      " is not 0 (free) or in [1, 3] (fixed)");
  k.depth = c.number("import.contact.depth");
  for (std::size_t i = 0; i < c.list_size("import.contact_overrides"); ++i) {
    const std::string p = "import.contact_overrides." + std::to_string(i) + ".";
    o.contact_overrides.push_back({c.text(p + "curve"), c.number(p + "depth")});
  }
  o.clean.drift.correct = c.boolean("import.drift.correct");
  o.clean.drift.source = c.text("import.drift.source");
  o.clean.drift.discard_fraction = c.number("import.drift.discard_fraction");
  o.clean.hold_tolerance = c.number("import.hold_tolerance");
  o.clean.breakage_drop_fraction = c.number("breakage.drop_fraction");
  o.dataset.normalization = c.text("import.normalization");
  o.dataset.reference_depth = c.number("import.reference_depth");
  o.dataset.reference_force = c.number("import.reference_force");
  o.dataset.grid_intervals = static_cast<int>(c.integer("import.grid_intervals"));
  o.dataset.outlier_limit = c.number("import.outlier_limit");
  return o;
}

ImportResult import_curves(const std::vector<std::string>& files, const ImportOptions& o) {
  ImportResult r;
  if (files.empty()) throw ConfigError("no input files");
  for (const std::string& f : files) {
    MeasuredCurve m = read_measured_curve(f, o.format, o.columns);
    // The name becomes an HDF5 group (/curves/NAME) and a CLI word (--exclude NAME).
    if (m.name.empty() || m.name == "." || m.name == ".." ||
        m.name.find_first_of("/,\n") != std::string::npos)
      throw DataFormatError(m.path + ": the file name gives no usable curve name ('" + m.name +
                            "'): rename the file");
    for (const MeasuredCurve& other : r.raw)
      if (other.name == m.name)
        throw ConfigError("two files give the curve name '" + m.name + "': " + other.path +
                          " and " + m.path + " (curves are named by file name)");
    r.raw.push_back(std::move(m));
  }
  auto known = [&](const std::string& name) {
    return std::any_of(r.raw.begin(), r.raw.end(),
                       [&](const MeasuredCurve& m) { return m.name == name; });
  };
  for (const std::string& x : o.exclude)
    if (!known(x)) throw ConfigError("--exclude " + x + ": no curve of that name is imported");
  for (const auto& [name, depth] : o.contact_overrides)
    if (!known(name))
      throw ConfigError("import.contact_overrides: no curve named '" + name + "' is imported");
  for (const MeasuredCurve& m : r.raw) {
    std::optional<double> override_depth;
    for (const auto& [name, depth] : o.contact_overrides)
      if (name == m.name) override_depth = depth;
    r.cleaned.push_back(clean_curve(m, o.clean, override_depth));
    r.excluded.push_back(std::find(o.exclude.begin(), o.exclude.end(), m.name) != o.exclude.end());
  }
  r.dataset = build_dataset(r.cleaned, r.excluded, o.dataset);
  return r;
}

namespace {

std::vector<double> pairs(const Branch& b) {
  std::vector<double> out;
  for (std::size_t k = 0; k < b.size(); ++k) {
    out.push_back(b.h[k]);
    out.push_back(b.f[k]);
  }
  return out;
}

void write_curve(Hdf5File& f, const std::string& g, const CurveData& d, bool has_time) {
  f.create_group(g);
  if (has_time) f.write(g + "/t", d.t, 1, "s");
  f.write(g + "/h", d.h, 1, "m");
  f.write(g + "/F", d.f, 1, "N");
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : "; ") + x;
  return s;
}

}  // namespace

CurveFeatures features_of(const CleanedCurve& c) {
  return {c.name, c.f_max, c.energies.elastic, c.energies.plastic,
          c.breakage.found ? c.breakage.force : std::nan("")};
}

void write_data_file(const std::string& path, const ImportResult& r) {
  Hdf5File f(path, Hdf5File::Mode::kCreate);
  const Dataset& ds = r.dataset;
  write_mean_curve(f, "aggfit measured dataset (aggfit import)", ds);
  f.write_attribute("/mean", "E_el", ds.mean_energies.elastic, energy_unit(ds));
  f.write_attribute("/mean", "E_pl", ds.mean_energies.plastic, energy_unit(ds));
  f.write_attribute("/mean", "E_tot", ds.mean_energies.total, energy_unit(ds));
  std::vector<CurveFeatures> averaged;
  for (std::size_t k : ds.included) averaged.push_back(features_of(r.cleaned[k]));
  write_averaged_names(f, averaged);
  f.create_group("/curves");
  for (std::size_t k = 0; k < r.raw.size(); ++k) {
    const MeasuredCurve& m = r.raw[k];
    const CleanedCurve& c = r.cleaned[k];
    const std::string g = "/curves/" + m.name;
    f.create_group(g);
    f.write_attribute(g, "path", m.path);
    f.write_attribute(g, "format", m.format);
    f.write_attribute(g, "excluded", r.excluded[k] ? 1.0 : 0.0, "1");
    f.write_attribute(g, "flags", joined(ds.outliers[k]));
    f.write_attribute(g, "notes", joined(c.notes));
    write_curve(f, g + "/raw", m.data, m.has_time);
    std::string meta;
    for (const auto& [key, value] : m.metadata) meta += key + ": " + value + "\n";
    f.write_attribute(g + "/raw", "metadata", meta);
    f.write_attribute(g + "/raw", "depth_column", m.depth_column);
    f.write_attribute(g + "/raw", "force_column", m.force_column);
    f.write_attribute(g + "/raw", "time_column", m.time_column);
    std::vector<std::int64_t> seg;
    std::string kinds;
    for (const Segment& s : c.segments) {
      seg.push_back(static_cast<std::int64_t>(s.begin));
      seg.push_back(static_cast<std::int64_t>(s.end));
      kinds += (kinds.empty() ? "" : ",") + std::string(SegmentKindToString(s.kind));
    }
    if (!seg.empty()) {
      f.write(g + "/raw/segments", seg, 2);
      f.write_attribute(g + "/raw/segments", "kinds", kinds);
    }
    if (!m.drift.h.empty()) {
      f.create_group(g + "/raw/drift");
      f.write(g + "/raw/drift/t", m.drift.t, 1, "s");
      f.write(g + "/raw/drift/h", m.drift.h, 1, "m");
    }
    write_curve(f, g + "/clean", c.curve, m.has_time);
    const ContactPoint& cp = c.contact;
    f.write_attribute(g + "/clean", "contact_method", cp.method);
    f.write_attribute(g + "/clean", "contact_depth", cp.depth, "m");
    f.write_attribute(g + "/clean", "contact_onset", cp.onset);
    f.write_attribute(g + "/clean", "onset_exponent", cp.onset_exponent, "1");
    f.write_attribute(g + "/clean", "contact_time", cp.time, "s");
    f.write_attribute(g + "/clean", "baseline_force", cp.baseline_force, "N");
    f.write_attribute(g + "/clean", "baseline_sigma", cp.baseline_sigma, "N");
    f.write_attribute(g + "/clean", "threshold", cp.threshold, "N");
    f.write_attribute(g + "/clean", "drift_rate", c.drift_rate, "m/s");
    f.write_attribute(g + "/clean", "h_max", c.h_max, "m");
    write_curve_features(f, g + "/clean", features_of(c));
    f.write_attribute(g + "/clean", "E_tot", c.energies.total, "J");
    f.create_group(g + "/branches");
    f.write(g + "/branches/loading", pairs(c.loading), 2, "m, N");
    if (c.hold.size() > 0) f.write(g + "/branches/hold", pairs(c.hold), 2, "m, N");
    f.write(g + "/branches/unloading", pairs(c.unloading), 2, "m, N");
    if (!r.excluded[k]) {
      f.create_group(g + "/grid");
      f.write(g + "/grid/loading", ds.curves[k].loading, 1, force_unit(ds));
      f.write(g + "/grid/unloading", ds.curves[k].unloading, 1, force_unit(ds));
    }
  }
  f.close();
}

}  // namespace aggfit
