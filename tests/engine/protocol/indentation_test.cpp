// Aggregates and the indentation protocol (MODEL.md §8–§10): lattice balls against exact
// porosity and coordination, reproducible random aggregates, a small aggregate indented with
// strong and with weak bonds, the energy budget, and the similarity transform of §7.
#include "engine/protocol/indentation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "engine/analysis/structure.hpp"
#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/relaxed_start.hpp"

namespace aggfit {
namespace {

Config small_fcc(int count) {
  Config c;
  c.apply_override("aggregate.structure=fcc");
  c.apply_override("aggregate.particle_count=" + std::to_string(count));
  return c;
}

TEST(Aggregates, FccBallHasTheLatticePorosityAndTwelveBondsInside) {
  // FCC packing fraction pi / sqrt(18) = 0.7405: porosity 0.2595 in the bulk; the probe sphere
  // (0.75 R) cuts particles at its rim, hence the issue's +-0.01.
  const Config c = small_fcc(3300);
  const Aggregate a = build_aggregate(c);
  const AggregateStructure s = measure_structure(a.position, a.radius, 4e-9);
  EXPECT_EQ(s.particle_count, 3300u);
  EXPECT_NEAR(s.porosity, 1.0 - M_PI / std::sqrt(18.0), 0.01);
  EXPECT_GT(s.diameter, 6.5e-6);
  EXPECT_LT(s.diameter, 7.5e-6);
  // Every bulk site has 12 neighbors: 2 x bonds / N approaches 12 minus the surface deficit.
  EXPECT_GT(s.coordination_number, 10.5);
  EXPECT_LT(s.coordination_number, 12.0);
}

TEST(Aggregates, VacanciesRaisePorosityAtTheSameCount) {
  Config c = small_fcc(1000);
  c.apply_override("aggregate.vacancy_fraction=0.1");
  const Aggregate a = build_aggregate(c);
  const AggregateStructure s = measure_structure(a.position, a.radius, 4e-9);
  EXPECT_EQ(s.particle_count, 1000u);
  EXPECT_NEAR(s.porosity, 1.0 - 0.9 * M_PI / std::sqrt(18.0), 0.03);
}

TEST(Aggregates, RandomAggregateIsReproducibleBitForBit) {
  Config c;
  c.apply_override("aggregate.particle_count=60");
  const Aggregate a = build_aggregate(c), b = build_aggregate(c);
  ASSERT_EQ(a.size(), 60u);
  EXPECT_EQ(0, std::memcmp(a.position.data(), b.position.data(), 60 * sizeof(Vec3)));
  const AggregateStructure s = measure_structure(a.position, a.radius, 4e-9);
  EXPECT_GT(s.coordination_number, 3.0) << "a connected, compact cluster";
  c.apply_override("aggregate.seed=2");
  EXPECT_NE(0,
            std::memcmp(a.position.data(), build_aggregate(c).position.data(), 60 * sizeof(Vec3)));
}

Config indent_config(double strength) {
  Config c = small_fcc(200);
  c.apply_override("indentation.max_displacement=60 nm");
  c.apply_override("bond.strength_factor=" + std::to_string(strength));
  return c;
}

TEST(Indentation, StrongBondsHoldAndUnloadSteeperWeakBondsBreakAndDissipateMore) {
  const Config strong_c = indent_config(100.0), weak_c = indent_config(0.01);
  const IndentationResult strong = run_indentation(strong_c, build_aggregate(strong_c));
  const IndentationResult weak = run_indentation(weak_c, build_aggregate(weak_c));
  EXPECT_EQ(strong.intact_final, strong.bonds_initial) << "no bond breaks";
  EXPECT_FALSE(strong.breakage.found);
  EXPECT_GT(strong.energies.elastic, 0.0);
  EXPECT_LT(strong.energies.elastic, strong.energies.total) << "unloading runs below loading";
  EXPECT_LT(weak.intact_final, weak.bonds_initial) << "weak bonds break";
  EXPECT_GT(weak.energies.plastic_over_elastic(), strong.energies.plastic_over_elastic());
  // MODEL.md §6: the budget closes to 1 % of the punch work, with breakage, friction, damping.
  for (const IndentationResult* r : {&strong, &weak}) {
    EXPECT_LT(r->energy_balance_error, 0.01);
    EXPECT_GT(r->ledger.friction + r->ledger.contact_damping, 0.0);
  }
  EXPECT_GT(weak.ledger.bond_breakage, 0.0);
  EXPECT_NEAR(strong.max_displacement, 60e-9, 1e-11);
  // The pieces the bonds hold together: the FCC ball is one before the test; strong bonds keep
  // it so, weak ones leave more; every particle is in one piece, the shares add up to 1.
  EXPECT_EQ(strong.fragments.initial_count, 1u);
  EXPECT_EQ(strong.fragments.count(), 1u);
  EXPECT_GT(weak.fragments.count(), 1u);
  for (const IndentationResult* r : {&strong, &weak}) {
    std::size_t particles = 0;
    double share = 0.0;
    for (const Fragment& f : r->fragments.pieces) {
      particles += f.particles;
      share += f.mass_share;
    }
    EXPECT_EQ(particles, r->structure.particle_count);
    EXPECT_NEAR(share, 1.0, 1e-12);
  }
}

TEST(Indentation, BitwiseTheSameAtOneAndTwoThreads) {
  // Weak bonds, so bonds break, contacts slide and vdW acts: the curve, the budget and the
  // bond table are bitwise equal whatever the thread count.
  Config c = indent_config(0.05);
  c.apply_override("indentation.max_displacement=30 nm");
  const Aggregate a = build_aggregate(c);
  const IndentationResult one = run_indentation(c, a);
  c.apply_override("parallel.threads=2");
  clear_relaxed_start_cache();  // the relaxation too runs at two threads
  const IndentationResult two = run_indentation(c, a);
  ASSERT_EQ(one.series.size(), two.series.size());
  for (std::size_t k = 0; k < one.series.size(); ++k) {
    EXPECT_EQ(0,
              std::memcmp(&one.series[k].punch_force, &two.series[k].punch_force, sizeof(double)));
    EXPECT_EQ(one.series[k].intact_bonds, two.series[k].intact_bonds);
  }
  EXPECT_EQ(0, std::memcmp(&one.ledger, &two.ledger, sizeof(EnergyLedger)));
  EXPECT_EQ(one.bonds.broken_step, two.bonds.broken_step);
  EXPECT_LT(one.intact_final, one.bonds_initial) << "bonds must break for this to mean much";
}

// Largest difference of the normalized curves (F/F_max and h/h_max) and of Ep/Eel between an
// unscaled run and one scaled by s.
// The curve is compared sample by sample when both runs took the same samples, else (the
// force-triggered samples of decision 51 can move with rounding) on the 201-point grid.
struct Similarity {
  double curve = 0, ratio = 0, force = 0;
  std::size_t intact_plain = 0, intact_scaled = 0, bonds = 0;
  bool same_samples = false;
};
Similarity compare_scaled(double s, bool ramp = false, bool breaking = false) {
  Config c = indent_config(100.0);
  c.apply_override("indentation.max_displacement=20 nm");
  if (breaking) {
    // MODEL.md §7: a random aggregate (unbonded pairs inside the vdW cut-off), the walls' vdW
    // (on by default), the equilibrated start, holds and bond breakage.
    c.apply_override("aggregate.structure=random");
    c.apply_override("aggregate.particle_count=120");
    c.apply_override("aggregate.seed=3");
    c.apply_override("bond.strength_factor=3");
    c.apply_override("indentation.max_displacement=40 nm");
    c.apply_override("indentation.speed=0.5 m/s");
  }
  if (!ramp) c.apply_override("indentation.ramp=0 nm");  // 3x fewer steps for rounding to grow in
  const Aggregate a = build_aggregate(c);
  const IndentationResult plain = run_indentation(c, a);
  c.set_number("similarity.scale", s);
  const IndentationResult scaled = run_indentation(c, a);
  Similarity out;
  out.same_samples = plain.series.size() == scaled.series.size();
  if (out.same_samples) {
    for (std::size_t k = 0; k < plain.series.size(); ++k) {
      out.curve = std::max(out.curve, std::fabs(plain.series[k].punch_force / plain.max_force -
                                                scaled.series[k].punch_force / scaled.max_force));
      out.curve = std::max(
          out.curve, std::fabs(plain.series[k].h - scaled.series[k].h) / plain.max_displacement);
    }
  } else {
    const std::vector<double> p = normalized_curve(plain), q = normalized_curve(scaled);
    for (std::size_t g = 0; g < p.size(); ++g)
      out.curve = std::max(out.curve, std::fabs(p[g] - q[g]));
  }
  const double r = plain.energies.plastic_over_elastic();
  out.ratio = std::fabs(scaled.energies.plastic_over_elastic() - r) / r;
  out.force = std::fabs(scaled.max_force - plain.max_force) / plain.max_force;
  out.intact_plain = plain.intact_final;
  out.intact_scaled = scaled.intact_final;
  out.bonds = plain.bonds_initial;
  return out;
}

TEST(Indentation, SimilarityTransformLeavesDimensionlessResultsUnchanged) {
  // MODEL.md §7: lengths x s, forces x s^3; results come back in physical units, so a scaled
  // and an unscaled run agree. With s = 4^10 (about 1e6) every scale factor is a power of two,
  // the arithmetic is the same up to exponents and the runs agree to 1e-9 (observed: 0).
  const Similarity exact = compare_scaled(1048576.0);
  EXPECT_TRUE(exact.same_samples);
  EXPECT_LT(exact.curve, 1e-9);
  EXPECT_LT(exact.ratio, 1e-9);
  EXPECT_LT(exact.force, 1e-9);
  EXPECT_EQ(exact.intact_plain, exact.intact_scaled);
}

TEST(Indentation, SimilarityHoldsWithVdwBetweenUnbondedPairsWallVdwAndBreakage) {
  // The same with everything that scales in more than one way: vdW between unbonded pairs
  // within the cut-off and with both walls (A_H x s^4 against lengths x s), the equilibrated
  // start and holds (kinetic energies against the cohesive energy and the work), bonds that
  // break (strengths x s), the speed ramp. s = 4^10: agreement to 1e-9 (observed: 0).
  const Similarity exact = compare_scaled(1048576.0, true, true);
  EXPECT_TRUE(exact.same_samples);
  EXPECT_LT(exact.curve, 1e-9);
  EXPECT_LT(exact.ratio, 1e-9);
  EXPECT_LT(exact.force, 1e-9);
  EXPECT_EQ(exact.intact_plain, exact.intact_scaled);
  EXPECT_LT(exact.intact_plain, exact.bonds) << "bonds must break for this to mean much";
}

TEST(Indentation, SimilarityTransformScalesTheSpeedRampToo) {
  // The ramp is a length: scaled by s like every length (it once was not, and a scaled run then
  // met the aggregate at full speed). With s = 4^10 the runs agree exactly again.
  const Similarity exact = compare_scaled(1048576.0, true);
  EXPECT_TRUE(exact.same_samples);
  EXPECT_LT(exact.curve, 1e-9);
  EXPECT_LT(exact.ratio, 1e-9);
  EXPECT_EQ(exact.intact_plain, exact.intact_scaled);
}

TEST(Indentation, SimilarityFactorsFollowEachKeysDimension) {
  // MODEL.md §7: lengths and stresses x s, energies (A_H) x s^4, times and speeds x sqrt(s),
  // rates / sqrt(s); density, accelerations and dimensionless keys unchanged. s = 16: exact.
  const Config c;
  const Config k = similarity_scaled(c, 16.0);
  EXPECT_EQ(k.number("indentation.ramp"), 16.0 * c.number("indentation.ramp"));
  EXPECT_EQ(k.number("bond.radius"), 16.0 * c.number("bond.radius"));
  EXPECT_EQ(k.number("material.shear_modulus"), 16.0 * c.number("material.shear_modulus"));
  EXPECT_EQ(k.number("vdw.hamaker"), 65536.0 * c.number("vdw.hamaker"));
  EXPECT_EQ(k.number("indentation.speed"), 4.0 * c.number("indentation.speed"));
  EXPECT_EQ(k.number("aggregate.damping"), c.number("aggregate.damping") / 4.0);
  EXPECT_EQ(k.number("material.density"), c.number("material.density"));
  EXPECT_EQ(k.number("bond.strength_factor"), c.number("bond.strength_factor"));
  EXPECT_EQ(k.number("similarity.scale"), 1.0);
  for (const auto& [key, node] : model_numbers(engine_schema()))
    EXPECT_FALSE(engine_schema().child(key.substr(0, key.find('.')))->study) << key;
}

TEST(Indentation, DensityScalingIsTheSameTestOnASlowerClock) {
  // MODEL.md §6a: density scaling is a lever on the time scale. Density x m with every time x
  // sqrt(m) (speeds, rates / sqrt(m), gravity / m) and lengths kept is an exact similarity: the
  // time step (Rayleigh, ~ sqrt(rho)) and every time grow by sqrt(m), m a and every force keep
  // their values. So it must give the same steps, samples, forces and bonds broken, on a clock
  // sqrt(m) slower, with everything that could break it on: vdW between unbonded pairs and with
  // both walls, the equilibrated start, holds (their drag and max_hold), the inertial-number
  // governor (rho in I), gravity (a vector key) and bonds that break. With
  // m = 4^5 every factor is a power of two and the arithmetic is the same up to exponents, so
  // the runs agree to 1e-12 of F_max (observed: 0); a time constant left out of the transform
  // (a key declared dimensionless, a constant in the code) would move the holds and the curve.
  Config c = indent_config(3.0);
  c.apply_override("aggregate.structure=random");
  c.apply_override("aggregate.particle_count=120");
  c.apply_override("aggregate.seed=3");
  c.apply_override("indentation.max_displacement=40 nm");
  c.apply_override("indentation.speed=0.5 m/s");
  c.apply_override("gravity=[0, 0, -9.81 m/s^2]");  // 1e-7 of a contact's load: chaos amplifies it
  const Aggregate a = build_aggregate(c);
  const IndentationResult plain = run_indentation(c, a);
  const double m = 1024.0, clock = 32.0;  // sqrt(m)
  const Config heavy = density_time_scaled(c, m);
  EXPECT_EQ(heavy.number("material.density"), m * c.number("material.density"));
  EXPECT_EQ(heavy.number("indentation.speed"), c.number("indentation.speed") / clock);
  EXPECT_EQ(heavy.number("indentation.quasi_static.max_hold"),
            clock * c.number("indentation.quasi_static.max_hold"));
  EXPECT_EQ(heavy.vector3("gravity").z, c.vector3("gravity").z / m);
  EXPECT_EQ(heavy.number("material.shear_modulus"), c.number("material.shear_modulus"));
  EXPECT_EQ(heavy.number("vdw.hamaker"), c.number("vdw.hamaker"));
  EXPECT_EQ(heavy.number("indentation.ramp"), c.number("indentation.ramp"));
  const IndentationResult slow = run_indentation(heavy, a);

  EXPECT_EQ(slow.time_step, clock * plain.time_step);
  EXPECT_EQ(slow.equilibration_steps, plain.equilibration_steps);
  EXPECT_EQ(slow.steps, plain.steps);
  EXPECT_EQ(slow.holds, plain.holds);
  EXPECT_GT(plain.holds, 0u) << "holds must occur for this to test their clocks";
  ASSERT_EQ(slow.series.size(), plain.series.size());
  double curve = 0.0;
  for (std::size_t k = 0; k < plain.series.size(); ++k) {
    curve = std::max(curve, std::fabs(slow.series[k].punch_force - plain.series[k].punch_force) /
                                plain.max_force);
    curve =
        std::max(curve, std::fabs(slow.series[k].h - plain.series[k].h) / plain.max_displacement);
    EXPECT_NEAR(slow.series[k].time, clock * plain.series[k].time,
                1e-12 * clock * plain.series.back().time);
    EXPECT_EQ(slow.series[k].intact_bonds, plain.series[k].intact_bonds);
  }
  EXPECT_LT(curve, 1e-12);
  EXPECT_GT(plain.energies.elastic, 0.0);
  EXPECT_NEAR(slow.energies.elastic, plain.energies.elastic, 1e-12 * plain.energies.elastic);
  EXPECT_NEAR(slow.energies.plastic, plain.energies.plastic, 1e-12 * plain.energies.plastic);
  EXPECT_EQ(slow.intact_final, plain.intact_final);
  EXPECT_LT(plain.intact_final, plain.bonds_initial) << "bonds must break for this to mean much";
}

TEST(Indentation, SimilarityTransformWithTheDecimalScaleAgreesToRounding) {
  // s = 1e6 (the paper's): rounding differs in the last bit, and a run in which bonds break
  // amplifies it (docs/decisions.md 49: a change in the twelfth digit moves a breaking paper
  // aggregate's curve by 0.69). Observed here: 4e-5 in the curve before the hold damping of
  // decision 48, 5.3e-3 with it (its holds end sooner, so more of them begin); with the speed
  // ramp's 3x more steps, 3e-2. Since decision 51 a force-triggered sample can move with the
  // rounding (770 against 769 samples), and the curves are compared on the 201-point grid.
  // Since decision 55 the balanced recovery (decision 53) decides every step whether the
  // imbalance is above its tolerance, and rounding flips some of those decisions: 3.7e-2 in
  // the curve and 5.3e-3 in Ep/Eel (0.07 % of E_el). The bounds are 0.1 and 1e-2.
  // A transform that misses a dimension is far outside the Ep/Eel bound (the unscaled ramp:
  // 17 %), and the power-of-two scale above checks the transform to 1e-9.
  const Similarity paper = compare_scaled(1e6);
  EXPECT_LT(paper.curve, 0.1);
  EXPECT_LT(paper.ratio, 1e-2);
  EXPECT_EQ(paper.intact_plain, paper.intact_scaled);
}

}  // namespace
}  // namespace aggfit
