// nlopt:<ALGORITHM> multi-start and the global+local driver.
#include <nlopt.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "calibrate/core/design.hpp"
#include "calibrate/drivers/local.hpp"
#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/first_error.hpp"

namespace aggfit {

DriverOptions DriverOptions::from_config(const Config& c) {
  DriverOptions o;
  o.driver = c.text("calibration.driver");
  o.max_evaluations = static_cast<int>(c.integer("calibration.max_evaluations"));
  const auto n = c.integer("calibration.aggregate_seeds");
  for (std::int64_t k = 0; k < n; ++k) o.seeds.push_back(c.integer("calibration.first_seed") + k);
  o.starts = static_cast<int>(c.integer("calibration.nlopt.starts"));
  o.xtol_rel = c.number("calibration.nlopt.xtol_rel");
  o.ftol_rel = c.number("calibration.nlopt.ftol_rel");
  o.initial_step = c.number("calibration.nlopt.initial_step");
  o.step = c.number("calibration.ceres.step");
  o.central = c.boolean("calibration.ceres.central");
  o.max_iterations = static_cast<int>(c.integer("calibration.ceres.max_iterations"));
  o.ceres_starts = static_cast<int>(c.integer("calibration.ceres.starts"));
  o.design = c.text("calibration.global.design");
  o.design_points = static_cast<int>(c.integer("calibration.global.points"));
  o.refine = static_cast<int>(c.integer("calibration.global.refine"));
  o.local = c.text("calibration.global.local");
  o.design_seed = static_cast<std::uint64_t>(c.integer("calibration.global.seed"));
  o.bayes_initial = static_cast<int>(c.integer("calibration.bayes.initial"));
  o.bayes_batch = static_cast<int>(c.integer("calibration.bayes.batch"));
  o.bayes_pool = static_cast<int>(c.integer("calibration.bayes.pool"));
  auto check_method = [](const std::string& m, const std::string& key) {
    if (m == "ceres") return;
    if (m.rfind("nlopt:", 0) != 0)
      throw ConfigError(key + ": '" + m +
                        "': expected global+local, bayes, ceres or nlopt:ALGORITHM");
    const std::string name = m.substr(6);
    const int a = static_cast<int>(nlopt_algorithm_from_string(name.c_str()));
    if (a < 0)
      throw ConfigError(key + ": unknown NLopt algorithm '" + name +
                        "' (names as in NLopt: GN_DIRECT_L, GN_CRS2_LM, LN_BOBYQA, LN_SBPLX, ...)");
    if (name.rfind("LD_", 0) == 0 || name.rfind("GD_", 0) == 0)
      throw ConfigError(key + ": " + name +
                        " needs gradients, which a DEM objective does not "
                        "have; use an LN_ or GN_ algorithm");
  };
  if (o.driver != "global+local" && o.driver != "bayes")
    check_method(o.driver, "calibration.driver");
  check_method(o.local, "calibration.global.local");
  if (o.driver == "global+local" && o.design_points >= o.max_evaluations)
    throw ConfigError("calibration.global.points: " + std::to_string(o.design_points) +
                      " leaves nothing of calibration.max_evaluations for the local stage");
  return o;
}

namespace detail {

Evaluation evaluate_point(const DriverContext& ctx, const std::vector<double>& u,
                          const std::string& phase, const std::vector<std::int64_t>& order) {
  Candidate c{ctx.objective.space().to_physical(u), ctx.options.seeds, phase, order};
  Evaluation e = ctx.evaluator.evaluate({c})[0];
  if (ctx.on_evaluated) ctx.on_evaluated(c, e);
  return e;
}

namespace {

struct NloptState {
  const DriverContext* ctx = nullptr;
  std::int64_t stage = 0, run = 0, step = 0;
  std::vector<double> best_u;
  double best = std::numeric_limits<double>::infinity();
  bool found = false;
  bool cancelled = false;
  nlopt_opt opt = nullptr;
  std::exception_ptr error;  // raised after nlopt_optimize: nothing may cross NLopt's C code
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  auto* s = static_cast<NloptState*>(data);
  (void)grad;  // only derivative-free algorithms are admitted
  const std::vector<double> u(x, x + n);
  Evaluation e;
  try {
    e = evaluate_point(*s->ctx, u, "local", {s->stage, s->run, s->step++, 0});
  } catch (...) {
    s->error = std::current_exception();
    nlopt_force_stop(s->opt);
    return kPenalty;
  }
  if (e.status == RunStatus::kCancelled) {
    s->cancelled = true;
    nlopt_force_stop(s->opt);
    return kPenalty;
  }
  if (!e.ok()) return kPenalty;  // a failed candidate: recorded, the search goes on
  if (e.objective < s->best) {
    s->best = e.objective;
    s->best_u = u;
    s->found = true;
  }
  return e.objective;
}

LocalRun run_nlopt(const DriverContext& ctx, const std::string& name, std::vector<double> u0,
                   int budget, std::int64_t stage, std::int64_t run) {
  LocalRun out;
  const unsigned n = static_cast<unsigned>(u0.size());
  const nlopt_algorithm alg = nlopt_algorithm_from_string(name.c_str());
  NloptState s;
  s.ctx = &ctx;
  s.stage = stage;
  s.run = run;
  s.opt = nlopt_create(alg, n);
  const std::vector<double> lo(n, 0.0), hi(n, 1.0);
  nlopt_set_lower_bounds(s.opt, lo.data());
  nlopt_set_upper_bounds(s.opt, hi.data());
  nlopt_set_min_objective(s.opt, nlopt_objective, &s);
  nlopt_set_maxeval(s.opt, std::max(1, budget));
  nlopt_set_xtol_rel(s.opt, ctx.options.xtol_rel);
  nlopt_set_ftol_rel(s.opt, ctx.options.ftol_rel);
  nlopt_set_initial_step1(s.opt, ctx.options.initial_step);
  // Stochastic global algorithms use NLopt's generator: seed it for reproducibility.
  nlopt_srand(static_cast<unsigned long>(1000 * stage + run + 1));
  double f = 0;
  const nlopt_result r = nlopt_optimize(s.opt, u0.data(), &f);
  nlopt_destroy(s.opt);
  if (s.error) std::rethrow_exception(s.error);
  out.u = s.found ? s.best_u : u0;  // the best point seen, not NLopt's last
  out.objective = s.best;
  out.found = s.found;
  out.evaluations = static_cast<int>(s.step);
  out.termination = s.cancelled ? "stopped" : std::string("nlopt ") + nlopt_result_to_string(r);
  return out;
}

}  // namespace

LocalRun run_local(const DriverContext& ctx, const std::string& method, std::vector<double> u0,
                   int budget, std::int64_t stage, std::int64_t run) {
  if (method == "ceres") return run_ceres(ctx, std::move(u0), budget, stage, run);
  return run_nlopt(ctx, method.substr(6), std::move(u0), budget, stage, run);
}

}  // namespace detail

namespace {

// K local runs at once; the best, ties to the lower run index.
DriverResult multi_start(const DriverContext& ctx, const std::string& method,
                         const std::vector<std::vector<double>>& starts, int budget_each,
                         std::int64_t stage, int used) {
  std::vector<detail::LocalRun> runs(starts.size());
  const int threads =
      std::max(1, std::min<int>(ctx.evaluator.width(), static_cast<int>(starts.size())));
  if (starts.size() == 1) {
    runs[0] = detail::run_local(ctx, method, starts[0], budget_each, stage, 0);
  } else {
    FirstError error;  // nothing may escape the region (a journal that cannot be written)
#pragma omp parallel for schedule(dynamic) num_threads(threads)
    for (std::size_t k = 0; k < starts.size(); ++k)
      error.run([&] {
        runs[k] = detail::run_local(ctx, method, starts[k], budget_each, stage,
                                    static_cast<std::int64_t>(k));
      });
    error.rethrow();
  }
  DriverResult r;
  r.evaluations = used;
  r.objective = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    r.evaluations += runs[k].evaluations;
    if (runs[k].found && runs[k].objective < r.objective) {
      r.objective = runs[k].objective;
      r.u = runs[k].u;
      r.found = true;
      r.termination = runs[k].termination;
    }
  }
  if (!r.found) {
    r.u = starts[0];
    r.termination = runs.empty() ? "no run" : runs[0].termination;
  }
  return r;
}

}  // namespace

