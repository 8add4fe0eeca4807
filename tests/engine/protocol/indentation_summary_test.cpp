// The engine's narrow face (indentation_summary.hpp): the features are those of the full
// record, a failure is a status with its reason (never an exception), and run statuses
// round-trip through their names and their one-line text.
#include "engine/protocol/indentation_summary.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "engine/core/errors.hpp"
#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation.hpp"
#include "engine/protocol/relaxed_start.hpp"

namespace aggfit {
namespace {

TEST(IndentationSummary, AStartThatStoppedAtItsCapIsReportedNotSilent) {
  // MODEL.md §8: the test begins from an aggregate at rest. A relaxation cut at 50 steps cannot
  // be: the run still completes (the curve is what it is) and its features say so.
  Config c;
  c.apply_override("aggregate.structure=fcc");
  c.apply_override("aggregate.particle_count=60");
  c.apply_override("indentation.max_displacement=5 nm");
  c.apply_override("indentation.equilibrate.min_steps=0");
  c.apply_override("indentation.equilibrate.max_steps=50");
  const IndentationSummary s = indent(c, build_aggregate(c));
  ASSERT_TRUE(s.ok()) << s.reason;
  EXPECT_FALSE(s.features.start_converged);
}

TEST(IndentationSummary, FeaturesAreThoseOfTheFullRecord) {
  Config c;
  c.apply_override("aggregate.structure=fcc");
  c.apply_override("aggregate.particle_count=200");
  c.apply_override("indentation.max_displacement=60 nm");
  c.apply_override("bond.strength_factor=0.01");  // bonds break: every feature is exercised
  const Aggregate a = build_aggregate(c);
  const IndentationResult full = run_indentation(c, a);
  const IndentationSummary s = indent(c, a);
  ASSERT_TRUE(s.ok()) << s.reason;
  const Features& f = s.features;
  EXPECT_EQ(f.max_force, full.max_force);
  EXPECT_EQ(f.max_displacement, full.max_displacement);
  EXPECT_EQ(f.elastic_energy, full.energies.elastic);
  EXPECT_EQ(f.plastic_energy, full.energies.plastic);
  EXPECT_EQ(f.plastic_over_elastic(), full.energies.plastic_over_elastic());
  ASSERT_TRUE(full.breakage.found);
  ASSERT_TRUE(f.breakage_force.has_value());
  EXPECT_EQ(*f.breakage_force, full.breakage.force);
  EXPECT_EQ(f.breakage_ratio(), full.breakage.force / full.max_force);
  EXPECT_EQ(f.bonds_initial, full.bonds_initial);
  EXPECT_LT(f.intact_fraction, 1.0);
  EXPECT_EQ(f.intact_fraction,
            static_cast<double>(full.intact_final) / static_cast<double>(full.bonds_initial));
  EXPECT_EQ(f.kinetic_to_work_max, full.kinetic_to_work_ratio_max);
  EXPECT_GT(f.kinetic_to_work_max, 0.0);
  EXPECT_EQ(f.unrelaxed_holds, full.unrelaxed_holds);
  EXPECT_EQ(f.drift_over_diameter_max, full.max_drift / full.structure.diameter);
  EXPECT_GT(f.drift_over_diameter_max, 0.0);
  EXPECT_TRUE(full.equilibration_converged);
  EXPECT_EQ(f.start_converged, full.equilibration_converged);
  EXPECT_EQ(s.loading.f, full.loading.f);
  EXPECT_EQ(s.unloading.h, full.unloading.h);
  EXPECT_EQ(s.steps, full.steps);
}

TEST(IndentationSummary, WithoutBreakageTheRatioIsOneAndTheForceNone) {
  Features f;
  f.max_force = 2e-6;
  EXPECT_FALSE(f.breakage_force.has_value());
  EXPECT_EQ(f.breakage_ratio(), 1.0);
  f.breakage_force = 1e-6;
  EXPECT_EQ(f.breakage_ratio(), 0.5);
}

TEST(IndentationSummary, AFailedSimulationIsAStatusWithItsReason) {
  // A punch at 10 km/s moves 370 nm in one 37 ps step, more than a particle radius: the run
  // diverges (SimulationDiverged), which the face reports instead of throwing.
  Config c;
  c.apply_override("aggregate.structure=fcc");
  c.apply_override("aggregate.particle_count=20");
  c.apply_override("indentation.speed=1e4 m/s");
  c.apply_override("indentation.ramp=0 nm");
  const IndentationSummary s = indent(c, build_aggregate(c));
  EXPECT_EQ(s.status, RunStatus::kFailed);
  EXPECT_NE(s.reason.find("overlap"), std::string::npos) << s.reason;
}

TEST(IndentationSummary, AnAbandonedRunIsCancelledAndLeavesNoRelaxedStartBehind) {
  // The abandon flag (a study's second Ctrl-C): set before the run, it is given up in the
  // equilibrated start's first chunk; the half-relaxed start is not cached, so the next run
  // relaxes afresh and gives the features of a run never interrupted.
  Config c;
  c.apply_override("aggregate.structure=fcc");
  c.apply_override("aggregate.particle_count=60");
  c.apply_override("indentation.max_displacement=20 nm");
  const Aggregate a = build_aggregate(c);
  clear_relaxed_start_cache();
  const std::atomic<bool> abandon{true};
  const IndentationSummary gone = indent(c, a, &abandon);
  EXPECT_EQ(gone.status, RunStatus::kCancelled);
  EXPECT_EQ(gone.reason, "abandoned");
  EXPECT_TRUE(gone.loading.f.empty());
  EXPECT_EQ(relaxed_start_cache_stats().entries, 0u);
  const std::atomic<bool> down{false};
  const IndentationSummary done = indent(c, a, &down);
  ASSERT_TRUE(done.ok()) << done.reason;
  clear_relaxed_start_cache();
  const IndentationSummary plain = indent(c, a);
  EXPECT_EQ(done.features.max_force, plain.features.max_force);
  EXPECT_EQ(done.loading.f, plain.loading.f);
}

TEST(IndentationSummary, AFlagSetDuringTheRunGivesItUp) {
  // The punch at 1e-2 of its speed (1.1e6 steps) takes tens of seconds; the flag comes 0.3 s
  // into the run.
  Config c;
  c.apply_override("aggregate.structure=fcc");
  c.apply_override("aggregate.particle_count=60");
  c.apply_override("indentation.max_displacement=100 nm");
  c.apply_override("indentation.speed=2.5e-3 m/s");
  const Aggregate a = build_aggregate(c);
  std::atomic<bool> abandon{false};
  std::thread signal([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    abandon = true;
  });
  IndentationSummary s;
  try {
    s = indent(c, a, &abandon);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
  }
  signal.join();
  EXPECT_EQ(s.status, RunStatus::kCancelled);
}

TEST(IndentationSummary, BadInputIsStillAConfigError) {
  EXPECT_THROW(indent(Config{}, Aggregate{}), ConfigError) << "no particle: the caller's error";
}

TEST(RunStatus, NamesAndTextsRoundTrip) {
  for (RunStatus st : {RunStatus::kNotRun, RunStatus::kOk, RunStatus::kFailed,
                       RunStatus::kCancelled, RunStatus::kLost}) {
    RunStatus back = RunStatus::kOk;
    ASSERT_TRUE(StringToRunStatus(RunStatusToString(st), &back));
    EXPECT_EQ(back, st);
    std::string reason;
    EXPECT_EQ(parse_status_text(status_text(st, "why: it broke"), &reason), st);
    EXPECT_EQ(reason, "why: it broke") << "a reason may hold ': ' itself";
  }
  RunStatus none = RunStatus::kOk;
  EXPECT_FALSE(StringToRunStatus("okay", &none));
  std::string reason;
  EXPECT_EQ(parse_status_text("ok", &reason), RunStatus::kOk);
  EXPECT_EQ(reason, "");
  EXPECT_EQ(parse_status_text("garbage", &reason), RunStatus::kFailed);
  EXPECT_EQ(reason, "garbage");
}

}  // namespace
}  // namespace aggfit
