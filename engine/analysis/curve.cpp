#include "engine/analysis/curve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aggfit {

double integrate(const Branch& b) {
  // Signed along the branch, then its magnitude: noise or ringing in h that goes back and
  // forth cancels instead of adding up.
  double e = 0.0;
  for (std::size_t k = 1; k < b.size(); ++k)
    e += (b.h[k] - b.h[k - 1]) * 0.5 * (b.f[k] + b.f[k - 1]);
  return std::fabs(e);
}

double CurveEnergies::plastic_over_elastic() const {
  return elastic > 0.0 ? plastic / elastic : std::numeric_limits<double>::infinity();
}

CurveEnergies curve_energies(const Branch& loading, const Branch& unloading) {
  CurveEnergies e;
  e.total = integrate(loading);
  Branch u = unloading;
  for (double& f : u.f) f = std::max(f, 0.0);
  e.elastic = integrate(u);
  e.plastic = e.total - e.elastic;
  return e;
}

Breakage detect_breakage(const Branch& loading, double drop_fraction,
                         const std::vector<std::int64_t>& broken) {
  const bool counts = !broken.empty();
  Breakage b;
  double peak = -std::numeric_limits<double>::infinity();
  std::size_t at = 0;
  for (std::size_t k = 0; k < loading.size(); ++k) {
    if (loading.f[k] > peak) {
      peak = loading.f[k];
      at = k;
    }
    if (peak > 0.0 && loading.f[k] < (1.0 - drop_fraction) * peak &&
        (!counts || broken[k] > broken[at])) {
      b.found = true;
      b.force = peak;
      b.displacement = loading.h[at];
      b.index = at;
      return b;
    }
  }
  return b;
}

}  // namespace aggfit
