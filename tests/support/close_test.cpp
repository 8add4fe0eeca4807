// The closeness helper must fail when it should: a helper that cannot fail hides every bug.
#include "tests/support/close.hpp"

#include <limits>

namespace aggfit::testing {
namespace {

TEST(IsClose, AcceptsWithinRelativeTolerance) {
  EXPECT_TRUE(IsClose(1.0 + 0.9e-3, 1.0, 1e-3));
  EXPECT_TRUE(IsClose(-2.0, -2.0 * (1 + 1e-9), 1e-8));
}

TEST(IsClose, RejectsOutsideRelativeTolerance) {
  EXPECT_FALSE(IsClose(1.0 + 1.1e-3, 1.0, 1e-3));
  EXPECT_FALSE(IsClose(0.5, 1.0, 1e-3));
  EXPECT_FALSE(IsClose(-1.0, 1.0, 1e-3));
}

TEST(IsClose, ZeroCheckIsTwoSided) {
  EXPECT_TRUE(IsClose(1e-13, 0.0, 0.0, 1e-12));
  EXPECT_TRUE(IsClose(-1e-13, 0.0, 0.0, 1e-12));
  EXPECT_FALSE(IsClose(-1e6, 0.0, 0.0, 1e-12));  // a one-sided x <= tol would pass this
  EXPECT_FALSE(IsClose(1e-11, 0.0, 0.0, 1e-12));
}

TEST(IsClose, RejectsNonFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(IsClose(nan, 1.0, 1.0));
  EXPECT_FALSE(IsClose(1.0, nan, 1.0));
  EXPECT_FALSE(IsClose(inf, inf, 1.0));
}

}  // namespace
}  // namespace aggfit::testing
