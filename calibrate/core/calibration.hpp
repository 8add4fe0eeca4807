// A whole calibration (MODEL.md §12): data and parameter space from the config, the driver,
// then at the optimum the uncertainty (Ceres covariance), identifiability flags, 1-D
// profiles and a re-run on fresh aggregate seeds. Library code: progress goes through the
// callback, nothing is printed.
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "calibrate/core/evaluator.hpp"
#include "calibrate/drivers/driver.hpp"

namespace aggfit {

struct SchemaNode;
struct SurrogatePosterior;

// The `calibration` config section (a study section; calibrate/schema.hpp).
SchemaNode calibration_schema_section();

// The two-sided 95 % quantile of Student's t with `dof` degrees of freedom (Boost.Math; below
// one degree of freedom, that of one).
double student_t95(double dof);

// The lag-1 autocorrelation of a residual vector's curve part: the loading branch's n_load
// residuals, then the unloading's n_unload, about zero (the residuals' expectation under the
// model; a branch's mean is not removed), pooled; 0 for fewer than three points. The
// calibration's intervals count a curve of n points as n (1 - rho) / (1 + rho) independent
// ones (AR(1)).
double lag1_correlation(const std::vector<double>& r, std::size_t n_load, std::size_t n_unload);

// The distribution of the objective (half the sum of squared residuals) where the model holds,
// at the truth and on any aggregates: m residuals of unit variance, the curve's loading and
// unloading branches (n_load, n_unload of them) each an AR(1) series of lag-1 correlation rho,
// the rest independent. Its mean is m/2 whatever rho, its spread much larger than that of m
// independent terms. The sum of squares Q = 2 f, a quadratic form in Gaussians, is taken as
// shift + scale * chi^2_dof with Q's first three cumulants (Pearson's approximation, exact at
// rho = 0; the two-moment Satterthwaite chi^2 puts too little weight in the tail, 1.4 % beyond
// its 99th percentile at the demo's rho). The fresh-seed check flags the optimum's objective on
// fresh aggregates beyond the 99th percentile (docs/calibration.md, "The fresh-seed check").
struct ObjectiveReference {
  double mean = 0, sd = 0;
  double shift = 0, scale = 1, dof = 0;
  double quantile(double p) const;  // of f
};
ObjectiveReference objective_at_truth(std::size_t m, std::size_t n_load, std::size_t n_unload,
                                      double rho);

struct ParameterEstimate {
  std::string path;
  double value = 0;      // physical
  double unit = 0;       // in the search box
  double std_error = 0;  // physical (NaN if unknown)
  // 95 %, physical (through the scale: asymmetric for log), with Student's t for the number
  // of measured curves behind the SD.
  // An undetermined parameter (it moves along a flat direction of the Jacobian) has the whole
  // search range as its interval and an infinite standard error, never a zero width.
  double ci_low = 0, ci_high = 0;
  bool at_bound = false;
  bool undetermined = false;
  // The linearized interval (the Jacobian's covariance), kept beside the posterior's when that
  // is the one reported; and the posterior median (NaN without a posterior).
  double linear_low = 0, linear_high = 0;
  double posterior_median = std::numeric_limits<double>::quiet_NaN();
  bool open_low = false, open_high = false;  // the posterior reaches the search range's side
  // The posterior's interval given the fit's aggregates, before the seed jackknife widened it
  // (the reported one then; NaN without a posterior).
  double given_seeds_low = std::numeric_limits<double>::quiet_NaN(),
         given_seeds_high = std::numeric_limits<double>::quiet_NaN();
  // The seed jackknife's standard deviation of the posterior mean over the fit's aggregates,
  // in the search box's unit (a log parameter: of its decades / the box's decades); NaN when
  // not estimated.
  double seed_sd_unit = std::numeric_limits<double>::quiet_NaN();
};

// The flags a posterior interval raises on its parameter: a side open at the search range's
// bound, and a best candidate outside its own interval (a minimum the objective's noise made:
// the surrogate, which smooths that noise, puts the probable values elsewhere).
std::vector<std::string> posterior_interval_flags(const ParameterEstimate& e);

struct CalibrationResult {
  std::string driver, termination;
  std::vector<ParameterEstimate> parameters;
  double objective = 0;
  Candidate best_candidate;
  Evaluation best;  // its curve and features
  bool found = false;
  bool uncertainty = false;           // covariance computed
  bool uncertainty_relative = false;  // residuals not scaled by a measured SD
  double interval_quantile = 1.96;    // Student's t of the 95 % intervals
  double interval_dof = 0;            // its degrees of freedom
  double variance_scale = 1;          // s^2 of the residuals (relative fits, fresh seeds)
  // The lag-1 correlation of the curve's residuals at the optimum and the share of the
  // residuals that count as independent (the variance scale is divided by it).
  double residual_correlation = 0, independent_share = 1;
  std::string interval_method;      // how the intervals were made, for summary.json
  std::vector<double> correlation;  // n x n
  // The posterior on the surrogate of the evaluations (calibrate/bayes/posterior.hpp).
  bool posterior = false;
  std::size_t posterior_points = 0;
  double surrogate_error = 0;  // its leave-one-out RMS near the optimum, objective units
  std::vector<double> posterior_correlation;
  std::vector<std::vector<double>> posterior_samples;  // physical, thinned (corner plot)
  // The seed jackknife (docs/calibration.md): the seeds left out one at a time (0: not done,
  // `seed_jackknife_why` says why) and the covariance of the posterior mean over them (unit
  // box, n x n) that the posterior was convolved with.
  std::size_t seed_jackknife_seeds = 0;
  std::string seed_jackknife_why;
  std::vector<double> seed_covariance;
  std::vector<double> singular_values;
  std::vector<std::string> flags;  // identifiability and other warnings
  // Per parameter: physical values and objectives along the 1-D profile.
  std::vector<std::vector<double>> profile_x, profile_objective;
  std::vector<std::int64_t> fresh_seeds;
  std::vector<double> fresh_objective;  // one by one
  // The optimum on all the fresh seeds together, scored as the fitted candidate is (NaN with
  // fewer than two fresh seeds or if one failed).
  double fresh_together = std::numeric_limits<double>::quiet_NaN();
  // What the objective on the fresh seeds together would be at the truth (the model's
  // distribution at the optimum's residual correlation), and its 99th percentile, beyond which
  // the check flags; dof 0 (and the limit twice the fitted objective) when the objective has
  // no absolute scale (no measured SD) or fewer than two fresh seeds were scored together.
  ObjectiveReference fresh_reference;
  double fresh_limit = std::numeric_limits<double>::quiet_NaN();
  int evaluations = 0;  // requested by the driver
  // Aggregate seeds per evaluated candidate (all phases but the fresh seeds): with adaptive
  // seeds they differ; min, mean, max, and those of the best candidate.
  std::size_t seeds_min = 0, seeds_max = 0, best_seeds = 0;
  double seeds_mean = 0;
  long simulated = 0, cache_hits = 0, resumed = 0, failed = 0;
  std::size_t journal_loaded = 0;
  double wall_seconds = 0;
  int threads = 1;                       // candidates at once
  std::string backend;                   // "openmp", "mpi"
  long lost_workers = 0, lost_runs = 0;  // MPI (EvaluatorStats)
  bool stopped = false;
};

struct CalibrationProgress {
  long done = 0;    // candidates evaluated so far (all phases)
  int budget = 0;   // driver budget
  double best = 0;  // best objective so far
  std::vector<double> best_x;
  std::string phase;
  std::size_t seeds = 0;  // of the candidate just evaluated
};

class Calibration {
 public:
  // `config_dir` resolves a relative calibration.data; `journal_path` empty: in memory.
  // `backend` builds the evaluator (default: OpenMP threads; calibrate/mpi: worker ranks).
  Calibration(const Config& config, const std::string& config_dir, const std::string& journal_path,
              int threads, const std::atomic<bool>* stop = nullptr,
              const EvaluatorFactory& backend = {});
  // The same with the target given (twin experiments, tests).
  Calibration(const Config& config, MeasuredTarget target, const std::string& journal_path,
              int threads, const std::atomic<bool>* stop = nullptr,
              const EvaluatorFactory& backend = {});
  ~Calibration();

