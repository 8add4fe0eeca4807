#include "tests/support/close.hpp"

#include <cmath>

namespace aggfit::testing {

::testing::AssertionResult IsClose(double actual, double expected, double rel, double abs_floor) {
  const double diff = std::fabs(actual - expected);
  const double tol = std::max(rel * std::fabs(expected), abs_floor);
  if (std::isfinite(actual) && std::isfinite(expected) && diff <= tol)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "actual " << actual << " vs expected " << expected << ": |diff| = " << diff
         << " > tolerance " << tol << " (rel " << rel << ", abs " << abs_floor << ")";
}

}  // namespace aggfit::testing
