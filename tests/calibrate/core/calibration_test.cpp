// Calibration on synthetic truth (STYLE.md, MercuryDPM's identity calibrations): data made by
// aggfit at known N, Nsf and A_H on a small aggregate, recovered by every driver; the journal
// as cache and resume; thread-count independence; failing candidates; config errors.
#include "calibrate/core/calibration.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "calibrate/core/journal.hpp"
#include "calibrate/schema.hpp"
#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/random.hpp"
#include "engine/io/hdf5_file.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/close.hpp"

namespace aggfit::testing {
namespace {

// A standard normal draw (Box–Muller) from the portable generator.
double standard_normal(Random& g) {
  return std::sqrt(-2 * std::log(1 - g.uniform())) * std::cos(2 * M_PI * g.uniform());
}

// 200 particles pressed 80 nm, two aggregates per candidate (common random numbers). These tests
// are about the drivers, not the quasi-static physics (tests/engine/protocol has those): the
// free-running punch (no holds, no inertial governor, no force balance at the turn) and a
// looser equilibrated start keep a candidate near a second,
// and the curve is sampled by travel only (record_force_step 0): on a free-running punch the
// force trigger of decision 51 samples the ringing, and with it the twin objective is rougher
// (measured: Nsf 7.5 % off with Ceres, an A_H interval beside the truth with BOBYQA).
// Truth N = 8 (a sixth of the bonds break), Nsf = 0.5, A_H = 6.5e-20 J. Smaller aggregates break in
// all-or-nothing cascades: their objective is too rough for any local driver (docs/calibration.md).
const char* kTwin = R"(
aggregate: {structure: random, particle_count: 200}
bond: {strength_factor: 8, stiffness_factor: 0.5}
indentation: {speed: 0.5 m/s, max_displacement: 80 nm, quasi_static: {kinetic_limit: 0, inertial_limit: 0, force_balance: 0},
              equilibrate: {kinetic_tolerance: 1e-10}, record_force_step: 0}
calibration:
  parameters:
    - {path: bond.strength_factor, lower: 2, upper: 50, scale: log, initial: 7}
    - {path: bond.stiffness_factor, lower: 0.1, upper: 2, scale: log, initial: 0.55}
    - {path: vdw.hamaker, lower: 1e-20, upper: 4e-19, scale: log, initial: 1e-19}
  aggregate_seeds: 2
  profile_points: 0
  fresh_seeds: 0
)";

Config twin(const std::string& extra = "") {
  return Config::from_yaml(std::string(kTwin) + extra, "twin.yaml", aggfit_schema());
}

const MeasuredTarget& truth_target() {
  static const MeasuredTarget t = simulated_target(twin(), {1, 2}, 50, "fixed-reference");
  return t;
}

CalibrationResult calibrate(const Config& c, const std::string& journal = "", int threads = 2) {
  Calibration cal(c, truth_target(), journal, threads);
  return cal.run();
}

void expect_recovered(const CalibrationResult& r) {
  // Tolerances: the twin data are exact (same engine, same aggregates), so what limits the
  // recovery is the objective's roughness: bonds break in discrete events, and the objective is
  // piecewise flat at the percent level in N (docs/calibration.md, "roughness"); measured, the
  // drivers stop 1.6-9 % from the truth in N and within 2.5 % in Nsf. 10 % and 5 % are tight
  // enough that a driver which stays at the start (N 7, Nsf 0.55: 12.5 % and 10 % off) fails.
  ASSERT_TRUE(r.found);
  ASSERT_EQ(r.parameters.size(), 3u);
  for (const auto& e : r.parameters)
    std::printf("  %s = %.4g [%.4g, %.4g]\n", e.path.c_str(), e.value, e.ci_low, e.ci_high);
  EXPECT_TRUE(IsClose(r.parameters[0].value, 8.0, 0.10)) << r.parameters[0].value;
  EXPECT_TRUE(IsClose(r.parameters[1].value, 0.5, 0.05)) << r.parameters[1].value;
  // A_H moves a bonded aggregate's curve little (since step 10 it acts on bonded pairs and the
  // walls too, and its interval has shrunk from the whole box to about a decade): recovered,
  // or inside its interval, or reported as poorly identified.
  bool flagged = false;
  for (const auto& f : r.flags)
    flagged |=
        f.find("vdw.hamaker") != std::string::npos || f.find("flat direction") != std::string::npos;
  const ParameterEstimate& ah = r.parameters[2];
  EXPECT_TRUE(IsClose(ah.value, 6.5e-20, 0.02) || (ah.ci_low <= 6.5e-20 && 6.5e-20 <= ah.ci_high) ||
              flagged)
      << ah.value << " [" << ah.ci_low << ", " << ah.ci_high << "]";
}

TEST(Calibration, CeresRecoversTheTruth) {
  // Each iteration costs 1 + n simulations; the narrow valley takes ~20 of them.
  const CalibrationResult r = calibrate(twin("  driver: ceres\n  max_evaluations: 90\n"));
  expect_recovered(r);
  std::printf("ceres: %d evaluations, objective %.3g, N %.4g Nsf %.4g AH %.3g\n", r.evaluations,
              r.objective, r.parameters[0].value, r.parameters[1].value, r.parameters[2].value);
}

TEST(Calibration, BobyqaRecoversTheTruth) {
  const CalibrationResult r =
      calibrate(twin("  driver: nlopt:LN_BOBYQA\n  max_evaluations: 50\n  nlopt: {starts: 1}\n"));
  expect_recovered(r);
  std::printf("bobyqa: %d evaluations, objective %.3g, N %.4g Nsf %.4g AH %.3g\n", r.evaluations,
              r.objective, r.parameters[0].value, r.parameters[1].value, r.parameters[2].value);
}

TEST(Calibration, GlobalLocalRecoversTheTruth) {
  // A tighter box (a factor 5 around the truth, not centred on it) so that 12 Sobol points
  // land near the valley;
  // the two best are refined by BOBYQA at the same time.
  Config c = twin(
      "  driver: global+local\n  max_evaluations: 60\n"
      "  global: {points: 12, refine: 2, local: nlopt:LN_BOBYQA}\n");
  for (const char* o : {"calibration.parameters.0.lower=3", "calibration.parameters.0.upper=15",
                        "calibration.parameters.1.lower=0.2", "calibration.parameters.1.upper=0.9"})
    c.apply_override(o);
  const CalibrationResult r = calibrate(c);
  expect_recovered(r);
  std::printf("global+local: %d evaluations, objective %.3g, N %.4g Nsf %.4g AH %.3g\n",
              r.evaluations, r.objective, r.parameters[0].value, r.parameters[1].value,
              r.parameters[2].value);
}

TEST(Calibration, OtherSeedTruthInsideTheIntervalOrFlagged) {
  // Data from aggregates 3 and 4, fitted on 1 and 2: the aggregates differ, so the truth
  // need not be hit, but the report must not claim more than it knows.
  static const MeasuredTarget other = simulated_target(twin(), {3, 4}, 50, "fixed-reference");
  // Fresh aggregates show the scatter between realizations; the intervals must account for it.
  Config c = twin("  driver: nlopt:LN_BOBYQA\n  max_evaluations: 24\n  nlopt: {starts: 1}\n");
  c.apply_override("calibration.fresh_seeds=2");
  Calibration cal(c, other, "", 2);
  const CalibrationResult r = cal.run();
  ASSERT_TRUE(r.found);
  const double truth[] = {8.0, 0.5, 6.5e-20};
  for (std::size_t k = 0; k < 3; ++k) {
    const ParameterEstimate& e = r.parameters[k];
    bool flagged = false;
    for (const auto& f : r.flags) flagged |= f.find(e.path) != std::string::npos;
    EXPECT_TRUE((truth[k] >= e.ci_low && truth[k] <= e.ci_high) || flagged)
        << e.path << " = " << e.value << " [" << e.ci_low << ", " << e.ci_high << "]";
  }
  // The fresh seeds together are scored as the fit scores its own: bitwise the optimum run on
  // both fresh seeds as one candidate.
  ASSERT_EQ(r.fresh_seeds.size(), 2u);
  ASSERT_EQ(r.fresh_objective.size(), 2u);
  const Evaluation together =
      cal.objective().evaluate({r.best_candidate.x, r.fresh_seeds, "fresh-seed", {4, -1, 0, 0}});
  ASSERT_TRUE(together.ok());
  EXPECT_EQ(r.fresh_together, together.objective);
  // Measured SDs give the objective an absolute scale: the check's limit is the 99th percentile
  // of the objective at the truth, for this fit's residual count, branches and correlation,
  // and the flag is raised exactly when the fresh seeds exceed it.
  ASSERT_TRUE(cal.objective().scaled_by_sd());
  const ObjectiveReference ref =
      objective_at_truth(cal.objective().residual_count(), cal.objective().loading_residuals(),
                         cal.objective().unloading_residuals(), r.residual_correlation);
  EXPECT_EQ(r.fresh_reference.mean, ref.mean);
  EXPECT_EQ(r.fresh_limit, ref.quantile(0.99));
  bool flagged = false;
  for (const auto& f : r.flags) flagged |= f.find("on fresh aggregate seeds") != std::string::npos;
  EXPECT_EQ(flagged, r.fresh_together > r.fresh_limit)
      << r.fresh_together << " vs " << r.fresh_limit;
}

// The small, fast problem for the mechanics (resume, threads, failures): 60 particles, one
// aggregate, ~0.1 s a candidate.
const char* kSmall = R"(
aggregate: {structure: random, particle_count: 60}
bond: {strength_factor: 8, stiffness_factor: 0.5}
indentation: {speed: 0.5 m/s, max_displacement: 50 nm, quasi_static: {kinetic_limit: 0, inertial_limit: 0, force_balance: 0},
              equilibrate: {kinetic_tolerance: 1e-10}}
calibration:
  parameters:
    - {path: bond.strength_factor, lower: 2, upper: 50, scale: log}
    - {path: bond.stiffness_factor, lower: 0.1, upper: 2, scale: log}
  aggregate_seeds: 1
  profile_points: 3
  fresh_seeds: 1
)";

