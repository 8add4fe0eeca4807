// The one closeness check of the test suite: relative tolerance with an absolute floor,
// |actual - expected| <= max(rel * |expected|, abs_floor). "Should be zero" is
// IsClose(x, 0, 0, tol), i.e. |x| <= tol (a one-sided x <= tol passes any large negative).
#pragma once

#include <gtest/gtest.h>

#include <vector>

namespace aggfit::testing {

::testing::AssertionResult IsClose(double actual, double expected, double rel,
                                   double abs_floor = 0);

// Bit for bit the same numbers, NaN included (a NaN is "no breakage" in the features, and NaN
// != NaN would fail an EXPECT_EQ on equal vectors).
::testing::AssertionResult BitwiseEqual(const std::vector<double>& actual,
                                        const std::vector<double>& expected);

}  // namespace aggfit::testing
