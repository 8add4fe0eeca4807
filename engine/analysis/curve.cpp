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

double integrate_positive(const Branch& b) {
  // As integrate(), of max(f, 0): a segment that crosses zero counts up to the crossing,
  // interpolated linearly (clamping the samples instead would count a segment from f0 > 0 to
  // f1 < 0 as if f fell to zero only at its end).
  double e = 0.0;
  for (std::size_t k = 1; k < b.size(); ++k) {
    const double f0 = b.f[k - 1], f1 = b.f[k], dh = b.h[k] - b.h[k - 1];
    if (f0 >= 0.0 && f1 >= 0.0) {
      e += dh * 0.5 * (f0 + f1);
    } else if (f0 > 0.0 || f1 > 0.0) {
      const double up = std::max(f0, f1);  // the positive end, and the share of dh it holds
      e += dh * 0.5 * up * (up / (std::fabs(f0) + std::fabs(f1)));
    }
  }
  return std::fabs(e);
}

CurveEnergies curve_energies(const Branch& loading, const Branch& unloading) {
  CurveEnergies e;
  e.total = integrate(loading);
  e.elastic = integrate_positive(unloading);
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
