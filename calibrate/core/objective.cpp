#include "calibrate/core/objective.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/analysis/resample.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/hash.hpp"
#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation_summary.hpp"

namespace aggfit {
namespace {

bool valid(double v) { return std::isfinite(v); }

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

double sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

double log_ratio(double pl, double el) {
  const double tot = std::fabs(pl) + std::fabs(el);
  return std::log10(std::max(pl, 1e-3 * tot + 1e-300) / std::max(el, 1e-3 * tot + 1e-300));
}

// The model part of a config: every top-level section but those the schema marks as study
// sections (SchemaNode::study).
std::uint64_t model_hash(const Config& c) {
  std::vector<std::string> study;
  for (const SchemaNode& section : c.schema().children)
    if (section.study) study.push_back(section.name);
  return c.yaml_hash(study);
}

}  // namespace

std::string feature_units() {
  static_assert(std::size(kFeatureUnits) == kFeatureCount &&
                std::size(kFeatureNames) == kFeatureCount);
  std::string units;
  for (const char* u : kFeatureUnits) units += (units.empty() ? "" : ", ") + std::string(u);
  return units;
}

MeasuredTarget simulated_target(const Config& c, const std::vector<std::int64_t>& seeds,
                                int grid_intervals, const std::string& normalization) {
  MeasuredTarget t;
  t.source = "simulation";
  t.normalization = normalization;
  t.grid = unit_grid(grid_intervals);
  std::vector<IndentationSummary> runs;
  for (std::int64_t seed : seeds) {
    Config cs = c;
    cs.apply_override("aggregate.seed=" + std::to_string(seed));
    runs.push_back(indent(cs, build_aggregate(cs)));
    const IndentationSummary& r = runs.back();
    if (!r.ok()) throw SimulationDiverged(r.reason);
    const Features& f = r.features;
    t.names.push_back("seed " + std::to_string(seed));
    t.f_max.push_back(f.max_force);
    t.e_el.push_back(f.elastic_energy);
    t.e_pl.push_back(f.plastic_energy);
    t.breakage_ratio.push_back(f.breakage_ratio());
    t.breakage_force.push_back(f.breakage_force.value_or(std::nan("")));
    t.h_ref += f.max_displacement / static_cast<double>(seeds.size());
    t.f_ref += f.max_force / static_cast<double>(seeds.size());
  }
  const std::size_t G = t.grid.size();
  std::vector<std::vector<double>> up, down;
  for (const IndentationSummary& r : runs) {
    const bool fixed = normalization == "fixed-reference";
    const double hs = fixed ? t.h_ref : r.features.max_displacement;
    const double fs = fixed ? t.f_ref : r.features.max_force;
    up.push_back(resample(r.loading, t.grid, hs, fs));
    down.push_back(resample(r.unloading, t.grid, hs, fs));
  }
  auto moments = [&](const std::vector<std::vector<double>>& v, std::vector<double>& m,
                     std::vector<double>& s, std::vector<std::int64_t>& n) {
    m.assign(G, 0.0);
    s.assign(G, std::numeric_limits<double>::quiet_NaN());
    n.assign(G, static_cast<std::int64_t>(v.size()));
    for (std::size_t g = 0; g < G; ++g) {
      std::vector<double> x;
      for (const auto& curve : v) x.push_back(curve[g]);
      m[g] = mean(x);
      if (x.size() > 1) s[g] = sd(x);
    }
  };
  moments(up, t.loading, t.loading_sd, t.loading_count);
  moments(down, t.unloading, t.unloading_sd, t.unloading_count);
  return t;
}

MeasuredTarget no_data_target(double h_max, int grid_intervals) {
  MeasuredTarget t;
  t.source = "none";
  t.normalization = "fixed-reference";
  t.h_ref = h_max;
  t.f_ref = 1.0;
  t.grid = unit_grid(grid_intervals);
  const std::size_t G = t.grid.size();
  t.loading.assign(G, std::numeric_limits<double>::quiet_NaN());
  t.loading_sd = t.unloading = t.unloading_sd = t.loading;
  t.loading_count.assign(G, 0);
  t.unloading_count.assign(G, 0);
  return t;
}

ObjectiveOptions ObjectiveOptions::from_config(const Config& c) {
  ObjectiveOptions o;
  const std::string p = "calibration.objective.";
  o.loading_weight = c.number(p + "loading_weight");
  o.unloading_weight = c.number(p + "unloading_weight");
  o.use_sd = c.boolean(p + "use_sd");
  o.sd_floor = c.number(p + "sd_floor");
  o.ep_over_eel_weight = c.number(p + "ep_over_eel_weight");
  o.breakage_weight = c.number(p + "breakage_weight");
  o.fmax_weight = c.number(p + "fmax_weight");
  o.model = c.text(p + "model");
  o.curve_variance = c.text(p + "curve_variance");
  o.spread_weight = c.number(p + "spread_weight");
  o.broken_share_weight = c.number(p + "broken_share_weight");
  o.seeds = static_cast<std::size_t>(c.integer("calibration.aggregate_seeds"));
  const std::string a = "calibration.adaptive_seeds.";
  o.max_seeds = static_cast<std::size_t>(c.integer(a + "max"));
  o.se_tolerance = c.number(a + "tolerance");
  o.se_relative = c.number(a + "relative_tolerance");
  if (o.max_seeds != 0 && o.max_seeds < o.seeds)
    throw ConfigError(a + "max: " + std::to_string(o.max_seeds) +
                      " is below calibration.aggregate_seeds (" + std::to_string(o.seeds) +
                      "); 0 turns adaptive seeds off");
  return o;
}

Objective::Objective(Config base, ParameterSpace space, MeasuredTarget target, ObjectiveOptions o)
    : base_(std::move(base)), space_(std::move(space)), target_(std::move(target)), o_(o) {
  base_.apply_override("parallel.threads=1");
  for (const Parameter& p : space_.parameters())
    for (const char* s : {"aggregate.", "particles.", "material."})
      if (p.path.rfind(s, 0) == 0) aggregate_depends_on_parameters_ = true;
  std::vector<double> lower;
  for (const Parameter& p : space_.parameters()) lower.push_back(p.lower);
  config_hash_ = model_hash(space_.apply(base_, lower));
  target_hash_ = target_hash(target_);
  const bool has_sd = target_.curves() >= 2;
  scaled_by_sd_ = o_.use_sd && has_sd;
  for (std::size_t g = 0; g < target_.grid.size(); ++g) {
    if (o_.loading_weight > 0 && fitted(false, g)) ++residual_count_, ++loading_residuals_;
    if (o_.unloading_weight > 0 && fitted(true, g)) ++residual_count_, ++unloading_residuals_;
  }
  std::vector<double> ep, br;
  for (std::size_t k = 0; k < target_.curves(); ++k) {
    ep.push_back(log_ratio(target_.e_pl[k], target_.e_el[k]));
    br.push_back(target_.breakage_ratio[k]);
  }
  ep_mean_ = mean(ep), ep_sd_ = sd(ep);
  br_mean_ = mean(br), br_sd_ = sd(br);
  fmax_mean_ = mean(target_.f_max), fmax_sd_ = sd(target_.f_max);
  for (double w : {o_.ep_over_eel_weight, o_.breakage_weight, o_.fmax_weight})
    if (w > 0) ++residual_count_;
  if (o_.population() && target_.curves() > 0) {
    double broke = 0;
    for (std::size_t k = 0; k < target_.curves(); ++k) broke += target_.broke(k) ? 1.0 : 0.0;
    broken_share_ = broke / static_cast<double>(target_.curves());
    if (o_.broken_share_weight > 0) ++residual_count_;
    loading_spread_ = rms_spread(false, target_.loading_sd, 0);
    unloading_spread_ = rms_spread(true, target_.unloading_sd, 0);
    // The spreads are compared where both sides have one: measured SDs and two fitted seeds.
    if (o_.spread_weight > 0 && scaled_by_sd_ && o_.seeds >= 2)
      residual_count_ += (o_.loading_weight > 0 && loading_spread_ > 0 ? 1 : 0) +
                         (o_.unloading_weight > 0 && unloading_spread_ > 0 ? 1 : 0);
  }
  if (residual_count_ == 0 && target_.source != "none")
    throw ConfigError("calibration.objective: no residuals (all weights 0 or no measured points)");
}

bool Objective::fitted(bool unloading, std::size_t g) const {
  const double m = unloading ? target_.unloading[g] : target_.loading[g];
  const double sd = unloading ? target_.unloading_sd[g] : target_.loading_sd[g];
  const std::int64_t n = unloading ? target_.unloading_count[g] : target_.loading_count[g];
  const auto curves = static_cast<std::int64_t>(std::max<std::size_t>(1, target_.curves()));
  // A grid point reached by fewer than half of the curves (the end of a fixed-reference grid)
  // says little about the mean; with SD scaling it needs an SD (two curves at least).
  if (!valid(m) || 2 * n < curves) return false;
  return !scaled_by_sd_ || (n >= 2 && valid(sd));
}

double Objective::rms_spread(bool unloading, const std::vector<double>& sd_v,
                             std::size_t offset) const {
  // The root mean square of the (floored) SD over the fitted points of a branch: the branch's
  // spread as one number. sd_v[offset + g] is the SD at grid point g.
  double s = 0, n = 0;
  for (std::size_t g = 0; g < target_.grid.size(); ++g) {
    if (!fitted(unloading, g)) continue;
    const double v = std::max(valid(sd_v[offset + g]) ? sd_v[offset + g] : 0.0, o_.sd_floor);
    s += v * v, n += 1;
  }
  return n > 0 ? std::sqrt(s / n) : 0.0;
}

std::shared_ptr<const Aggregate> Objective::aggregate(const Config& c, std::int64_t seed) const {
  if (!aggregate_depends_on_parameters_) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = aggregates_.find(seed);
    if (it != aggregates_.end()) return it->second;
  }
  Config with_seed = c;
  with_seed.apply_override("aggregate.seed=" + std::to_string(seed));
  auto a = std::make_shared<const Aggregate>(build_aggregate(with_seed));
  if (!aggregate_depends_on_parameters_) {
    std::lock_guard<std::mutex> lock(mutex_);
    aggregates_.emplace(seed, a);
  }
  return a;
}

