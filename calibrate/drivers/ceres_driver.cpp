// The ceres driver: bounded trust-region least squares on the residual vector, with the
// Jacobian from finite differences whose simulations run as one parallel batch; and Ceres's
// covariance at an optimum. Ceres and Eigen headers stay in this file.
#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "calibrate/drivers/local.hpp"

namespace aggfit {

bool residual_jacobian(const DriverContext& ctx, const std::vector<double>& u,
                       const std::vector<std::int64_t>& order, std::vector<double>* residuals,
                       std::vector<double>* jacobian, BestSeen* best) {
  const std::size_t n = u.size();
  const double h = ctx.options.step;
  const ParameterSpace& space = ctx.objective.space();
  std::vector<Candidate> batch;
  std::vector<double> plus(n), minus(n);
  auto push = [&](const std::vector<double>& p, std::int64_t j) {
    std::vector<std::int64_t> o = order;
    o.resize(4, 0);
    o[3] = j;
    batch.push_back({space.to_physical(p), ctx.options.seeds, "jacobian", o});
  };
  push(u, 0);
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> p = u;
    // Forward step, backward at the upper bound; central where both fit.
    plus[k] = u[k] + h <= 1.0 ? h : -h;
    p[k] = u[k] + plus[k];
    push(p, static_cast<std::int64_t>(2 * k + 1));
    if (ctx.options.central) {
      minus[k] = u[k] - h >= 0.0 && u[k] + h <= 1.0 ? -h : 0.0;
      if (minus[k] != 0.0) {
        p[k] = u[k] + minus[k];
        push(p, static_cast<std::int64_t>(2 * k + 2));
      }
    }
  }
  const std::vector<Evaluation> e =
      ctx.evaluator.evaluate(batch, [&](std::size_t, const Candidate& c, const Evaluation& ev) {
        if (ctx.on_evaluated) ctx.on_evaluated(c, ev);
      });
  if (best)
    for (std::size_t b = 0; b < e.size(); ++b)
      if (e[b].ok() && e[b].objective < best->objective) {
        best->objective = e[b].objective;
        best->u = space.to_unit(batch[b].x);
      }
  for (const Evaluation& ev : e)
    if (!ev.ok()) return false;
  const std::size_t m = e[0].residuals.size();
  if (residuals) *residuals = e[0].residuals;
  if (jacobian) {
    jacobian->assign(m * n, 0.0);
    std::size_t at = 1;
    for (std::size_t k = 0; k < n; ++k) {
      const Evaluation& a = e[at++];
      if (ctx.options.central && minus[k] != 0.0) {
        const Evaluation& b = e[at++];
        for (std::size_t i = 0; i < m; ++i)
          (*jacobian)[i * n + k] = (a.residuals[i] - b.residuals[i]) / (plus[k] - minus[k]);
      } else {
        for (std::size_t i = 0; i < m; ++i)
          (*jacobian)[i * n + k] = (a.residuals[i] - e[0].residuals[i]) / plus[k];
      }
    }
  }
  return true;
}

namespace {

class DemCost : public ceres::CostFunction {
 public:
  DemCost(const DriverContext& ctx, std::size_t n, std::int64_t stage, std::int64_t run, int budget)
      : ctx_(ctx), n_(n), stage_(stage), run_(run), budget_(budget) {
    set_num_residuals(static_cast<int>(ctx.objective.residual_count()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(n));
  }

  // An exception (a journal that cannot be written) must not cross Ceres: it is kept, the
  // solver aborts at its next iteration callback, and the driver raises it after Solve.
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (error_) return false;
    try {
      return evaluate(parameters, residuals, jacobians);
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }
  const std::exception_ptr& error() const { return error_; }

  bool evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
    const std::vector<double> u(parameters[0], parameters[0] + n_);
    const std::vector<std::int64_t> order{stage_, run_, step_++, 0};
    if (ctx_.stop && ctx_.stop->load()) return false;
    std::vector<double> r, j;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      evaluations_ += static_cast<int>(1 + n_ * (ctx_.options.central ? 2 : 1));
      BestSeen seen{best_u_, best_};
      const bool ok = residual_jacobian(ctx_, u, order, &r, &j, &seen);
      best_ = seen.objective;
      best_u_ = seen.u;
      if (!ok) return false;
      std::copy(j.begin(), j.end(), jacobians[0]);
    } else {
      ++evaluations_;
      const Evaluation e = detail::evaluate_point(ctx_, u, "local", order);
      if (!e.ok()) return false;  // Ceres shrinks the step and tries again
      r = e.residuals;
    }
    if (r.size() != static_cast<std::size_t>(num_residuals())) return false;
    std::copy(r.begin(), r.end(), residuals);
    double s = 0;
    for (double x : r) s += x * x;
    if (0.5 * s < best_) {
      best_ = 0.5 * s;
      best_u_ = u;
    }
    return true;
  }

  int evaluations() const { return evaluations_; }
  bool over_budget() const { return evaluations_ >= budget_; }
  double best() const { return best_; }
  const std::vector<double>& best_u() const { return best_u_; }

