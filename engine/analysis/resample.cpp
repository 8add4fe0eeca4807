#include "engine/analysis/resample.hpp"

#include <algorithm>
#include <utility>

namespace aggfit {

std::vector<double> unit_grid(int n) {
  std::vector<double> g;
  for (int k = 0; k <= n; ++k) g.push_back(static_cast<double>(k) / n);
  return g;
}

std::vector<double> resample(const Branch& b, const std::vector<double>& grid, double h_scale,
                             double f_scale) {
  // Sort by h (a branch is monotonic up to ringing; ties keep recording order).
  std::vector<std::pair<double, double>> pts;
  for (std::size_t k = 0; k < b.size(); ++k) pts.push_back({b.h[k] / h_scale, b.f[k] / f_scale});
  std::stable_sort(pts.begin(), pts.end(),
                   [](const auto& a, const auto& c) { return a.first < c.first; });
  std::vector<double> out;
  for (double x : grid) {
    if (pts.empty() || x < pts.front().first || x > pts.back().first) {
      out.push_back(0.0);
      continue;
    }
    auto hi = std::lower_bound(pts.begin(), pts.end(), x,
                               [](const auto& p, double v) { return p.first < v; });
    if (hi == pts.begin()) {
      out.push_back(hi->second);
      continue;
    }
    const auto lo = hi - 1;
    const double w = hi->first > lo->first ? (x - lo->first) / (hi->first - lo->first) : 0.0;
    out.push_back(lo->second + w * (hi->second - lo->second));
  }
  return out;
}

}  // namespace aggfit
