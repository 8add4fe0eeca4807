// The posterior of a calibration on a surrogate of its evaluations (MODEL.md §12a): the
// objective is ½ χ², so exp(−objective) is the likelihood; a Gaussian process fitted to the
// evaluated candidates (in the unit box, a flat prior there: log-uniform for log parameters)
// stands for it between them, and Metropolis samples it. Intervals are quantiles of the
// samples: never of zero width, and open where they reach the box.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace aggfit {

struct SurrogatePosterior {
  bool ok = false;
  std::string why;                           // why not, when not ok
  std::vector<double> low, median, high;     // unit box: 2.5, 50 and 97.5 % quantiles
  std::vector<bool> open_low, open_high;     // the 95 % interval within 5 % of the box's side
  std::vector<double> correlation;           // n x n, of the samples
  std::vector<double> mean;                  // unit box, of the samples
  std::vector<std::vector<double>> samples;  // a thinned set, unit box (corner plots)
  std::vector<std::vector<double>> chain;    // every kept sample, unit box (widen_posterior)
  std::size_t points = 0;                    // evaluations the surrogate was fitted to
  double loo_rms = 0;     // its leave-one-out error (objective units) near the optimum
  double acceptance = 0;  // of the chain
};

// u: evaluated points (unit box), f: their objectives (non-finite ones are left out); start:
// where the chain starts (the optimum). Deterministic for a seed.
SurrogatePosterior surrogate_posterior(const std::vector<std::vector<double>>& u,
                                       const std::vector<double>& f,
                                       const std::vector<double>& start, std::uint64_t seed = 1);

// The posterior convolved with a Gaussian of covariance `covariance` (n x n, row-major, unit
// box; positive semi-definite): every sample of the chain moved by its own draw and reflected
// at the box's sides (the flat prior ends there), and the quantiles, mean, correlation and
// thinned samples taken again. Adding the spread of an estimate over what the posterior is
// conditioned on (the fit's aggregates: the law of total variance). Deterministic for a seed.
void widen_posterior(SurrogatePosterior& p, const std::vector<double>& covariance,
                     std::uint64_t seed);

}  // namespace aggfit
