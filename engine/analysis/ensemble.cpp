#include "engine/analysis/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aggfit {

double Spread::standard_error() const {
  return n > 1 ? sd / std::sqrt(static_cast<double>(n)) : 0.0;
}

Spread spread_of(const std::vector<double>& x) {
  Spread s;
  s.n = x.size();
  if (x.empty()) return s;
  for (const double v : x) s.mean += v;
  s.mean /= static_cast<double>(s.n);
  if (s.n > 1) {
    double ss = 0.0;
    for (const double v : x) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
  }
  return s;
}

std::vector<Spread> pointwise_spread(const std::vector<std::vector<double>>& series) {
  if (series.empty()) return {};
  const std::size_t m = series[0].size();
  std::vector<Spread> out(m);
  std::vector<double> column(series.size());
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t k = 0; k < series.size(); ++k) {
      if (series[k].size() != m) throw std::invalid_argument("pointwise_spread: unequal lengths");
      column[k] = series[k][i];
    }
    out[i] = spread_of(column);
  }
  return out;
}

double difference_standard_error(const Spread& a, const Spread& b) {
  return std::hypot(a.standard_error(), b.standard_error());
}

bool agree(const Spread& a, const Spread& b, double tolerance) {
  return std::fabs(a.mean - b.mean) <= tolerance + 2.0 * difference_standard_error(a, b);
}

double largest_unexplained_difference(const std::vector<Spread>& a, const std::vector<Spread>& b) {
  if (a.size() != b.size())
    throw std::invalid_argument("largest_unexplained_difference: unequal lengths");
  double worst = -INFINITY;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(
        worst, std::fabs(a[i].mean - b[i].mean) - 2.0 * difference_standard_error(a[i], b[i]));
  return a.empty() ? 0.0 : worst;
}

}  // namespace aggfit
