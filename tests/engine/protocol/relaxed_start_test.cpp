// The relaxed-start cache (engine/protocol/relaxed_start.hpp): the equilibrated start does not
// depend on the bonds, so runs that differ only in N or Nsf reuse one relaxation. A reused start
// must change no result: the run from the cache is bitwise the run that relaxed by itself.
#include "engine/protocol/relaxed_start.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation.hpp"

namespace aggfit {
namespace {

Config small_random() {
  Config c;
  c.apply_override("aggregate.particle_count=80");
  c.apply_override("aggregate.seed=5");
  c.apply_override("indentation.max_displacement=15 nm");
  c.apply_override("bond.strength_factor=0.02");  // some bonds break: the bond law matters
  return c;
}

bool same_run(const IndentationResult& a, const IndentationResult& b) {
  if (a.series.size() != b.series.size()) return false;
  for (std::size_t k = 0; k < a.series.size(); ++k)
    if (std::memcmp(&a.series[k].punch_force, &b.series[k].punch_force, sizeof(double)) != 0 ||
        a.series[k].intact_bonds != b.series[k].intact_bonds)
      return false;
  return std::memcmp(&a.ledger, &b.ledger, sizeof(EnergyLedger)) == 0 &&
         a.bonds.broken_step == b.bonds.broken_step;
}

TEST(RelaxedStartCache, AnotherBondLawReusesTheStartAndGivesBitwiseTheFreshRun) {
  Config c = small_random();
  const Aggregate a = build_aggregate(c);
  clear_relaxed_start_cache();
  const IndentationResult first = run_indentation(c, a);
  c.apply_override("bond.strength_factor=0.01");
  c.apply_override("bond.stiffness_factor=0.5");
  c.apply_override("damping.local=0.2");
  const IndentationResult reused = run_indentation(c, a);
  RelaxedStartCacheStats stats = relaxed_start_cache_stats();
  EXPECT_EQ(stats.misses, 1u);
  EXPECT_EQ(stats.hits, 1u);
  clear_relaxed_start_cache();
  const IndentationResult fresh = run_indentation(c, a);
  EXPECT_EQ(relaxed_start_cache_stats().misses, 1u);
  EXPECT_TRUE(same_run(reused, fresh)) << "a cached start must not change the run";
  EXPECT_FALSE(same_run(first, fresh)) << "the bond law must reach the reused system";
  EXPECT_LT(fresh.intact_final, fresh.bonds_initial) << "bonds must break for this to mean much";
  EXPECT_EQ(reused.equilibration_steps, fresh.equilibration_steps);
}

TEST(RelaxedStartCache, WhatTheRelaxationReadsIsPartOfTheKey) {
  Config c = small_random();
  const Aggregate a = build_aggregate(c);
  clear_relaxed_start_cache();
  (void)relaxed_start(c, a);
  c.apply_override("vdw.hamaker=8e-20 J");
  (void)relaxed_start(c, a);
  c.apply_override("material.friction=0.3");
  (void)relaxed_start(c, a);
  c.apply_override("indentation.equilibrate.max_steps=150000");  // an integer of the key
  (void)relaxed_start(c, a);
  Aggregate moved = a;
  moved.position[7].x += 1e-12;
  (void)relaxed_start(c, moved);
  EXPECT_EQ(relaxed_start_cache_stats().misses, 5u);
  EXPECT_EQ(relaxed_start_cache_stats().hits, 0u);
  (void)relaxed_start(c, moved);
  EXPECT_EQ(relaxed_start_cache_stats().hits, 1u);
}

// A calibration with adaptive seeds visits up to eight aggregates in turn, candidate after
// candidate; a cache that held fewer would miss on every visit (least recently used, cycled).
TEST(RelaxedStartCache, EightSeedsVisitedInTurnAreRelaxedOnceEach) {
  Config c = small_random();
  c.apply_override("indentation.equilibrate.max_steps=400");  // the key, not the rest, matters
  std::vector<Aggregate> seeds;
  for (int k = 1; k <= 8; ++k) {
    c.apply_override("aggregate.seed=" + std::to_string(k));
    seeds.push_back(build_aggregate(c));
  }
  clear_relaxed_start_cache();
  for (int pass = 0; pass < 3; ++pass)
    for (const Aggregate& a : seeds) (void)relaxed_start(c, a);
  EXPECT_EQ(relaxed_start_cache_stats().misses, 8u);
  EXPECT_EQ(relaxed_start_cache_stats().hits, 16u);
  EXPECT_EQ(relaxed_start_cache_stats().entries, 8u);
}

// The quench (every velocity zeroed every `quench_interval` steps) stops modes nothing damps,
// but also a slow one a force drives: the 300-particle aggregate of seed 1 tips as a rigid body
// on the substrate under its vdW torque (its top particles all move at one angular velocity,
// the spin of each equal to it), and each quench stops the tipping before it gets anywhere, so
// at the default interval the relaxation reaches max_steps with the kinetic energy 1e-6 of the
// cohesive one. Without the quench local damping lets it finish and come to rest at the
// tolerance (docs/quasi-static.md, "A start that does not converge"). The default interval
// itself is the explicit one, bit for bit.
TEST(RelaxedStart, ATippingAggregateThatTheQuenchHoldsBackComesToRestWithoutIt) {
  Config c;
  c.apply_override("aggregate.particle_count=300");
  c.apply_override("aggregate.seed=1");
  c.apply_override("indentation.equilibrate.max_steps=100000");  // 200,000 by default: the same
  const Aggregate a = build_aggregate(c);
  clear_relaxed_start_cache();
  const RelaxedStart quenched = relaxed_start(c, a);
  EXPECT_FALSE(quenched.converged);
  EXPECT_EQ(quenched.steps, 100000u);
  EXPECT_GT(quenched.kinetic_ratio, 1e-8);
  c.apply_override("indentation.equilibrate.quench_interval=0");
  const RelaxedStart free = relaxed_start(c, a);
  EXPECT_TRUE(free.converged);
  EXPECT_LE(free.kinetic_ratio, 1e-14);
  EXPECT_LT(free.steps, 100000u);  // measured 79,000
  EXPECT_EQ(relaxed_start_cache_stats().misses, 2u) << "the interval is part of the key";
  Config small = small_random();
  clear_relaxed_start_cache();
  const RelaxedStart by_default = relaxed_start(small, build_aggregate(small));
  small.apply_override("indentation.equilibrate.quench_interval=2000");
  clear_relaxed_start_cache();
  const RelaxedStart explicit_2000 = relaxed_start(small, build_aggregate(small));
  EXPECT_EQ(by_default.steps, explicit_2000.steps);
  ASSERT_EQ(by_default.system.particles().size(), explicit_2000.system.particles().size());
  EXPECT_EQ(std::memcmp(by_default.system.particles().position.data(),
                        explicit_2000.system.particles().position.data(),
                        sizeof(Vec3) * by_default.system.particles().size()),
            0);
}

TEST(RelaxedStartCache, TheBondLawIsFixedOnceBondsExist) {
  Config c = small_random();
  PreparedIndentation t = prepare_indentation(c, build_aggregate(c));
  EXPECT_THROW(t.system->set_bond_law(t.system->options().bond), std::logic_error);
}

}  // namespace
}  // namespace aggfit
