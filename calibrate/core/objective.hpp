// The simulated indentation as an objective (MODEL.md §12): a candidate (physical parameter
// values and aggregate seeds) runs one single-threaded, deterministic indentation per seed;
// the mean normalized curve on the data's grid and the features give the residual vector
// r (simulated minus measured, weighted, divided by the measured spread) and the objective
// 1/2 sum r^2. Thread-safe: candidates run concurrently.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "calibrate/core/parameter_space.hpp"
#include "calibrate/core/target.hpp"
#include "engine/config/config.hpp"
#include "engine/protocol/run_status.hpp"

namespace aggfit {

struct Aggregate;

struct ObjectiveOptions {
  // "population" (MODEL.md §12a, docs/calibration.md): the measured and simulated sets are two
  // samples of populations, compared point by point, their spreads compared too, and the share
  // of curves that broke; "mean": the simulated mean against the measured one with the measured
  // spread on both sides (before version 0.11).
  std::string model = "population";
  // The variance of the difference of the two means (population model): "welch",
  // s_m^2/M + s_s^2/K with the seeds' own SD s_s; "measured", the measured SD for both
  // samples, s_m^2 (1/M + 1/K): the variance under the hypothesis that both are drawn from one
  // population, estimated where it does not depend on the candidate, so that a candidate
  // cannot lower its residuals by scattering more, as it can with Welch's (docs/calibration.md,
  // "Which variance": on the README demo it did not do better, so it is not the default).
  std::string curve_variance = "welch";
  double loading_weight = 1, unloading_weight = 1;
  bool use_sd = true;
  double sd_floor = 0.01;
  double ep_over_eel_weight = 0, breakage_weight = 0, fmax_weight = 0;
  double spread_weight = 1, broken_share_weight = 1;  // population only
  std::size_t seeds = 1;  // aggregates per fitted candidate (the spread residuals need two)
  // Adaptive seeds (MODEL.md §12a, calibration.adaptive_seeds): a candidate gets one more seed
  // at a time, up to max_seeds, while the jackknife standard error of its objective over its
  // seeds exceeds max(tolerance, relative_tolerance x objective). max_seeds 0: off.
  std::size_t max_seeds = 0;
  double se_tolerance = 1.0, se_relative = 0.05;
  bool population() const { return model == "population"; }
  bool welch() const { return curve_variance == "welch"; }
  bool adaptive() const { return max_seeds > seeds; }
  static ObjectiveOptions from_config(const Config& c);
};

struct Candidate {
  std::vector<double> x;            // physical values, in ParameterSpace order
  std::vector<std::int64_t> seeds;  // aggregate seeds (common random numbers)
  std::string phase;                // "design", "local", "jacobian", "profile", "fresh-seed"
  std::vector<std::int64_t> order;  // canonical position (journal order), e.g. {stage, run, step}
  // Its run on one of its seeds as a one-seed candidate of its own (phase "seed": how the
  // journal holds the parts of a candidate, which adaptive seeds and the seed jackknife combine).
  Candidate part(std::int64_t seed) const { return {x, {seed}, "seed", order}; }
};

// Stable names of the feature slots of an Evaluation: means over the seeds; then MODEL.md §6a's
// checks of the runs (the largest over the seeds, and the seeds' total of unrelaxed holds);
// then the spread over the seeds (MODEL.md §12a): the share of seeds whose aggregate broke and
// the sample SDs of F_max, log10(E_pl/E_el) and the breakage ratio (NaN below two seeds); last
// the seeds whose equilibrated start stopped at its max_steps unconverged (a journal written
// before session 23 has NaN there: unknown).
inline constexpr const char* kFeatureNames[] = {"F_max",
                                                "E_el",
                                                "E_pl",
                                                "Ep_over_Eel",
                                                "breakage_ratio",
                                                "intact_bond_fraction",
                                                "breakage_force",
                                                "kinetic_to_work_max",
                                                "unrelaxed_holds",
                                                "drift_over_diameter_max",
                                                "broken_share",
                                                "F_max_sd",
                                                "log_Ep_over_Eel_sd",
                                                "breakage_ratio_sd",
                                                "unconverged_starts"};
inline constexpr std::size_t kFeatureCount = 15;
// Their SI units, as the journal's and sweep.h5's `features` / `outputs` record them.
inline constexpr const char* kFeatureUnits[] = {"N", "J", "J", "1", "1", "1", "N", "1",
                                                "1", "1", "1", "N", "1", "1", "1"};
// kFeatureUnits joined by ", ": the `unit` of a dataset with one column per feature.
std::string feature_units();
// Slots the population objective reads (kFeatureNames).
inline constexpr std::size_t kBrokenShare = 10, kFmaxSd = 11, kLogEpOverEelSd = 12,
                             kBreakageRatioSd = 13, kUnconvergedStarts = 14;

struct Evaluation {
  RunStatus status = RunStatus::kNotRun;
  std::string reason;  // why it failed or was lost
  double objective = 0;
  std::vector<double> residuals;
  std::vector<double> curve;  // mean normalized force: loading then unloading on the grid
  // Its sample SD over the seeds, point by point (NaN below two seeds; empty in a journal
  // written before version 0.11).
  std::vector<double> curve_sd;
  std::vector<double> features = std::vector<double>(kFeatureCount, 0.0);  // means over seeds
  double wall_seconds = 0;
  std::size_t seeds = 0;  // aggregate seeds combined (adaptive seeds: those it got)
  bool cached = false;
  bool ok() const { return status == RunStatus::kOk; }
  void set_status(RunStatus s, std::string why = "") {
    status = s;
    reason = std::move(why);
  }
  // "ok", "failed: <reason>", "cancelled", "lost: <reason>": journals, summaries and reports.
  std::string status_text() const { return aggfit::status_text(status, reason); }
};

// A target made by simulation (twin experiments): the config's indentation on each seed,
// normalized like measured curves ("per-curve", or "fixed-reference" with the mean maxima as
// references), mean and SD on a grid of `grid_intervals`.
MeasuredTarget simulated_target(const Config& c, const std::vector<std::int64_t>& seeds,
                                int grid_intervals, const std::string& normalization);

// No measured data (sweeps): the curve is recorded as F in newtons on h / h_max, no residuals.
MeasuredTarget no_data_target(double h_max, int grid_intervals = 100);

// One aggregate seed's indentation of a candidate, resampled on the target's grid.
struct SeedRun {
  std::string error;       // empty: ok
  bool cancelled = false;  // abandoned on the way (Objective::set_abandon_flag): nothing else
  std::vector<double> loading, unloading;
  double f_max = 0, e_el = 0, e_pl = 0, breakage_ratio = 1, breakage_force = 0,
         intact = 1;                                           // breakage_force NaN: none
  double kinetic_to_work = 0, unrelaxed_holds = 0, drift = 0;  // MODEL.md §6a's checks
  double unconverged_start = 0;  // 1: its equilibrated start stopped at max_steps (MODEL.md §8)
  double wall_seconds = 0;
};

class Objective {
 public:
  Objective(Config base, ParameterSpace space, MeasuredTarget target, ObjectiveOptions o);

