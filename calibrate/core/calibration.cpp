#include "calibrate/core/calibration.hpp"

#include <omp.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>

#include "calibrate/bayes/posterior.hpp"
#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"

#ifndef AGGFIT_VERSION
#define AGGFIT_VERSION "unknown"
#endif

namespace aggfit {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

}  // namespace

std::vector<std::string> posterior_interval_flags(const ParameterEstimate& e) {
  std::vector<std::string> flags;
  if (e.open_low || e.open_high)
    flags.push_back(e.path + ": the posterior reaches " +
                    std::string(e.open_low && e.open_high ? "both sides"
                                : e.open_low              ? "the lower side"
                                                          : "the upper side") +
                    " of the search range: the interval is open there");
  if (!e.undetermined && (e.value < e.ci_low || e.value > e.ci_high))
    flags.push_back(e.path + ": the best candidate, " + fmt(e.value) +
                    ", lies outside its posterior interval [" + fmt(e.ci_low) + ", " +
                    fmt(e.ci_high) +
                    "]: its low objective is partly noise, which the surrogate smooths; "
                    "the posterior median, " +
                    fmt(e.posterior_median) + ", is the better estimate");
  return flags;
}

double student_t95(double dof) {
  // Fewer than one degree of freedom (one curve, or as many residuals as parameters) has no
  // scale estimate at all; one degree of freedom is the widest the formula can say.
  const boost::math::students_t t(std::max(dof, 1.0));
  return boost::math::quantile(boost::math::complement(t, 0.025));
}

double ObjectiveReference::quantile(double p) const {
  const boost::math::chi_squared chi2(dof);
  return 0.5 * (shift + scale * boost::math::quantile(chi2, p));
}

ObjectiveReference objective_at_truth(std::size_t m, std::size_t n_load, std::size_t n_unload,
                                      double rho) {
  ObjectiveReference r;
  if (m == 0) return r;
  rho = std::clamp(rho, 0.0, 0.99);
  const double rho2 = rho * rho;
  // The cumulants of Q = sum r^2 with correlation matrix C: kappa_j = 2^(j-1) (j-1)! tr(C^j).
  // For an AR(1) branch of n, C_st = rho^|s-t|: pairs at distance d number 2 (n - d), and
  // ordered triples spanning d (where |s-t| + |t-u| + |u-s| = 2d) number 6 d (n - d).
  double tr2 = 0, tr3 = 0;
  std::size_t curve = 0;
  for (std::size_t n : {n_load, n_unload}) {
    n = std::min(n, m - curve);
    curve += n;
    tr2 += static_cast<double>(n), tr3 += static_cast<double>(n);
    double power = 1;
    for (std::size_t d = 1; d < n && power > 1e-18; ++d) {
      power *= rho2;
      const double far = static_cast<double>(n - d);
      tr2 += 2.0 * far * power;
      tr3 += 6.0 * static_cast<double>(d) * far * power;
    }
  }
  tr2 += static_cast<double>(m - curve), tr3 += static_cast<double>(m - curve);
  const double k1 = static_cast<double>(m), k2 = 2.0 * tr2, k3 = 8.0 * tr3;
  r.mean = 0.5 * k1;
  r.sd = 0.5 * std::sqrt(k2);
  r.scale = k3 / (4.0 * k2);
  r.dof = 8.0 * k2 * k2 * k2 / (k3 * k3);
  r.shift = k1 - r.scale * r.dof;
  return r;
}

namespace {

// A flat direction of the Jacobian (singular value below this share of the largest) leaves
// every parameter undetermined whose component along it is at least kFlatComponent: moving
// along the direction then moves that parameter by at least a twentieth of the step.
constexpr double kFlatShare = 1e-3, kFlatComponent = 0.05;

// The physical value of a unit coordinate, extrapolated beyond the box (for intervals).
double extrapolated(const Parameter& p, double u) {
  if (!p.log) return p.lower + u * (p.upper - p.lower);
  return std::pow(10.0, std::log10(p.lower) + u * (std::log10(p.upper) - std::log10(p.lower)));
}

}  // namespace

