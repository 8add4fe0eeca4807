#include "engine/packing/random_packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "engine/core/checked.hpp"
#include "engine/core/random.hpp"

namespace aggfit {

std::vector<PackedSphere> random_packing(const PackingOptions& o) {
  Random rng(o.seed);
  const Vec3 extent = o.box_max - o.box_min;
  const double rmax = 0.5 * o.diameter_max;
  const double cell = 2.0 * rmax + o.min_gap;
  // The cells of the box: refused before an allocation that cannot succeed (a box of 1 m).
  checked_count(std::max(1.0, extent.x / cell) * std::max(1.0, extent.y / cell) *
                    std::max(1.0, extent.z / cell),
                1e8, "simulate.packing.box_min, simulate.packing.box_max", "grid cells",
                "a box of more than 1e8 particle cells");
  auto ncell = [&](double e) { return std::max(1, static_cast<int>(e / cell)); };
  const int nx = ncell(extent.x), ny = ncell(extent.y), nz = ncell(extent.z);
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nx) * ny * nz);
  auto coord = [&](double v, double lo, int n) {
    return std::clamp(static_cast<int>((v - lo) / cell), 0, n - 1);
  };

  std::vector<PackedSphere> out;
  out.reserve(o.count);
  for (std::size_t k = 0; k < o.count; ++k) {
    const double r = 0.5 * rng.uniform(o.diameter_min, o.diameter_max);
    if (2 * r > extent.x || 2 * r > extent.y || 2 * r > extent.z)
      throw std::runtime_error("packing box is smaller than one particle");
    bool placed = false;
    for (std::size_t attempt = 0; attempt < o.max_attempts_per_particle && !placed; ++attempt) {
      const Vec3 x{rng.uniform(o.box_min.x + r, o.box_max.x - r),
                   rng.uniform(o.box_min.y + r, o.box_max.y - r),
                   rng.uniform(o.box_min.z + r, o.box_max.z - r)};
      const int cx = coord(x.x, o.box_min.x, nx), cy = coord(x.y, o.box_min.y, ny),
                cz = coord(x.z, o.box_min.z, nz);
      bool free = true;
      for (int z = std::max(cz - 1, 0); free && z <= std::min(cz + 1, nz - 1); ++z)
        for (int y = std::max(cy - 1, 0); free && y <= std::min(cy + 1, ny - 1); ++y)
          for (int xx = std::max(cx - 1, 0); free && xx <= std::min(cx + 1, nx - 1); ++xx)
            for (std::uint32_t b : grid[(static_cast<std::size_t>(z) * ny + y) * nx + xx]) {
              const double reach = r + out[b].radius + o.min_gap;
              if (norm2(out[b].position - x) < reach * reach) {
                free = false;
                break;
              }
            }
      if (!free) continue;
      Vec3 v;
      if (o.speed > 0.0) {
        // Uniform direction on the sphere.
        const double cz2 = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * std::numbers::pi);
        const double s = std::sqrt(1.0 - cz2 * cz2);
        v = Vec3{s * std::cos(phi), s * std::sin(phi), cz2} * o.speed;
      }
      grid[(static_cast<std::size_t>(cz) * ny + cy) * nx + cx].push_back(
          static_cast<std::uint32_t>(out.size()));
      out.push_back({x, r, v});
      placed = true;
    }
    if (!placed) {
      throw std::runtime_error("random packing: could place only " + std::to_string(out.size()) +
                               " of " + std::to_string(o.count) +
                               " particles in the box; enlarge it or lower the count");
    }
  }
  // Emit in spatial order (cells z, y, x; then insertion order) so that IDs assigned in output
  // order are spatially coherent: loops in ID order then walk memory locally.
  std::vector<std::size_t> order(out.size());
  std::vector<std::uint64_t> key(out.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    order[k] = k;
    const Vec3& x = out[k].position;
    key[k] = (static_cast<std::uint64_t>(coord(x.z, o.box_min.z, nz)) << 42) |
             (static_cast<std::uint64_t>(coord(x.y, o.box_min.y, ny)) << 21) |
             static_cast<std::uint64_t>(coord(x.x, o.box_min.x, nx));
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  std::vector<PackedSphere> sorted;
  sorted.reserve(out.size());
  for (std::size_t k : order) sorted.push_back(out[k]);
  return sorted;
}

}  // namespace aggfit
