#include "engine/core/units.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/support/close.hpp"

namespace aggfit::testing {
namespace {

TEST(Units, ConvertsTheUnitsConfigsUse) {
  // Exact decimal scalings: 1e-15 relative covers the one rounding of value * factor.
  struct Case {
    const char* text;
    Dimension d;
    double si;
  };
  const Case cases[] = {
      {"400 nm", dim::kLength, 400e-9},
      {"3.1e10 Pa", dim::kPressure, 3.1e10},
      {"2200 kg/m^3", dim::kDensity, 2200.0},
      {"1 m/s", dim::kVelocity, 1.0},
      {"9.81 m/s^2", dim::kAcceleration, 9.81},
      {"50 um", dim::kLength, 50e-6},
      {"50 \xC2\xB5m", dim::kLength, 50e-6},
      {"6.5e-20 J", dim::kEnergy, 6.5e-20},
      {"0.05 GPa", dim::kPressure, 0.05e9},
      {"2.2 g/cm^3", dim::kDensity, 2200.0},
      {"12 uN", dim::kForce, 12e-6},
      {"3 ms", dim::kTime, 3e-3},
      {"5e3 1/s", dim::kRate, 5e3},
      {"100 nm/s", dim::kVelocity, 100e-9},
      {"1e13 N/m^3", {-2, 1, -2}, 1e13},
      {"7", dim::kNone, 7.0},
      {"  42.5e-9  ", dim::kLength, 42.5e-9},  // a plain number is SI
  };
  for (const Case& c : cases)
    EXPECT_TRUE(IsClose(parse_quantity(c.text, c.d), c.si, 1e-15)) << c.text;
}

TEST(Units, RejectsWrongDimensionWithAClearReason) {
  try {
    parse_quantity("400 Pa", dim::kLength);
    FAIL() << "accepted a pressure for a length";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unit 'Pa' is a pressure (Pa), expected a length (m)");
  }
}

TEST(Units, RejectsUnknownUnitsAndGarbage) {
  EXPECT_THROW(parse_quantity("400 furlongs", dim::kLength), std::invalid_argument);
  EXPECT_THROW(parse_quantity("abc", dim::kLength), std::invalid_argument);
  EXPECT_THROW(parse_quantity("", dim::kLength), std::invalid_argument);
  EXPECT_THROW(parse_quantity("1 m/", dim::kLength), std::invalid_argument);
  EXPECT_THROW(parse_quantity("1 m^x", dim::kLength), std::invalid_argument);
  EXPECT_THROW(parse_quantity("5 nm", dim::kNone), std::invalid_argument);
}

TEST(Units, SiSymbolsRoundTrip) {
  for (Dimension d : {dim::kLength, dim::kDensity, dim::kPressure, dim::kVelocity,
                      dim::kAcceleration, dim::kEnergy, dim::kRate, dim::kForce}) {
    const std::string text = "1.5 " + si_symbol(d);
    EXPECT_EQ(parse_quantity(text, d), 1.5) << text;
  }
}

}  // namespace
}  // namespace aggfit::testing