// The lag-1 autocorrelation of the curve's residuals within each branch, pooled over the
// branches, about zero (their expectation under the model, not their sample mean: a share of
// the misfit common to a whole branch is a correlated component, docs/decisions.md 60);
// 0 for fewer than three points.
double lag1_correlation(const std::vector<double>& r, std::size_t n_load, std::size_t n_unload) {
  double num = 0, den = 0;
  std::size_t begin = 0;
  for (std::size_t len : {n_load, n_unload}) {
    if (len >= 3 && begin + len <= r.size()) {
      for (std::size_t i = begin; i < begin + len; ++i) {
        den += r[i] * r[i];
        if (i + 1 < begin + len) num += r[i] * r[i + 1];
      }
    }
    begin += len;
  }
  return den > 0 ? num / den : 0.0;
}

Calibration::Calibration(const Config& config, const std::string& config_dir,
                         const std::string& journal_path, int threads,
                         const std::atomic<bool>* stop, const EvaluatorFactory& backend)
    : Calibration(config, load_target(config.text("calibration.data"), config_dir, config),
                  journal_path, threads, stop, backend) {}

Calibration::Calibration(const Config& config, MeasuredTarget target,
                         const std::string& journal_path, int threads,
                         const std::atomic<bool>* stop, const EvaluatorFactory& backend)
    : threads_(threads > 0 ? threads : omp_get_num_procs()), stop_(stop) {
  ParameterSpace space = ParameterSpace::from_config(config);
  options_ = DriverOptions::from_config(config);
  objective_ = std::make_unique<Objective>(config, std::move(space), std::move(target),
                                           ObjectiveOptions::from_config(config));
  std::vector<std::string> paths;
  for (const Parameter& p : objective_->space().parameters()) paths.push_back(p.path);
  journal_ =
      std::make_unique<Journal>(journal_path, objective_->config_hash(), paths, AGGFIT_VERSION);
  evaluator_ = (backend ? backend : openmp_evaluator())(*objective_, *journal_, threads_, stop_);
  profile_points_ = static_cast<int>(config.integer("calibration.profile_points"));
  fresh_seeds_ = static_cast<int>(config.integer("calibration.fresh_seeds"));
  first_seed_ = config.integer("calibration.first_seed");
  seed_jackknife_ = config.boolean("calibration.seed_jackknife");
}

Calibration::~Calibration() = default;

