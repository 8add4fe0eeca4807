// Coverage study (MODEL.md §12a, issue 18): repeated twin calibrations with truths drawn inside
// the search box and measured aggregates the fit never saw. For each driver it prints the
// fraction of 95 % intervals that hold the truth (per parameter), the median interval width
// (decades, the parameters are on log scales) and the evaluations used. Not a test: the
// figures are statistics of a few dozen calibrations, documented in docs/calibration.md.
//
//   coverage [repetitions=12] [particles=60] [evaluations=24] [threads=2]
//   [drivers=global+local,bayes] [adaptive=0] [variance=welch] [fresh=0]
//   [stride=0] [first=0]
//
// adaptive > 3: calibration.adaptive_seeds.max (a candidate gets up to that many aggregates,
// one at a time, while its objective's Monte-Carlo error is large); 0: three seeds each.
// variance: calibration.objective.curve_variance (welch or measured).
// fresh: calibration.fresh_seeds, the aggregates the optimum is re-run on; their objective
// widens the intervals where it is larger than the fit's (the schema's default is 3; 0 keeps
// the studies of sessions 12-16 reproducible). The fresh seeds are 1001, 1002, ..., which
// for the first truth (data seeds 1000-1004) are three of its measured aggregates: its fresh
// check is the fit against its own data, and can only be too lenient.
// stride: truth r fits aggregate seeds from 1 + stride r (calibration.first_seed) instead of
// every truth from 1, so that the truths' calibrations are independent trials, not all bound
// to the same fit aggregates (100 keeps every fit, fresh and data seed of a truth apart).
// first: the truths are r = first ... first + repetitions - 1 (Sobol points, data and fit
// seeds as above), so that a study can be extended by new trials: 48 and then 48 more from
// first = 48 are the 96 trials of one run of 96.
//
// Beyond coverage, the calibration of the posterior itself (simulation-based calibration,
// Talts et al. 2018): in each trial, the share q of the posterior's samples below the truth,
// per parameter. For honest posteriors q is uniform over the trials; z = Phi^-1(q) is then a
// standard normal, so the SD of z (and its robust twin from the median |z|) is the factor by
// which the intervals are too narrow (> 1) or too wide (< 1), and its mean the bias in SDs.
// Printed per trial with the intervals' two widening factors (fresh seeds, correlation of
// neighbouring residuals), so the trials the intervals fail can be told apart.
#include <omp.h>

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_util.hpp"
#include "calibrate/bayes/metropolis.hpp"
#include "calibrate/core/calibration.hpp"
#include "calibrate/core/design.hpp"
#include "calibrate/schema.hpp"
#include "engine/config/config.hpp"

using namespace aggfit;

