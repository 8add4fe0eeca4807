#include "tests/support/close.hpp"

#include <cmath>
#include <cstring>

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

::testing::AssertionResult BitwiseEqual(const std::vector<double>& actual,
                                        const std::vector<double>& expected) {
  if (actual.size() != expected.size())
    return ::testing::AssertionFailure() << "sizes " << actual.size() << " vs " << expected.size();
  for (std::size_t k = 0; k < actual.size(); ++k)
    if (std::memcmp(&actual[k], &expected[k], sizeof(double)) != 0)
      return ::testing::AssertionFailure()
             << "element " << k << ": " << actual[k] << " vs " << expected[k];
  return ::testing::AssertionSuccess();
}

}  // namespace aggfit::testing
