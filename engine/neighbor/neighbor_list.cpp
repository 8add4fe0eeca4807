#include "engine/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cassert>

#include "engine/core/parallel.hpp"

namespace aggfit {
namespace {

// Visits every particle b in the 27 cells around a's cell that forms a listed pair with a.
template <typename Visit>
void for_each_candidate(const Particles& p, const CellList& cells, std::size_t a, double reach,
                        Visit&& visit) {
  int cx, cy, cz;
  cells.coords_of(p.position[a], cx, cy, cz);
  const Vec3 xa = p.position[a];
  const double ra = p.radius[a];
  const std::uint32_t rank_a = p.rank[a];
  for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, cells.cells_z() - 1); ++z) {
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, cells.cells_y() - 1); ++y) {
      for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, cells.cells_x() - 1); ++x) {
        const std::size_t c = cells.index(x, y, z);
        for (const std::uint32_t* it = cells.begin(c); it != cells.end(c); ++it) {
          const std::uint32_t b = *it;
          if (p.rank[b] <= rank_a) continue;
          const double range = ra + p.radius[b] + reach;
          if (norm2(p.position[b] - xa) < range * range) visit(b);
        }
      }
    }
  }
}

}  // namespace

void NeighborList::build(const Particles& p, const Options& options) {
  assert(options.skin > 0.0 && options.extra_gap >= 0.0);
  options_ = options;
  const std::size_t n = p.size();
  const double reach = options.extra_gap + options.skin;
  cells_.build(p.position, 2.0 * p.max_radius() + reach);

  // Pass 1: row lengths. Pass 2: fill rows, sorted by partner rank.
  offsets_.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 64) num_threads(options.threads)
  for (std::size_t a = 0; a < n; ++a) {
    std::size_t count = 0;
    for_each_candidate(p, cells_, a, reach, [&](std::uint32_t) { ++count; });
    offsets_[a + 1] = count;
  }
  for (std::size_t a = 0; a < n; ++a) offsets_[a + 1] += offsets_[a];
  const std::size_t pairs = offsets_[n];
  first_.resize(pairs);
  second_.resize(pairs);
#pragma omp parallel for schedule(dynamic, 64) num_threads(options.threads)
  for (std::size_t a = 0; a < n; ++a) {
    std::size_t k = offsets_[a];
    for_each_candidate(p, cells_, a, reach, [&](std::uint32_t b) {
      first_[k] = static_cast<std::uint32_t>(a);
      second_[k++] = b;
    });
    std::sort(second_.begin() + offsets_[a], second_.begin() + offsets_[a + 1],
              [&](std::uint32_t u, std::uint32_t v) { return p.rank[u] < p.rank[v]; });
  }

  // Incidence: each particle's pairs, sorted by partner rank.
  incidence_offsets_.assign(n + 1, 0);
  for (std::size_t q = 0; q < pairs; ++q) {
    ++incidence_offsets_[first_[q] + 1];
    ++incidence_offsets_[second_[q] + 1];
  }
  for (std::size_t a = 0; a < n; ++a) incidence_offsets_[a + 1] += incidence_offsets_[a];
  incidence_.resize(2 * pairs);
  std::vector<std::size_t> fill(incidence_offsets_.begin(), incidence_offsets_.end() - 1);
  for (std::size_t q = 0; q < pairs; ++q) {
    incidence_[fill[first_[q]]++] = static_cast<std::uint32_t>(q << 1);
    incidence_[fill[second_[q]]++] = static_cast<std::uint32_t>((q << 1) | 1u);
  }
  auto partner = [&](std::uint32_t e) {
    const std::size_t q = e >> 1;
    return p.rank[(e & 1u) ? first_[q] : second_[q]];
  };
#pragma omp parallel for schedule(dynamic, 64) num_threads(options.threads)
  for (std::size_t a = 0; a < n; ++a) {
    std::sort(incidence_.begin() + incidence_offsets_[a],
              incidence_.begin() + incidence_offsets_[a + 1],
              [&](std::uint32_t u, std::uint32_t v) { return partner(u) < partner(v); });
  }
  reference_ = p.position;
  ++builds_;
}

bool NeighborList::needs_rebuild(const Particles& p) const {
  if (reference_.size() != p.size()) return true;
  const double limit2 = 0.25 * options_.skin * options_.skin;
  // Non-finite positions also force a rebuild; the system reports them as divergence.
  return parallel_any(p.size(), options_.threads, [&](std::size_t a) {
    return !(norm2(p.position[a] - reference_[a]) <= limit2);
  });
}

}  // namespace aggfit