namespace {

// The share of the posterior samples of parameter k below `truth` (ties count half), kept
// inside [1/(S+1), S/(S+1)] so that a truth beyond every sample has a finite z.
double truth_quantile(const std::vector<std::vector<double>>& samples, std::size_t k,
                      double truth) {
  double below = 0;
  for (const auto& s : samples) below += s[k] < truth ? 1.0 : s[k] == truth ? 0.5 : 0.0;
  const double n = static_cast<double>(samples.size());
  return std::clamp(below / n, 1.0 / (n + 1), n / (n + 1));
}

// Lag-1 correlations of the curve's residuals r (loading then unloading, n_l and n_u points)
// about each branch's mean, pooled over the branches, beside Calibration's estimate about zero
// (lag1_correlation, docs/decisions.md 60 as amended in session 18; the mean was removed
// before): of the values (`ranks` false, the old estimate) or of their ranks within the branch
// (a few large residuals cannot set it). For comparing estimators in the study.
double lag1_about_mean(const std::vector<double>& r, std::size_t n_l, std::size_t n_u, bool ranks) {
  double num = 0, den = 0;
  std::size_t begin = 0;
  for (std::size_t len : {n_l, n_u}) {
    if (len >= 3 && begin + len <= r.size()) {
      std::vector<double> x(r.begin() + static_cast<std::ptrdiff_t>(begin),
                            r.begin() + static_cast<std::ptrdiff_t>(begin + len));
      if (ranks) {
        std::vector<std::size_t> order(len);
        for (std::size_t i = 0; i < len; ++i) order[i] = i;
        std::sort(order.begin(), order.end(), [&](auto a, auto b) { return x[a] < x[b]; });
        for (std::size_t i = 0; i < len; ++i) x[order[i]] = static_cast<double>(i);
      }
      double m = 0;
      for (double v : x) m += v;
      m /= static_cast<double>(len);
      for (std::size_t i = 0; i < len; ++i) {
        den += (x[i] - m) * (x[i] - m);
        if (i + 1 < len) num += (x[i] - m) * (x[i + 1] - m);
      }
    }
    begin += len;
  }
  return den > 0 ? num / den : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::atoi(argv[1]) : 12;
  const int particles = argc > 2 ? std::atoi(argv[2]) : 60;
  const int evaluations = argc > 3 ? std::atoi(argv[3]) : 24;
  const int threads = argc > 4 ? std::atoi(argv[4]) : 2;
  std::vector<std::string> drivers;
  {
    std::stringstream in(argc > 5 ? argv[5] : "global+local,bayes");
    std::string d;
    while (std::getline(in, d, ',')) drivers.push_back(d);
  }
  const int adaptive = argc > 6 ? std::atoi(argv[6]) : 0;
  if (adaptive != 0 && adaptive < 3) {
    std::fprintf(stderr, "coverage: adaptive must be 0 (off) or at least 3, got %d\n", adaptive);
    return 2;
  }
  const std::string variance = argc > 7 ? argv[7] : "welch";
  if (variance != "welch" && variance != "measured") {
    std::fprintf(stderr, "coverage: variance must be welch or measured, got %s\n",
                 variance.c_str());
    return 2;
  }
  const int fresh = argc > 8 ? std::atoi(argv[8]) : 0;
  if (fresh < 0) {
    std::fprintf(stderr, "coverage: fresh must be at least 0, got %d\n", fresh);
    return 2;
  }
  const int stride = argc > 9 ? std::atoi(argv[9]) : 0;
  if (stride < 0) {
    std::fprintf(stderr, "coverage: stride must be at least 0, got %d\n", stride);
    return 2;
  }
  const int first = argc > 10 ? std::atoi(argv[10]) : 0;
  if (first < 0) {
    std::fprintf(stderr, "coverage: first must be at least 0, got %d\n", first);
    return 2;
  }
  // The box: N in [4, 40], Nsf in [0.2, 2]; the truths are Sobol points of its inner half (in
  // log space), so no truth sits on a bound.
  const double lo[] = {4, 0.2}, hi[] = {40, 2};
  const std::string base =
      "aggregate: {structure: random, particle_count: " + std::to_string(particles) +
      "}\n"
      "indentation: {speed: 0.5 m/s, max_displacement: 50 nm, quasi_static: {kinetic_limit: 0, "
      "inertial_limit: 0, force_balance: 0}, equilibrate: {kinetic_tolerance: 1e-10}}\n"
      "calibration:\n"
      "  parameters:\n"
      "    - {path: bond.strength_factor, lower: 4, upper: 40, scale: log}\n"
      "    - {path: bond.stiffness_factor, lower: 0.2, upper: 2, scale: log}\n"
      "  aggregate_seeds: 3\n"
      "  adaptive_seeds: {max: " +
      std::to_string(adaptive) +
      "}\n"
      "  max_evaluations: " +
      std::to_string(evaluations) +
      "\n"
      "  objective: {curve_variance: " +
      variance +
      "}\n"
      "  profile_points: 0\n"
      "  fresh_seeds: " +
      std::to_string(fresh) +
      "\n"
      "  global: {points: " +
      std::to_string(std::max(4, evaluations / 2)) + ", refine: 1, local: ceres}\n";
  std::printf("machine: %s, %u hardware threads\n", bench::cpu_model().c_str(),
              static_cast<unsigned>(omp_get_num_procs()));
  std::printf(
      "model: random aggregates of %d particles, 50 nm; data: 5 aggregates (seeds 1000 + 10 r "
      "...), fit on seeds s-(s+2)%s with s = 1 + %d r; %d truths from r = %d; %d evaluations per "
      "calibration; curve variance %s; %d fresh seeds\n",
      particles,
      adaptive > 0 ? (" and up to seed s+" + std::to_string(adaptive - 1) + " (adaptive)").c_str()
                   : "",
      stride, repetitions, first, evaluations, variance.c_str(), fresh);
  const Design truths = sobol(first + repetitions, 2, 1);
  for (const std::string& driver : drivers) {
    std::vector<int> covered(2, 0), covered_linear(2, 0), covered_given(2, 0);
    std::vector<std::vector<double>> width(2);
    std::vector<double> evals, seeds;
    std::vector<std::vector<double>> z(2);  // Phi^-1 of the truth's posterior quantile
    std::vector<std::vector<int>> pit(2, std::vector<int>(10, 0));
    int done = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = first; r < first + repetitions; ++r) {
      double truth[2];
      for (int k = 0; k < 2; ++k)
        truth[k] = std::pow(10.0, std::log10(lo[k]) + (0.25 + 0.5 * truths[r][k]) *
                                                          (std::log10(hi[k]) - std::log10(lo[k])));
      Config c =
          Config::from_yaml(base + "  driver: " + driver + "\n", "coverage", aggfit_schema());
      c.set_number("bond.strength_factor", truth[0]);
      c.set_number("bond.stiffness_factor", truth[1]);
      c.apply_override("calibration.first_seed=" + std::to_string(1 + stride * r));
      std::vector<std::int64_t> data_seeds;
      for (int k = 0; k < 5; ++k) data_seeds.push_back(1000 + 10 * r + k);
      const MeasuredTarget target = simulated_target(c, data_seeds, 40, "fixed-reference");
      Calibration cal(c, target, "", threads);
      const CalibrationResult res = cal.run();
      if (!res.found || res.parameters.size() != 2) continue;
      ++done;
      evals.push_back(static_cast<double>(res.simulated));
      seeds.push_back(res.seeds_mean);
      std::printf("  %-12s truth N %.3g Nsf %.3g:", driver.c_str(), truth[0], truth[1]);
      for (int k = 0; k < 2; ++k) {
        const ParameterEstimate& e = res.parameters[static_cast<std::size_t>(k)];
        covered[k] += truth[k] >= e.ci_low && truth[k] <= e.ci_high;
        const double ll = res.posterior ? e.linear_low : e.ci_low;
        const double lh = res.posterior ? e.linear_high : e.ci_high;
        covered_linear[k] += truth[k] >= ll && truth[k] <= lh;
        width[k].push_back(std::log10(e.ci_high / e.ci_low));
        std::printf("  %.3g [%.3g, %.3g] (lin. [%.3g, %.3g])", e.value, e.ci_low, e.ci_high, ll,
                    lh);
      }
      std::printf("  seeds %.1f (optimum %zu)", res.seeds_mean, res.best_seeds);
      if (res.posterior && !res.posterior_samples.empty()) {
        std::printf("  q");
        for (std::size_t k = 0; k < 2; ++k) {
          const double q = truth_quantile(res.posterior_samples, k, truth[k]);
          z[k].push_back(boost::math::quantile(boost::math::normal(), q));
          ++pit[k][std::min(9, static_cast<int>(10 * q))];
          std::printf(" %.3f", q);
        }
      }
      // The variance scale's two widenings: fresh seeds (s^2 beyond the share's) and the
      // correlation of neighbouring residuals (1 / share), as factors on the intervals.
      std::printf("  widened %.2fx fresh, %.2fx correlation",
                  std::sqrt(res.variance_scale * res.independent_share),
                  std::sqrt(1 / res.independent_share));
      {
        const std::size_t nl = cal.objective().loading_residuals(),
                          nu = cal.objective().unloading_residuals();
        std::printf("  lag1 centered %.3f zero-mean %.3f ranks %.3f (curve %zu of %zu)",
                    lag1_about_mean(res.best.residuals, nl, nu, false),
                    lag1_correlation(res.best.residuals, nl, nu),
                    lag1_about_mean(res.best.residuals, nl, nu, true), nl + nu,
                    res.best.residuals.size());
      }
      // The posterior given the fit's aggregates, before the seed jackknife widened it.
      std::printf("  given seeds");
      for (int k = 0; k < 2; ++k) {
        const ParameterEstimate& e = res.parameters[static_cast<std::size_t>(k)];
        const bool has = std::isfinite(e.given_seeds_low);
        const double gl = has ? e.given_seeds_low : e.ci_low;
        const double gh = has ? e.given_seeds_high : e.ci_high;
        covered_given[k] += truth[k] >= gl && truth[k] <= gh;
        std::printf(" [%.3g, %.3g]", gl, gh);
      }
      std::printf(" jackknife %zu seeds\n", res.seed_jackknife_seeds);
      std::fflush(stdout);
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "%s: %d calibrations in %.0f s; coverage of the 95 %% intervals: N %d/%d, Nsf %d/%d "
        "(linearized: N %d/%d, Nsf %d/%d); median width N %.2f, Nsf %.2f decades; median "
        "simulated %.0f (candidates; one-seed runs with adaptive seeds), seeds per candidate "
        "%.1f; given the fit's seeds (before the seed jackknife): N %d/%d, Nsf %d/%d\n",
        driver.c_str(), done, wall, covered[0], done, covered[1], done, covered_linear[0], done,
        covered_linear[1], done, quantile(width[0], 0.5), quantile(width[1], 0.5),
        quantile(evals, 0.5), quantile(seeds, 0.5), covered_given[0], done, covered_given[1], done);
    const char* names[] = {"N", "Nsf"};
    for (std::size_t k = 0; k < 2; ++k) {
      if (z[k].size() < 2) continue;
      double mean = 0, var = 0;
      for (double v : z[k]) mean += v;
      mean /= static_cast<double>(z[k].size());
      for (double v : z[k]) var += (v - mean) * (v - mean);
      var /= static_cast<double>(z[k].size() - 1);
      std::vector<double> abs_z;
      for (double v : z[k]) abs_z.push_back(std::fabs(v));
      // For a standard normal, median |z| = 0.6745: the robust SD.
      std::printf(
          "%s: posterior calibration of %s over %zu trials: z = Phi^-1(q) mean %.2f, SD "
          "%.2f (robust %.2f; 1 when honest); PIT deciles",
          driver.c_str(), names[k], z[k].size(), mean, std::sqrt(var),
          quantile(abs_z, 0.5) / 0.6744897501960817);
      for (int b : pit[k]) std::printf(" %d", b);
      std::printf("\n");
    }
  }
  return 0;
}
