#include "calibrate/experiment/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "engine/core/errors.hpp"

namespace aggfit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

std::vector<double> resample_measured(const Branch& b, const std::vector<double>& grid,
                                      double h_scale, double f_scale, bool unloading) {
  std::vector<std::pair<double, double>> pts;
  for (std::size_t k = 0; k < b.size(); ++k) pts.push_back({b.h[k] / h_scale, b.f[k] / f_scale});
  std::vector<double> out(grid.size(), kNaN);
  if (pts.size() < 2) return out;
  const bool lost_contact = unloading && pts.back().second <= 0.0;
  std::stable_sort(pts.begin(), pts.end(),
                   [](const auto& a, const auto& c) { return a.first < c.first; });
  const double lo = pts.front().first, hi = pts.back().first;
  const double spacing = grid.size() > 1 ? grid[1] - grid[0] : 1.0;
  for (std::size_t g = 0; g < grid.size(); ++g) {
    const double x = grid[g];
    if (x < lo) {
      if (lost_contact) out[g] = 0.0;
      continue;
    }
    if (x > hi) continue;
    const auto first = std::lower_bound(pts.begin(), pts.end(), x - spacing,
                                        [](const auto& p, double v) { return p.first < v; });
    const auto last = std::upper_bound(pts.begin(), pts.end(), x + spacing,
                                       [](double v, const auto& p) { return v < p.first; });
    double n = 0, mx = 0, my = 0;
    for (auto p = first; p != last; ++p) {
      n += 1;
      mx += p->first;
      my += p->second;
    }
    if (n >= 3) {
      mx /= n;
      my /= n;
      double sxx = 0, sxy = 0;
      for (auto p = first; p != last; ++p) {
        sxx += (p->first - mx) * (p->first - mx);
        sxy += (p->first - mx) * (p->second - my);
      }
      if (sxx > 1e-6 * spacing * spacing * n) {
        out[g] = my + sxy / sxx * (x - mx);
        continue;
      }
    }
    auto up = std::lower_bound(pts.begin(), pts.end(), x,
                               [](const auto& p, double v) { return p.first < v; });
    if (up == pts.begin()) {
      out[g] = up->second;
      continue;
    }
    const auto down = up - 1;
    const double w = up->first > down->first ? (x - down->first) / (up->first - down->first) : 0.0;
    out[g] = down->second + w * (up->second - down->second);
  }
  return out;
}

