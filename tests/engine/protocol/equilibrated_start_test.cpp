// The equilibrated start (MODEL.md §8, decision 10), the required test: the aggregate relaxed on
// the substrate with every interaction on and bonded in that state is in equilibrium, so with
// the punch far away nothing happens for the length of an indentation, at the weakest bonds of
// Table 2 (N = 1e-4) and the strongest attraction of the study (A_H = 1e-19 J).
//
// Before any bond breaks the trajectory does not depend on N (the strengths enter only the
// breakage check), so a run at N = 1e-4 in which no bond breaks stands for every N of Table 2
// above it: one run per A_H covers the whole table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation.hpp"

namespace aggfit {
namespace {

Config random_aggregate_config(double hamaker) {
  Config c;
  c.apply_override("aggregate.particle_count=300");
  c.apply_override("aggregate.seed=3");
  c.apply_override("bond.strength_factor=1e-4");
  char value[64];
  std::snprintf(value, sizeof value, "%.17g J", hamaker);
  c.apply_override(std::string("vdw.hamaker=") + value);
  c.apply_override(std::string("aggregate.hamaker=") + value);
  return c;
}

class EquilibratedStart : public ::testing::TestWithParam<double> {};

TEST_P(EquilibratedStart, PunchFarAwayNothingBreaksAndNothingMoves) {
  const Config c = random_aggregate_config(GetParam());
  const Aggregate a = build_aggregate(c);
  PreparedIndentation t = prepare_indentation(c, a);
  System& s = *t.system;
  ASSERT_GT(t.result.bonds_initial, 300u);
  // The steps of a 100 nm indentation at the default speed (the punch does not move here).
  const double travel = c.number("indentation.start_gap") + 2.0 * 100e-9;
  const auto steps =
      static_cast<std::uint64_t>(travel / c.number("indentation.speed") / s.time_step());
  // Round-off level: the relaxation stops below kinetic_tolerance (1e-12) of the cohesive
  // energy; the bonded aggregate must stay there (an aggregate that starts to fall apart
  // reaches 1e-6 and more within a few hundred steps).
  const double cohesive = std::fabs(s.vdw_energy());
  double worst = 0.0;
  for (std::uint64_t k = 0; k < steps; k += 500) {
    s.run(500);
    worst = std::max(worst, s.kinetic_energy() / cohesive);
  }
  std::printf("A_H %.3g J: %llu equilibration steps, %llu steps, %zu bonds, max KE/E_vdw %.3g\n",
              GetParam(), static_cast<unsigned long long>(t.result.equilibration_steps),
              static_cast<unsigned long long>(steps), t.result.bonds_initial, worst);
  EXPECT_EQ(s.bonds().intact_count(), t.result.bonds_initial) << "no bond breaks";
  EXPECT_LT(worst, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(TableTwoAttraction, EquilibratedStart, ::testing::Values(6.5e-20, 1e-19));

}  // namespace
}  // namespace aggfit
