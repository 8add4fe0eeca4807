// The pieces a test breaks an aggregate into (docs/decisions.md 68): the clusters of particles
// joined by intact bonds, a particle without one a piece of its own. n/n0 (MODEL.md §10) counts
// bonds; this counts what they hold together, and where each piece went: the lateral shift of
// its mass centre over the test tells fragments pushed out from under the punch (part of the
// mass moved, the rest stayed) from an aggregate that slid or rolled as a whole (one piece
// holding nearly all the mass moved).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/core/vec3.hpp"

namespace aggfit {

struct Fragment {
  std::size_t particles = 0;
  double mass_share = 0;  // of the aggregate's mass
  Vec3 shift;             // displacement of its mass centre over the test, m
  double lateral_shift() const;
};

struct Fragments {
  // Largest mass first (ties: the piece whose smallest particle ID is smaller first).
  std::vector<Fragment> pieces;
  std::size_t initial_count = 0;  // pieces of the bond network before the test (all intact)
  std::size_t count() const { return pieces.size(); }
  double largest_share() const { return pieces.empty() ? 0.0 : pieces.front().mass_share; }
  // Mass share of the pieces whose mass centre moved sideways by more than `distance`.
  double moved_share(double distance) const;
};

// Every array in one order (particle by particle, e.g. by ID); `bond_i`, `bond_j` index into
// it, `intact` flags the bonds that hold at the end. `start` and `end` are the positions before
// and after the test.
Fragments find_fragments(const std::vector<double>& mass, const std::vector<Vec3>& start,
                         const std::vector<Vec3>& end, const std::vector<std::uint32_t>& bond_i,
                         const std::vector<std::uint32_t>& bond_j,
                         const std::vector<std::uint8_t>& intact);

}  // namespace aggfit
