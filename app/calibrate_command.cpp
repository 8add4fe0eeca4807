// aggfit calibrate CONFIG -o DIR: fit the calibration.parameters to the measured curves
// (MODEL.md §12). DIR/journal.h5 is written as candidates finish (the cache: re-running the
// command resumes); at the end DIR/summary.json, calibrated.yaml, report.html and
// config.resolved.yaml appear at once. SIGINT/SIGTERM (and SIGUSR1, for mpirun) finish cleanly
// with the best so far once the running indentations are done; a second signal abandons those
// (app/stop_signals.hpp).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/commands.hpp"
#include "app/config_loading.hpp"
#include "app/progress.hpp"
#include "app/report.hpp"
#include "app/stop_signals.hpp"
#include "app/summary.hpp"
#include "calibrate/core/calibration.hpp"
#include "calibrate/experiment/data_file.hpp"
#include "calibrate/mpi/cluster.hpp"
#include "engine/core/provenance.hpp"
#include "engine/io/output_dir.hpp"

namespace aggfit::cli {
namespace {

nlohmann::ordered_json num(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

std::string short_params(const ParameterSpace& s, const std::vector<double>& x) {
  std::ostringstream o;
  o.precision(3);
  for (std::size_t k = 0; k < x.size(); ++k) {
    std::string name = s[k].path.substr(s[k].path.find_last_of('.') + 1);
    o << (k ? " " : "") << name << "=" << x[k];
  }
  return o.str();
}

// fit.csv: the measured mean and SD and the best candidate's mean and SD over its seeds on the
// target's grid, normalized as the target is and in physical units through h_ref and F_ref
// (per-curve normalization: the set's mean h_max and F_max), under a provenance comment.
std::string fit_csv(const MeasuredTarget& t, const Evaluation& best) {
  const std::size_t G = t.grid.size();
  const std::string h = depth_unit(t), f = force_unit(t);
  auto at = [](const std::vector<double>& v, std::size_t k) {
    return k < v.size() ? v[k] : std::numeric_limits<double>::quiet_NaN();
  };
  std::ostringstream c;
  c.precision(17);
  c << "# " << provenance_line() << ": measured and best-fit curves (h_ref " << t.h_ref
    << " m, F_ref " << t.f_ref << " N)\n";
  c << "h [" << h << "],h [m]";
  for (const char* branch : {"loading", "unloading"})
    for (const char* side : {"measured", "fitted"})
      c << "," << side << "_" << branch << " [" << f << "]," << side << "_" << branch << "_sd ["
        << f << "]," << side << "_" << branch << " [N]";
  c << "\n";
  for (std::size_t g = 0; g < G; ++g) {
    c << t.grid[g] << "," << t.grid[g] * t.h_ref;
    for (std::size_t b = 0; b < 2; ++b) {
      const double measured = b == 0 ? t.loading[g] : t.unloading[g];
      const double measured_sd = b == 0 ? t.loading_sd[g] : t.unloading_sd[g];
      const double fitted = at(best.curve, b * G + g), fitted_sd = at(best.curve_sd, b * G + g);
      c << "," << measured << "," << measured_sd << "," << measured * t.f_ref << "," << fitted
        << "," << fitted_sd << "," << fitted * t.f_ref;
    }
    c << "\n";
  }
  return c.str();
}

}  // namespace

int run_calibrate(const CommonOptions& o) {
  const std::string config_dir = std::filesystem::path(o.config).parent_path().string();
  auto threads_of = [&](const Config& c) {
    return o.threads > 0 ? o.threads : static_cast<int>(c.integer("calibration.threads"));
  };
  if (mpi::is_worker())  // the same study, candidates from rank 0, nothing written
    return mpi::serve([&] {
      const Config c = load_config(o);
      auto cal = std::make_shared<const Calibration>(c, config_dir, "", threads_of(c));
      return mpi::WorkerStudy{cal, &cal->objective(), cal->threads()};
    });
  const Config config = load_config(o);
  OutputDir out(o.output, lock_mode(o.wait));
  const std::string journal = (std::filesystem::path(o.output) / "journal.h5").string();
  Calibration cal(config, config_dir, journal, threads_of(config), StopSignals::flag(),
                  mpi::backend({o.worker_timeout}));
  // target.h5 belongs with the summary: into a directory that already holds a finished
  // calibration's it goes with the new summary at commit, so a run killed on the way leaves
  // the earlier result whole. Into a new directory it is written now, for aggfit report on
  // the running calibration.
  const bool finished_before = std::filesystem::exists(out.final_path("summary.json"));
  write_target_file(finished_before ? out.stage("target.h5") : out.final_path("target.h5"),
                    cal.objective().target());

  cal.set_abandon_flag(StopSignals::abandon_flag());
  std::optional<StopSignals> stop_signals(std::in_place, study_stop_mode());
  const int budget = static_cast<int>(config.integer("calibration.max_evaluations"));
  const double profile_runs = static_cast<double>(cal.objective().space().size()) *
                              static_cast<double>(config.integer("calibration.profile_points"));
  const double fresh_runs = static_cast<double>(config.integer("calibration.fresh_seeds"));
  double total = budget + profile_runs + fresh_runs;
  Progress progress("calibrate", total, "candidates", o.progress);
  const ParameterSpace& space = cal.objective().space();
  const CalibrationResult r = cal.run([&](const CalibrationProgress& p) {
    std::ostringstream extra;
    extra.precision(4);
    extra << p.phase;
    if (cal.objective().options().adaptive()) extra << " K=" << p.seeds;
    if (std::isfinite(p.best))
      extra << ", best " << p.best << " at " << short_params(space, p.best_x);
    // The driver may use more candidates than its budget (a Jacobian's stencil is evaluated
    // whole; adaptive seeds add one-seed runs): then the total grows by what is still to come.
    const double later = p.phase == "fresh-seed" ? 0.0
                         : p.phase == "profile"  ? fresh_runs
                                                 : profile_runs + fresh_runs;
    if (static_cast<double>(p.done) + later > total) {
      total = static_cast<double>(p.done) + later;
      progress.set_total(total);
    }
    progress.update(static_cast<double>(p.done), extra.str());
  });
  progress.finish();
  stop_signals.reset();
  refuse_if_every_worker_lost(r.backend, r.lost_workers, journal);
  if (stopped_before_any_result("calibrate", "candidate", r.stopped, journal)) return 130;

  nlohmann::ordered_json j;
  j["command"] = "calibrate";
  j["driver"] = r.driver;
  j["termination"] = r.termination;
  j["stopped"] = r.stopped;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (const ParameterEstimate& e : r.parameters)
    params[e.path] = {{"value", e.value},
                      {"std_error", num(e.std_error)},
                      {"ci95", {num(e.ci_low), num(e.ci_high)}},
                      {"ci95_linearized",
                       r.posterior ? nlohmann::ordered_json{num(e.linear_low), num(e.linear_high)}
                                   : nlohmann::ordered_json{num(e.ci_low), num(e.ci_high)}},
                      {"posterior_median", num(e.posterior_median)},
                      {"ci95_given_seeds", {num(e.given_seeds_low), num(e.given_seeds_high)}},
                      {"seed_sd_unit", num(e.seed_sd_unit)},
                      {"open", {e.open_low, e.open_high}},
                      {"at_bound", e.at_bound},
                      {"undetermined", e.undetermined}};
  j["parameters"] = params;
  j["objective"] = num(r.objective);
  j["evaluations"] = r.evaluations;
  j["simulated"] = r.simulated;
  j["cache_hits"] = r.cache_hits;
  j["resumed"] = r.resumed;
  j["failed"] = r.failed;
  j["journal_entries_at_start"] = r.journal_loaded;
  j["wall_seconds"] = r.wall_seconds;
  j["threads"] = r.threads;
  write_backend(j, r.backend, r.lost_workers, r.lost_runs);
  j["aggregate_seeds"] = r.best_candidate.seeds;
  {
    const ObjectiveOptions& oo = cal.objective().options();
    j["adaptive_seeds"] = {
        {"on", oo.adaptive()},
        {"max", oo.max_seeds},
        {"tolerance", oo.se_tolerance},
        {"relative_tolerance", oo.se_relative},
        {"best_candidate", r.best_seeds},
        {"per_candidate", {{"min", r.seeds_min}, {"mean", r.seeds_mean}, {"max", r.seeds_max}}}};
  }
  j["flags"] = r.flags;
  j["uncertainty"] = r.uncertainty ? (r.uncertainty_relative ? "relative" : "absolute") : "none";
  j["interval_method"] = r.uncertainty ? r.interval_method : "none";
  j["interval_quantile"] =
      num(r.uncertainty ? r.interval_quantile : std::numeric_limits<double>::quiet_NaN());
  j["correlation"] = r.correlation;
  j["residual_correlation"] = r.residual_correlation;
  j["independent_share"] = r.independent_share;
  {
    nlohmann::ordered_json samples = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < r.posterior_samples.size(); i += 2)
      samples.push_back(r.posterior_samples[i]);
    j["posterior"] = {{"on", r.posterior},
                      {"evaluations", r.posterior_points},
                      {"surrogate_error", r.surrogate_error},
                      {"correlation", r.posterior_correlation},
                      {"seed_jackknife",
                       {{"seeds", r.seed_jackknife_seeds},
                        {"covariance_unit", r.seed_covariance},
                        {"why_not", r.seed_jackknife_why}}},
                      {"samples", samples}};
  }
  j["singular_values"] = r.singular_values;
  nlohmann::ordered_json features = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < kFeatureCount && k < r.best.features.size(); ++k)
    features[kFeatureNames[k]] = num(r.best.features[k]);
  j["best_features"] = features;
  double fm = 0, fs = 0;
  std::size_t fn = 0;
  for (double f : r.fresh_objective)
    if (std::isfinite(f)) fm += f, ++fn;
  if (fn) fm /= static_cast<double>(fn);
  for (double f : r.fresh_objective)
    if (std::isfinite(f)) fs += (f - fm) * (f - fm);
  const double fresh_sd = fn > 1 ? std::sqrt(fs / static_cast<double>(fn - 1)) : 0.0;
  j["fresh_seeds"] = {
      {"seeds", r.fresh_seeds},
      {"objective", r.fresh_objective},
      {"mean", fn ? num(fm) : nullptr},
      {"sd", fn > 1 ? num(fresh_sd) : nullptr},
      {"together", std::isfinite(r.fresh_together) ? num(r.fresh_together) : nullptr},
      {"limit", std::isfinite(r.fresh_limit) ? num(r.fresh_limit) : nullptr}};
  if (r.fresh_reference.dof > 0)
    j["fresh_seeds"]["at_truth"] = {{"mean", r.fresh_reference.mean},
                                    {"sd", r.fresh_reference.sd},
                                    {"p99", r.fresh_limit},
                                    {"chi2_shift", r.fresh_reference.shift},
                                    {"chi2_scale", r.fresh_reference.scale},
                                    {"chi2_dof", r.fresh_reference.dof}};
  nlohmann::ordered_json profiles = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < space.size() && k < r.profile_x.size(); ++k) {
    nlohmann::ordered_json obj = nlohmann::ordered_json::array();
    for (double f : r.profile_objective[k]) obj.push_back(num(f));
    profiles[space[k].path] = {{"x", r.profile_x[k]}, {"objective", obj}};
  }
  j["profiles"] = profiles;
  j["outputs"] = {"summary.json",         "calibrated.yaml", "fit.csv",  "report.html",
                  "config.resolved.yaml", "journal.h5",      "target.h5"};

  Config calibrated = config;
  std::ostringstream head;
  head << "# " << provenance_line() << "\n";
  head << "# Calibrated by aggfit calibrate (" << r.driver << ", objective " << r.objective
       << "):\n";
  for (const ParameterEstimate& e : r.parameters) {
    calibrated.set_number(e.path, e.value);
    head << "#   " << e.path << " = " << e.value << "  (95 % interval " << e.ci_low << " .. "
         << e.ci_high << ")\n";
  }
  head << "# Every key below is the calibration's config with these values; aggfit indent takes it "
          "as it is.\n";
  out.write_text("calibrated.yaml", head.str() + calibrated.to_yaml());
  write_resolved_config(out, config);
  out.write_text("fit.csv", fit_csv(cal.objective().target(), r.best));
  stamp_provenance(j);  // the report shows it; the summary written below is the same
  out.write_text("report.html", build_report(o.output, &j));
  if (commit_with_summary(out, j, "summary.json", o.json)) {
    std::printf(
        "aggfit calibrate: %s, %d evaluations (%ld simulated, %ld repeated, %ld from an earlier "
        "run's journal), %.3g s on %d threads%s\n",
        r.driver.c_str(), r.evaluations, r.simulated, r.cache_hits - r.resumed, r.resumed,
        r.wall_seconds, r.threads, mpi_ranks_text(r.backend).c_str());
    std::printf("  %s\n", r.termination.c_str());
    if (cal.objective().options().adaptive())
      std::printf("  aggregate seeds per candidate %zu to %zu (mean %.2g); %zu at the optimum\n",
                  r.seeds_min, r.seeds_max, r.seeds_mean, r.best_seeds);
    for (const ParameterEstimate& e : r.parameters)
      std::printf("  %-26s %12.5g   95 %% interval [%.4g, %.4g]%s%s\n", e.path.c_str(), e.value,
                  e.ci_low, e.ci_high, e.undetermined ? "  UNDETERMINED (the search range)" : "",
                  e.at_bound ? "  AT BOUND" : "");
    std::printf("  objective %.5g", r.objective);
    if (std::isfinite(r.fresh_together))
      std::printf(
          "; on %zu fresh aggregate seeds together %.5g (one by one %.4g +- %.2g; at the truth "
          "%.4g +- %.2g)",
          fn, r.fresh_together, fm, fresh_sd, r.fresh_reference.mean, r.fresh_reference.sd);
    else if (fn)
      std::printf("; on %zu fresh aggregate seed%s %.4g +- %.2g", fn, fn > 1 ? "s" : "", fm,
                  fresh_sd);
    std::printf("\n");
    for (const auto& f : r.flags) std::printf("  flag: %s\n", f.c_str());
    std::printf("  report: %s/report.html; calibrated set: %s/calibrated.yaml\n", o.output.c_str(),
                o.output.c_str());
  }
  return r.stopped ? 130 : 0;
}

}  // namespace aggfit::cli
