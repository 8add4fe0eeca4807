// The one closeness check of the test suite: relative tolerance with an absolute floor,
// |actual - expected| <= max(rel * |expected|, abs_floor). "Should be zero" is
// IsClose(x, 0, 0, tol), i.e. |x| <= tol (a one-sided x <= tol passes any large negative).
#pragma once

#include <gtest/gtest.h>

namespace aggfit::testing {

::testing::AssertionResult IsClose(double actual, double expected, double rel,
                                   double abs_floor = 0);

}  // namespace aggfit::testing
