#include "engine/neighbor/cell_list.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace aggfit {

void CellList::build(const std::vector<Vec3>& positions, double min_cell_size) {
  assert(min_cell_size > 0.0);
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3& x : positions) {
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  if (positions.empty()) lo = hi = Vec3{};
  lo_ = lo;
  const Vec3 extent = hi - lo;
  // Enlarge cells until the grid has at most ~2 cells per particle (and >= 1 per axis).
  const double max_cells = std::max<double>(64.0, 2.0 * static_cast<double>(positions.size()));
  size_ = min_cell_size;
  auto count = [&](double e) { return std::max(1.0, std::floor(e / size_)); };
  while (count(extent.x) * count(extent.y) * count(extent.z) > max_cells) size_ *= 1.25;
  nx_ = static_cast<int>(count(extent.x));
  ny_ = static_cast<int>(count(extent.y));
  nz_ = static_cast<int>(count(extent.z));
  // With floor(), cells are >= size_ wide; stretch them to cover the box exactly.
  const std::size_t ncell = static_cast<std::size_t>(nx_) * ny_ * nz_;
  start_.assign(ncell + 1, 0);
  members_.resize(positions.size());
  std::vector<std::uint32_t> cell(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    cell[i] = static_cast<std::uint32_t>(cell_of(positions[i]));
    ++start_[cell[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < positions.size(); ++i)
    members_[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
}

void CellList::coords_of(const Vec3& x, int& ix, int& iy, int& iz) const {
  auto coord = [&](double v, double l, int n) {
    const int c = static_cast<int>((v - l) / size_);
    return std::clamp(c, 0, n - 1);
  };
  ix = coord(x.x, lo_.x, nx_);
  iy = coord(x.y, lo_.y, ny_);
  iz = coord(x.z, lo_.z, nz_);
}

std::size_t CellList::cell_of(const Vec3& x) const {
  int ix, iy, iz;
  coords_of(x, ix, iy, iz);
  return index(ix, iy, iz);
}

}  // namespace aggfit
