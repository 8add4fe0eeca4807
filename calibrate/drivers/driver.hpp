// Calibration drivers (MODEL.md §12): nlopt:<ALGORITHM> (multi-start, each start its own
// optimizer, run at the same time), ceres (bounded trust-region least squares with a parallel
// finite-difference Jacobian), global+local (a space-filling design in parallel, then the
// best points refined) and bayes (a design, then batches chosen on a Gaussian-process
// surrogate where they inform the posterior most; MODEL.md §12a). All work in the unit box; every
// simulation goes through the Evaluator. Budgets count every requested candidate, cached or not, so
// a resumed study makes exactly the decisions of an uninterrupted one.
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "calibrate/core/evaluator.hpp"

namespace aggfit {

class Config;

struct DriverOptions {
  std::string driver = "global+local";
  int max_evaluations = 200;
  std::vector<std::int64_t> seeds;
  // nlopt
  int starts = 2;
  double xtol_rel = 1e-3, ftol_rel = 1e-4, initial_step = 0.1;
  // ceres
  double step = 0.02;
  bool central = false;
  int max_iterations = 30;
  int ceres_starts = 1;
  // global+local
  std::string design = "sobol";
  int design_points = 12, refine = 1;
  std::string local = "ceres";
  std::uint64_t design_seed = 1;
  // bayes: design points (0: 4 (n + 1)), candidates per batch, the candidate pool's size
  int bayes_initial = 0, bayes_batch = 4, bayes_pool = 2048;
  // Validates names (driver, NLopt algorithm): throws ConfigError naming the key.
  static DriverOptions from_config(const Config& c);
};

struct DriverResult {
  std::vector<double> u;  // best point seen (unit box)
  double objective = 0;
  bool found = false;   // some candidate succeeded
  int evaluations = 0;  // requested by the driver (cached or not)
  std::string termination;
};

struct DriverContext {
  const Objective& objective;
  Evaluator& evaluator;
  const DriverOptions& options;
  const std::atomic<bool>* stop = nullptr;
  // Every evaluation the driver receives (progress display).
  std::function<void(const Candidate&, const Evaluation&)> on_evaluated;
};

DriverResult run_driver(const DriverContext& ctx);

struct BestSeen {
  std::vector<double> u;
  double objective = std::numeric_limits<double>::infinity();
};

// Finite-difference Jacobian of the residuals at u in the unit box (forward, or central;
// one-sided at a bound), its n+1 or 2n+1 simulations as one parallel batch. Row-major
// m x n. Returns false if a simulation failed. `best` (optional) is lowered to the best
// stencil point: a stencil point can be the best candidate seen.
bool residual_jacobian(const DriverContext& ctx, const std::vector<double>& u,
                       const std::vector<std::int64_t>& order, std::vector<double>* residuals,
                       std::vector<double>* jacobian, BestSeen* best);

// Ceres's covariance (dense SVD, rank-deficient tolerated) of the unit-box parameters at u
// for the cost 1/2 sum r^2; also the singular values of the Jacobian, largest first, and its
// right singular vectors (n x n row-major, column k belongs to singular value k). False if
// it failed.
bool covariance_at(const DriverContext& ctx, const std::vector<double>& u,
                   std::vector<double>* covariance, std::vector<double>* singular_values,
                   std::vector<double>* singular_vectors);

}  // namespace aggfit