void Calibration::posterior_intervals(CalibrationResult& res, const std::vector<double>& u_best) {
  // Every evaluation of the fitted objective so far (this run's and a resumed journal's): the
  // design, the local search, its stencils and the profiles; not the fresh seeds (another
  // objective) nor the one-seed parts of candidates.
  const ParameterSpace& space = objective_->space();
  const std::size_t n = space.size();
  const std::size_t G = objective_->target().grid.size();
  std::vector<std::vector<double>> u;
  std::vector<double> f;
  std::vector<Candidate> candidates;
  for (const JournalEntry& e : journal_->entries()) {
    const std::string& ph = e.candidate.phase;
    if (ph == "fresh-seed" || ph == "seed" || !e.evaluation.ok()) continue;
    Evaluation ev = e.evaluation;
    objective_->score(ev, e.candidate.seeds.size());  // the weights of this run
    u.push_back(space.to_unit(e.candidate.x));
    f.push_back(ev.objective);
    candidates.push_back(e.candidate);
  }
  // The likelihood exp(-f / s^2), tempered by (1.96 / t)^2: the residual scale s^2 and
  // Student's t of the linearized intervals (the SD comes from a few curves), so that in the
  // Gaussian limit both methods give the same interval.
  const double temper =
      std::pow(1.959963984540054 / res.interval_quantile, 2) / std::max(res.variance_scale, 1e-300);
  std::vector<double> tempered = f;
  for (double& v : tempered) v *= temper;
  SurrogatePosterior p = surrogate_posterior(u, tempered, u_best, 1);
  if (!p.ok) {
    res.flags.push_back("no posterior: " + p.why + "; the intervals are linearized");
    return;
  }
  const std::vector<double> given_low = p.low, given_high = p.high;  // given the fit's seeds
  if (seed_jackknife_) seed_jackknife(res, p, u, f, candidates, temper, u_best, G);
  res.posterior = true;
  res.posterior_points = p.points;
  res.surrogate_error = p.loo_rms;
  res.posterior_correlation = p.correlation;
  for (const auto& smp : p.samples) res.posterior_samples.push_back(space.to_physical(smp));
  if (res.parameters.size() != n) return;
  for (std::size_t i = 0; i < n; ++i) {
    ParameterEstimate& e = res.parameters[i];
    e.linear_low = e.ci_low, e.linear_high = e.ci_high;
    e.posterior_median = space.to_physical(i, p.median[i]);
    e.open_low = p.open_low[i], e.open_high = p.open_high[i];
    if (!res.seed_covariance.empty())
      e.seed_sd_unit = std::sqrt(std::max(0.0, res.seed_covariance[i * n + i]));
    if (e.undetermined) continue;  // the whole range already
    e.given_seeds_low = space.to_physical(i, given_low[i]);
    e.given_seeds_high = space.to_physical(i, given_high[i]);
    e.ci_low = space.to_physical(i, p.low[i]);
    e.ci_high = space.to_physical(i, p.high[i]);
    for (std::string& flag : posterior_interval_flags(e)) res.flags.push_back(std::move(flag));
  }
  if (res.seed_jackknife_seeds > 0) {
    std::string widened;
    for (std::size_t i = 0; i < n; ++i) {
      const double w0 = given_high[i] - given_low[i], w1 = p.high[i] - p.low[i];
      widened += (i ? ", " : "") + space[i].path + " " + (w0 > 0 ? fmt(w1 / w0) : "1") + "x";
    }
    res.flags.push_back(
        "intervals widened for the fit's own aggregates (the posterior mean's "
        "spread over them, each of " +
        std::to_string(res.seed_jackknife_seeds) + " seeds left out in turn): " + widened);
  }
  res.interval_method =
      "posterior: exp(-objective) on a Gaussian-process surrogate of " + std::to_string(p.points) +
      " evaluations, flat prior on the search box, the likelihood tempered by the residual "
      "scale and " +
      (res.interval_dof > 0 ? "Student's t (" + fmt(res.interval_dof) + " degrees of freedom)"
                            : std::string("the normal quantile (no covariance at the optimum)")) +
      ", Metropolis 2.5-97.5 % quantiles (surrogate leave-one-out error " + fmt(p.loo_rms) +
      " near the optimum)" +
      (res.seed_jackknife_seeds > 0
           ? ", convolved with the posterior mean's jackknife covariance over the " +
                 std::to_string(res.seed_jackknife_seeds) + " fit seeds"
           : std::string(", given the fit's aggregates (no seed jackknife: ") +
                 (seed_jackknife_ ? res.seed_jackknife_why : std::string("off")) + ")");
  if (p.loo_rms > 1.0)
    res.flags.push_back("the surrogate's leave-one-out error near the optimum is " +
                        fmt(p.loo_rms) +
                        " (objective units, > 1): the posterior intervals are rough; more "
                        "evaluations near the optimum would sharpen them");
}

