#include "engine/packing/lattice.hpp"

#include <algorithm>
#include <cmath>

#include "engine/core/checked.hpp"

namespace aggfit {

std::vector<Vec3> lattice_ball(const LatticeOptions& o) {
  const double s = o.diameter + o.gap;  // nearest-neighbor distance
  // About 0.74 (2R/s)^3 sites: refused before a loop of (R/s)^3 iterations that cannot end.
  checked_count(0.74 * std::pow(2.0 * o.ball_radius / s, 3), 1e8, "lattice ball", "sites",
                "radius " + std::to_string(o.ball_radius) + " m");
  const double r2 = o.ball_radius * o.ball_radius;
  std::vector<Vec3> out;
  auto keep = [&](const Vec3& x) {
    if (norm2(x) <= r2) out.push_back(o.centre + x);
  };
  if (o.lattice == Lattice::kFcc) {
    const double a = s * std::sqrt(2.0);  // cubic cell edge
    const int n = static_cast<int>(std::ceil(o.ball_radius / a)) + 1;
    const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int k = -n; k <= n; ++k)
      for (int j = -n; j <= n; ++j)
        for (int i = -n; i <= n; ++i)
          for (const Vec3& b : basis) keep(Vec3{(i + b.x) * a, (j + b.y) * a, (k + b.z) * a});
  } else {
    // Triangular layers A, B, A, ... at height s sqrt(2/3); B shifted by (s/2, s/(2 sqrt 3)).
    const double dy = s * std::sqrt(3.0) / 2.0, dz = s * std::sqrt(2.0 / 3.0);
    const int n = static_cast<int>(std::ceil(o.ball_radius / std::min(dy, dz))) + 2;
    for (int k = -n; k <= n; ++k) {
      const bool b_layer = (k % 2) != 0;
      for (int j = -n; j <= n; ++j)
        for (int i = -n; i <= n; ++i) {
          double x = (i + 0.5 * (j & 1)) * s, y = j * dy;
          if (b_layer) {
            x += 0.5 * s;
            y += s / (2.0 * std::sqrt(3.0));
          }
          keep(Vec3{x, y, k * dz});
        }
    }
  }
  std::sort(out.begin(), out.end(), [](const Vec3& u, const Vec3& v) {
    if (u.z != v.z) return u.z < v.z;
    if (u.y != v.y) return u.y < v.y;
    return u.x < v.x;
  });
  return out;
}

}  // namespace aggfit
