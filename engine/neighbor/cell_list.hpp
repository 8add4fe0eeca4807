// Uniform binning of particle centres into cubic cells (counting sort), rebuilt with the
// neighbor list. Cells are at least `min_cell_size` wide so that every pair within that range
// lies in the same or an adjacent cell.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/vec3.hpp"

namespace aggfit {

class CellList {
 public:
  // Bins `positions`. The grid covers their bounding box; its cell count is capped near the
  // particle count so that scattered particles cannot blow up memory.
  void build(const std::vector<Vec3>& positions, double min_cell_size);

  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }
  int cells_z() const { return nz_; }
  std::size_t cell_of(const Vec3& x) const;
  void coords_of(const Vec3& x, int& ix, int& iy, int& iz) const;
  std::size_t index(int ix, int iy, int iz) const {
    return (static_cast<std::size_t>(iz) * ny_ + iy) * nx_ + ix;
  }
  // Storage indices of the particles in cell c.
  const std::uint32_t* begin(std::size_t c) const { return members_.data() + start_[c]; }
  const std::uint32_t* end(std::size_t c) const { return members_.data() + start_[c + 1]; }

 private:
  Vec3 lo_;
  double size_ = 1.0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> members_;
};

}  // namespace aggfit
