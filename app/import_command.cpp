// aggfit import FILE... -o DIR: read instrument exports, find contact points, split branches,
// normalize and average (MODEL.md §11); writes data.h5, config.resolved.yaml and summary.json.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/summary.hpp"
#include "calibrate/experiment/import.hpp"
#include "calibrate/schema.hpp"
#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/provenance.hpp"
#include "engine/io/output_dir.hpp"

namespace aggfit::cli {
namespace {

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

int run_import(const ImportCommandOptions& o) {
  Config config = !o.config_text.empty()
                      ? Config::from_yaml(o.config_text, o.config, aggfit_schema())
                  : o.config.empty() ? Config(aggfit_schema())
                                     : Config::from_file(o.config, aggfit_schema());
  for (const auto& s : o.sets) config.apply_override(s);
  if (!o.format.empty()) config.apply_override("import.format=" + o.format);
  set_config_hash(config.hash());
  ImportOptions options = import_options_from_config(config);
  options.exclude = o.exclude;

  const ImportResult r = import_curves(o.files, options);
  const Dataset& ds = r.dataset;

  OutputDir out(o.output, lock_mode(o.wait));
  write_data_file(out.stage("data.h5"), r);
  write_resolved_config(out, config);

  nlohmann::ordered_json j;
  j["command"] = "import";
  j["normalization"] = ds.normalization;
  j["h_ref"] = ds.h_ref;
  j["F_ref"] = ds.f_ref;
  j["grid_points"] = ds.grid.size();
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  nlohmann::ordered_json outliers = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < r.raw.size(); ++k) {
    const MeasuredCurve& m = r.raw[k];
    const CleanedCurve& c = r.cleaned[k];
    nlohmann::ordered_json f;
    f["name"] = m.name;
    f["path"] = m.path;
    f["format"] = m.format;
    f["points"] = m.data.size();
    nlohmann::ordered_json segs = nlohmann::ordered_json::array();
    for (const Segment& s : c.segments)
      segs.push_back({{"kind", SegmentKindToString(s.kind)}, {"points", s.size()}});
    f["segments"] = segs;
    const ContactPoint& cp = c.contact;
    f["contact_point"] = {{"method", cp.method},
                          {"depth", cp.depth},
                          {"time", cp.time},
                          {"baseline_force", cp.baseline_force},
                          {"baseline_sigma", cp.baseline_sigma},
                          {"threshold", cp.threshold},
                          {"threshold_depth", cp.threshold_depth},
                          {"onset", cp.onset},
                          {"onset_exponent", std::isfinite(cp.onset_exponent)
                                                 ? nlohmann::ordered_json(cp.onset_exponent)
                                                 : nlohmann::ordered_json(nullptr)}};
    f["drift_rate"] = c.drift_corrected ? nlohmann::ordered_json(c.drift_rate) : nullptr;
    f["h_max"] = c.h_max;
    f["F_max"] = c.f_max;
    f["E_tot"] = c.energies.total;
    f["E_el"] = c.energies.elastic;
    f["E_pl"] = c.energies.plastic;
    f["Ep_over_Eel"] = number_or_null(c.energies.plastic_over_elastic());
    f["breakage_force"] = c.breakage.found ? nlohmann::ordered_json(c.breakage.force) : nullptr;
    nlohmann::ordered_json flags = nlohmann::ordered_json::array();
    if (r.excluded[k]) flags.push_back("excluded (--exclude)");
    for (const auto& why : ds.outliers[k]) flags.push_back("outlier: " + why);
    f["flags"] = flags;
    f["notes"] = c.notes;
    f["excluded"] = static_cast<bool>(r.excluded[k]);
    if (!ds.outliers[k].empty())
      outliers.push_back({{"curve", m.name}, {"reasons", ds.outliers[k]}});
    files.push_back(f);
  }
  j["files"] = files;
  j["outliers"] = outliers;
  j["mean"] = {{"curves", ds.included.size()},
               {"E_el_normalized", ds.mean_energies.elastic},
               {"E_pl_normalized", ds.mean_energies.plastic},
               {"E_el", ds.mean_energies.elastic * ds.h_ref * ds.f_ref},
               {"E_pl", ds.mean_energies.plastic * ds.h_ref * ds.f_ref},
               {"Ep_over_Eel", number_or_null(ds.mean_energies.plastic_over_elastic())}};
  j["outputs"] = {"data.h5", "config.resolved.yaml", "summary.json"};
  if (commit_with_summary(out, j, "summary.json", o.json)) {
    std::printf("aggfit import: %zu curves (%zu averaged), %s normalization\n", r.raw.size(),
                ds.included.size(), ds.normalization.c_str());
    std::printf("  %-28s %7s %10s %10s %10s %10s %9s\n", "curve", "points", "contact/nm",
                "h_max/nm", "F_max/uN", "E_el/pJ", "Ep/Eel");
    for (std::size_t k = 0; k < r.raw.size(); ++k) {
      const CleanedCurve& c = r.cleaned[k];
      std::printf("  %-28s %7zu %10.2f %10.2f %10.3f %10.4g %9.3g%s\n", c.name.c_str(),
                  r.raw[k].data.size(), c.contact.depth * 1e9, c.h_max * 1e9, c.f_max * 1e6,
                  c.energies.elastic * 1e12, c.energies.plastic_over_elastic(),
                  r.excluded[k]            ? "  (excluded)"
                  : ds.outliers[k].empty() ? ""
                                           : "  OUTLIER");
      for (const auto& why : ds.outliers[k]) std::printf("      outlier: %s\n", why.c_str());
    }
    std::printf("  mean curve: Ep/Eel %.3g\n", ds.mean_energies.plastic_over_elastic());
    if (!outliers.empty())
      std::printf("  outliers are kept in the mean; --exclude NAME removes one\n");
    std::printf("  wrote %s/{data.h5, config.resolved.yaml, summary.json}\n", o.output.c_str());
  }
  return 0;
}

}  // namespace aggfit::cli