const MeasuredTarget& small_target() {
  static const MeasuredTarget t = simulated_target(
      Config::from_yaml(kSmall, "small.yaml", aggfit_schema()), {1}, 40, "fixed-reference");
  return t;
}

CalibrationResult small_run(const std::string& extra, int threads,
                            const std::string& journal = "") {
  Calibration cal(Config::from_yaml(std::string(kSmall) + extra, "small.yaml", aggfit_schema()),
                  small_target(), journal, threads);
  return cal.run();
}

TEST(Calibration, StudentsTQuantileIsTheTablesToSevenDigits) {
  // Two-sided 95 %: t_{0.975} for 1, 4 and 30 degrees of freedom (Abramowitz & Stegun, table
  // 26.10, to the digits given there) and the normal limit 1.959964; the hand table it
  // replaces was 1 % off between 10 and 30 degrees of freedom.
  EXPECT_NEAR(student_t95(1), 12.706205, 1e-6);
  EXPECT_NEAR(student_t95(4), 2.776445, 1e-6);
  EXPECT_NEAR(student_t95(30), 2.042272, 1e-6);
  EXPECT_NEAR(student_t95(1e9), 1.959964, 1e-6);
  EXPECT_EQ(student_t95(0), student_t95(1)) << "no scale estimate: the widest the formula says";
}

TEST(Calibration, APosteriorIntervalFlagsItsOpenSidesAndABestCandidateOutsideIt) {
  // The coverage study (docs/calibration.md, session 17) found a best candidate outside its own
  // posterior interval (Nsf 0.818 against [0.826, 1.88]): the report must say so.
  ParameterEstimate e;
  e.path = "bond.stiffness_factor";
  e.value = 0.818, e.ci_low = 0.826, e.ci_high = 1.88, e.posterior_median = 1.1;
  std::vector<std::string> flags = posterior_interval_flags(e);
  ASSERT_EQ(flags.size(), 1u);
  EXPECT_EQ(flags[0].rfind("bond.stiffness_factor: the best candidate, 0.818, lies outside its "
                           "posterior interval [0.826, 1.88]",
                           0),
            0u)
      << flags[0];
  EXPECT_NE(flags[0].find("median, 1.1,"), std::string::npos) << flags[0];
  e.value = 1.0;  // inside: no flag; the upper side open: one
  EXPECT_TRUE(posterior_interval_flags(e).empty());
  e.open_high = true;
  flags = posterior_interval_flags(e);
  ASSERT_EQ(flags.size(), 1u);
  EXPECT_NE(flags[0].find("reaches the upper side of the search range"), std::string::npos);
  e.open_low = true;
  EXPECT_NE(posterior_interval_flags(e)[0].find("both sides"), std::string::npos);
  e = ParameterEstimate{};  // undetermined: its interval is the box, whatever the value
  e.undetermined = true, e.value = 5, e.ci_low = 1, e.ci_high = 2;
  EXPECT_TRUE(posterior_interval_flags(e).empty());
}

TEST(Calibration, TheLagOneCorrelationOfAnAr1SeriesIsItsCoefficient) {
  // x_i = rho x_(i-1) + e_i with rho = 0.8 over 4,000 points in two branches: the estimate is
  // within 0.03 (its standard error is about sqrt((1 - rho^2) / n) = 0.01); white noise gives
  // |rho| < 0.05. The residuals' expectation under the model is zero, so a branch's mean is
  // not removed: white noise about an offset c shared by the branch has lag-1 correlation
  // c^2 / (c^2 + 1) (0.9 for c = 3), the offset being the component all its points share.
  Random g(11);
  auto normal = [&] { return standard_normal(g); };
  std::vector<double> ar, white, offset;
  for (int b = 0; b < 2; ++b) {
    double x = 0;
    for (int i = 0; i < 2000; ++i) {
      x = 0.8 * x + normal();
      ar.push_back(x);
      white.push_back(normal());
      offset.push_back(normal() + (b == 0 ? 3.0 : -3.0));
    }
  }
  ar.push_back(100.0);  // a feature residual after the curve: not part of it
  EXPECT_NEAR(lag1_correlation(ar, 2000, 2000), 0.8, 0.03);
  EXPECT_LT(std::fabs(lag1_correlation(white, 2000, 2000)), 0.05);
  EXPECT_NEAR(lag1_correlation(offset, 2000, 2000), 0.9, 0.02);
  EXPECT_EQ(lag1_correlation({1.0, 2.0}, 2, 0), 0.0);
}

