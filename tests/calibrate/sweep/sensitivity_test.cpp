// Designs and sensitivity estimators against analytic answers: Sobol sequence reference
// points, Latin hypercube strata, Morris on a linear model, Sobol indices of the Ishigami
// function (a = 7, b = 0.1) and of a linear model; and sweeps: grid counts, the Table 2
// layout on a small aggregate, resume and extension through the journal.
#include "calibrate/sweep/sensitivity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "calibrate/schema.hpp"
#include "calibrate/sweep/sweep.hpp"
#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/close.hpp"

namespace aggfit::testing {
namespace {

TEST(Design, SobolSequenceReferencePoints) {
  // Joe & Kuo's sequence without scrambling (as scipy.stats.qmc.Sobol(scramble=False)).
  const double expected[7][3] = {
      {0.5, 0.5, 0.5},       {0.75, 0.25, 0.25},    {0.25, 0.75, 0.75},   {0.375, 0.375, 0.625},
      {0.875, 0.875, 0.125}, {0.625, 0.125, 0.875}, {0.125, 0.625, 0.375}};
  const Design d = sobol(7, 3, 1);
  for (int i = 0; i < 7; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(d[i][k], expected[i][k]) << i << "," << k;
  // Every dimension of the first 2^m points is a permutation of the dyadic grid.
  const Design e = sobol(64, kSobolMaxDims, 0);
  for (int k = 0; k < kSobolMaxDims; ++k) {
    std::set<int> cells;
    for (const auto& p : e) cells.insert(static_cast<int>(p[k] * 64));
    EXPECT_EQ(cells.size(), 64u) << k;
  }
}

TEST(Design, LatinHypercubeStratifiesEveryCoordinate) {
  const Design d = latin_hypercube(50, 4, 9);
  for (int k = 0; k < 4; ++k) {
    std::set<int> strata;
    for (const auto& p : d) {
      EXPECT_GE(p[k], 0.0);
      EXPECT_LT(p[k], 1.0);
      strata.insert(static_cast<int>(p[k] * 50));
    }
    EXPECT_EQ(strata.size(), 50u) << k;
  }
  EXPECT_EQ(latin_hypercube(50, 4, 9), d);  // deterministic
}

TEST(Morris, LinearModelEffectsAreTheCoefficients) {
  const double c[] = {1.0, -2.0, 3.0};
  const Design pts = morris_trajectories(10, 3, 4, 5);
  ASSERT_EQ(pts.size(), 10u * 4u);
  std::vector<double> y;
  for (const auto& p : pts) y.push_back(c[0] * p[0] + c[1] * p[1] + c[2] * p[2]);
  const MorrisIndices m = morris_indices(pts, y, 3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(IsClose(m.mu_star[k], std::fabs(c[k]), 1e-12)) << k;
    EXPECT_TRUE(IsClose(m.mu[k], c[k], 1e-12)) << k;
    EXPECT_TRUE(IsClose(m.sigma[k], 0.0, 0, 1e-12)) << k;
  }
  // Prefix-stable: more trajectories extend the old ones.
  const Design more = morris_trajectories(12, 3, 4, 5);
  EXPECT_TRUE(std::equal(pts.begin(), pts.end(), more.begin()));
}

std::vector<double> evaluate(const Design& pts, double (*f)(const std::vector<double>&)) {
  std::vector<double> y;
  for (const auto& p : pts) y.push_back(f(p));
  return y;
}

TEST(Sobol, IshigamiIndicesWithinTheirIntervals) {
  // x in [-pi, pi]^3; exact: S = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437).
  const int n = 4096;
  const Design pts = saltelli_points(n, 3);
  ASSERT_EQ(pts.size(), static_cast<std::size_t>(n) * 5);
  const auto y = evaluate(pts, [](const std::vector<double>& u) {
    const double pi = 3.141592653589793;
    const double x1 = -pi + 2 * pi * u[0], x2 = -pi + 2 * pi * u[1], x3 = -pi + 2 * pi * u[2];
    return std::sin(x1) + 7.0 * std::sin(x2) * std::sin(x2) + 0.1 * std::pow(x3, 4) * std::sin(x1);
  });
  const SobolIndices s = sobol_indices(y, n, 3, 300, 11);
  const double first[] = {0.3139, 0.4424, 0.0}, total[] = {0.5576, 0.4424, 0.2437};
  for (int k = 0; k < 3; ++k) {
    // The bootstrap interval, widened by the 4th digit of the exact values.
    EXPECT_LE(s.first_low[k] - 1e-3, first[k]) << k;
    EXPECT_GE(s.first_high[k] + 1e-3, first[k]) << k;
    EXPECT_LE(s.total_low[k] - 1e-3, total[k]) << k;
    EXPECT_GE(s.total_high[k] + 1e-3, total[k]) << k;
    EXPECT_LT(s.first_high[k] - s.first_low[k], 0.1) << k;  // and the intervals are informative
  }
}

TEST(Sobol, LinearModelIndices) {
  // f = x1 + 2 x2 + 3 x3 on the unit cube: S_i = ST_i = c_i^2 / sum c^2.
  const int n = 2048;
  const auto y = evaluate(saltelli_points(n, 3),
                          [](const std::vector<double>& u) { return u[0] + 2 * u[1] + 3 * u[2]; });
  const SobolIndices s = sobol_indices(y, n, 3, 200, 3);
  const double exact[] = {1.0 / 14, 4.0 / 14, 9.0 / 14};
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(IsClose(s.first[k], exact[k], 0, 0.01)) << k;
    EXPECT_TRUE(IsClose(s.total[k], exact[k], 0, 0.01)) << k;
    EXPECT_LE(s.first_low[k] - 1e-3, exact[k]);
    EXPECT_GE(s.first_high[k] + 1e-3, exact[k]);
  }
}

const char* kSmall = R"(
aggregate: {structure: random, particle_count: 60}
indentation: {speed: 0.5 m/s, max_displacement: 50 nm, quasi_static: {kinetic_limit: 0, inertial_limit: 0, force_balance: 0},
              equilibrate: {kinetic_tolerance: 1e-10}}
bond: {strength_factor: 20}
)";

TEST(Sweep, GridCountsAndDesignSizes) {
  Config c = Config::from_yaml(std::string(kSmall) + R"(sweep:
  design: grid
  parameters:
    - {path: bond.strength_factor, values: "5, 10, 20"}
    - {path: bond.stiffness_factor, values: "0.5, 1"}
)",
                               "grid.yaml", aggfit_schema());
  EXPECT_EQ(Sweep(c, "", 1).run_count(), 6u);
  c.apply_override("sweep.design=sobol-indices");
  c.apply_override("sweep.samples=8");
  c.apply_override("sweep.parameters.0.lower=5");
  c.apply_override("sweep.parameters.0.upper=50");
  c.apply_override("sweep.parameters.1.lower=0.5");
  c.apply_override("sweep.parameters.1.upper=2");
  EXPECT_EQ(Sweep(c, "", 1).run_count(), 8u * (2 + 2));
  c.apply_override("sweep.design=morris");
  EXPECT_EQ(Sweep(c, "", 1).run_count(), 8u * 3);
  c.apply_override("sweep.outputs=F_max, nonsense");
  EXPECT_THROW(Sweep(c, "", 1), ConfigError);
}