void Calibration::seed_jackknife(CalibrationResult& res, SurrogatePosterior& p,
                                 const std::vector<std::vector<double>>& u,
                                 const std::vector<double>& f,
                                 const std::vector<Candidate>& candidates, double temper,
                                 const std::vector<double>& u_best, std::size_t grid) {
  // The posterior is conditioned on the aggregates the fit simulated: another draw of them
  // moves it (their strength and stiffness together, docs/calibration.md "Where the misses
  // point"). By the law of total variance the spread of its mean over those draws adds to
  // its own; the jackknife estimates that spread from the fit's seeds, each left out in turn,
  // from the journaled runs of every candidate's seeds (a recombination, no simulation).
  const std::size_t n = u_best.size();
  std::vector<std::int64_t> seeds;  // every seed a surrogate point was evaluated on
  std::vector<std::vector<SeedRun>> runs(candidates.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const Candidate& cand = candidates[c];
    if (cand.seeds.size() < 3) {
      res.seed_jackknife_why = "a candidate has fewer than three seeds";
      return;
    }
    for (std::int64_t s : cand.seeds) {
      const std::optional<Evaluation> one = journal_->find(objective_->key(cand.part(s)));
      if (!one) {
        res.seed_jackknife_why =
            "the journal lacks a candidate's seed runs (a journal written "
            "before the seed jackknife)";
        return;
      }
      runs[c].push_back(Objective::seed_run_of(*one, grid));
      if (std::find(seeds.begin(), seeds.end(), s) == seeds.end()) seeds.push_back(s);
    }
  }
  std::sort(seeds.begin(), seeds.end());
  const std::size_t k = seeds.size();
  std::vector<std::vector<double>> means;
  for (std::int64_t left_out : seeds) {
    std::vector<double> fj = f;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const Candidate& cand = candidates[c];
      const auto at = std::find(cand.seeds.begin(), cand.seeds.end(), left_out);
      if (at == cand.seeds.end()) continue;  // not evaluated on it: unchanged
      Candidate rest = cand;
      std::vector<SeedRun> rest_runs = runs[c];
      const auto pos = static_cast<std::ptrdiff_t>(at - cand.seeds.begin());
      rest.seeds.erase(rest.seeds.begin() + pos);
      rest_runs.erase(rest_runs.begin() + pos);
      const Evaluation e = objective_->combine(rest, rest_runs);
      fj[c] = e.ok() ? e.objective : std::numeric_limits<double>::quiet_NaN();
    }
    for (double& v : fj) v *= temper;
    // The same chain seed as the full posterior: the differences are the seed's, not the
    // chain's.
    const SurrogatePosterior pj = surrogate_posterior(u, fj, u_best, 1);
    if (!pj.ok) {
      res.seed_jackknife_why = "a leave-one-seed-out surrogate failed: " + pj.why;
      return;
    }
    means.push_back(pj.mean);
  }
  std::vector<double> centre(n, 0.0);
  for (const auto& m : means)
    for (std::size_t i = 0; i < n; ++i) centre[i] += m[i] / static_cast<double>(k);
  std::vector<double> cov(n * n, 0.0);
  const double factor = static_cast<double>(k - 1) / static_cast<double>(k);
  for (const auto& m : means)
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b)
        cov[a * n + b] += factor * (m[a] - centre[a]) * (m[b] - centre[b]);
  widen_posterior(p, cov, 2);
  res.seed_jackknife_seeds = k;
  res.seed_covariance = cov;
}