TEST(Calibration, TheObjectiveAtTheTruthHasTheChiSquareLawOfCorrelatedResiduals) {
  // Independent residuals: 2 f is chi^2_m exactly (m = 10: the 99th percentile of chi^2_10 is
  // 23.2093, tables), mean m/2, SD sqrt(m/2).
  const ObjectiveReference white = objective_at_truth(10, 4, 4, 0.0);
  EXPECT_NEAR(white.quantile(0.99), 0.5 * 23.2093, 1e-4);
  EXPECT_DOUBLE_EQ(white.mean, 5.0);
  EXPECT_NEAR(white.sd, std::sqrt(5.0), 1e-12);
  // The demo's shape: two branches of 100 AR(1) residuals at rho = 0.95 and two independent
  // ones. Monte Carlo over 40,000 such vectors: the mean is m/2 (within 3 of its standard
  // errors), the SD the exact finite-branch one (within 2 %, its standard error being about
  // 0.5 %; the asymptotic 2 n (1 + rho^2)/(1 - rho^2) would be 5 % high for branches of 100),
  // and the 99th percentile of the three-cumulant chi^2 is exceeded 1 % of the time (between
  // 0.85 % and 1.2 %: the binomial error is 0.05 %; numpy's 200,000 vectors give 1.006 %, where
  // the two-moment chi^2's percentile is exceeded 1.41 % of the time).
  const ObjectiveReference ref = objective_at_truth(202, 100, 100, 0.95);
  EXPECT_DOUBLE_EQ(ref.mean, 101.0);
  Random g(5);
  auto normal = [&] { return standard_normal(g); };
  const int trials = 40000;
  const double limit = ref.quantile(0.99), innovation = std::sqrt(1 - 0.95 * 0.95);
  double sum = 0, sum2 = 0;
  int beyond = 0;
  for (int t = 0; t < trials; ++t) {
    double f = 0;
    for (int b = 0; b < 2; ++b) {
      double x = normal();
      for (int i = 0; i < 100; ++i) {
        if (i > 0) x = 0.95 * x + innovation * normal();
        f += 0.5 * x * x;
      }
    }
    for (int k = 0; k < 2; ++k) {
      const double z = normal();
      f += 0.5 * z * z;
    }
    sum += f, sum2 += f * f;
    beyond += f > limit;
  }
  const double mean = sum / trials, sd = std::sqrt(sum2 / trials - mean * mean);
  EXPECT_NEAR(mean, ref.mean, 3 * ref.sd / std::sqrt(trials));
  EXPECT_NEAR(sd / ref.sd, 1.0, 0.02);
  EXPECT_GT(beyond, 0.0085 * trials);
  EXPECT_LT(beyond, 0.012 * trials);
}

TEST(Calibration, AParameterTheCurveDoesNotSeeIsUndeterminedNotExact) {
  // N between 1e4 and 1e5: no bond of the small aggregate breaks, so the curve does not depend
  // on N and the Jacobian's N column is zero. The pseudo-inverse gave it a standard error of 0
  // and an interval of zero width (the README demo before decision 55: N = 57.4 "exactly");
  // an undetermined parameter's interval is the whole search range instead, flagged.
  Config c = Config::from_yaml(kSmall, "small.yaml", aggfit_schema());
  for (const char* o : {"calibration.parameters.0.lower=1e4", "calibration.parameters.0.upper=1e5",
                        "calibration.driver=ceres", "calibration.max_evaluations=8",
                        "calibration.profile_points=0", "calibration.fresh_seeds=0"})
    c.apply_override(o);
  Calibration cal(c, small_target(), "", 2);
  const CalibrationResult r = cal.run();
  ASSERT_TRUE(r.found);
  ASSERT_TRUE(r.uncertainty);
  const ParameterEstimate &n = r.parameters[0], &nsf = r.parameters[1];
  EXPECT_TRUE(n.undetermined);
  EXPECT_EQ(n.ci_low, 1e4);
  EXPECT_EQ(n.ci_high, 1e5);
  EXPECT_TRUE(std::isinf(n.std_error));
  EXPECT_FALSE(nsf.undetermined) << "the stiffness still moves the curve";
  EXPECT_GT(nsf.std_error, 0.0);
  EXPECT_LT(nsf.ci_low, nsf.value);
  EXPECT_GT(nsf.ci_high, nsf.value);
  bool flagged = false;
  for (const auto& f : r.flags)
    flagged |= f.find("bond.strength_factor: undetermined") != std::string::npos;
  EXPECT_TRUE(flagged);
  EXPECT_NE(r.interval_method.find("Student's t"), std::string::npos) << r.interval_method;
}

TEST(Calibration, SameResultAtOneAndTwoThreads) {
  const std::string c =
      "  driver: global+local\n  max_evaluations: 16\n"
      "  global: {points: 6, refine: 2, local: nlopt:LN_BOBYQA}\n";
  const CalibrationResult a = small_run(c, 1), b = small_run(c, 2);
  ASSERT_TRUE(a.found && b.found);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_EQ(a.parameters[k].value, b.parameters[k].value) << k;
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.fresh_objective, b.fresh_objective);
  EXPECT_EQ(a.profile_objective, b.profile_objective);
}

TEST(Evaluator, SeedsInParallelGiveTheBitsOfOneAfterTheOther) {
  // The OpenMP backend runs a candidate's seeds as separate tasks and combines them in seed
  // order: every number must be that of Objective::evaluate, which runs them in turn.
  Calibration cal(Config::from_yaml(kSmall, "small.yaml", aggfit_schema()), small_target(), "", 2);
  const Objective& objective = cal.objective();
  const std::vector<Candidate> batch = {{{8.0, 0.5}, {1, 2, 3}, "design", {0, 0}},
                                        {{20.0, 1.5}, {1, 2, 3}, "design", {0, 1}}};
  for (const std::size_t count : {std::size_t{1}, std::size_t{2}}) {  // 1: a Ceres trial step
    Journal journal("", objective.config_hash(), {"a", "b"}, "test");
    OpenMpEvaluator evaluator(objective, journal, 2);
    const std::vector<Candidate> part(batch.begin(), batch.begin() + count);
    const std::vector<Evaluation> parallel = evaluator.evaluate(part);
    for (std::size_t i = 0; i < count; ++i) {
      const Evaluation one = objective.evaluate(batch[i]);
      ASSERT_EQ(one.status_text(), "ok");
      EXPECT_EQ(parallel[i].status, one.status);
      EXPECT_EQ(parallel[i].objective, one.objective);
      EXPECT_EQ(parallel[i].residuals, one.residuals);
      EXPECT_EQ(parallel[i].curve, one.curve);
      EXPECT_TRUE(BitwiseEqual(parallel[i].features, one.features));
    }
  }
}

TEST(Evaluator, AnAbandonedCandidateIsCancelledNotJournaledAndRunsAgainLater) {
  // A study's second Ctrl-C (Objective::set_abandon_flag): the running seeds give up, the
  // candidate comes back "cancelled" and is not journaled; with the flag down the same
  // candidate runs as if nothing had happened.
  Calibration cal(Config::from_yaml(kSmall, "small.yaml", aggfit_schema()), small_target(), "", 2);
  std::atomic<bool> abandon{true};
  cal.set_abandon_flag(&abandon);
  const Objective& objective = cal.objective();
  Journal journal("", objective.config_hash(), {"a", "b"}, "test");
  OpenMpEvaluator evaluator(objective, journal, 2);
  const Candidate c = {{8.0, 0.5}, {1, 2, 3}, "design", {0, 0}};
  const Evaluation gone = evaluator.evaluate({c})[0];
  EXPECT_EQ(gone.status_text(), "cancelled");
  EXPECT_EQ(journal.size(), 0u);
  EXPECT_EQ(objective.evaluate(c).status_text(), "cancelled");  // one seed after the other
  abandon = false;
  const Evaluation done = evaluator.evaluate({c})[0];
  ASSERT_EQ(done.status_text(), "ok");
  EXPECT_EQ(journal.size(), 4u);  // the candidate and its three seeds' runs
  cal.set_abandon_flag(nullptr);
  EXPECT_EQ(done.objective, objective.evaluate(c).objective);
}

