#include "calibrate/sweep/sensitivity.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/random.hpp"

namespace aggfit {

Design morris_trajectories(int r, int dims, int levels, std::uint64_t seed) {
  Random rng(seed);
  const double delta = levels / (2.0 * (levels - 1));
  Design out;
  for (int t = 0; t < r; ++t) {
    // Base point on the levels that leave room for +delta.
    std::vector<double> x(static_cast<std::size_t>(dims));
    const int room = levels / 2;  // levels 0 .. p/2 - 1 can step up by delta
    for (auto& v : x) v = std::floor(rng.uniform() * room) / (levels - 1);
    std::vector<int> order(static_cast<std::size_t>(dims));
    for (int k = 0; k < dims; ++k) order[static_cast<std::size_t>(k)] = k;
    for (int k = dims - 1; k > 0; --k)
      std::swap(
          order[static_cast<std::size_t>(k)],
          order[static_cast<std::size_t>(std::min(k, static_cast<int>(rng.uniform() * (k + 1))))]);
    std::vector<double> sign(static_cast<std::size_t>(dims));
    for (auto& s : sign) s = rng.uniform() < 0.5 ? 1.0 : -1.0;
    // Start at x (or x + delta where the step goes down), then move each coordinate once.
    for (int k = 0; k < dims; ++k)
      if (sign[static_cast<std::size_t>(k)] < 0) x[static_cast<std::size_t>(k)] += delta;
    out.push_back(x);
    for (int k : order) {
      x[static_cast<std::size_t>(k)] += sign[static_cast<std::size_t>(k)] * delta;
      out.push_back(x);
    }
  }
  return out;
}

MorrisIndices morris_indices(const Design& points, const std::vector<double>& y, int dims) {
  MorrisIndices m;
  const auto d = static_cast<std::size_t>(dims);
  std::vector<std::vector<double>> effects(d);
  for (std::size_t start = 0; start + d < points.size() + 0 && start + d < y.size() + 0;
       start += d + 1) {
    for (std::size_t s = 0; s < d; ++s) {
      const auto& a = points[start + s];
      const auto& b = points[start + s + 1];
      std::size_t k = 0;
      while (k < d && a[k] == b[k]) ++k;
      if (k == d) continue;
      effects[k].push_back((y[start + s + 1] - y[start + s]) / (b[k] - a[k]));
    }
  }
  for (std::size_t k = 0; k < d; ++k) {
    const auto& e = effects[k];
    double mu = 0, mu_star = 0;
    for (double v : e) mu += v, mu_star += std::fabs(v);
    const double n = static_cast<double>(std::max<std::size_t>(1, e.size()));
    mu /= n;
    mu_star /= n;
    double var = 0;
    for (double v : e) var += (v - mu) * (v - mu);
    m.mu.push_back(mu);
    m.mu_star.push_back(mu_star);
    m.sigma.push_back(e.size() > 1 ? std::sqrt(var / static_cast<double>(e.size() - 1)) : 0.0);
  }
  return m;
}

Design saltelli_points(int n, int dims) {
  const Design s = sobol(n, 2 * dims, 1);
  Design out;
  const auto d = static_cast<std::size_t>(dims);
  for (const auto& row : s)
    out.push_back(std::vector<double>(row.begin(), row.begin() + static_cast<long>(d)));
  for (const auto& row : s)
    out.push_back(std::vector<double>(row.begin() + static_cast<long>(d), row.end()));
  for (std::size_t i = 0; i < d; ++i)
    for (const auto& row : s) {
      std::vector<double> ab(row.begin(), row.begin() + static_cast<long>(d));
      ab[i] = row[d + i];
      out.push_back(ab);
    }
  return out;
}

namespace {

void jansen(const std::vector<double>& y, std::size_t n, std::size_t d,
            const std::vector<std::size_t>& rows, std::vector<double>* first,
            std::vector<double>* total) {
  double mean = 0;
  for (std::size_t j : rows) mean += y[j] + y[n + j];
  mean /= 2.0 * static_cast<double>(rows.size());
  double var = 0;
  for (std::size_t j : rows)
    var += (y[j] - mean) * (y[j] - mean) + (y[n + j] - mean) * (y[n + j] - mean);
  var /= 2.0 * static_cast<double>(rows.size()) - 1.0;
  first->assign(d, 0.0);
  total->assign(d, 0.0);
  if (!(var > 0)) return;
  for (std::size_t i = 0; i < d; ++i) {
    double s1 = 0, st = 0;
    for (std::size_t j : rows) {
      const double a = y[j], b = y[n + j], ab = y[(2 + i) * n + j];
      s1 += (b - ab) * (b - ab);
      st += (a - ab) * (a - ab);
    }
    const double m = static_cast<double>(rows.size());
    (*first)[i] = (var - 0.5 * s1 / m) / var;
    (*total)[i] = 0.5 * st / m / var;
  }
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

SobolIndices sobol_indices(const std::vector<double>& y, int n, int dims, int bootstrap,
                           std::uint64_t seed) {
  SobolIndices s;
  const auto N = static_cast<std::size_t>(n), d = static_cast<std::size_t>(dims);
  std::vector<std::size_t> rows(N);
  for (std::size_t j = 0; j < N; ++j) rows[j] = j;
  jansen(y, N, d, rows, &s.first, &s.total);
  Random rng(seed);
  std::vector<std::vector<double>> bf(d), bt(d);
  for (int b = 0; b < bootstrap; ++b) {
    for (auto& r : rows)
      r = std::min(N - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(N)));
    std::vector<double> f, t;
    jansen(y, N, d, rows, &f, &t);
    for (std::size_t i = 0; i < d; ++i) bf[i].push_back(f[i]), bt[i].push_back(t[i]);
  }
  for (std::size_t i = 0; i < d; ++i) {
    const bool have = !bf[i].empty();
    s.first_low.push_back(have ? percentile(bf[i], 0.025) : s.first[i]);
    s.first_high.push_back(have ? percentile(bf[i], 0.975) : s.first[i]);
    s.total_low.push_back(have ? percentile(bt[i], 0.025) : s.total[i]);
    s.total_high.push_back(have ? percentile(bt[i], 0.975) : s.total[i]);
  }
  return s;
}

}  // namespace aggfit
