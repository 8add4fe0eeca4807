// The replica statistics of the speed study (docs/decisions.md 49): sample mean and standard
// deviation against hand-computed values, and the agreement rule |Δmean| <= tol + 2 SE, which
// for single runs is the plain tolerance.
#include "engine/analysis/ensemble.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aggfit::testing {
namespace {

TEST(Ensemble, MeanAndSampleStandardDeviation) {
  const Spread s = spread_of({1.0, 2.0, 3.0, 6.0});
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.sd, std::sqrt(14.0 / 3.0));  // squares 4 + 1 + 0 + 9 over n - 1 = 3
  EXPECT_DOUBLE_EQ(s.standard_error(), std::sqrt(14.0 / 3.0) / 2.0);
  const Spread one = spread_of({5.0});
  EXPECT_EQ(one.sd, 0.0);
  EXPECT_EQ(one.standard_error(), 0.0);
}

TEST(Ensemble, AgreementIsTheToleranceWidenedByTwoStandardErrors) {
  // Single runs: the plain tolerance.
  EXPECT_TRUE(agree(spread_of({1.00}), spread_of({1.02}), 0.02 + 1e-12));
  EXPECT_FALSE(agree(spread_of({1.00}), spread_of({1.03}), 0.02));
  // Two ensembles of 4 with sd 1 each: SE of the difference sqrt(1/4 + 1/4) = 0.707, so a
  // difference of means of 1.4 is within 2 SE and 1.5 is not (tolerance 0).
  const Spread a = spread_of({-1.0, -1.0, 1.0, 1.0});  // mean 0, sd sqrt(4/3)
  EXPECT_NEAR(difference_standard_error(a, a), std::sqrt(2.0 * 4.0 / 3.0 / 4.0), 1e-15);
  const double se2 = 2.0 * difference_standard_error(a, a);
  const Spread b =
      spread_of({-1.0 + 0.99 * se2, -1.0 + 0.99 * se2, 1.0 + 0.99 * se2, 1.0 + 0.99 * se2});
  const Spread c =
      spread_of({-1.0 + 1.01 * se2, -1.0 + 1.01 * se2, 1.0 + 1.01 * se2, 1.0 + 1.01 * se2});
  EXPECT_TRUE(agree(a, b, 0.0));
  EXPECT_FALSE(agree(a, c, 0.0));
}

TEST(Ensemble, PointwiseCurvesAndTheirLargestUnexplainedDifference) {
  // Two replicas per side; at the first point both sides are exact (SE 0), at the second they
  // scatter by +-1.
  const std::vector<Spread> a = pointwise_spread({{0.0, 1.0}, {0.0, -1.0}});
  const std::vector<Spread> b = pointwise_spread({{0.1, 1.5}, {0.1, -0.5}});
  ASSERT_EQ(a.size(), 2u);
  EXPECT_DOUBLE_EQ(a[1].sd, std::sqrt(2.0));
  // Point 0: 0.1 - 0; point 1: 0.5 - 2 sqrt(1 + 1) < 0.
  EXPECT_NEAR(largest_unexplained_difference(a, b), 0.1, 1e-15);
  EXPECT_THROW(pointwise_spread({{0.0}, {0.0, 1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace aggfit::testing
