#include "engine/core/random.hpp"

#include <gtest/gtest.h>

namespace aggfit::testing {
namespace {

TEST(Random, SameSeedSameStreamDifferentSeedDifferentStream) {
  Random a(5), b(5), c(6);
  for (int k = 0; k < 100; ++k) {
    const std::uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

TEST(Random, UniformIsInUnitIntervalWithTheRightMean) {
  // Mean of 1e5 uniforms: standard error 0.29/sqrt(1e5) = 9e-4; 5 sigma bound.
  Random r(1);
  double sum = 0;
  for (int k = 0; k < 100000; ++k) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 1e5, 0.5, 5 * 9.2e-4);
}

TEST(Random, StreamIsPinned) {
  // The stream is part of the reproducibility contract (seeds in configs): pin its start.
  // Changing the generator changes every seeded packing and aggregate: do it deliberately.
  Random r(42);
  EXPECT_EQ(r.next(), 1546998764402558742ull);
  EXPECT_EQ(r.next(), 6990951692964543102ull);
}

}  // namespace
}  // namespace aggfit::testing