Evaluation Objective::evaluate(const Candidate& cand) const {
  std::vector<SeedRun> runs;
  for (std::size_t k = 0; k < cand.seeds.size(); ++k) {
    runs.push_back(run_seed(cand, k));
    if (!runs.back().error.empty() || runs.back().cancelled) break;  // failed, or given up
  }
  return combine(cand, runs);
}

SeedRun Objective::run_seed(const Candidate& cand, std::size_t k) const {
  SeedRun s;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const Config c = space_.apply(base_, cand.x);
    const bool fixed = target_.normalization == "fixed-reference";
    const std::int64_t seed = cand.seeds.at(k);
    Config cs = c;
    cs.apply_override("aggregate.seed=" + std::to_string(seed));
    const IndentationSummary r = indent(cs, *aggregate(c, seed), abandon_);
    if (r.status == RunStatus::kCancelled) {  // abandoned: nothing else to fill in
      s.cancelled = true;
      return s;
    }
    if (!r.ok()) throw SimulationDiverged(r.reason);
    const Features& f = r.features;
    if (!(f.max_force > 0) || !std::isfinite(f.max_force))
      throw SimulationDiverged("no force on the punch (F_max = " + std::to_string(f.max_force) +
                               ")");
    const double hs = fixed ? target_.h_ref : f.max_displacement;
    const double fs = fixed ? target_.f_ref : f.max_force;
    s.loading = resample(r.loading, target_.grid, hs, fs);
    s.unloading = resample(r.unloading, target_.grid, hs, fs);
    s.f_max = f.max_force;
    s.e_el = f.elastic_energy;
    s.e_pl = f.plastic_energy;
    s.breakage_ratio = f.breakage_ratio();
    s.breakage_force = f.breakage_force.value_or(std::nan(""));  // NaN: no breakage
    s.intact = f.intact_fraction;
    s.kinetic_to_work = f.kinetic_to_work_max;
    s.unrelaxed_holds = static_cast<double>(f.unrelaxed_holds);
    s.drift = f.drift_over_diameter_max;
    s.unconverged_start = f.start_converged ? 0.0 : 1.0;
  } catch (const std::exception& ex) {
    s.error = ex.what();
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

Evaluation Objective::combine(const Candidate& cand, const std::vector<SeedRun>& runs) const {
  Evaluation e;
  const std::size_t G = target_.grid.size();
  e.curve.assign(2 * G, 0.0);
  e.seeds = runs.size();
  for (const SeedRun& s : runs) e.wall_seconds += s.wall_seconds;
  for (const SeedRun& s : runs)
    if (s.cancelled) {  // abandoned: not a result
      e.set_status(RunStatus::kCancelled);
      e.objective = std::numeric_limits<double>::infinity();
      return e;
    }
  for (const SeedRun& s : runs)
    if (!s.error.empty()) {  // the first failing seed, in seed order
      e.set_status(RunStatus::kFailed, s.error);
      e.objective = std::numeric_limits<double>::infinity();
      return e;
    }
  if (runs.size() != cand.seeds.size() || runs.empty()) {
    e.set_status(RunStatus::kFailed, "a seed's run is missing");
    e.objective = std::numeric_limits<double>::infinity();
    return e;
  }
  const double n = static_cast<double>(cand.seeds.size());
  double f_max = 0, e_el = 0, e_pl = 0, br = 0, intact = 0, bf = 0, broke = 0;
  double kinetic = 0, unrelaxed = 0, drift = 0, unconverged = 0;
  std::vector<double> fmaxes, log_ratios, ratios;
  for (const SeedRun& s : runs) {
    for (std::size_t g = 0; g < G; ++g) {
      e.curve[g] += s.loading[g] / n;
      e.curve[G + g] += s.unloading[g] / n;
    }
    f_max += s.f_max;
    e_el += s.e_el;
    e_pl += s.e_pl;
    br += s.breakage_ratio;
    if (std::isfinite(s.breakage_force)) bf += s.breakage_force, ++broke;
    intact += s.intact;
    kinetic = std::max(kinetic, s.kinetic_to_work);
    unrelaxed += s.unrelaxed_holds;
    drift = std::max(drift, s.drift);
    unconverged += s.unconverged_start;
    fmaxes.push_back(s.f_max);
    log_ratios.push_back(log_ratio(s.e_pl, s.e_el));
    ratios.push_back(s.breakage_ratio);
  }
  // The spread over the seeds (MODEL.md §12a): point by point and of the features.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool spread = runs.size() >= 2;
  e.curve_sd.assign(2 * G, nan);
  if (spread)
    for (std::size_t g = 0; g < G; ++g) {
      std::vector<double> up, down;
      for (const SeedRun& s : runs) up.push_back(s.loading[g]), down.push_back(s.unloading[g]);
      e.curve_sd[g] = sd(up);
      e.curve_sd[G + g] = sd(down);
    }
  e.features = {f_max / n,
                e_el / n,
                e_pl / n,
                e_el > 0 ? e_pl / e_el : std::numeric_limits<double>::infinity(),
                br / n,
                intact / n,
                broke > 0 ? bf / broke : std::nan(""),  // over the seeds that broke
                kinetic,
                unrelaxed,
                drift,
                broke / n,
                spread ? sd(fmaxes) : nan,
                spread ? sd(log_ratios) : nan,
                spread ? sd(ratios) : nan,
                unconverged};
  try {
    score(e, cand.seeds.size());
    e.set_status(RunStatus::kOk);
  } catch (const std::exception& ex) {
    e.set_status(RunStatus::kFailed, ex.what());
    e.objective = std::numeric_limits<double>::infinity();
    e.residuals.clear();
  }
  return e;
}

bool Objective::scorable(const Evaluation& e, std::size_t seed_count) const {
  if (!o_.population() || target_.curves() == 0) return true;
  if (e.features.size() <= kBrokenShare || !valid(e.features[kBrokenShare])) return false;
  return seed_count < 2 || e.curve_sd.size() == 2 * target_.grid.size();
}

void Objective::score(Evaluation& e, std::size_t seed_count) const {
  const std::size_t G = target_.grid.size();
  const double M = static_cast<double>(std::max<std::size_t>(1, target_.curves()));
  const double K = static_cast<double>(std::max<std::size_t>(1, seed_count));
  // The difference of two means (M measured curves, K simulated) has the variance
  // s_m^2 / M + s_s^2 / K (Welch), s_s estimated from the seeds where there are two
  // (curve_variance: welch); or s^2 (1/M + 1/K) if both sides are drawn from one population of
  // SD s, taken as the measured s_m, which the candidate cannot change by scattering more
  // (curve_variance: measured; its scatter is compared by the spread residuals below). The
  // mean model and one seed take s_m for both sides.
  const bool population = o_.population() && target_.curves() > 0;
  const bool sim_spread = population && seed_count >= 2 && e.curve_sd.size() == 2 * G;
  const bool welch_scale = sim_spread && o_.welch();
  const double mean_factor = std::sqrt(1.0 / M + 1.0 / K);
  auto mean_scale = [&](double measured, double simulated, double floor) {
    const double sm = std::max(valid(measured) ? measured : 0.0, floor);
    if (!welch_scale) return sm * mean_factor;
    const double ss = std::max(valid(simulated) ? simulated : 0.0, floor);
    return std::sqrt(sm * sm / M + ss * ss / K);
  };
  std::size_t n_load = 0, n_unload = 0;
  for (std::size_t g = 0; g < G; ++g) {
    n_load += fitted(false, g);
    n_unload += fitted(true, g);
  }
  const double n_total = static_cast<double>(n_load + n_unload);
  auto branch_weight = [&](double w, std::size_t n) {
    return n > 0 ? std::sqrt(w * n_total / (2.0 * static_cast<double>(n))) : 0.0;
  };
  const double wl = branch_weight(o_.loading_weight, n_load);
  const double wu = branch_weight(o_.unloading_weight, n_unload);
  e.residuals.clear();
  auto add_branch = [&](const std::vector<double>& mean_v, const std::vector<double>& sd_v,
                        const std::vector<std::int64_t>& count, std::size_t offset, double w) {
    if (w <= 0) return;
    const bool unloading = offset > 0;
    for (std::size_t g = 0; g < G; ++g) {
      if (!fitted(unloading, g)) continue;
      double scale = 1.0;
      if (scaled_by_sd_)
        scale = mean_scale(count[g] >= 2 ? sd_v[g] : 0.0,
                           welch_scale ? e.curve_sd[offset + g] : 0.0, o_.sd_floor);
      e.residuals.push_back(w * (e.curve[offset + g] - mean_v[g]) / scale);
    }
  };
  add_branch(target_.loading, target_.loading_sd, target_.loading_count, 0, wl);
  add_branch(target_.unloading, target_.unloading_sd, target_.unloading_count, G, wu);
  auto feature = [&](double w, double sim, double meas, double spread, double sim_sd,
                     double floor) {
    if (w <= 0) return;
    const double scale = scaled_by_sd_ ? mean_scale(spread, sim_sd, floor) : floor;
    e.residuals.push_back(std::sqrt(w) * (sim - meas) / scale);
  };
  const std::vector<double>& f = e.features;
  feature(o_.ep_over_eel_weight, log_ratio(f[2], f[1]), ep_mean_, ep_sd_, f[kLogEpOverEelSd], 0.05);
  feature(o_.breakage_weight, f[4], br_mean_, br_sd_, f[kBreakageRatioSd], 0.02);
  feature(o_.fmax_weight, f[0], fmax_mean_, fmax_sd_, f[kFmaxSd],
          0.01 * std::fabs(fmax_mean_) + 1e-300);
  if (population) {
    // Whether the curves broke: two binomial shares, M measured and K simulated, compared
    // with the pooled share's variance (kept off 0 and 1 by half a curve, so that two sets
    // that both never or always break compare as equal, not as undefined).
    if (o_.broken_share_weight > 0) {
      const double ps = f[kBrokenShare], pm = broken_share_;
      const double half = 0.5 / (M + K);
      const double p = std::clamp((pm * M + ps * K) / (M + K), half, 1.0 - half);
      e.residuals.push_back(std::sqrt(o_.broken_share_weight) * (ps - pm) /
                            std::sqrt(p * (1.0 - p) * (1.0 / M + 1.0 / K)));
    }
    // The spread of the curves: log of the ratio of the branches' RMS SDs, whose standard
    // error for normal samples is sqrt(1 / (2 (M - 1)) + 1 / (2 (K - 1))). A candidate of
    // fewer seeds than the fit's (the fresh-seed check) has no spread: 0.
    if (o_.spread_weight > 0 && scaled_by_sd_ && o_.seeds >= 2) {
      const double se = std::sqrt(0.5 / (M - 1.0) + (K >= 2 ? 0.5 / (K - 1.0) : 0.0));
      auto spread = [&](bool unloading, double measured, double w) {
        if (w <= 0 || !(measured > 0)) return;
        double r = 0;
        if (sim_spread)
          r = std::log(rms_spread(unloading, e.curve_sd, unloading ? G : 0) / measured) / se;
        e.residuals.push_back(std::sqrt(o_.spread_weight) * r);
      };
      spread(false, loading_spread_, o_.loading_weight);
      spread(true, unloading_spread_, o_.unloading_weight);
    }
  }
  double s = 0;
  for (double r : e.residuals) s += r * r;
  e.objective = 0.5 * s;
}

double Objective::seed_standard_error(const Candidate& c, const std::vector<SeedRun>& runs) const {
  const std::size_t K = runs.size();
  if (K < 3 || c.seeds.size() != K) return std::numeric_limits<double>::infinity();
  std::vector<double> f;
  for (std::size_t j = 0; j < K; ++j) {
    Candidate cj = c;
    cj.seeds.erase(cj.seeds.begin() + static_cast<long>(j));
    std::vector<SeedRun> rj = runs;
    rj.erase(rj.begin() + static_cast<long>(j));
    const Evaluation e = combine(cj, rj);
    if (!e.ok()) return std::numeric_limits<double>::infinity();
    f.push_back(e.objective);
  }
  const double m = mean(f);
  double s = 0;
  for (double v : f) s += (v - m) * (v - m);
  return std::sqrt(static_cast<double>(K - 1) / static_cast<double>(K) * s);
}

bool Objective::needs_more_seeds(const Candidate& c, const Evaluation& e,
                                 const std::vector<SeedRun>& runs) const {
  if (!o_.adaptive() || !e.ok() || c.seeds.size() >= o_.max_seeds) return false;
  const double se = seed_standard_error(c, runs);
  return !(se <= std::max(o_.se_tolerance, o_.se_relative * std::fabs(e.objective)));
}

SeedRun Objective::seed_run_of(const Evaluation& e, std::size_t grid_size) {
  SeedRun s;
  s.wall_seconds = e.wall_seconds;
  if (!e.ok()) {
    s.error = e.reason.empty() ? e.status_text() : e.reason;
    return s;
  }
  const std::size_t G = grid_size;
  s.loading.assign(e.curve.begin(), e.curve.begin() + static_cast<long>(G));
  s.unloading.assign(e.curve.begin() + static_cast<long>(G),
                     e.curve.begin() + static_cast<long>(2 * G));
  const std::vector<double>& f = e.features;
  s.f_max = f[0];
  s.e_el = f[1];
  s.e_pl = f[2];
  s.breakage_ratio = f[4];
  s.intact = f[5];
  s.breakage_force = f[6];
  s.kinetic_to_work = f[7];
  s.unrelaxed_holds = f[8];
  s.drift = f[9];
  s.unconverged_start = f[kUnconvergedStarts];  // a one-seed candidate: 0 or 1 (NaN: unknown)
  return s;
}

std::uint64_t Objective::key(const Candidate& c) const {
  Fnv1a h;
  h.add(static_cast<std::int64_t>(config_hash_));
  h.add(static_cast<std::int64_t>(target_hash_));
  for (std::size_t k = 0; k < c.x.size(); ++k) {
    h.add(space_[k].path);
    h.add(c.x[k]);
  }
  for (std::int64_t s : c.seeds) h.add(s);
  return h.value();
}

}  // namespace aggfit
