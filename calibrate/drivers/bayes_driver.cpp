// driver: bayes (MODEL.md §12a, docs/calibration.md): a Sobol design, then batches of
// candidates chosen on a Gaussian-process surrogate of the objective where they inform the
// posterior most, run in parallel through the evaluator (journal, MPI) like every batch. The
// posterior itself is sampled after the search, from every evaluation (Calibration).
#include <algorithm>
#include <cmath>
#include <limits>

#include "calibrate/bayes/gaussian_process.hpp"
#include "calibrate/core/design.hpp"
#include "calibrate/drivers/local.hpp"

namespace aggfit::detail {

DriverResult run_bayes(const DriverContext& ctx) {
  const DriverOptions& o = ctx.options;
  const ParameterSpace& space = ctx.objective.space();
  const std::size_t n = space.size();
  DriverResult r;
  std::vector<std::vector<double>> us;
  std::vector<double> fs;
  auto run_batch = [&](const std::vector<std::vector<double>>& points, std::int64_t stage,
                       std::int64_t step, const std::string& phase) {
    std::vector<Candidate> batch;
    for (std::size_t i = 0; i < points.size(); ++i)
      batch.push_back({space.to_physical(points[i]),
                       o.seeds,
                       phase,
                       {stage, step, static_cast<std::int64_t>(i), 0}});
    const std::vector<Evaluation> e =
        ctx.evaluator.evaluate(batch, [&](std::size_t, const Candidate& c, const Evaluation& ev) {
          if (ctx.on_evaluated) ctx.on_evaluated(c, ev);
        });
    r.evaluations += static_cast<int>(batch.size());
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (!e[i].ok() || !std::isfinite(e[i].objective)) continue;
      us.push_back(points[i]);
      fs.push_back(e[i].objective);
      if (!r.found || e[i].objective < r.objective) {
        r.found = true;
        r.objective = e[i].objective;
        r.u = points[i];
      }
    }
  };
  const int initial = o.bayes_initial > 0 ? o.bayes_initial : static_cast<int>(4 * (n + 1));
  run_batch(sobol(std::min(initial, o.max_evaluations), static_cast<int>(n)), 0, 0, "design");
  // The pool the batches are chosen from: a dense Sobol set (never the design's points) and,
  // each round, points around the best ones, where the posterior's mass is.
  const Design pool = sobol(o.bayes_pool, static_cast<int>(n), 1 + initial);
  for (std::int64_t round = 1; r.evaluations < o.max_evaluations; ++round) {
    if (ctx.stop && ctx.stop->load()) {
      r.termination = "stopped";
      return r;
    }
    if (us.size() < 2 * n + 2) {
      r.termination = "too few successful design points for a surrogate";
      break;
    }
    const double f_min = *std::min_element(fs.begin(), fs.end());
    std::vector<std::vector<double>> x = us;
    std::vector<double> g;
    for (double f : fs) g.push_back(std::log(f - f_min + 1.0));
    GaussianProcess gp = GaussianProcess::fit(x, g);
    const GpHyperparameters h = gp.hyperparameters();
    std::vector<std::vector<double>> candidates = pool;
    {
      std::vector<std::size_t> best(fs.size());
      for (std::size_t i = 0; i < best.size(); ++i) best[i] = i;
      std::stable_sort(best.begin(), best.end(),
                       [&](std::size_t a, std::size_t b) { return fs[a] < fs[b]; });
      const Design local = sobol(64, static_cast<int>(n), 1 + 64 * static_cast<int>(round));
      for (std::size_t k = 0; k < std::min<std::size_t>(4, best.size()); ++k)
        for (const auto& p : local) {
          std::vector<double> c = us[best[k]];
          for (std::size_t j = 0; j < n; ++j)
            c[j] = std::clamp(c[j] + 2.0 * h.length[j] * (p[j] - 0.5), 0.0, 1.0);
          candidates.push_back(std::move(c));
        }
    }
    const int q = std::min(o.bayes_batch, o.max_evaluations - r.evaluations);
    std::vector<std::vector<double>> chosen;
    for (int k = 0; k < q; ++k) {
      // Where the posterior exp(-f) is large and the surrogate unsure of it: the likelihood
      // times the SD of log(f - f_min + 1).
      double best_a = -1;
      std::size_t best_i = 0;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        // Not again where a candidate has been (a journal hit would spend the budget on nothing).
        bool seen = false;
        for (const auto& p : x) {
          double d2 = 0;
          for (std::size_t j = 0; j < n; ++j)
            d2 += (p[j] - candidates[i][j]) * (p[j] - candidates[i][j]);
          seen |= d2 < 1e-6;
        }
        if (seen) continue;
        const double mu = gp.mean(candidates[i]);
        const double fhat = f_min - 1.0 + std::exp(std::min(mu, 700.0));
        const double a = std::exp(-(fhat - f_min)) * std::sqrt(gp.variance(candidates[i]));
        if (a > best_a) best_a = a, best_i = i;
      }
      if (best_a < 0) break;  // every point of the pool has been evaluated
      chosen.push_back(candidates[best_i]);
      // Kriging believer: the chosen point enters the surrogate at its predicted value, so
      // the next choice goes where the surrogate is still unsure.
      x.push_back(candidates[best_i]);
      g.push_back(gp.mean(candidates[best_i]));
      candidates.erase(candidates.begin() + static_cast<long>(best_i));
      gp = GaussianProcess(x, g, h);
    }
    if (chosen.empty()) {
      r.termination = "the candidate pool is exhausted (raise calibration.bayes.pool)";
      break;
    }
    run_batch(chosen, 1, round, "bayes");
  }
  if (r.termination.empty()) r.termination = "evaluation budget used";
  if (!r.found) r.u = space.initial_unit();
  return r;
}

}  // namespace aggfit::detail
