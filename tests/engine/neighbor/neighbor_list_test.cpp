// The Verlet half list against an O(N^2) brute force on random polydisperse configurations,
// also after particles drift within and past the skin (Cabana's neighbor-list tests).
#include "engine/neighbor/neighbor_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

#include "engine/core/random.hpp"

namespace aggfit::testing {
namespace {

using PairSet = std::set<std::pair<ParticleId, ParticleId>>;

Particles random_particles(std::size_t n, double side, std::uint64_t seed) {
  Random rng(seed);
  Particles p;
  for (std::size_t k = 0; k < n; ++k) {
    // IDs deliberately not in storage order.
    const auto id = static_cast<ParticleId>((k * 7919) % 100003);
    p.add(id, {rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0, side)},
          rng.uniform(100e-9, 300e-9), 2200);
  }
  // Ranks (the list's orientation and sort key) in yet another order: reversed storage.
  for (std::size_t k = 0; k < n; ++k) p.rank[k] = static_cast<std::uint32_t>(n - 1 - k);
  return p;
}

PairSet brute_force(const Particles& p, double reach) {
  PairSet out;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = 0; b < p.size(); ++b) {
      if (p.rank[a] >= p.rank[b]) continue;
      const double r = p.radius[a] + p.radius[b] + reach;
      if (norm2(p.position[b] - p.position[a]) < r * r) out.insert({p.id[a], p.id[b]});
    }
  return out;
}

PairSet listed(const NeighborList& nl, const Particles& p) {
  PairSet out;
  for (std::size_t q = 0; q < nl.pair_count(); ++q) {
    EXPECT_LT(p.rank[nl.first(q)], p.rank[nl.second(q)]) << "half list ordered by rank";
    out.insert({p.id[nl.first(q)], p.id[nl.second(q)]});
  }
  EXPECT_EQ(out.size(), nl.pair_count()) << "no duplicates";
  return out;
}

class NeighborListVsBruteForce : public ::testing::TestWithParam<int> {};

TEST_P(NeighborListVsBruteForce, ListsExactlyThePairsWithinRange) {
  const int threads = GetParam();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Particles p = random_particles(800, 6e-6, seed);
    NeighborList nl;
    NeighborList::Options o;
    o.skin = 50e-9;
    o.extra_gap = 10e-9;
    o.threads = threads;
    nl.build(p, o);
    EXPECT_EQ(listed(nl, p), brute_force(p, o.skin + o.extra_gap)) << "seed " << seed;
    EXPECT_FALSE(nl.needs_rebuild(p));
  }
}

TEST_P(NeighborListVsBruteForce, StaysCompleteWithinHalfSkinAndAsksForRebuildPastIt) {
  Particles p = random_particles(800, 6e-6, 9);
  NeighborList nl;
  NeighborList::Options o;
  o.skin = 60e-9;
  o.threads = GetParam();
  nl.build(p, o);
  Random rng(4);
  // Every particle moves just under skin/2 in a random direction.
  for (auto& x : p.position) {
    Vec3 d{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    x += d * (0.499 * o.skin / norm(d));
  }
  EXPECT_FALSE(nl.needs_rebuild(p));
  const PairSet have = listed(nl, p);
  for (const auto& pair : brute_force(p, o.extra_gap)) EXPECT_TRUE(have.count(pair)) << "missed";
  // One particle past skin/2 triggers a rebuild, which matches brute force again.
  p.position[17] += Vec3{0.6 * o.skin, 0, 0};
  EXPECT_TRUE(nl.needs_rebuild(p));
  nl.build(p, o);
  EXPECT_EQ(listed(nl, p), brute_force(p, o.skin + o.extra_gap));
}

TEST_P(NeighborListVsBruteForce, IncidenceListsEveryPairOnceForEachSideSortedByPartnerRank) {
  Particles p = random_particles(500, 4e-6, 5);
  NeighborList nl;
  NeighborList::Options o;
  o.threads = GetParam();
  nl.build(p, o);
  std::vector<int> seen(nl.pair_count(), 0);
  for (std::size_t a = 0; a < p.size(); ++a) {
    std::uint32_t last = 0;
    bool first = true;
    for (const std::uint32_t* e = nl.incidence_begin(a); e != nl.incidence_end(a); ++e) {
      const std::size_t q = *e >> 1;
      const bool is_second = *e & 1u;
      EXPECT_EQ(is_second ? nl.second(q) : nl.first(q), a);
      const std::uint32_t partner = p.rank[is_second ? nl.first(q) : nl.second(q)];
      if (!first) {
        EXPECT_LT(last, partner);
      }
      last = partner;
      first = false;
      seen[q] += is_second ? 10 : 1;
    }
  }
  for (int s : seen) EXPECT_EQ(s, 11);
}

TEST(CellList, ScatteredParticlesDoNotBlowUpTheGrid) {
  Particles p = random_particles(100, 1e-6, 2);
  p.position[0] = {1.0, 1.0, 1.0};  // one particle a metre away
  NeighborList nl;
  nl.build(p, {});
  EXPECT_EQ(listed(nl, p), brute_force(p, NeighborList::Options{}.skin));
}

INSTANTIATE_TEST_SUITE_P(Threads, NeighborListVsBruteForce, ::testing::Values(1, 2));

}  // namespace
}  // namespace aggfit::testing
