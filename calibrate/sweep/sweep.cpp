#include "calibrate/sweep/sweep.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "calibrate/experiment/text_file.hpp"
#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"

#ifndef AGGFIT_VERSION
#define AGGFIT_VERSION "unknown"
#endif

namespace aggfit {
namespace {

// "1, 0.5, 1e-3": the SI values of a listed design.
std::vector<double> parse_values(const std::string& text, const std::string& key) {
  std::vector<double> v;
  for (std::string_view field : split_fields(text, ',')) {
    if (field.empty()) continue;
    double x = 0;
    bool non_finite = false;
    if (!parse_number(field, false, &x, &non_finite))
      throw ConfigError(key + ": '" + std::string(field) +
                        "' is not a number (SI values, comma-separated)");
    v.push_back(x);
  }
  return v;
}

double map_unit(const SweepParameter& p, double u) {
  if (!p.log) return p.lower + u * (p.upper - p.lower);
  return std::pow(10.0, std::log10(p.lower) + u * (std::log10(p.upper) - std::log10(p.lower)));
}

}  // namespace

double output_value(const Evaluation& e, const std::string& name) {
  for (std::size_t k = 0; k < kFeatureCount; ++k)
    if (name == kFeatureNames[k])
      return e.ok() ? e.features[k] : std::numeric_limits<double>::quiet_NaN();
  return std::numeric_limits<double>::quiet_NaN();
}

Sweep::Sweep(const Config& config, const std::string& journal_path, int threads,
             const std::atomic<bool>* stop, const EvaluatorFactory& backend)
    : config_(config), threads_(threads > 0 ? threads : omp_get_num_procs()), stop_(stop) {
  design_ = config.text("sweep.design");
  samples_ = static_cast<int>(config.integer("sweep.samples"));
  bootstrap_ = static_cast<int>(config.integer("sweep.bootstrap"));
  seed_ = static_cast<std::uint64_t>(config.integer("sweep.seed"));
  for (std::string_view field : split_fields(config.text("sweep.outputs"), ',')) {
    if (field.empty()) continue;
    const std::string o(field);
    bool known = false;
    for (const char* f : kFeatureNames) known |= o == f;
    if (!known)
      throw ConfigError("sweep.outputs: unknown output '" + o +
                        "' (F_max, E_el, E_pl, Ep_over_Eel, "
                        "breakage_ratio, intact_bond_fraction, breakage_force)");
    outputs_.push_back(o);
  }
  const std::size_t n = config.list_size("sweep.parameters");
  if (n == 0) throw ConfigError("sweep.parameters: at least one parameter is needed");
  std::vector<Parameter> space_params;
  for (std::size_t k = 0; k < n; ++k) {
    const std::string key = "sweep.parameters." + std::to_string(k) + ".";
    SweepParameter p;
    p.path = config.text(key + "path");
    if (p.path.empty() || !config.is_number(p.path))
      throw ConfigError(key + "path: '" + p.path + "' is not a numeric config key");
    p.values = parse_values(config.text(key + "values"), key + "values");
    p.lower = config.number(key + "lower");
    p.upper = config.number(key + "upper");
    p.log = config.text(key + "scale") == "log";
    p.reference = config.number(key + "reference");
    if (p.reference == 0) p.reference = config.number(p.path);
    const bool listed = design_ == "one-at-a-time" || design_ == "grid";
    if (listed && p.values.empty())
      throw ConfigError(key + "values: the " + design_ + " design needs a list of values");
    if (!listed && !(p.lower < p.upper)) throw ConfigError(key + "upper: must be > lower");
    if (!listed && p.log && !(p.lower > 0))
      throw ConfigError(key + "lower: must be > 0 for scale log");
    for (double v : p.values) {
      Config probe = config;
      try {
        probe.set_number(p.path, v);
      } catch (const ConfigError& e) {
        throw ConfigError(key + "values: " + e.what());
      }
    }
    Parameter q;
    q.path = p.path;
    q.log = false;
    double lo = listed ? p.reference : p.lower, hi = listed ? p.reference : p.upper;
    for (double v : p.values) lo = std::min(lo, v), hi = std::max(hi, v);
    q.lower = lo;
    q.upper = hi > lo ? hi : lo + std::max(1e-300, std::fabs(lo) * 1e-9);
    space_params.push_back(q);
    parameters_.push_back(p);
  }
  std::vector<std::int64_t> seeds;
  for (std::int64_t k = 0; k < config.integer("sweep.aggregate_seeds"); ++k)
    seeds.push_back(config.integer("sweep.first_seed") + k);
  const std::size_t d = parameters_.size();
  std::vector<double> reference;
  for (const auto& p : parameters_) reference.push_back(p.reference);
  auto add = [&](std::vector<double> x, int varied, std::int64_t a, std::int64_t b) {
    candidates_.push_back({std::move(x), seeds, "sweep", {0, a, b, 0}});
    varied_.push_back(varied);
  };
  if (design_ == "one-at-a-time") {
    add(reference, -1, 0, 0);
    for (std::size_t k = 0; k < d; ++k)
      for (std::size_t i = 0; i < parameters_[k].values.size(); ++i) {
        std::vector<double> x = reference;
        x[k] = parameters_[k].values[i];
        add(x, static_cast<int>(k), static_cast<std::int64_t>(k + 1), static_cast<std::int64_t>(i));
      }
  } else if (design_ == "grid") {
    std::vector<std::size_t> idx(d, 0);
    std::int64_t count = 0;
    while (true) {
      std::vector<double> x;
      for (std::size_t k = 0; k < d; ++k) x.push_back(parameters_[k].values[idx[k]]);
      add(x, -1, 0, count++);
      std::size_t k = 0;
      while (k < d && ++idx[k] == parameters_[k].values.size()) idx[k++] = 0;
      if (k == d) break;
    }
  } else {
    const int dims = static_cast<int>(d);
    if (design_ == "latin-hypercube")
      unit_points_ = latin_hypercube(samples_, dims, seed_);
    else if (design_ == "sobol-sequence")
      unit_points_ = sobol(samples_, dims, 1);
    else if (design_ == "morris")
      unit_points_ = morris_trajectories(samples_, dims,
                                         static_cast<int>(config.integer("sweep.levels")), seed_);
    else
      unit_points_ = saltelli_points(samples_, dims);
    if (dims > kSobolMaxDims &&
        (design_ == "sobol-sequence" || (design_ == "sobol-indices" && 2 * dims > kSobolMaxDims)))
      throw ConfigError("sweep.parameters: too many parameters for the Sobol design");
    for (std::size_t i = 0; i < unit_points_.size(); ++i) {
      std::vector<double> x;
      for (std::size_t k = 0; k < d; ++k) x.push_back(map_unit(parameters_[k], unit_points_[i][k]));
      add(x, -1, 0, static_cast<std::int64_t>(i));
    }
  }
  objective_ = std::make_unique<Objective>(
      config, ParameterSpace(space_params, config),
      no_data_target(config.number("indentation.max_displacement")), ObjectiveOptions{});
  std::vector<std::string> paths;
  for (const auto& p : parameters_) paths.push_back(p.path);
  journal_ =
      std::make_unique<Journal>(journal_path, objective_->config_hash(), paths, AGGFIT_VERSION);
  evaluator_ = (backend ? backend : openmp_evaluator())(*objective_, *journal_, threads_, stop_);
}

Sweep::~Sweep() = default;

SweepResult Sweep::run(const std::function<void(long, std::size_t)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepResult r;
  r.design = design_;
  r.parameters = parameters_;
  r.outputs = outputs_;
  r.threads = evaluator_->width();
  r.backend = evaluator_->backend();
  r.journal_loaded = journal_->loaded();
  long done = 0;
  const std::vector<Evaluation> e =
      evaluator_->evaluate(candidates_, [&](std::size_t, const Candidate&, const Evaluation&) {
        ++done;
        if (progress) progress(done, candidates_.size());
      });
  for (std::size_t i = 0; i < candidates_.size(); ++i)
    r.runs.push_back({candidates_[i], e[i], varied_[i]});
  r.stopped = stop_ && stop_->load();
  if (design_ == "one-at-a-time" && !r.runs.empty()) {
    for (std::size_t k = 0; k < parameters_.size(); ++k) {
      // The reference row: the run of this parameter at its reference value, else the base run.
      const SweepRun* ref = &r.runs[0];
      for (const SweepRun& run : r.runs)
        if (run.parameter == static_cast<int>(k) && run.candidate.x[k] == parameters_[k].reference)
          ref = &run;
      const Evaluation& re = ref->evaluation;
      for (const SweepRun& run : r.runs) {
        if (run.parameter != static_cast<int>(k)) continue;
        const Evaluation& ev = run.evaluation;
        Table2Row row;
        row.path = parameters_[k].path;
        row.value = run.candidate.x[k];
        row.reference = run.candidate.x[k] == parameters_[k].reference;
        row.ep_ratio = output_value(ev, "E_pl") / output_value(re, "E_pl");
        row.eel_ratio = output_value(ev, "E_el") / output_value(re, "E_el");
        row.ep_over_eel = output_value(ev, "E_pl") / output_value(ev, "E_el");
        row.breakage = std::isfinite(output_value(ev, "breakage_force"));  // NaN: none
        row.breakage_over_fmax_ref = output_value(ev, "breakage_force") / output_value(re, "F_max");
        row.intact = output_value(ev, "intact_bond_fraction");
        r.table.push_back(row);
      }
    }
  }
  const int dims = static_cast<int>(parameters_.size());
  for (const std::string& o : outputs_) {
    std::vector<double> y;
    for (const SweepRun& run : r.runs) y.push_back(output_value(run.evaluation, o));
    if (design_ == "morris") r.morris.push_back(morris_indices(unit_points_, y, dims));
    if (design_ == "sobol-indices") {
      r.sobol_base = samples_;
      r.sobol.push_back(sobol_indices(y, samples_, dims, bootstrap_, seed_));
    }
  }
  r.simulated = evaluator_->stats().simulated;
  r.cache_hits = evaluator_->stats().cache_hits;
  r.resumed = evaluator_->stats().resumed;
  r.failed = evaluator_->stats().failed;
  r.lost_workers = evaluator_->stats().lost_workers;
  r.lost_runs = evaluator_->stats().lost_runs;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace aggfit
