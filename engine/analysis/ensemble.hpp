// Replicas of a chaotic run (MODEL.md §6a, docs/decisions.md 49): a fragmenting aggregate
// amplifies a change at round-off level into a different sawtooth, so a quasi-static study
// compares distributions of runs, not one run with one run. Means, standard deviations and the
// part of a difference of two means that its own standard error does not explain.
#pragma once

#include <cstddef>
#include <vector>

namespace aggfit {

struct Spread {
  double mean = 0;
  double sd = 0;  // sample standard deviation (n - 1); 0 for a single value
  std::size_t n = 0;
  double standard_error() const;  // sd / sqrt(n); 0 for n <= 1
};

Spread spread_of(const std::vector<double>& x);

// Pointwise spread of equally long series (curves resampled on a common grid).
std::vector<Spread> pointwise_spread(const std::vector<std::vector<double>>& series);

// sqrt(se_a^2 + se_b^2): the standard error of mean_a - mean_b (independent samples).
double difference_standard_error(const Spread& a, const Spread& b);

// Whether two ensembles agree within `tolerance`: |mean_a - mean_b| <= tolerance + 2 SE of the
// difference. With one run each (SE = 0) this is the plain |a - b| <= tolerance.
bool agree(const Spread& a, const Spread& b, double tolerance);

// The same pointwise over two curves: the largest |mean difference| - 2 SE over the grid (<= the
// tolerance: the curves agree at every point).
double largest_unexplained_difference(const std::vector<Spread>& a, const std::vector<Spread>& b);

}  // namespace aggfit
