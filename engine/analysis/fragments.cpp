#include "engine/analysis/fragments.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

namespace aggfit {
namespace {

// Union–find over the particles with path halving; a join keeps the smaller root, so each root
// is its piece's smallest index and the pieces come out the same whatever the bond order.
class Pieces {
 public:
  explicit Pieces(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::uint32_t root(std::uint32_t a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = root(a);
    b = root(b);
    if (a < b) std::swap(a, b);
    parent_[a] = b;  // the smaller index stays the root
  }
  std::size_t count() {
    std::size_t c = 0;
    for (std::uint32_t a = 0; a < parent_.size(); ++a) c += root(a) == a;
    return c;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace

double Fragment::lateral_shift() const { return std::hypot(shift.x, shift.y); }

double Fragments::moved_share(double distance) const {
  double share = 0.0;
  for (const Fragment& f : pieces)
    if (f.lateral_shift() > distance) share += f.mass_share;
  return share;
}

Fragments find_fragments(const std::vector<double>& mass, const std::vector<Vec3>& start,
                         const std::vector<Vec3>& end, const std::vector<std::uint32_t>& bond_i,
                         const std::vector<std::uint32_t>& bond_j,
                         const std::vector<std::uint8_t>& intact) {
  const std::size_t n = mass.size();
  assert(start.size() == n && end.size() == n);
  assert(bond_i.size() == bond_j.size() && intact.size() == bond_i.size());
  Fragments out;
  Pieces all(n), held(n);
  for (std::size_t b = 0; b < bond_i.size(); ++b) {
    all.join(bond_i[b], bond_j[b]);
    if (intact[b]) held.join(bond_i[b], bond_j[b]);
  }
  out.initial_count = all.count();

  // Per root: particles, mass and mass-weighted displacement, summed in particle order.
  std::vector<Fragment> by_root(n);
  std::vector<double> piece_mass(n, 0.0);
  double total = 0.0;
  for (std::uint32_t a = 0; a < n; ++a) {
    const std::uint32_t r = held.root(a);
    Fragment& f = by_root[r];
    ++f.particles;
    piece_mass[r] += mass[a];
    f.shift += mass[a] * (end[a] - start[a]);
    total += mass[a];
  }
  std::vector<std::uint32_t> roots;
  for (std::uint32_t a = 0; a < n; ++a)
    if (by_root[a].particles > 0) roots.push_back(a);
  std::stable_sort(roots.begin(), roots.end(), [&](std::uint32_t a, std::uint32_t b) {
    return piece_mass[a] > piece_mass[b];  // ties keep the smaller root first
  });
  for (const std::uint32_t r : roots) {
    Fragment f = by_root[r];
    f.shift *= 1.0 / piece_mass[r];
    f.mass_share = piece_mass[r] / total;
    out.pieces.push_back(f);
  }
  return out;
}

}  // namespace aggfit