  CalibrationResult run(const std::function<void(const CalibrationProgress&)>& progress = {});

  const Objective& objective() const { return *objective_; }
  int threads() const { return threads_; }  // candidates at once in this process
  const Journal& journal() const { return *journal_; }
  // Running indentations are given up once `abandon` is set (Objective::set_abandon_flag):
  // `stop` lets them finish, this does not.
  void set_abandon_flag(const std::atomic<bool>* abandon) { objective_->set_abandon_flag(abandon); }

 private:
  // The posterior on a surrogate of the journal's evaluations: intervals, correlations, flags.
  void posterior_intervals(CalibrationResult& res, const std::vector<double>& u_best);
  // Convolves p with the jackknife covariance of its mean over the fit's seeds (or says in
  // res.seed_jackknife_why why not); u, f: the surrogate's points and their untempered
  // objectives, evaluated on `candidates`.
  void seed_jackknife(CalibrationResult& res, SurrogatePosterior& p,
                      const std::vector<std::vector<double>>& u, const std::vector<double>& f,
                      const std::vector<Candidate>& candidates, double temper,
                      const std::vector<double>& u_best, std::size_t grid);

  std::unique_ptr<Objective> objective_;
  std::unique_ptr<Journal> journal_;
  std::unique_ptr<Evaluator> evaluator_;
  DriverOptions options_;
  int threads_;
  int profile_points_, fresh_seeds_;
  bool seed_jackknife_ = true;
  std::int64_t first_seed_;
  const std::atomic<bool>* stop_;
};

}  // namespace aggfit