TEST(Calibration, JournalIsTheCache) {
  const std::string path = test_temp("aggfit_calibration_", "journal.h5").string();
  std::filesystem::remove(path);
  const std::string c = "  driver: nlopt:LN_SBPLX\n  max_evaluations: 10\n  nlopt: {starts: 1}\n";
  const CalibrationResult first = small_run(c, 2, path);
  EXPECT_GT(first.simulated, 0);
  const CalibrationResult again = small_run(c, 2, path);
  EXPECT_EQ(again.simulated, 0);  // everything came from the journal
  EXPECT_EQ(again.journal_loaded, static_cast<std::size_t>(first.simulated));
  EXPECT_EQ(again.parameters[0].value, first.parameters[0].value);
  EXPECT_EQ(again.objective, first.objective);
  // A larger budget reuses the journal and runs only the new candidates.
  const CalibrationResult more =
      small_run("  driver: nlopt:LN_SBPLX\n  max_evaluations: 14\n  nlopt: {starts: 1}\n", 2, path);
  // New: at most 4 driver candidates, and at the new optimum its stencil (1 + n), profiles
  // (2 x 3) and fresh seed (1); the first 10 driver candidates come from the journal.
  EXPECT_LE(more.simulated, 4 + 3 + 6 + 1);
  EXPECT_GE(more.cache_hits, 10);
  EXPECT_LE(more.objective, first.objective);
}

TEST(Calibration, AJournalWithFewerFeaturesLoadsTheMissingOnesAsUnknown) {
  // A journal written before the evaluator had MODEL.md §6a's checks as features (7 columns):
  // its entries load, their first seven features as written, the three new ones NaN.
  const std::string path = test_temp("aggfit_calibration_", "old_journal.h5").string();
  {
    Hdf5File f(path, Hdf5File::Mode::kCreate);
    f.write_attribute("/", "content", "aggfit journal: every finished candidate");
    f.write_attribute("/", "code_version", "0.9");
    f.write_attribute("/", "parameters", "bond.strength_factor");
    f.write("/config_hash", std::vector<std::int64_t>{42});
    f.write("/key", std::vector<std::int64_t>{7});
    f.write("/x", std::vector<double>{25.0}, 1, "1");
    f.write("/seeds", std::vector<std::int64_t>{1});
    f.write("/seed_offsets", std::vector<std::int64_t>{0, 1});
    f.write("/order", std::vector<std::int64_t>{0}, 1);
    f.write("/curve", std::vector<double>{0.5}, 1, "1");
    f.write("/features", std::vector<double>{1, 2, 3, 4, 5, 6, 7}, 7, "1");
    f.write("/objective", std::vector<double>{3.0}, 1, "1");
    f.write("/wall_seconds", std::vector<double>{1.0}, 1, "s");
    f.write_attribute("/", "status", "ok");
    f.write_attribute("/", "phase", "design");
    f.close();
  }
  std::vector<std::string> paths;
  const std::vector<JournalEntry> entries = Journal::read(path, &paths);
  ASSERT_EQ(entries.size(), 1u);
  const std::vector<double>& f = entries[0].evaluation.features;
  ASSERT_EQ(f.size(), kFeatureCount);
  for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(f[k], static_cast<double>(k + 1)) << k;
  for (std::size_t k = 7; k < kFeatureCount; ++k) EXPECT_TRUE(std::isnan(f[k])) << kFeatureNames[k];
}

