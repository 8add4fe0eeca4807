// Markov-chain Monte Carlo on a box (MODEL.md §12a: the posterior of the Bayesian calibration,
// sampled on its surrogate): random-walk Metropolis whose Gaussian proposal adapts to the
// chain's covariance during the burn-in (Haario et al. 2001) and is fixed afterwards, so the
// kept samples are those of a proper Markov chain. Deterministic for a seed (engine/core/random).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "engine/core/random.hpp"

namespace aggfit {

// Standard normal deviates (Box–Muller on our own uniforms: the same stream everywhere).
class StandardNormal {
 public:
  explicit StandardNormal(std::uint64_t seed);
  double operator()();
  double uniform() { return random_.uniform(); }

 private:
  Random random_;
  double spare_ = 0;
  bool has_spare_ = false;
};

struct MetropolisOptions {
  std::size_t samples = 20000;  // kept, after the burn-in
  std::size_t burn_in = 5000;
  std::size_t thin = 1;
  double initial_step = 0.05;  // proposal SD per coordinate before adaptation
  std::uint64_t seed = 1;
};

struct MetropolisResult {
  std::vector<std::vector<double>> samples;
  double acceptance = 0;  // of the kept part
};

// log_density(u): the log of an unnormalized density, -inf where it is zero; proposals
// outside [lower, upper] are rejected. `start` must have a finite density.
MetropolisResult metropolis(const std::function<double(const std::vector<double>&)>& log_density,
                            const std::vector<double>& start, const std::vector<double>& lower,
                            const std::vector<double>& upper,
                            const MetropolisOptions& options = {});

// The q-quantile (0..1) of v (linear interpolation between order statistics).
double quantile(std::vector<double> v, double q);

}  // namespace aggfit