  // Runs the candidate's simulations, one seed after the other, and combines them; never throws
  // for a failing simulation (the status says).
  Evaluation evaluate(const Candidate& c) const;
  // The same in two parts, so that a backend can run a candidate's seeds at once: seed `k` of
  // the candidate, then the combination of all its seeds' runs (in seed order: the sums, and
  // so the bits, are those of evaluate).
  SeedRun run_seed(const Candidate& c, std::size_t k) const;
  // A flag that, once set, makes running and later seed runs give up within a few hundred
  // steps (SeedRun::cancelled; the candidate comes back "cancelled" and is not journaled): the
  // second Ctrl-C of a study, when the first one's wait for the running indentations is too
  // long. Null (the default): runs always finish.
  void set_abandon_flag(const std::atomic<bool>* abandon) { abandon_ = abandon; }
  Evaluation combine(const Candidate& c, const std::vector<SeedRun>& runs) const;
  // Residuals and objective of a simulated mean curve, its spread and the features (the part of
  // evaluate after the simulations; public for tests).
  void score(Evaluation& e, std::size_t seed_count) const;
  // Whether a journaled evaluation of `seed_count` seeds has what score needs (a journal from
  // before the population objective lacks the spreads: its candidates run again).
  bool scorable(const Evaluation& e, std::size_t seed_count) const;

  // The jackknife standard error of a candidate's objective over its seeds' runs (leave one
  // seed out, score the rest): the Monte-Carlo error of the objective. Infinite below three
  // seeds or if a leave-one-out combination fails.
  double seed_standard_error(const Candidate& c, const std::vector<SeedRun>& runs) const;
  // Whether an evaluated candidate should get another seed (adaptive seeds).
  bool needs_more_seeds(const Candidate& c, const Evaluation& e,
                        const std::vector<SeedRun>& runs) const;
  // A one-seed evaluation as the run it was made of (exact: combine of one run copies it).
  static SeedRun seed_run_of(const Evaluation& e, std::size_t grid_size);

  std::size_t residual_count() const { return residual_count_; }
  // The curve's residuals among them: the loading branch's first, then the unloading's.
  std::size_t loading_residuals() const { return loading_residuals_; }
  std::size_t unloading_residuals() const { return unloading_residuals_; }
  // Journal key: config (model part), data grid, parameter values and seeds.
  std::uint64_t key(const Candidate& c) const;
  std::uint64_t config_hash() const { return config_hash_; }
  // True when residuals are scaled by a measured SD (absolute uncertainty).
  bool scaled_by_sd() const { return scaled_by_sd_; }

  const ParameterSpace& space() const { return space_; }
  const MeasuredTarget& target() const { return target_; }
  const Config& base() const { return base_; }
  const ObjectiveOptions& options() const { return o_; }

 private:
  std::shared_ptr<const Aggregate> aggregate(const Config& c, std::int64_t seed) const;
  // Whether grid point g of a branch enters the residuals.
  bool fitted(bool unloading, std::size_t g) const;
  // The RMS of a branch's floored SD (sd_v[offset + g]) over its fitted points.
  double rms_spread(bool unloading, const std::vector<double>& sd_v, std::size_t offset) const;

  Config base_;
  ParameterSpace space_;
  MeasuredTarget target_;
  ObjectiveOptions o_;
  std::size_t residual_count_ = 0, loading_residuals_ = 0, unloading_residuals_ = 0;
  std::uint64_t config_hash_ = 0, target_hash_ = 0;
  bool scaled_by_sd_ = false;
  bool aggregate_depends_on_parameters_ = false;
  // Measured feature means and spreads: log10 Ep/Eel, breakage ratio, F_max.
  double ep_mean_ = 0, ep_sd_ = 0, br_mean_ = 0, br_sd_ = 0, fmax_mean_ = 0, fmax_sd_ = 0;
  // The population model: the measured share of curves that broke, and per branch the RMS of
  // the measured SD over the fitted points.
  double broken_share_ = 0, loading_spread_ = 0, unloading_spread_ = 0;
  mutable std::mutex mutex_;
  mutable std::map<std::int64_t, std::shared_ptr<const Aggregate>> aggregates_;
  const std::atomic<bool>* abandon_ = nullptr;
};

}  // namespace aggfit