TEST(Calibration, AJournalWhoseCurvesWereZeroedOrWhoseSizesDisagreeIsRefused) {
  // Written whole by Journal, so every checksum holds: only the content is wrong.
  auto journal_with = [](const std::string& name, std::vector<double> curve) {
    const std::string path = test_temp("aggfit_calibration_", name).string();
    std::filesystem::remove(path);
    Journal j(path, 42, {"bond.strength_factor"}, "test");
    Candidate c{{25.0}, {1}, "design", {0, 0, 0, 0}};
    Evaluation e;
    e.status = RunStatus::kOk;
    e.objective = 3.0;
    e.curve = std::move(curve);
    e.features.assign(kFeatureCount, 1.0);
    j.add(7, c, e);
    return path;
  };
  std::vector<std::string> paths;
  EXPECT_EQ(Journal::read(journal_with("good.h5", {0.0, 0.5, 1.0}), &paths).size(), 1u);
  for (const auto& [name, curve] : std::vector<std::pair<std::string, std::vector<double>>>{
           {"zeroed.h5", {0.0, 0.0, 0.0}}, {"infinite.h5", {0.0, 1e300 * 1e300, 1.0}}}) {
    const std::string path = journal_with(name, curve);
    try {
      Journal::read(path, &paths);
      FAIL() << name;
    } catch (const DataFormatError& e) {
      EXPECT_NE(std::string(e.what()).find("not a simulated curve"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(Calibration, FailingCandidatesAreRecordedAndTheSearchGoesOn) {
  // Time steps beyond the stability limit diverge: those candidates fail, the rest succeed.
  const std::string c = R"(  driver: global+local
  max_evaluations: 10
  global: {points: 6, local: nlopt:LN_BOBYQA}
)";
  Config cfg = Config::from_yaml(std::string(kSmall) + c, "small.yaml", aggfit_schema());
  cfg.apply_override("calibration.parameters.1.path=time.step");
  cfg.apply_override("calibration.parameters.1.lower=1e-11");
  cfg.apply_override("calibration.parameters.1.upper=3e-9");
  Calibration cal(cfg, small_target(), "", 2);
  const CalibrationResult r = cal.run();
  EXPECT_TRUE(r.found);
  EXPECT_GT(r.failed, 0);
  bool recorded = false;
  for (const auto& e : cal.journal().entries())
    recorded |= e.evaluation.status == RunStatus::kFailed && !e.evaluation.reason.empty();
  EXPECT_TRUE(recorded);
}

TEST(Calibration, BadConfigsNameTheKey) {
  auto error = [](const std::string& extra,
                  const std::vector<std::string>& sets = {}) -> std::string {
    try {
      Config c = Config::from_yaml(std::string(kSmall) + extra, "small.yaml", aggfit_schema());
      for (const auto& s : sets) c.apply_override(s);
      Calibration cal(c, small_target(), "", 1);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error("", {"calibration.parameters.0.path=bond.strenght_factor"})
                .find("calibration.parameters.0.path"),
            std::string::npos);
  EXPECT_NE(
      error("", {"calibration.parameters.1.upper=0.05"}).find("calibration.parameters.1.upper"),
      std::string::npos);
  EXPECT_NE(error("", {"calibration.parameters.1.lower=0"}).find("calibration.parameters.1.lower"),
            std::string::npos);
  EXPECT_NE(error("  driver: simplex\n").find("calibration.driver"), std::string::npos);
  EXPECT_NE(error("  driver: nlopt:LN_NOPE\n").find("unknown NLopt algorithm 'LN_NOPE'"),
            std::string::npos);
  EXPECT_NE(error("  driver: nlopt:LD_LBFGS\n").find("needs gradients"), std::string::npos);
  EXPECT_NE(
      error("  max_evaluations: 10\n  global: {points: 10}\n").find("calibration.global.points"),
      std::string::npos);
  EXPECT_NE(error("", {"calibration.parameters.1.path=bond.strength_factor"}).find("listed twice"),
            std::string::npos);
}

// Five measured curves, two of which broke (one of them at its F_max: ratio 1, but broken), on
// three grid points; SD 0.1 everywhere the curves reach.
MeasuredTarget population_target() {
  MeasuredTarget t;
  t.normalization = "per-curve";
  t.grid = {0.0, 0.5, 1.0};
  t.loading = {0.0, 0.5, 0.9};
  t.loading_sd = {0.1, 0.1, 0.1};
  t.loading_count = {5, 5, 5};
  t.unloading = {0.0, 0.2, 1.0};
  t.unloading_sd = {0.1, 0.1, 0.1};
  t.unloading_count = {5, 5, 5};
  for (int k = 0; k < 5; ++k) {
    t.names.push_back("c" + std::to_string(k));
    t.f_max.push_back(1e-5);
    t.e_el.push_back(1e-12);
    t.e_pl.push_back(1e-12);
    t.breakage_ratio.push_back(k == 0 ? 0.5 : 1.0);
    t.breakage_force.push_back(k == 0 ? 0.5e-5 : (k == 1 ? 1e-5 : std::nan("")));
  }
  return t;
}

TEST(Objective, ResidualsByHandAndPointsFewCurvesReach) {
  // Three grid points; the last is reached by one curve of five (the end of a fixed-reference
  // grid): it must not enter, or its floor-sized scale would dominate the objective.
  MeasuredTarget t = population_target();
  t.loading_sd = {0.0, 0.1, std::nan("")};
  t.loading_count = {5, 5, 1};
  t.unloading_sd = {0.0, 0.1, 0.1};
  // The mean model (before version 0.11): the measured spread on both sides.
  Config c = Config::from_yaml(kSmall, "small.yaml", aggfit_schema());
  c.apply_override("calibration.objective.model=mean");
  const Objective o(c, ParameterSpace::from_config(c), t, ObjectiveOptions::from_config(c));
  ASSERT_EQ(o.residual_count(), 5u);  // loading 0 and 0.5; unloading 0, 0.5, 1
  Evaluation e;
  e.curve = {0.0, 0.6, 0.5, 0.0, 0.2, 1.0};  // loading off by 0.1 at 0.5 only
  o.score(e, 1);
  // n = 5 points, loading branch 2 of them: w = sqrt(5 / (2 * 2)); scale = max(0.1, floor)
  // x sqrt(1/5 + 1/1). Unloading matches.
  const double r = std::sqrt(5.0 / 4.0) * 0.1 / (0.1 * std::sqrt(1.2));
  ASSERT_EQ(e.residuals.size(), 5u);
  EXPECT_TRUE(IsClose(e.residuals[1], r, 1e-12));
  EXPECT_TRUE(IsClose(e.objective, 0.5 * r * r, 1e-12));
  EXPECT_TRUE(o.scaled_by_sd());
}

// The small problem's population objective on three seeds against population_target(), the
// curve residuals scaled by `curve_variance` (welch or measured).
Objective three_seed_objective(const std::string& curve_variance) {
  Config c = Config::from_yaml(kSmall, "small.yaml", aggfit_schema());
  c.apply_override("calibration.aggregate_seeds=3");
  c.apply_override("calibration.objective.curve_variance=" + curve_variance);
  return Objective(c, ParameterSpace::from_config(c), population_target(),
                   ObjectiveOptions::from_config(c));
}

TEST(Objective, StartsThatStoppedAtTheirCapAreCountedOverTheSeeds) {
  // MODEL.md §8: a seed whose equilibrated start stopped at max_steps still moving counts in
  // its candidate's unconverged_starts (the sum over the seeds), also through the journal's
  // one-seed parts (seed_run_of), which adaptive seeds combine.
  const Objective o = three_seed_objective("welch");
  const std::size_t G = o.target().grid.size();
  std::vector<SeedRun> runs(3);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    runs[k].loading.assign(G, 0.5);
    runs[k].unloading.assign(G, 0.25);
    runs[k].f_max = 1e-6;
    runs[k].e_el = 1e-15;
    runs[k].e_pl = 1e-14;
    runs[k].unconverged_start = k == 1 ? 0.0 : 1.0;
  }
  const Candidate c{{8.0, 0.5}, {1, 2, 3}, "design", {0, 0}};
  const Evaluation all = o.combine(c, runs);
  ASSERT_TRUE(all.ok()) << all.reason;
  EXPECT_STREQ(kFeatureNames[kUnconvergedStarts], "unconverged_starts");
  EXPECT_EQ(all.features[kUnconvergedStarts], 2.0);
  const Evaluation part = o.combine(c.part(1), {runs[0]});
  ASSERT_TRUE(part.ok()) << part.reason;
  EXPECT_EQ(Objective::seed_run_of(part, G).unconverged_start, 1.0);
}

TEST(Objective, PopulationResidualsAreWelchsTwoSampleStatisticsByHand) {
  // MODEL.md §12a, docs/calibration.md, curve_variance: welch: M = 5 measured curves against
  // K = 3 seeds. A point's residual is the difference of the means over sqrt(s_m^2 / M +
  // s_s^2 / K); the share of curves that broke is a two-sample binomial comparison; each
  // branch's spread enters as log(RMS SD simulated / RMS SD measured) over its standard error.
  const Objective o = three_seed_objective("welch");
  // 6 points, the broken share, two spreads.
  ASSERT_EQ(o.residual_count(), 9u);
  Evaluation e;
  e.curve = {0.0, 0.6, 0.9, 0.0, 0.2, 1.0};  // loading off by 0.1 at 0.5 only
  e.curve_sd = {0.2, 0.2, 0.2, 0.05, 0.005, 0.05};
  e.features.assign(kFeatureCount, 0.0);
  e.features[kBrokenShare] = 1.0 / 3.0;
  o.score(e, 3);
  ASSERT_EQ(e.residuals.size(), 9u);
  const double M = 5, K = 3;
  EXPECT_TRUE(IsClose(e.residuals[1], 0.1 / std::sqrt(0.01 / M + 0.04 / K), 1e-12));
  EXPECT_EQ(e.residuals[0], 0.0);
  EXPECT_EQ(e.residuals[4], 0.0);  // matched, whatever its spread (floored at 0.01)
  // Broken share: 2/5 measured (the break at F_max counts), 1/3 simulated; pooled 3/8.
  const double p = 3.0 / 8.0;
  EXPECT_TRUE(
      IsClose(e.residuals[6], (1.0 / 3.0 - 0.4) / std::sqrt(p * (1 - p) * (1 / M + 1 / K)), 1e-12));
  // Spreads: loading RMS 0.2 against 0.1; unloading sqrt((0.05^2 + 0.01^2 + 0.05^2) / 3).
  const double se = std::sqrt(0.5 / (M - 1) + 0.5 / (K - 1));
  EXPECT_TRUE(IsClose(e.residuals[7], std::log(2.0) / se, 1e-12));
  const double rms_u = std::sqrt((0.0025 + 0.0001 + 0.0025) / 3.0);
  EXPECT_TRUE(IsClose(e.residuals[8], std::log(rms_u / 0.1) / se, 1e-12));
  double sum = 0;
  for (double r : e.residuals) sum += r * r;
  EXPECT_TRUE(IsClose(e.objective, 0.5 * sum, 1e-12));

  // A candidate's larger scatter lowers its curve residuals but is paid for in its spread
  // residual: the same curve with half the spread scores a larger curve term and a smaller
  // spread term.
  Evaluation tight = e;
  for (double& v : tight.curve_sd) v *= 0.5;
  o.score(tight, 3);
  EXPECT_GT(std::fabs(tight.residuals[1]), std::fabs(e.residuals[1]));
  EXPECT_LT(std::fabs(tight.residuals[7]), std::fabs(e.residuals[7]));

  // One seed (the fresh-seed check) has no spread of its own: the measured SD stands for both
  // sides and the spread residuals are 0, so the count stays.
  Evaluation one = e;
  one.curve_sd.assign(6, std::nan(""));
  o.score(one, 1);
  ASSERT_EQ(one.residuals.size(), 9u);
  EXPECT_TRUE(IsClose(one.residuals[1], 0.1 / (0.1 * std::sqrt(1 / M + 1.0)), 1e-12));
  EXPECT_EQ(one.residuals[7], 0.0);
  EXPECT_EQ(one.residuals[8], 0.0);
  // A journal entry without the spread cannot be scored by this model (it runs again).
  Evaluation old = e;
  old.curve_sd.clear();
  EXPECT_FALSE(o.scorable(old, 3));
  EXPECT_TRUE(o.scorable(old, 1));
  EXPECT_TRUE(o.scorable(e, 3));
}

TEST(Objective, TheMeasuredVarianceCannotBeLoweredByScattering) {
  // curve_variance: measured: a point's residual is the difference of the means
  // over s_m sqrt(1/M + 1/K), whatever the seeds' own spread, which only the spread residuals
  // see. So the objective is smallest where the seeds scatter as the measured curves do, while
  // Welch's statistic rewards a candidate that scatters more than they (its curve term falls
  // with the seeds' SD faster than its one spread residual per branch grows): the bias that
  // lets a candidate at its seeds' breakage threshold look better (docs/calibration.md).
  const MeasuredTarget t = population_target();
  const Objective o = three_seed_objective("measured");
  ASSERT_FALSE(o.options().welch());
  ASSERT_EQ(o.residual_count(), 9u);
  Evaluation e;
  e.curve = {0.0, 0.6, 0.9, 0.0, 0.2, 1.0};  // loading off by 0.1 at 0.5, where s_m = 0.1
  e.curve_sd = {0.2, 0.2, 0.2, 0.05, 0.005, 0.05};
  e.features.assign(kFeatureCount, 0.0);
  e.features[kBrokenShare] = 1.0 / 3.0;
  o.score(e, 3);
  const double M = 5, K = 3;
  EXPECT_TRUE(IsClose(e.residuals[1], 0.1 / (0.1 * std::sqrt(1 / M + 1 / K)), 1e-12));
  Evaluation wide = e;
  for (double& v : wide.curve_sd) v *= 4.0;
  o.score(wide, 3);
  EXPECT_EQ(wide.residuals[1], e.residuals[1]);
  EXPECT_GT(std::fabs(wide.residuals[7]), std::fabs(e.residuals[7]));

  // The objective against the seeds' spread, s_s = k s_m on every point, the means off by
  // s_m everywhere: its minimum is at k = 1 with the measured variance, beyond it with Welch's.
  auto objective_at = [&](const Objective& obj, double k) {
    Evaluation x;
    x.curve.resize(6);
    x.curve_sd.resize(6);
    const std::vector<double> measured = {t.loading[0],   t.loading[1],   t.loading[2],
                                          t.unloading[0], t.unloading[1], t.unloading[2]};
    const std::vector<double> sd = {t.loading_sd[0],   t.loading_sd[1],   t.loading_sd[2],
                                    t.unloading_sd[0], t.unloading_sd[1], t.unloading_sd[2]};
    for (std::size_t g = 0; g < 6; ++g) {
      const double s_m = std::max(sd[g], 0.01);
      x.curve[g] = measured[g] + s_m;
      x.curve_sd[g] = k * s_m;
    }
    x.features.assign(kFeatureCount, 0.0);
    x.features[kBrokenShare] = 0.4;
    obj.score(x, 3);
    return x.objective;
  };
  EXPECT_LT(objective_at(o, 1.0), objective_at(o, 0.5));
  EXPECT_LT(objective_at(o, 1.0), objective_at(o, 2.0));
  const Objective w = three_seed_objective("welch");
  EXPECT_GT(objective_at(w, 1.0), objective_at(w, 2.0));
}

TEST(Objective, TwoSetsThatNeverBreakCompareAsEqual) {
  // Neither side breaks: the pooled share is kept off 0 by half a curve, so the residual is
  // 0 and finite; all simulated seeds broken against none measured is a large residual.
  Config c = Config::from_yaml(kSmall, "small.yaml", aggfit_schema());
  c.apply_override("calibration.aggregate_seeds=3");
  MeasuredTarget t = population_target();
  t.breakage_ratio.assign(5, 1.0);
  t.breakage_force.assign(5, std::nan(""));
  const Objective o(c, ParameterSpace::from_config(c), t, ObjectiveOptions::from_config(c));
  Evaluation e;
  e.curve = t.loading;
  e.curve.insert(e.curve.end(), t.unloading.begin(), t.unloading.end());
  e.curve_sd.assign(6, 0.1);
  e.features.assign(kFeatureCount, 0.0);
  o.score(e, 3);
  EXPECT_EQ(e.residuals[6], 0.0);
  EXPECT_TRUE(IsClose(e.objective, 0.0, 1e-12)) << e.objective;
  e.features[kBrokenShare] = 1.0;
  o.score(e, 3);
  // Pooled 3/8: (1 - 0) / sqrt(3/8 * 5/8 * (1/5 + 1/3)) = 2.93.
  EXPECT_TRUE(IsClose(e.residuals[6], 1.0 / std::sqrt(15.0 / 64.0 * (8.0 / 15.0)), 1e-12));
}

TEST(Objective, TheSeedsSpreadIsTheirSampleSdAndIsJournaled) {
  // combine() gives the point-by-point sample SD over the seeds and the broken share; the
  // journal keeps the SD, so a resumed study scores the candidate as it was scored.
  Config c = Config::from_yaml(kSmall, "small.yaml", aggfit_schema());
  c.apply_override("calibration.aggregate_seeds=2");
  const MeasuredTarget t = population_target();
  const Objective o(c, ParameterSpace::from_config(c), t, ObjectiveOptions::from_config(c));
  SeedRun a, b;
  a.loading = {0.0, 0.4, 0.8};
  a.unloading = {0.0, 0.1, 0.9};
  b.loading = {0.0, 0.6, 1.0};
  b.unloading = {0.0, 0.3, 1.0};
  a.f_max = 1e-5, b.f_max = 2e-5;
  a.e_el = b.e_el = 1e-12;
  a.e_pl = b.e_pl = 1e-12;
  a.breakage_force = 0.5e-5;  // broke
  b.breakage_force = std::nan("");
  Candidate cand{{8.0, 0.5}, {1, 2}, "design", {0, 0, 0, 0}};
  const Evaluation e = o.combine(cand, {a, b});
  ASSERT_TRUE(e.ok()) << e.reason;
  ASSERT_EQ(e.curve_sd.size(), 6u);
  EXPECT_TRUE(IsClose(e.curve_sd[1], std::sqrt(0.02), 1e-12));   // 0.4 and 0.6
  EXPECT_TRUE(IsClose(e.curve_sd[5], std::sqrt(0.005), 1e-12));  // 0.9 and 1.0
  EXPECT_EQ(e.features[kBrokenShare], 0.5);
  EXPECT_TRUE(IsClose(e.features[kFmaxSd], std::sqrt(0.5e-10), 1e-12));

  const std::string path = test_temp("aggfit_calibration_", "spread_journal.h5").string();
  std::filesystem::remove(path);
  {
    Journal j(path, 7, {"bond.strength_factor", "bond.stiffness_factor"}, "test");
    j.add(o.key(cand), cand, e);
  }
  const std::vector<JournalEntry> back = Journal::read(path, nullptr);
  ASSERT_EQ(back.size(), 1u);
  const std::vector<double>& sd = back[0].evaluation.curve_sd;
  ASSERT_EQ(sd.size(), e.curve_sd.size());
  EXPECT_EQ(std::memcmp(sd.data(), e.curve_sd.data(), sd.size() * sizeof(double)), 0);
  Evaluation rescored = back[0].evaluation;
  o.score(rescored, 2);
  EXPECT_EQ(rescored.objective, e.objective);
}

// Adaptive seeds (MODEL.md §12a): the small problem against four other aggregates.
const MeasuredTarget& four_curve_target() {
  static const MeasuredTarget t =
      simulated_target(Config::from_yaml(kSmall, "small.yaml", aggfit_schema()), {11, 12, 13, 14},
                       40, "fixed-reference");
  return t;
}

Config adaptive(std::size_t max, double tolerance) {
  Config c = Config::from_yaml(kSmall, "small.yaml", aggfit_schema());
  c.apply_override("calibration.aggregate_seeds=3");
  c.apply_override("calibration.adaptive_seeds.max=" + std::to_string(max));
  c.set_number("calibration.adaptive_seeds.tolerance", tolerance);
  c.apply_override("calibration.adaptive_seeds.relative_tolerance=0");
  return c;
}

TEST(AdaptiveSeeds, ACandidateGetsSeedsUntilItsErrorIsSmallOrTheCapAndTheBitsOfOneRun) {
  const Candidate a{{5.0, 0.3}, {1, 2, 3}, "design", {0, 0, 0, 0}};
  const Candidate b{{20.0, 1.0}, {1, 2, 3}, "design", {0, 1, 0, 0}};
  const std::string path = test_temp("aggfit_adaptive_", "journal.h5").string();
  std::filesystem::remove(path);
  const Config c = adaptive(5, 1e-12);  // never small enough: the cap
  const Objective o(c, ParameterSpace::from_config(c), four_curve_target(),
                    ObjectiveOptions::from_config(c));
  std::vector<Evaluation> first;
  {
    Journal j(path, o.config_hash(), {"bond.strength_factor", "bond.stiffness_factor"}, "test");
    auto ev = openmp_evaluator()(o, j, 2, nullptr);
    first = ev->evaluate({a, b});
    // Five seeds each, one at a time, every one a simulation of its own.
    EXPECT_EQ(ev->stats().simulated, 10);
    std::size_t seed_entries = 0;
    for (const JournalEntry& e : j.entries()) seed_entries += e.candidate.phase == "seed";
    EXPECT_EQ(seed_entries, 10u);
  }
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_TRUE(first[i].ok()) << first[i].reason;
    EXPECT_EQ(first[i].seeds, 5u);
    // Bitwise the candidate run on seeds 1-5 at once: the one-seed runs combine exactly.
    Candidate whole = i == 0 ? a : b;
    whole.seeds = {1, 2, 3, 4, 5};
    const Evaluation direct = o.evaluate(whole);
    EXPECT_EQ(std::memcmp(&direct.objective, &first[i].objective, sizeof(double)), 0);
    ASSERT_EQ(direct.curve.size(), first[i].curve.size());
    EXPECT_EQ(std::memcmp(direct.curve.data(), first[i].curve.data(),
                          direct.curve.size() * sizeof(double)),
              0);
  }
  {
    // Resumed: everything from the journal, the same bits.
    Journal j(path, o.config_hash(), {"bond.strength_factor", "bond.stiffness_factor"}, "test");
    auto ev = openmp_evaluator()(o, j, 1, nullptr);
    const std::vector<Evaluation> again = ev->evaluate({a, b});
    EXPECT_EQ(ev->stats().simulated, 0);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(again[i].objective, first[i].objective);
  }
  {
    // A tolerance every candidate meets: no seed beyond the three.
    const Config loose = adaptive(5, 1e12);
    const Objective ol(loose, ParameterSpace::from_config(loose), four_curve_target(),
                       ObjectiveOptions::from_config(loose));
    Journal j("", ol.config_hash(), {"bond.strength_factor", "bond.stiffness_factor"}, "test");
    auto ev = openmp_evaluator()(ol, j, 2, nullptr);
    for (const Evaluation& e : ev->evaluate({a, b})) EXPECT_EQ(e.seeds, 3u);
  }
}

TEST(AdaptiveSeeds, AStencilKeepsCommonSeedsWhereADesignDoesNot) {
  // Two candidates whose standard errors at three seeds straddle the tolerance: in a design
  // batch only the noisier gets a fourth seed; in a finite-difference stencil both do, so the
  // stencil's differences stay on common aggregates.
  Candidate a{{5.0, 0.3}, {1, 2, 3}, "design", {0, 0, 0, 0}};
  Candidate b{{20.0, 1.0}, {1, 2, 3}, "design", {0, 1, 0, 0}};
  const Config probe = adaptive(4, 1.0);
  const Objective op(probe, ParameterSpace::from_config(probe), four_curve_target(),
                     ObjectiveOptions::from_config(probe));
  auto runs_of = [&](const Candidate& c) {
    std::vector<SeedRun> r;
    for (std::size_t k = 0; k < c.seeds.size(); ++k) r.push_back(op.run_seed(c, k));
    return r;
  };
  const double sa = op.seed_standard_error(a, runs_of(a));
  const double sb = op.seed_standard_error(b, runs_of(b));
  ASSERT_TRUE(std::isfinite(sa) && std::isfinite(sb));
  ASSERT_NE(sa, sb);
  const Config c = adaptive(4, std::sqrt(sa * sb));  // between the two
  const Objective o(c, ParameterSpace::from_config(c), four_curve_target(),
                    ObjectiveOptions::from_config(c));
  const std::size_t noisier = sa > sb ? 0 : 1;
  for (const char* phase : {"design", "jacobian"}) {
    a.phase = b.phase = phase;
    Journal j("", o.config_hash(), {"bond.strength_factor", "bond.stiffness_factor"}, "test");
    auto ev = openmp_evaluator()(o, j, 2, nullptr);
    const std::vector<Evaluation> e = ev->evaluate({a, b});
    ASSERT_TRUE(e[0].ok() && e[1].ok());
    EXPECT_EQ(e[noisier].seeds, 4u) << phase;
    EXPECT_EQ(e[1 - noisier].seeds, std::string(phase) == "jacobian" ? 4u : 3u) << phase;
  }
  // The cap below the fitted seeds is refused by name.
  Config bad = adaptive(2, 1.0);
  try {
    ObjectiveOptions::from_config(bad);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& ex) {
    EXPECT_NE(std::string(ex.what()).find("calibration.adaptive_seeds.max"), std::string::npos);
  }
}

TEST(Calibration, TheSeedJackknifeRecombinesTheSeedRunsAndWidensByTheAggregatesSpread) {
  // docs/calibration.md, "The seed jackknife": the posterior given the fit's three aggregates
  // is convolved with the spread of its mean over them, each seed left out in turn, from the
  // journaled runs of every candidate's seeds. Checked: (1) every candidate's seed runs are in
  // the journal and combine to its bits; (2) a candidate without one seed, recombined, has
  // the bits of that candidate simulated afresh; (3) the posterior given the seeds is what a
  // calibration with seed_jackknife off reports, bit for bit, and the jackknife's intervals
  // hold it; (4) three identical aggregates (an fcc ball without vacancies: the seed does not
  // enter) have no spread, so their intervals stay those given the seeds.
  auto config = [](const std::string& structure, bool jackknife) {
    Config c = Config::from_yaml(std::string(kSmall) + "  driver: bayes\n  max_evaluations: 16\n",
                                 "small.yaml", aggfit_schema());
    c.apply_override("aggregate.structure=" + structure);
    c.apply_override("calibration.aggregate_seeds=3");
    c.apply_override("calibration.profile_points=0");
    c.apply_override("calibration.fresh_seeds=0");
    c.apply_override("calibration.bayes.initial=12");
    c.apply_override(std::string("calibration.seed_jackknife=") + (jackknife ? "true" : "false"));
    return c;
  };
  const std::string path = test_temp("aggfit_calibration_", "jackknife_journal.h5").string();
  std::filesystem::remove(path);
  Calibration cal(config("random", true), four_curve_target(), path, 2);
  const CalibrationResult r = cal.run();
  ASSERT_TRUE(r.found);
  ASSERT_TRUE(r.posterior) << (r.flags.empty() ? "" : r.flags.back());
  const Objective& o = cal.objective();
  const std::size_t G = o.target().grid.size();
  std::size_t candidates = 0;
  for (const JournalEntry& e : cal.journal().entries()) {
    if (e.candidate.phase == "seed" || !e.evaluation.ok()) continue;
    ++candidates;
    std::vector<SeedRun> runs;
    for (std::int64_t seed : e.candidate.seeds) {
      const auto one = cal.journal().find(o.key(e.candidate.part(seed)));
      ASSERT_TRUE(one.has_value()) << "seed " << seed << " of a " << e.candidate.phase;
      runs.push_back(Objective::seed_run_of(*one, G));
    }
    const Evaluation again = o.combine(e.candidate, runs);
    EXPECT_EQ(std::memcmp(&again.objective, &e.evaluation.objective, sizeof(double)), 0);
  }
  EXPECT_GE(candidates, 16u);  // the driver's and the linearized intervals' stencil
  {
    // (2) The best candidate without seed 2.
    const Candidate& best = r.best_candidate;
    std::vector<SeedRun> runs;
    for (std::int64_t seed : {1, 3})
      runs.push_back(Objective::seed_run_of(*cal.journal().find(o.key(best.part(seed))), G));
    const Candidate rest{best.x, {1, 3}, "design", {}};
    const Evaluation recombined = o.combine(rest, runs), fresh = o.evaluate(rest);
    ASSERT_TRUE(fresh.ok());
    EXPECT_EQ(std::memcmp(&recombined.objective, &fresh.objective, sizeof(double)), 0);
  }
  EXPECT_EQ(r.seed_jackknife_seeds, 3u) << r.seed_jackknife_why;
  ASSERT_EQ(r.seed_covariance.size(), 4u);
  EXPECT_GT(r.seed_covariance[0] + r.seed_covariance[3], 0.0);
  EXPECT_GE(r.seed_covariance[0] * r.seed_covariance[3],
            r.seed_covariance[1] * r.seed_covariance[2] - 1e-15);  // semi-definite
  EXPECT_NE(r.interval_method.find("jackknife"), std::string::npos) << r.interval_method;
  // (3) The same search without the jackknife (from the journal: nothing is simulated).
  Calibration off(config("random", false), four_curve_target(), path, 2);
  const CalibrationResult q = off.run();
  ASSERT_TRUE(q.posterior);
  EXPECT_EQ(q.simulated, 0);
  EXPECT_EQ(q.seed_jackknife_seeds, 0u);
  for (std::size_t k = 0; k < 2; ++k) {
    const ParameterEstimate& e = r.parameters[k];
    std::printf(
        "  %s = %.4g: given the seeds [%.4g, %.4g], jackknife SD %.3g of the box, "
        "widened [%.4g, %.4g]\n",
        e.path.c_str(), e.value, e.given_seeds_low, e.given_seeds_high, e.seed_sd_unit, e.ci_low,
        e.ci_high);
    EXPECT_EQ(e.value, q.parameters[k].value);
    EXPECT_EQ(e.given_seeds_low, q.parameters[k].ci_low);
    EXPECT_EQ(e.given_seeds_high, q.parameters[k].ci_high);
    // Wider, but for the chain's own noise where the posterior fills a side of the box
    // (1 % of the interval's log-width).
    const double given = std::log(e.given_seeds_high / e.given_seeds_low);
    EXPECT_GE(std::log(e.ci_high / e.ci_low), 0.99 * given) << e.path;
  }
  // (4) Identical aggregates.
  static const MeasuredTarget fcc_data =
      simulated_target(config("fcc", true), {21, 22}, 40, "fixed-reference");
  Calibration same(config("fcc", true), fcc_data, "", 2);
  const CalibrationResult s = same.run();
  ASSERT_TRUE(s.posterior);
  ASSERT_EQ(s.seed_jackknife_seeds, 3u) << s.seed_jackknife_why;
  for (double c : s.seed_covariance) EXPECT_LT(std::fabs(c), 1e-24);
  for (const ParameterEstimate& e : s.parameters) {
    EXPECT_NEAR(e.ci_low, e.given_seeds_low, 1e-9 * e.given_seeds_low) << e.path;
    EXPECT_NEAR(e.ci_high, e.given_seeds_high, 1e-9 * e.given_seeds_high) << e.path;
  }
}

TEST(Calibration, BayesDriverPosteriorIsNeverOfZeroWidthAndHoldsTheTruthOrSaysSo) {
  // driver: bayes on the small problem's exact twin (data from aggregates 1 and 2, fitted on
  // the same two: the objective is 0 at the truth N = 8, Nsf = 0.5): a design of 12, then
  // batches of 4 chosen on the surrogate, 28 candidates in all. The intervals are the
  // posterior's (MODEL.md §12a): never of zero width, the truth inside or the parameter
  // flagged; bitwise the same at one and two threads (the batches do not depend on the
  // threads). Whether they cover the truth when the fit's aggregates are not the data's is
  // the coverage study's question (bench/, docs/calibration.md), not a test's.
  static const MeasuredTarget twin2 = simulated_target(
      Config::from_yaml(kSmall, "small.yaml", aggfit_schema()), {1, 2}, 40, "fixed-reference");
  auto run = [](int threads) {
    Config c = Config::from_yaml(std::string(kSmall) + "  driver: bayes\n  max_evaluations: 28\n",
                                 "small.yaml", aggfit_schema());
    c.apply_override("calibration.aggregate_seeds=2");
    c.apply_override("calibration.profile_points=0");
    c.apply_override("calibration.fresh_seeds=0");
    c.apply_override("calibration.bayes.initial=12");
    Calibration cal(c, twin2, "", threads);
    CalibrationResult r = cal.run();
    std::size_t bayes = 0;
    for (const JournalEntry& e : cal.journal().entries()) bayes += e.candidate.phase == "bayes";
    EXPECT_EQ(bayes, 16u);
    return r;
  };
  const CalibrationResult r = run(2);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.evaluations, 28);
  ASSERT_TRUE(r.posterior) << (r.flags.empty() ? "" : r.flags.back());
  EXPECT_EQ(r.interval_method.rfind("posterior", 0), 0u) << r.interval_method;
  const double truth[] = {8.0, 0.5};
  for (std::size_t k = 0; k < 2; ++k) {
    const ParameterEstimate& e = r.parameters[k];
    std::printf("  %s = %.4g, posterior [%.4g, %.4g], median %.4g, linearized [%.4g, %.4g]\n",
                e.path.c_str(), e.value, e.ci_low, e.ci_high, e.posterior_median, e.linear_low,
                e.linear_high);
    EXPECT_LT(e.ci_low, e.ci_high);
    bool flagged = false;
    for (const auto& f : r.flags) flagged |= f.find(e.path) != std::string::npos;
    EXPECT_TRUE((truth[k] >= e.ci_low && truth[k] <= e.ci_high) || flagged) << e.path;
  }
  const CalibrationResult one = run(1);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(one.parameters[k].value, r.parameters[k].value);
    EXPECT_EQ(one.parameters[k].ci_low, r.parameters[k].ci_low);
    EXPECT_EQ(one.parameters[k].ci_high, r.parameters[k].ci_high);
  }
}

}  // namespace
}  // namespace aggfit::testing
