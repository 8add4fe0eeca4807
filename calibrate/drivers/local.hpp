// Internal to the drivers: one local run from a start point with its own budget.
#pragma once

#include <string>
#include <vector>

#include "calibrate/drivers/driver.hpp"

namespace aggfit::detail {

struct LocalRun {
  std::vector<double> u;
  double objective = 0;
  bool found = false;
  int evaluations = 0;
  std::string termination;
};

// method: "ceres" or "nlopt:ALGORITHM". `stage` and `run` make the candidates' canonical
// order {stage, run, step, stencil}.
LocalRun run_local(const DriverContext& ctx, const std::string& method, std::vector<double> u0,
                   int budget, std::int64_t stage, std::int64_t run);

LocalRun run_ceres(const DriverContext& ctx, std::vector<double> u0, int budget, std::int64_t stage,
                   std::int64_t run);

// Evaluates one unit-box point (counting it); penalty objective for a failed candidate.
Evaluation evaluate_point(const DriverContext& ctx, const std::vector<double>& u,
                          const std::string& phase, const std::vector<std::int64_t>& order);

inline constexpr double kPenalty = 1e30;

// driver: bayes (calibrate/drivers/bayes_driver.cpp).
DriverResult run_bayes(const DriverContext& ctx);

}  // namespace aggfit::detail