TEST(Sweep, OneAtATimeGivesTheTable2Layout) {
  const Config c = Config::from_yaml(std::string(kSmall) + R"(sweep:
  design: one-at-a-time
  parameters:
    - {path: bond.strength_factor, values: "40, 20, 10, 5, 2", reference: 20}
)",
                                     "oat.yaml", aggfit_schema());
  Sweep s(c, "", 2);
  const SweepResult r = s.run();
  ASSERT_EQ(r.table.size(), 5u);
  EXPECT_EQ(r.simulated, 5);  // the row at the reference value is the reference run itself
  EXPECT_EQ(r.cache_hits, 1);
  const Table2Row* ref = nullptr;
  for (const auto& row : r.table)
    if (row.reference) ref = &row;
  ASSERT_NE(ref, nullptr);
  EXPECT_EQ(ref->value, 20.0);
  EXPECT_EQ(ref->ep_ratio, 1.0);  // 1 by construction
  EXPECT_EQ(ref->eel_ratio, 1.0);
  // Ep/Eel rises as N falls, and fewer bonds survive.
  for (std::size_t i = 1; i < r.table.size(); ++i) {
    EXPECT_GE(r.table[i].ep_over_eel, r.table[i - 1].ep_over_eel) << i;
    EXPECT_LE(r.table[i].intact, r.table[i - 1].intact) << i;
  }
  EXPECT_FALSE(r.table.front().breakage);
  EXPECT_TRUE(r.table.back().breakage);
}

TEST(Sweep, ResumesAndExtendsWithoutRerunning) {
  const std::string journal = test_temp("aggfit_sweep_", "journal.h5").string();
  std::filesystem::remove(journal);
  Config c = Config::from_yaml(std::string(kSmall) + R"(sweep:
  design: sobol-sequence
  samples: 4
  parameters:
    - {path: bond.strength_factor, lower: 2, upper: 50}
)",
                               "seq.yaml", aggfit_schema());
  const SweepResult first = Sweep(c, journal, 2).run();
  EXPECT_EQ(first.simulated, 4);
  const SweepResult again = Sweep(c, journal, 2).run();
  EXPECT_EQ(again.simulated, 0);
  EXPECT_EQ(again.cache_hits, 4);
  c.apply_override("sweep.samples=7");
  const SweepResult more = Sweep(c, journal, 2).run();
  EXPECT_EQ(more.simulated, 3);  // only the new points
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_TRUE(BitwiseEqual(more.runs[i].evaluation.features, first.runs[i].evaluation.features))
        << i;
}

}  // namespace
}  // namespace aggfit::testing