DriverResult run_driver(const DriverContext& ctx) {
  const DriverOptions& o = ctx.options;
  if (o.driver == "bayes") return detail::run_bayes(ctx);
  const std::size_t n = ctx.objective.space().size();
  const std::vector<double> initial = ctx.objective.space().initial_unit();
  if (o.driver == "global+local") {
    const Design d = o.design == "sobol"
                         ? sobol(o.design_points, static_cast<int>(n))
                         : latin_hypercube(o.design_points, static_cast<int>(n), o.design_seed);
    std::vector<Candidate> batch;
    for (std::size_t i = 0; i < d.size(); ++i)
      batch.push_back({ctx.objective.space().to_physical(d[i]),
                       o.seeds,
                       "design",
                       {0, static_cast<std::int64_t>(i), 0, 0}});
    std::vector<Evaluation> results =
        ctx.evaluator.evaluate(batch, [&](std::size_t, const Candidate& c, const Evaluation& e) {
          if (ctx.on_evaluated) ctx.on_evaluated(c, e);
        });
    std::vector<std::size_t> rank;
    for (std::size_t i = 0; i < results.size(); ++i)
      if (results[i].ok()) rank.push_back(i);
    std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) {
      return results[a].objective < results[b].objective;
    });
    DriverResult global;
    global.evaluations = static_cast<int>(batch.size());
    if (rank.empty()) {
      global.u = initial;
      global.termination = "every design point failed";
      return global;
    }
    if (ctx.stop && ctx.stop->load()) {
      global.u = d[rank[0]];
      global.objective = results[rank[0]].objective;
      global.found = true;
      global.termination = "stopped";
      return global;
    }
    std::vector<std::vector<double>> starts;
    for (std::size_t k = 0; k < rank.size() && static_cast<int>(k) < o.refine; ++k)
      starts.push_back(d[rank[k]]);
    const int budget = (o.max_evaluations - global.evaluations) / static_cast<int>(starts.size());
    DriverResult local = multi_start(ctx, o.local, starts, budget, 1, global.evaluations);
    if (!local.found || results[rank[0]].objective < local.objective) {  // keep the best seen
      local.u = d[rank[0]];
      local.objective = results[rank[0]].objective;
      local.found = true;
    }
    return local;
  }
  const int count = std::max(1, o.driver == "ceres" ? o.ceres_starts : o.starts);
  std::vector<std::vector<double>> starts{initial};
  for (const auto& p : sobol(count - 1, static_cast<int>(n), 2))
    starts.push_back(p);  // 1: the centre
  return multi_start(ctx, o.driver, starts, o.max_evaluations / static_cast<int>(starts.size()), 1,
                     0);
}

}  // namespace aggfit
