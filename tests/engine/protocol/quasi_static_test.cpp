// The quasi-static devices of MODEL.md §6a and the adhesion of §4: local damping (its force law
// and its ledger entry), the equilibrium-controlled punch (holds begin over the kinetic limit,
// end once relaxed, are marked in the curve, and a hold that cannot relax is flagged), the
// inertial-number governor (docs/decisions.md 52), and an aggregate held by the substrate's vdW.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation.hpp"
#include "engine/protocol/punch_protocol.hpp"
#include "tests/support/close.hpp"
#include "tests/support/scenarios.hpp"

namespace aggfit::testing {
namespace {

TEST(LocalDamping, TakesAlphaOfTheUnbalancedForceAndBooksWhatItTakes) {
  // One sphere under a constant force F (gravity g) starting at rest: with local damping the
  // net force is (1 - alpha) F along the motion, so v(t) = (1 - alpha) g t exactly (Verlet is
  // exact for constant acceleration), and the damping takes alpha F . dx, its ledger entry.
  SystemOptions o = options_with(1.0, 0.0, 0.0);
  o.gravity = {0, 0, -9.81e6};
  o.local_damping = 0.3;
  auto s = make_system(o);
  s->particles().add(0, {0, 0, 0}, 200e-9, silica().density);
  s->initialize();
  // The first step starts at rest: no damping until it moves (sign(0) = 0).
  s->run(1000);
  const Particles& p = s->particles();
  const double t = s->time(), dt = s->time_step();
  const double g = 9.81e6;
  // The first kick is undamped (v = 0 at the start): v = g dt/2 + (1 - alpha) g (t - dt/2).
  EXPECT_TRUE(IsClose(p.velocity[0].z, -(g * 0.5 * dt + 0.7 * g * (t - 0.5 * dt)), 1e-12));
  const double drop = -p.position[0].z;
  const double work_by_gravity = p.mass[0] * g * drop;
  const double ke = s->kinetic_energy();
  const EnergyLedger e = s->energy_ledger();
  EXPECT_GT(e.local_damping, 0.0);
  // Energy: W_gravity = KE + local damping loss, to the trapezoid rule's accuracy (1e-3 here:
  // the damping force switches on after the first half step).
  EXPECT_TRUE(IsClose(work_by_gravity, ke + e.local_damping, 1e-3));
  EXPECT_TRUE(IsClose(e.local_damping / work_by_gravity, 0.3, 2e-3));
}

Config small_indentation() {
  Config c;
  c.apply_override("aggregate.particle_count=120");
  c.apply_override("aggregate.seed=3");
  c.apply_override("bond.strength_factor=3");
  c.apply_override("indentation.max_displacement=40 nm");
  c.apply_override("indentation.speed=0.5 m/s");
  return c;
}

TEST(EquilibriumControl, HoldsBeginOverTheLimitEndRelaxedAndAreMarked) {
  Config c = small_indentation();
  const Aggregate a = build_aggregate(c);
  const IndentationResult r = run_indentation(c, a);
  ASSERT_GT(r.holds, 0u) << "bonds break here: the punch must have held";
  EXPECT_EQ(r.unrelaxed_holds, 0u);
  std::size_t began = 0, ended = 0;
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    const IndentationSample& x = r.series[k];
    if (x.hold == HoldMark::kBegan) {
      ++began;
      // The next sample closes the hold at the same punch position (it stood still).
      ASSERT_LT(k + 1, r.series.size());
      const IndentationSample& y = r.series[k + 1];
      if (y.hold == HoldMark::kEnded) {
        EXPECT_EQ(y.h, x.h);
      }
    }
    ended += x.hold == HoldMark::kEnded;
  }
  EXPECT_EQ(began, r.holds);
  EXPECT_GE(ended + 1, began) << "every hold ends (the last may end in the turn)";
  // While the punch moves the kinetic energy stays under the limit, max(1 % of the punch work,
  // 1 % of 1/2 M v^2): checked at every sample, the force-triggered ones (decision 51) included,
  // which fall where things happen.
  double mass = 0.0;
  for (const double radius : a.radius)
    mass += c.number("material.density") * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double v = c.number("indentation.speed");
  const double floor = 0.01 * 0.5 * mass * v * v;
  std::size_t moving = 0;
  for (const IndentationSample& x : r.series) {
    if (x.hold != HoldMark::kNone || x.h <= 0.0) continue;
    ++moving;
    EXPECT_LE(x.kinetic_energy, std::max(0.01 * x.work, floor) * (1.0 + 1e-12)) << "h " << x.h;
  }
  EXPECT_GT(moving, 100u);
  // MODEL.md §6a's 1 % from the first per cent of the work on, where it is over the floor
  // (0.0162 here: the floor still rules just after 1 % of this small aggregate's work).
  EXPECT_LT(r.kinetic_to_work_ratio_max, 0.02);
  EXPECT_LT(r.energy_balance_error, 0.01) << "the ledger closes with local damping in it";
  EXPECT_GT(r.ledger.local_damping, 0.0);
}

TEST(EquilibriumControl, AHoldThatCannotRelaxEndsFlagged) {
  // No damping at all and a hold limit of a few steps: holds time out, and are counted.
  Config c = small_indentation();
  c.apply_override("damping.local=0");
  c.apply_override("indentation.quasi_static.max_hold=1 ns");
  c.apply_override("indentation.quasi_static.kinetic_limit=1e-4");
  c.apply_override("indentation.quasi_static.kinetic_floor=1e-4");
  c.apply_override("indentation.quasi_static.hold_damping=-1");  // nothing to speed holds up
  c.apply_override("indentation.quasi_static.hold_drag=0");
  const IndentationResult r = run_indentation(c, build_aggregate(c));
  EXPECT_GT(r.unrelaxed_holds, 0u);
  EXPECT_LE(r.unrelaxed_holds, r.holds);
}

// small_indentation() with the `common` overrides, run as it is and with one more override,
// on the same aggregate.
struct TwoRuns {
  Config config;
  Aggregate aggregate;
  IndentationResult base, changed;
};
TwoRuns runs_with(const std::vector<std::string>& common, const std::string& override) {
  TwoRuns t;
  t.config = small_indentation();
  for (const std::string& o : common) t.config.apply_override(o);
  t.aggregate = build_aggregate(t.config);
  t.base = run_indentation(t.config, t.aggregate);
  t.config.apply_override(override);
  t.changed = run_indentation(t.config, t.aggregate);
  return t;
}
TwoRuns default_and(const std::string& override) { return runs_with({}, override); }

TEST(EquilibriumControl, TheChecksOfAQuasiStaticTestTellHoldsFromAFreeRunningPunch) {
  // MODEL.md §6a's checks as every run reports them: the share of samples with kinetic energy
  // over 1 % of the work, the last loading displacement where that happened, the mass centre's
  // drift and samples where the punch pushes an aggregate the substrate does not hold.
  const TwoRuns runs = default_and("indentation.quasi_static.kinetic_limit=0");
  const IndentationResult &held = runs.base, &free = runs.changed;
  EXPECT_GT(free.kinetic_exceedance_fraction, 0.0) << "0.5 m/s without holds is not quasi-static";
  EXPECT_GT(free.quasi_static_from, 0.0);
  EXPECT_LT(held.kinetic_exceedance_fraction, free.kinetic_exceedance_fraction);
  for (const IndentationResult* r : {&held, &free}) {
    EXPECT_LE(r->quasi_static_from, r->max_displacement);
    EXPECT_GT(r->max_drift, 0.0) << "a random aggregate pushed down moves a little sideways";
    EXPECT_LT(r->max_drift, 0.1 * r->structure.diameter);
  }
  EXPECT_EQ(held.unsupported_samples, 0u) << "the substrate carries what the punch pushes";
}

TEST(EquilibriumControl, NoHoldBeginsBelowTheFloor) {
  // kinetic_floor = 1: the limit is at least 1/2 M v^2 (the aggregate moving as a whole at the
  // punch's speed). Every hold must begin above it, and there are fewer holds than at 0.01.
  // The governor off: where it rules, the floor is at the governed speed (decision 52). The
  // turn's hold (at h_max) begins on the force balance, not on the kinetic energy (decision 53).
  const TwoRuns runs = runs_with({"indentation.quasi_static.inertial_limit=0"},
                                 "indentation.quasi_static.kinetic_floor=1");
  const IndentationResult &low = runs.base, &high = runs.changed;
  const Config& c = runs.config;
  double mass = 0.0;
  for (const double r : runs.aggregate.radius)
    mass += c.number("material.density") * 4.0 / 3.0 * M_PI * r * r * r;
  const double v = c.number("indentation.speed"), floor = 0.5 * mass * v * v;
  const double h_max = c.number("indentation.max_displacement");
  for (const IndentationSample& x : high.series) {
    if (x.hold == HoldMark::kBegan && x.h < h_max) {
      EXPECT_GT(x.kinetic_energy, floor) << "at h = " << x.h;
    }
  }
  EXPECT_LT(high.holds, low.holds);
  ASSERT_GT(low.holds, 0u);
}

TEST(EquilibriumControl, HoldDampingActsWhileThePunchHoldsAndOnlyThen) {
  // The protocol on a relaxed, bonded aggregate with the punch already "in contact" (top_z
  // above it, so h > 0): a kick over the limit begins a hold, which swaps in the hold damping;
  // once relaxed, the test's own damping is back.
  Config c = small_indentation();
  PreparedIndentation t = prepare_indentation(c, build_aggregate(c));
  System& s = *t.system;
  PunchProtocol::Options o;
  o.speed = 0.5;
  o.max_displacement = 40e-9;
  o.kinetic_limit = 0.01;
  o.kinetic_floor = 0.01;
  o.resume_fraction = 0.1;
  o.max_hold = 1e-6;
  o.hold_damping = 0.9;
  o.hold_drag = 1e9;
  const double top = s.walls()[t.punch].point.z + 1e-9;
  PunchProtocol p(o, t.punch, t.substrate, top);
  p.start(s);
  const double local = s.options().local_damping, global = s.options().global_damping;
  ASSERT_EQ(local, 0.3);
  ASSERT_EQ(global, 0.0);
  for (Vec3& v : s.particles().velocity) v = {0.3, 0, 0};  // KE = 0.36 x 1/2 M v^2
  s.step();
  ASSERT_EQ(p.advance(s), PunchEvent::kHoldBegan);
  EXPECT_EQ(s.options().local_damping, 0.9);
  EXPECT_EQ(s.options().global_damping, 1e9);
  const double z = s.walls()[t.punch].point.z;
  PunchEvent e = PunchEvent::kHolding;
  int steps = 0;
  while (e == PunchEvent::kHolding && steps < 200000) {
    s.step();
    e = p.advance(s);
    ++steps;
    if (e == PunchEvent::kHolding) {
      ASSERT_EQ(s.walls()[t.punch].point.z, z) << "the punch stands still during a hold";
    }
  }
  ASSERT_EQ(e, PunchEvent::kHoldEnded);
  EXPECT_EQ(p.unrelaxed_holds(), 0u);
  EXPECT_EQ(s.options().local_damping, local);
  EXPECT_EQ(s.options().global_damping, global);
  // A drag c alone takes KE down as e^(-2ct): from 0.36 to 0.001 x 1/2 M v^2 (the resume
  // level) in ln(360)/(2c) = 2.9 ns. The aggregate's elastic energy feeds some back; a bound
  // of 3x that (with local damping 0.3 alone this hold takes hundreds of ns on the paper
  // aggregate: docs/quasi-static.md).
  EXPECT_LT(p.hold_time(), 3.0 * std::log(360.0) / (2.0 * 1e9));
}

TEST(EquilibriumControl, HoldDampingChangesNothingWithoutHolds) {
  // With the control off there are no holds, so the hold damping must leave the run bitwise
  // as it is.
  Config c = small_indentation();
  c.apply_override("indentation.quasi_static.kinetic_limit=0");
  c.apply_override("indentation.max_displacement=10 nm");
  const Aggregate a = build_aggregate(c);
  const IndentationResult plain = run_indentation(c, a);
  c.apply_override("indentation.quasi_static.hold_damping=0.9");
  c.apply_override("indentation.quasi_static.hold_drag=1e9");
  const IndentationResult with = run_indentation(c, a);
  ASSERT_EQ(plain.series.size(), with.series.size());
  for (std::size_t k = 0; k < plain.series.size(); ++k) {
    ASSERT_EQ(plain.series[k].punch_force, with.series[k].punch_force) << k;
    ASSERT_EQ(plain.series[k].kinetic_energy, with.series[k].kinetic_energy) << k;
  }
  EXPECT_EQ(with.ledger.global_damping, 0.0);
}

TEST(InertialGovernor, HoldsTheFlowsInertialNumberAndIsItsClosedForm) {
  // docs/decisions.md 52. I = (v / L) d sqrt(rho / P), P = F / (pi L^2 / 4): recomputed here
  // from the aggregate (L its top above the substrate, d the mean diameter, rho the material's
  // density) for every sample, and held to the limit wherever the governor does not sit on its
  // floor. The limit is set so that it rules on this small aggregate at 0.5 m/s.
  const TwoRuns runs = runs_with({"indentation.quasi_static.inertial_limit=0"},
                                 "indentation.quasi_static.inertial_limit=2e-3");
  const IndentationResult &free = runs.base, &governed = runs.changed;
  const Config& c = runs.config;
  double diameters = 0.0;
  for (const double r : runs.aggregate.radius) diameters += 2.0 * r;
  const double d = diameters / static_cast<double>(runs.aggregate.radius.size());
  const double L = governed.top_z, rho = c.number("material.density");
  const double v = c.number("indentation.speed"), limit = 2e-3;
  const double floor = c.number("indentation.quasi_static.inertial_min_speed") * v;
  std::size_t ruled = 0, pushed = 0;
  for (const IndentationSample& x : governed.series) {
    if (x.unloading || x.h <= 0.0 || !(x.punch_force > 0.0)) continue;
    ++pushed;
    const double P = x.punch_force / (std::numbers::pi * L * L / 4.0);
    const double I = x.punch_speed / L * d * std::sqrt(rho / P);
    ASSERT_TRUE(IsClose(x.inertial_number, I, 1e-12)) << "h " << x.h;
    EXPECT_LE(x.punch_speed, v * (1.0 + 1e-12));
    if (x.punch_speed > floor * (1.0 + 1e-12)) {
      EXPECT_LE(x.inertial_number, limit * (1.0 + 1e-12)) << "h " << x.h;
      ruled += x.punch_speed < v * (1.0 - 1e-9) && x.hold == HoldMark::kNone;
    }
  }
  EXPECT_GT(pushed, 50u);
  EXPECT_GT(ruled, 10u) << "the governor must have slowed the punch somewhere";
  EXPECT_GT(free.inertial_number_max, limit) << "without it this run's flow is faster";
  EXPECT_LT(governed.inertial_exceedance_fraction, free.inertial_exceedance_fraction);
  EXPECT_GT(free.inertial_exceedance_fraction, 0.0);
  EXPECT_GT(governed.steps, free.steps) << "the governed punch is slower";
  // The unloading leg is not governed: it runs at the profile's speed.
  for (const IndentationSample& x : governed.series) {
    if (x.unloading && x.hold == HoldMark::kNone) {
      EXPECT_LE(x.punch_speed, v * (1.0 + 1e-12));
    }
  }
}

TEST(InertialGovernor, OffChangesNothing) {
  // inertial_limit = 0: its floor may be anything, the run is bitwise the same.
  const TwoRuns runs = runs_with({"indentation.quasi_static.inertial_limit=0"},
                                 "indentation.quasi_static.inertial_min_speed=0.5");
  ASSERT_EQ(runs.base.series.size(), runs.changed.series.size());
  for (std::size_t k = 0; k < runs.base.series.size(); ++k) {
    ASSERT_EQ(runs.base.series[k].punch_force, runs.changed.series[k].punch_force) << k;
    ASSERT_EQ(runs.base.series[k].punch_speed, runs.changed.series[k].punch_speed) << k;
  }
  EXPECT_EQ(runs.base.steps, runs.changed.steps);
}

TEST(ForceBalance, TheTurnRelaxesAndTheRecoveryKeepsThePunchInBalance) {
  // docs/decisions.md 53. small_indentation() ends on a wreck that is still moving at h_max:
  // the punch carries 24 nN and the substrate 37 nN. With force_balance the punch holds there
  // until the two agree within 1 %, and the unloading punch, while it still pushes, moves no
  // faster than the aggregate follows: measured, the largest imbalance over the recovery falls
  // from 0.70 to 0.02 of the force at the turn. The loading before the turn is the default run's,
  // bit for bit.
  // The governor off, so that the wreck arrives at h_max still moving (with it on, this one
  // arrives slowly and nearly balanced).
  const TwoRuns runs = runs_with(
      {"indentation.quasi_static.inertial_limit=0", "indentation.quasi_static.force_balance=0"},
      "indentation.quasi_static.force_balance=0.01");
  const IndentationResult &base = runs.base, &balanced = runs.changed;
  const double h_max = runs.config.number("indentation.max_displacement");
  std::size_t k = 0;
  for (; k < base.series.size() && base.series[k].h < h_max; ++k) {
    ASSERT_LT(k, balanced.series.size());
    ASSERT_EQ(base.series[k].punch_force, balanced.series[k].punch_force) << k;
  }
  ASSERT_LT(k + 1, balanced.series.size());
  const IndentationSample &began = balanced.series[k], &turn = balanced.series[k + 1];
  EXPECT_EQ(began.hold, HoldMark::kBegan);
  EXPECT_EQ(turn.hold, HoldMark::kEnded);
  EXPECT_FALSE(turn.unloading) << "the turn is the loading branch's last point";
  EXPECT_GT(std::fabs(began.punch_force - began.substrate_force), 0.2 * began.punch_force)
      << "the wreck is out of balance when the punch arrives";
  EXPECT_LE(std::fabs(turn.punch_force - turn.substrate_force), 0.01 * turn.punch_force);
  EXPECT_EQ(balanced.unloading.f.front(), turn.punch_force);
  EXPECT_GT(base.recovery_imbalance_max, 0.3);
  EXPECT_LT(balanced.recovery_imbalance_max, 0.1);
  EXPECT_EQ(balanced.unrelaxed_holds, 0u);
  // After the recovery, the pull-off runs at the profile's speed again.
  const double v = runs.config.number("indentation.speed");
  double fastest_after = 0.0;
  bool pushed = true;
  for (const IndentationSample& x : balanced.series) {
    if (!x.unloading) continue;
    pushed = pushed && x.punch_force > 0.0;
    if (!pushed) fastest_after = std::max(fastest_after, x.punch_speed);
  }
  EXPECT_GT(fastest_after, 0.5 * v);
}

TEST(ForceBalance, AnIntactAggregatesElasticEnergyDoesNotDependOnIt) {
  // An intact bonded aggregate unloads elastically and keeps up with the punch at 0.5 m/s
  // (imbalance 0.1-0.5 % of the force): the balanced unloading, which starts slow and speeds up
  // while the imbalance stays below half the tolerance, gives the same E_el and costs few
  // steps. 1 %: the trapezoids on two differently sampled unloading branches (measured
  // 0.15 %); steps measured 1.08x.
  const TwoRuns runs =
      runs_with({"bond.strength_factor=1000", "indentation.quasi_static.force_balance=0"},
                "indentation.quasi_static.force_balance=0.01");
  const IndentationResult &base = runs.base, &balanced = runs.changed;
  ASSERT_EQ(base.bonds_initial - base.intact_final, 0u) << "intact";
  EXPECT_TRUE(IsClose(balanced.energies.elastic, base.energies.elastic, 1e-2))
      << balanced.energies.elastic << " against " << base.energies.elastic;
  EXPECT_TRUE(IsClose(balanced.energies.total, base.energies.total, 1e-2));
  EXPECT_LT(balanced.steps, 1.2 * static_cast<double>(base.steps));
}

TEST(CurveRecording, TheForceTriggerResolvesTheElasticRecoveryOfABrokenAggregate) {
  // small_indentation() breaks bonds (n/n0 0.72) and ends on a wreck: at the turn the punch
  // force is 0.4 % of F_max and the elastic recovery that is all of E_el is over within about
  // 0.2 nm, less than one record_interval (1 nm). The reference samples every 0.005 nm of
  // travel. The same trajectory (sampling changes no physics), recorded at the defaults (1 nm
  // and the force trigger at 0.5 % of the branch's scale): E_el within 3 % of the reference
  // (measured 0.2 %) and F_max within 1 % (measured 0.25 %), with 20x fewer unloading samples.
  // Travel alone at 1 nm misses E_el by 14 %: the trigger is what resolves it.
  Config c = small_indentation();
  const Aggregate a = build_aggregate(c);
  const IndentationResult standard = run_indentation(c, a);
  c.apply_override("indentation.record_force_step=0");
  const IndentationResult travel = run_indentation(c, a);
  c.apply_override("indentation.record_interval=0.005 nm");
  const IndentationResult fine = run_indentation(c, a);
  ASSERT_EQ(standard.steps, fine.steps) << "recording changes nothing in the run";
  ASSERT_LT(fine.intact_final, fine.bonds_initial * 9 / 10) << "the case must break bonds";
  const double e_ref = fine.energies.elastic;
  ASSERT_GT(e_ref, 0.0);
  EXPECT_NEAR(standard.energies.elastic / e_ref, 1.0, 0.03);
  EXPECT_NEAR(standard.max_force / fine.max_force, 1.0, 0.01);
  EXPECT_LT(standard.unloading.size() * 10, fine.unloading.size());
  EXPECT_GT(std::fabs(travel.energies.elastic / e_ref - 1.0), 0.05);
}

TEST(EquilibriumControl, OffMeansNoHolds) {
  // None at the turn either, where the force balance would hold (decision 53).
  Config c = small_indentation();
  c.apply_override("indentation.quasi_static.kinetic_limit=0");
  c.apply_override("indentation.quasi_static.force_balance=0.01");
  const IndentationResult r = run_indentation(c, build_aggregate(c));
  EXPECT_EQ(r.holds, 0u);
  for (const IndentationSample& x : r.series) EXPECT_EQ(x.hold, HoldMark::kNone);
}

// A bonded 19-particle cluster resting on the substrate, pushed sideways: with the substrate's
// vdW it stays (adhesion holds it: friction needs a normal force, and only vdW gives one); with
// wall vdW off the same push slides or rolls it away.
double sideways_travel(double wall_hamaker) {
  Config c;
  c.apply_override("aggregate.structure=fcc");
  c.apply_override("aggregate.particle_count=19");
  c.apply_override("vdw.wall_hamaker=" + std::to_string(wall_hamaker) + " J");
  c.apply_override("damping.local=0");
  PreparedIndentation t = prepare_indentation(c, build_aggregate(c));
  System& s = *t.system;
  Particles& p = s.particles();
  Vec3 start;
  for (std::size_t a = 0; a < p.size(); ++a) start += p.position[a];
  // The nudge: every particle at 0.05 m/s along x (kinetic energy 1e-2 of the cohesive energy
  // with the substrate).
  for (std::size_t a = 0; a < p.size(); ++a) p.velocity[a] = {0.05, 0, 0};
  s.run(20000);
  Vec3 end;
  for (std::size_t a = 0; a < p.size(); ++a) end += p.position[a];
  return (end.x - start.x) / static_cast<double>(p.size());
}

TEST(SubstrateAdhesion, AnAdheringAggregateDoesNotRollOffWhereANonAdheringOneDoes) {
  const double held = sideways_travel(-1.0);  // default: vdw.wall_hamaker follows vdw.hamaker
  const double free = sideways_travel(0.0);
  std::printf("sideways travel: adhering %.3g nm, not adhering %.3g nm\n", held * 1e9, free * 1e9);
  EXPECT_LT(std::fabs(held), 5e-9) << "held within a few nm by the substrate";
  EXPECT_GT(std::fabs(free), 10.0 * std::fabs(held));
}

}  // namespace
}  // namespace aggfit::testing