Dataset build_dataset(const std::vector<CleanedCurve>& curves, const std::vector<bool>& excluded,
                      const DatasetOptions& o) {
  Dataset ds;
  ds.normalization = o.normalization;
  for (std::size_t k = 0; k < curves.size(); ++k)
    if (!excluded[k]) ds.included.push_back(k);
  if (ds.included.empty()) throw DataFormatError("no curves left to average (all excluded)");
  double mean_h = 0, mean_f = 0;
  for (std::size_t k : ds.included) {
    mean_h += curves[k].h_max;
    mean_f += curves[k].f_max;
  }
  mean_h /= static_cast<double>(ds.included.size());
  mean_f /= static_cast<double>(ds.included.size());
  const bool fixed = o.normalization == "fixed-reference";
  ds.h_ref = fixed && o.reference_depth > 0 ? o.reference_depth : mean_h;
  ds.f_ref = fixed && o.reference_force > 0 ? o.reference_force : mean_f;
  double g_max = 1.0;
  if (fixed) {
    g_max = 0;
    for (std::size_t k : ds.included) g_max = std::max(g_max, curves[k].h_max / ds.h_ref);
  }
  for (int g = 0; g <= o.grid_intervals; ++g)
    ds.grid.push_back(g_max * static_cast<double>(g) / o.grid_intervals);

  ds.curves.resize(curves.size());
  for (std::size_t k : ds.included) {
    const CleanedCurve& c = curves[k];
    const double hs = fixed ? ds.h_ref : c.h_max, fs = fixed ? ds.f_ref : c.f_max;
    Branch up = c.loading;
    for (std::size_t j = 1; j < c.hold.size(); ++j) {
      up.h.push_back(c.hold.h[j]);
      up.f.push_back(c.hold.f[j]);
    }
    ds.curves[k].loading = resample_measured(up, ds.grid, hs, fs, false);
    ds.curves[k].unloading = resample_measured(c.unloading, ds.grid, hs, fs, true);
  }

  auto moments = [&](auto member, std::vector<double>& mean, std::vector<double>& sd,
                     std::vector<std::int64_t>& count) {
    const std::size_t G = ds.grid.size();
    mean.assign(G, kNaN);
    sd.assign(G, kNaN);
    count.assign(G, 0);
    for (std::size_t g = 0; g < G; ++g) {
      double s = 0, s2 = 0;
      std::int64_t n = 0;
      for (std::size_t k : ds.included) {
        const double v = (ds.curves[k].*member)[g];
        if (std::isnan(v)) continue;
        s += v;
        ++n;
      }
      count[g] = n;
      if (n == 0) continue;
      const double m = s / static_cast<double>(n);
      for (std::size_t k : ds.included) {
        const double v = (ds.curves[k].*member)[g];
        if (!std::isnan(v)) s2 += (v - m) * (v - m);
      }
      mean[g] = m;
      if (n > 1) sd[g] = std::sqrt(s2 / static_cast<double>(n - 1));
    }
  };
  moments(&GridCurve::loading, ds.loading, ds.loading_sd, ds.loading_count);
  moments(&GridCurve::unloading, ds.unloading, ds.unloading_sd, ds.unloading_count);

  // Energies of the mean curve (grid units; times h_ref F_ref for joules).
  Branch load, unload;
  for (std::size_t g = 0; g < ds.grid.size(); ++g) {
    if (!std::isnan(ds.loading[g])) {
      load.h.push_back(ds.grid[g]);
      load.f.push_back(ds.loading[g]);
    }
  }
  for (std::size_t g = ds.grid.size(); g-- > 0;) {
    if (!std::isnan(ds.unloading[g])) {
      unload.h.push_back(ds.grid[g]);
      unload.f.push_back(ds.unloading[g]);
    }
  }
  ds.mean_energies = curve_energies(load, unload);

  // Outliers: robust z-scores (0.6745 (x - median) / MAD) of F_max, E_el, E_pl and the curve's
  // rms distance from the median curve.
  ds.outliers.resize(curves.size());
  if (ds.included.size() >= 3) {
    std::vector<double> median_curve;
    for (std::size_t g = 0; g < ds.grid.size(); ++g) {
      for (auto member : {&GridCurve::loading, &GridCurve::unloading}) {
        std::vector<double> v;
        for (std::size_t k : ds.included)
          if (!std::isnan((ds.curves[k].*member)[g])) v.push_back((ds.curves[k].*member)[g]);
        median_curve.push_back(v.empty() ? kNaN : median(v));
      }
    }
    auto shape = [&](std::size_t k) {
      double s = 0;
      int n = 0;
      for (std::size_t g = 0; g < ds.grid.size(); ++g) {
        const double a = ds.curves[k].loading[g], b = ds.curves[k].unloading[g];
        if (!std::isnan(a) && !std::isnan(median_curve[2 * g])) {
          s += (a - median_curve[2 * g]) * (a - median_curve[2 * g]);
          ++n;
        }
        if (!std::isnan(b) && !std::isnan(median_curve[2 * g + 1])) {
          s += (b - median_curve[2 * g + 1]) * (b - median_curve[2 * g + 1]);
          ++n;
        }
      }
      return n ? std::sqrt(s / n) : 0.0;
    };
    struct Feature {
      const char* name;
      const char* unit;
      double (*get)(const CleanedCurve&);
    };
    const Feature features[] = {
        {"F_max", "N", [](const CleanedCurve& c) { return c.f_max; }},
        {"E_el", "J", [](const CleanedCurve& c) { return c.energies.elastic; }},
        {"E_pl", "J", [](const CleanedCurve& c) { return c.energies.plastic; }},
    };
    auto test = [&](const std::vector<double>& x, const std::string& name, const std::string& unit,
                    bool one_sided) {
      const double med = median(x);
      std::vector<double> dev;
      for (double v : x) dev.push_back(std::fabs(v - med));
      const double mad = median(dev);
      if (!(mad > 0)) return;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double z = 0.6745 * (x[i] - med) / mad;
        if ((one_sided ? z : std::fabs(z)) > o.outlier_limit)
          ds.outliers[ds.included[i]].push_back(name + " = " + fmt(x[i]) + unit + " is " +
                                                fmt(std::fabs(z)) + " robust SDs from the median " +
                                                fmt(med) + unit);
      }
    };
    for (const Feature& f : features) {
      std::vector<double> x;
      for (std::size_t k : ds.included) x.push_back(f.get(curves[k]));
      test(x, f.name, std::string(" ") + f.unit, false);
    }
    std::vector<double> x;
    for (std::size_t k : ds.included) x.push_back(shape(k));
    test(x, "rms distance from the median normalized curve", "", true);
  }
  return ds;
}

}  // namespace aggfit