 private:
  const DriverContext& ctx_;
  std::size_t n_;
  std::int64_t stage_, run_;
  int budget_;
  mutable std::int64_t step_ = 0;
  mutable int evaluations_ = 0;
  mutable double best_ = std::numeric_limits<double>::infinity();
  mutable std::vector<double> best_u_;
  mutable std::exception_ptr error_;
};

class Stopper : public ceres::IterationCallback {
 public:
  Stopper(const DemCost& cost, const std::atomic<bool>* stop) : cost_(cost), stop_(stop) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (cost_.error()) return ceres::SOLVER_ABORT;
    if ((stop_ && stop_->load()) || cost_.over_budget())
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const DemCost& cost_;
  const std::atomic<bool>* stop_;
};

}  // namespace

namespace detail {

LocalRun run_ceres(const DriverContext& ctx, std::vector<double> u0, int budget, std::int64_t stage,
                   std::int64_t run) {
  LocalRun out;
  const std::size_t n = u0.size();
  std::vector<double> u = u0;
  auto* cost = new DemCost(ctx, n, stage, run, budget);  // owned by the problem
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, u.data());
  for (std::size_t k = 0; k < n; ++k) {
    problem.SetParameterLowerBound(u.data(), static_cast<int>(k), 0.0);
    problem.SetParameterUpperBound(u.data(), static_cast<int>(k), 1.0);
  }
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  // Levenberg-Marquardt without Jacobi scaling and with a unit floor on the damping
  // diagonal: a flat direction (a parameter the curve hardly sees) gets a step of order
  // gradient / mu instead of being thrown to a bound, while well-determined directions
  // (J^T J ~ 1e4..1e6 here) take Gauss-Newton steps.
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.jacobi_scaling = false;
  o.min_lm_diagonal = 1.0;
  o.initial_trust_region_radius = 1.0;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = ctx.options.max_iterations;
  o.function_tolerance = 1e-4;  // relative change of the cost: DEM objectives are rough
  o.parameter_tolerance = 1e-3;
  o.gradient_tolerance = 1e-10;
  o.num_threads = 1;  // the parallelism is in the finite-difference batches
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  Stopper stopper(*cost, ctx.stop);
  o.callbacks.push_back(&stopper);
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  if (cost->error()) std::rethrow_exception(cost->error());
  out.found = std::isfinite(cost->best());
  out.u = out.found ? cost->best_u() : u0;
  out.objective = cost->best();
  out.evaluations = cost->evaluations();
  out.termination = (ctx.stop && ctx.stop->load()) ? "stopped"
                    : cost->over_budget()
                        ? "evaluation budget used"
                        : std::string("ceres ") +
                              ceres::TerminationTypeToString(summary.termination_type) + ": " +
                              summary.message;
  return out;
}

}  // namespace detail

bool covariance_at(const DriverContext& ctx, const std::vector<double>& u,
                   std::vector<double>* covariance, std::vector<double>* singular_values,
                   std::vector<double>* singular_vectors) {
  const std::size_t n = u.size();
  std::vector<double> r, j;
  if (!residual_jacobian(ctx, u, {2, 0, 0, 0}, &r, &j, nullptr)) return false;
  const std::size_t m = r.size();
  Eigen::MatrixXd J(static_cast<long>(m), static_cast<long>(n));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t k = 0; k < n; ++k)
      J(static_cast<long>(i), static_cast<long>(k)) = j[i * n + k];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  singular_values->assign(svd.singularValues().data(),
                          svd.singularValues().data() + svd.singularValues().size());
  singular_vectors->assign(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < n; ++k)
      (*singular_vectors)[i * n + k] = svd.matrixV()(static_cast<long>(i), static_cast<long>(k));

  // Ceres's covariance of a problem whose one residual block returns this r and J.
  class Fixed : public ceres::CostFunction {
   public:
    Fixed(const std::vector<double>& res, const std::vector<double>& jac, std::size_t params)
        : r_(res), j_(jac) {
      set_num_residuals(static_cast<int>(res.size()));
      mutable_parameter_block_sizes()->push_back(static_cast<int>(params));
    }
    bool Evaluate(double const* const*, double* residuals, double** jacobians) const override {
      std::copy(r_.begin(), r_.end(), residuals);
      if (jacobians && jacobians[0]) std::copy(j_.begin(), j_.end(), jacobians[0]);
      return true;
    }

   private:
    std::vector<double> r_, j_;
  };
  std::vector<double> x = u;
  ceres::Problem problem;
  problem.AddResidualBlock(new Fixed(r, j, n), nullptr, x.data());
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;  // pseudo-inverse: a flat direction does not fail the report
  co.min_reciprocal_condition_number = 1e-12;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks{{x.data(), x.data()}};
  if (!cov.Compute(blocks, &problem)) return false;
  covariance->assign(n * n, 0.0);
  return cov.GetCovarianceBlock(x.data(), x.data(), covariance->data());
}

}  // namespace aggfit
