// Physical dimensions and unit strings ("400 nm", "3.1e10 Pa", "2200 kg/m^3", "1 m/s").
// Config values are converted to SI once, at load time (MODEL.md: everything is SI).
#pragma once

#include <string>
#include <string_view>

namespace aggfit {

// Exponents of the SI base dimensions length, mass and time (all aggfit needs).
struct Dimension {
  int length = 0;
  int mass = 0;
  int time = 0;
  friend constexpr bool operator==(const Dimension&, const Dimension&) = default;
};

namespace dim {
inline constexpr Dimension kNone{0, 0, 0};
inline constexpr Dimension kLength{1, 0, 0};
inline constexpr Dimension kMass{0, 1, 0};
inline constexpr Dimension kTime{0, 0, 1};
inline constexpr Dimension kVelocity{1, 0, -1};
inline constexpr Dimension kAcceleration{1, 0, -2};
inline constexpr Dimension kDensity{-3, 1, 0};
inline constexpr Dimension kForce{1, 1, -2};
inline constexpr Dimension kPressure{-1, 1, -2};
inline constexpr Dimension kEnergy{2, 1, -2};
inline constexpr Dimension kRate{0, 0, -1};
}  // namespace dim

// SI unit symbol of a dimension, e.g. "kg/m^3"; "" for dimensionless.
std::string si_symbol(const Dimension& d);

// A parsed unit expression: factor to SI as a ratio numerator/denominator of exact powers of
// ten and other exact factors, so that "400 nm" converts as 400 / 1e9 = 4e-7 exactly (a single
// correctly rounded division) rather than 400 * 1e-9 = 4.0000000000000003e-7.
struct Unit {
  double numerator = 1.0;
  double denominator = 1.0;
  Dimension dimension;
  double to_si() const { return numerator / denominator; }
  double convert(double value) const { return value * numerator / denominator; }
};

// Parses a unit expression such as "nm", "kg/m^3", "N/m^3", "m s^-2", "um", "µm".
// Throws std::invalid_argument with a short reason on failure.
Unit parse_unit(std::string_view text);

// Parses "<number> [unit]" and converts to SI, checking the dimension against `expected`.
// Throws std::invalid_argument with a short reason ("unit 'nm' is a length, expected a
// pressure (Pa)") on failure.
double parse_quantity(std::string_view text, const Dimension& expected);

// Human name of a dimension for error messages: "length (m)", "pressure (Pa)".
std::string describe(const Dimension& d);

}  // namespace aggfit