CalibrationResult Calibration::run(
    const std::function<void(const CalibrationProgress&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  CalibrationResult res;
  res.driver = options_.driver;
  res.threads = evaluator_->width();
  res.backend = evaluator_->backend();
  res.journal_loaded = journal_->loaded();
  const ParameterSpace& space = objective_->space();
  const std::size_t n = space.size();

  std::mutex mutex;
  double seeds_sum = 0;
  long seeds_n = 0;
  CalibrationProgress p;
  p.budget = options_.max_evaluations;
  p.best = std::numeric_limits<double>::infinity();
  DriverContext ctx{*objective_, *evaluator_, options_, stop_,
                    [&](const Candidate& c, const Evaluation& e) {
                      std::lock_guard<std::mutex> lock(mutex);
                      ++p.done;
                      p.phase = c.phase;
                      p.seeds = c.seeds.size();
                      if (c.phase != "fresh-seed" && e.ok()) {
                        res.seeds_min = seeds_n == 0 ? p.seeds : std::min(res.seeds_min, p.seeds);
                        res.seeds_max = std::max(res.seeds_max, p.seeds);
                        seeds_sum += static_cast<double>(p.seeds), ++seeds_n;
                      }
                      if (e.ok() && e.objective < p.best) {
                        p.best = e.objective;
                        p.best_x = c.x;
                      }
                      if (progress) progress(p);
                    }};
  const DriverResult d = run_driver(ctx);
  res.evaluations = d.evaluations;
  res.termination = d.termination;
  res.found = d.found;
  res.stopped = stop_ && stop_->load();
  // (The bayes driver spends its whole budget by design.)
  if (options_.driver != "bayes" &&
      (d.termination == "evaluation budget used" || d.termination == "nlopt MAXEVAL_REACHED"))
    res.flags.push_back(
        "the local search used its whole evaluation budget: the optimum may not be "
        "converged (raise calibration.max_evaluations)");
  if (!d.found) {
    res.flags.push_back("no candidate succeeded: see the journal's statuses");
  } else {
    res.objective = d.objective;
    res.best_candidate = {space.to_physical(d.u), options_.seeds, "local", {1, 0, 0, 0}};
    res.best = evaluator_->evaluate({res.best_candidate})[0];  // cached: its curve
    res.best_seeds = res.best.seeds;
    // MODEL.md §8: a test begins from an aggregate at rest. A start that stopped at its step
    // cap still moving is said, as `aggfit indent` says it (NaN: a journal that did not record it).
    const double unconverged = res.best.ok() ? res.best.features[kUnconvergedStarts] : 0.0;
    if (unconverged > 0)
      res.flags.push_back(fmt(unconverged) + " of the best candidate's " +
                          std::to_string(res.best.seeds) +
                          " aggregates began from an equilibrated start that stopped at "
                          "indentation.equilibrate.max_steps still moving (docs/quasi-static.md, "
                          "\"A start that does not converge\")");
    // 1-D profiles through the optimum and fresh seeds: one parallel batch.
    std::vector<Candidate> batch;
    if (!res.stopped) {
      for (std::size_t i = 0; i < n && profile_points_ > 1; ++i)
        for (int k = 0; k < profile_points_; ++k) {
          std::vector<double> u = d.u;
          u[i] = static_cast<double>(k) / (profile_points_ - 1);
          batch.push_back({space.to_physical(u),
                           options_.seeds,
                           "profile",
                           {3, static_cast<std::int64_t>(i), k, 0}});
        }
      for (int k = 0; k < fresh_seeds_; ++k) {
        const std::int64_t seed = first_seed_ + 1000 + k;
        res.fresh_seeds.push_back(seed);
        batch.push_back({res.best_candidate.x, {seed}, "fresh-seed", {4, k, 0, 0}});
      }
    }
    const std::vector<Evaluation> extra = evaluator_->evaluate(
        batch,
        [&](std::size_t, const Candidate& c, const Evaluation& e) { ctx.on_evaluated(c, e); });
    res.profile_x.assign(n, {});
    res.profile_objective.assign(n, {});
    for (std::size_t b = 0; b < batch.size(); ++b) {
      const Candidate& c = batch[b];
      const double f =
          extra[b].ok() ? extra[b].objective : std::numeric_limits<double>::quiet_NaN();
      if (c.phase == "profile") {
        const auto i = static_cast<std::size_t>(c.order[1]);
        res.profile_x[i].push_back(c.x[i]);
        res.profile_objective[i].push_back(f);
      } else {
        res.fresh_objective.push_back(f);
      }
    }
    // The fresh seeds together: the optimum scored on them as the fit scores its own seeds
    // (their mean curve, spread and broken share), the statistic the fitted objective is, so
    // the two compare like with like; one by one each is a one-seed candidate.
    if (res.fresh_seeds.size() >= 2) {
      std::vector<SeedRun> runs;
      for (std::size_t b = 0; b < batch.size(); ++b)
        if (batch[b].phase == "fresh-seed")
          runs.push_back(Objective::seed_run_of(extra[b], objective_->target().grid.size()));
      const Candidate together{res.best_candidate.x, res.fresh_seeds, "fresh-seed", {4, -1, 0, 0}};
      const Evaluation e = objective_->combine(together, runs);
      if (e.ok()) res.fresh_together = e.objective;
    }
    // One by one, each fresh seed's residuals are scaled by the measured SD alone, which is
    // what the widening of the intervals below assumes; the flag compares like with like.
    double fresh = 0;
    int fresh_n = 0;
    for (double f : res.fresh_objective)
      if (std::isfinite(f)) fresh += f, ++fresh_n;
    const double fresh_compared = std::isfinite(res.fresh_together) ? res.fresh_together
                                  : fresh_n > 0                     ? fresh / fresh_n
                                                                    : 0.0;
    // The residual correlation at the optimum (the intervals below use it too).
    res.residual_correlation =
        std::clamp(lag1_correlation(res.best.residuals, objective_->loading_residuals(),
                                    objective_->unloading_residuals()),
                   0.0, 0.98);
    // What the fresh seeds' objective is compared with: the fitted objective is not the
    // reference, since a fit absorbs much of its own aggregates' realization when the residuals
    // are correlated (docs/calibration.md, "The fresh-seed check"). Scored together on new
    // aggregates, the optimum's objective has, if the model holds there, the distribution of
    // the objective at the truth; the check flags beyond its 99th percentile. Without an
    // absolute residual scale (no measured SD) only the ratio to the fitted objective is left.
    const bool absolute = std::isfinite(res.fresh_together) && objective_->scaled_by_sd();
    if (absolute) {
      res.fresh_reference =
          objective_at_truth(objective_->residual_count(), objective_->loading_residuals(),
                             objective_->unloading_residuals(), res.residual_correlation);
      res.fresh_limit = res.fresh_reference.quantile(0.99);
    } else if (fresh_n > 0) {
      res.fresh_limit = 2.0 * d.objective;
    }
    if (fresh_n > 0 && fresh_compared > res.fresh_limit + 1e-12) {
      const std::string against =
          absolute ? "the 99th percentile of its distribution where the model holds, " +
                         fmt(res.fresh_limit) + " (mean " + fmt(res.fresh_reference.mean) + " +- " +
                         fmt(res.fresh_reference.sd) + " at lag-1 correlation " +
                         fmt(res.residual_correlation) + "); " + fmt(d.objective) +
                         " on the fitted seeds"
                   : fmt(d.objective) + " on the fitted seeds";
      res.flags.push_back("on fresh aggregate seeds the objective is " + fmt(fresh_compared) +
                          ", beyond " + against +
                          ": the fit depends on the aggregate realization (raise "
                          "calibration.aggregate_seeds)");
    }
    for (std::size_t i = 0; i < n; ++i) {
      double lo = std::numeric_limits<double>::infinity();
      for (double f : res.profile_objective[i]) lo = std::min(lo, f);
      if (lo < 0.9 * d.objective)
        res.flags.push_back(space[i].path + ": the profile finds a lower objective (" + fmt(lo) +
                            ") than the optimum (" + fmt(d.objective) + "): a local minimum?");
    }
    std::vector<double> cov, sv, vectors;
    if (!res.stopped && covariance_at(ctx, d.u, &cov, &sv, &vectors)) {
      res.uncertainty = true;
      res.singular_values = sv;
      res.uncertainty_relative = !objective_->scaled_by_sd();
      const double m = static_cast<double>(objective_->residual_count());
      // Without a measured SD the scale of the residuals is unknown: estimate it from the fit.
      double s2 = res.uncertainty_relative && m > static_cast<double>(n)
                      ? 2.0 * d.objective / (m - static_cast<double>(n))
                      : 1.0;
      // Aggregates other than the fitted ones show the scatter between realizations, which
      // the fitted seeds cannot: if their residuals are larger than the scaling assumes,
      // widen the intervals accordingly (s^2 from the fresh seeds' objective).
      if (fresh_n > 0 && m > static_cast<double>(n)) {
        const double s2_fresh = 2.0 * (fresh / fresh_n) / (m - static_cast<double>(n));
        if (s2_fresh > s2) {
          res.flags.push_back("intervals widened by " + fmt(std::sqrt(s2_fresh / s2)) +
                              "x for the scatter between aggregates (fresh seeds)");
          s2 = s2_fresh;
        }
      }
      // Neighbouring points of a curve are not independent (a curve is smooth on the scale
      // of its grid), so half the sum of squares over them counts too much information: with
      // the lag-1 correlation rho of the residuals at the optimum, the curve's n points carry
      // as much as n (1 - rho) / (1 + rho) independent ones would (AR(1)), and the variance
      // scale grows by the inverse of the independent share of all residuals.
      {
        const double nl = static_cast<double>(objective_->loading_residuals());
        const double nu = static_cast<double>(objective_->unloading_residuals());
        const double rho = res.residual_correlation;
        if (rho > 0 && m > 0) {
          const double share = ((nl + nu) * (1 - rho) / (1 + rho) + (m - nl - nu)) / m;
          res.independent_share = share;
          s2 /= share;
          res.flags.push_back("intervals widened by " + fmt(std::sqrt(1 / share)) +
                              "x for the correlation of neighbouring residuals (lag-1 " + fmt(rho) +
                              ": the curve's " + fmt(nl + nu) + " points count as " +
                              fmt((nl + nu) * (1 - rho) / (1 + rho)) + ")");
        }
      }
      for (double& c : cov) c *= s2;
      res.variance_scale = s2;
      res.correlation.assign(n * n, 0.0);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
          const double den = std::sqrt(cov[i * n + i] * cov[j * n + j]);
          res.correlation[i * n + j] = den > 0 ? cov[i * n + j] / den : (i == j ? 1.0 : 0.0);
        }
      // The residual scale comes from M measured curves (SD) or from the m - n residual
      // degrees of freedom: Student's t, not the normal 1.96, for the interval.
      const double dof = res.uncertainty_relative
                             ? m - static_cast<double>(n)
                             : static_cast<double>(objective_->target().curves()) - 1.0;
      const double q = student_t95(dof);
      res.interval_quantile = q;
      res.interval_dof = std::max(dof, 1.0);
      res.interval_method = "linearized: the Jacobian's covariance at the optimum, Student's t (" +
                            fmt(res.interval_dof) +
                            " degrees of freedom); an undetermined parameter gets the search "
                            "range";
      const double smax = sv.empty() ? 0 : sv.front();
      std::vector<bool> undetermined(n, false);
      for (std::size_t k = 0; k < sv.size(); ++k) {
        if (sv[k] > kFlatShare * smax) continue;
        res.flags.push_back("flat direction: singular value " + fmt(sv[k]) +
                            " of the Jacobian is < 1e-3 of the largest (" + fmt(smax) + ")");
        for (std::size_t i = 0; i < n; ++i)
          if (std::fabs(vectors[i * n + k]) >= kFlatComponent) undetermined[i] = true;
      }
      for (std::size_t i = 0; i < n; ++i) {
        ParameterEstimate e;
        const double su = std::sqrt(std::max(0.0, cov[i * n + i]));
        e.path = space[i].path;
        e.unit = d.u[i];
        e.value = space.to_physical(i, d.u[i]);
        e.undetermined = undetermined[i];
        if (e.undetermined) {
          // The pseudo-inverse gives a flat direction no variance at all: the data say nothing
          // about the parameter, so the interval is everything the search allowed.
          e.std_error = std::numeric_limits<double>::infinity();
          e.ci_low = space[i].lower;
          e.ci_high = space[i].upper;
          res.flags.push_back(e.path +
                              ": undetermined (it moves along a flat direction of the Jacobian): "
                              "its interval is the whole search range");
        } else {
          e.std_error = su * space.derivative(i, d.u[i]);
          e.ci_low = extrapolated(space[i], d.u[i] - q * su);
          e.ci_high = extrapolated(space[i], d.u[i] + q * su);
          if (q * su > 0.5)
            res.flags.push_back(
                e.path +
                ": poorly identified (its 95 % interval spans more than half the search range)");
        }
        res.parameters.push_back(e);
      }
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
          if (std::fabs(res.correlation[i * n + j]) > 0.95)
            res.flags.push_back("correlation " + space[i].path + " / " + space[j].path + " = " +
                                fmt(res.correlation[i * n + j]) + " (> 0.95)");
      if (res.uncertainty_relative)
        res.flags.push_back(
            "uncertainty is relative only: the residuals are not scaled by a measured SD "
            "(fewer than two curves, or objective.use_sd false)");
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        ParameterEstimate e;
        e.path = space[i].path;
        e.unit = d.u[i];
        e.value = space.to_physical(i, d.u[i]);
        e.std_error = e.ci_low = e.ci_high = std::numeric_limits<double>::quiet_NaN();
        res.parameters.push_back(e);
      }
      if (!res.stopped)
        res.flags.push_back("no uncertainty: a finite-difference simulation at the optimum failed");
    }
    if (!res.stopped) posterior_intervals(res, d.u);
    for (ParameterEstimate& e : res.parameters) {
      e.at_bound = e.unit < 0.01 || e.unit > 0.99;
      if (e.at_bound)
        res.flags.push_back(e.path + ": at a bound of the search range (" + fmt(e.value) + ")");
    }
  }
  res.seeds_mean = seeds_n > 0 ? seeds_sum / static_cast<double>(seeds_n) : 0.0;
  res.simulated = evaluator_->stats().simulated;
  res.cache_hits = evaluator_->stats().cache_hits;
  res.resumed = evaluator_->stats().resumed;
  res.failed = evaluator_->stats().failed;
  res.lost_workers = evaluator_->stats().lost_workers;
  res.lost_runs = evaluator_->stats().lost_runs;
  res.stopped = stop_ && stop_->load();
  if (res.stopped) res.termination = "stopped by signal: best so far";
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace aggfit
