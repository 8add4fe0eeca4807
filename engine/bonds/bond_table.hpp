// The bond table: every solid bond ever made, keyed by the stable IDs of its two particles
// (MUSEN), separate from contact history. Intact bonds carry their state; broken bonds keep
// when, how and where they broke for analysis. Each row has id_i < id_j. finish() sorts rows by
// (id_i, id_j); System::initialize re-sorts them into the summation order (sort_by_rank).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/bonds/solid_bond.hpp"
#include "engine/particles/particles.hpp"

namespace aggfit {

class BondTable {
 public:
  std::size_t size() const { return id_i.size(); }
  std::size_t intact_count() const { return intact_; }

  // Bonds every pair of particles whose surface gap is <= create_gap, all loads zero
  // (MODEL.md §3). Replaces the table. Returns the number of bonds made.
  std::size_t create(const Particles& p, double create_gap, std::uint64_t step);
  // Adds one bond (tests, tables); call finish() after the last one.
  void add(const Particles& p, std::size_t a, std::size_t b, std::uint64_t step);
  // Sorts rows by IDs and rebuilds the storage-index maps, the summation order and the
  // per-particle incidence.
  void finish(const Particles& p);
  // Reorders rows into the summation order (by the ranks of their ends, Particles::rank), so the
  // force pass reads bond states in sequence; then remaps. System::initialize calls it.
  void sort_by_rank(const Particles& p);
  // Refreshes storage indices after particles were re-sorted.
  void remap(const Particles& p);

  void mark_broken(std::size_t b, BondBreakMode mode, std::uint64_t step, const Vec3& where);

  // Every bond (intact or not) in the summation order: by the ranks of its ends (see
  // Particles::rank). Refreshed by remap().
  const std::vector<std::uint32_t>& order() const { return order_; }
  // Incidence of particle (storage index) a: bond indices sorted by partner rank.
  const std::uint32_t* incidence_begin(std::size_t a) const {
    return incidence_.data() + incidence_offsets_[a];
  }
  const std::uint32_t* incidence_end(std::size_t a) const {
    return incidence_.data() + incidence_offsets_[a + 1];
  }
  // Mean intact bonds per particle, 2 x intact / N.
  double coordination_number(std::size_t particles) const;

  // Columns (one entry per bond).
  std::vector<ParticleId> id_i, id_j;           // id_i < id_j
  std::vector<std::uint32_t> index_i, index_j;  // current storage indices
  std::vector<BondState> state;
  std::vector<std::uint64_t> created_step;
  std::vector<std::uint8_t> intact;
  std::vector<std::uint64_t> broken_step;  // valid when broken
  std::vector<BondBreakMode> mode;         // kIntact, or how it broke
  std::vector<Vec3> broken_at;             // contact point when it broke, m

 private:
  void reorder(const std::vector<std::size_t>& order);  // row k becomes old row order[k]
  std::size_t intact_ = 0;
  std::vector<std::size_t> incidence_offsets_;
  std::vector<std::uint32_t> incidence_;
  std::vector<std::uint32_t> order_;
};

}  // namespace aggfit
