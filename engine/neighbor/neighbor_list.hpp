// Verlet half list over a cell list, with a skin and a displacement check (Cabana, LAMMPS).
// Stored compressed: pair p joins first(p) and second(p) (storage indices) with
// id[first] < id[second], rows grouped by first. An incidence list gives, for every particle,
// its pairs sorted by the partner's ID: the fixed order in which per-pair forces are summed, so
// results are bitwise independent of thread count and storage order.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/vec3.hpp"
#include "engine/neighbor/cell_list.hpp"
#include "engine/particles/particles.hpp"

namespace aggfit {

class NeighborList {
 public:
  struct Options {
    double skin = 40e-9;     // m, > 0: extra range so the list stays valid for skin/2 of motion
    double extra_gap = 0.0;  // m, >= 0: surface gap up to which pairs interact (vdW cut-off)
    int threads = 1;         // OpenMP threads for the build, >= 1
  };

  // Lists every pair whose surface gap is below extra_gap + skin.
  void build(const Particles& p, const Options& options);
  // True once some particle moved more than skin/2 since the last build (or none was made).
  bool needs_rebuild(const Particles& p) const;

  std::size_t pair_count() const { return first_.size(); }
  std::uint32_t first(std::size_t pair) const { return first_[pair]; }
  std::uint32_t second(std::size_t pair) const { return second_[pair]; }
  // Row of particle a: pairs offsets_[a] .. offsets_[a+1]-1 have first == a.
  std::size_t row_begin(std::size_t a) const { return offsets_[a]; }
  std::size_t row_end(std::size_t a) const { return offsets_[a + 1]; }

  // Incidence of particle a, sorted by partner ID. Entry e encodes pair (e >> 1) and whether a
  // is that pair's second particle (e & 1).
  const std::uint32_t* incidence_begin(std::size_t a) const {
    return incidence_.data() + incidence_offsets_[a];
  }
  const std::uint32_t* incidence_end(std::size_t a) const {
    return incidence_.data() + incidence_offsets_[a + 1];
  }

  std::size_t builds() const { return builds_; }
  const Options& options() const { return options_; }

 private:
  Options options_;
  CellList cells_;
  std::vector<std::size_t> offsets_;
  std::vector<std::uint32_t> first_;
  std::vector<std::uint32_t> second_;
  std::vector<std::size_t> incidence_offsets_;
  std::vector<std::uint32_t> incidence_;
  std::vector<Vec3> reference_;  // positions at the last build
  std::size_t builds_ = 0;
};

}  // namespace aggfit
