#include "engine/core/units.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aggfit {
namespace {

struct BaseUnit {
  std::string_view symbol;
  double to_si;
  Dimension dimension;
};

constexpr std::array<BaseUnit, 9> kBaseUnits{{
    {"m", 1.0, dim::kLength},
    {"g", 1e-3, dim::kMass},  // exact as a divisor: 1 / 1e3
    {"s", 1.0, dim::kTime},
    {"N", 1.0, dim::kForce},
    {"Pa", 1.0, dim::kPressure},
    {"J", 1.0, dim::kEnergy},
    {"Hz", 1.0, dim::kRate},
    {"rad", 1.0, dim::kNone},
    {"1", 1.0, dim::kNone},
}};

struct Prefix {
  std::string_view symbol;
  double factor;
};

constexpr std::array<Prefix, 12> kPrefixes{{
    {"f", 1e-15},
    {"p", 1e-12},
    {"n", 1e-9},
    {"u", 1e-6},
    {"\xC2\xB5", 1e-6},  // micro sign U+00B5 (UTF-8)
    {"\xCE\xBC", 1e-6},  // Greek small mu U+03BC (UTF-8)
    {"m", 1e-3},
    {"c", 1e-2},
    {"k", 1e3},
    {"M", 1e6},
    {"G", 1e9},
    {"T", 1e12},
}};

Dimension scaled(const Dimension& d, int p) { return {d.length * p, d.mass * p, d.time * p}; }
Dimension add(const Dimension& a, const Dimension& b) {
  return {a.length + b.length, a.mass + b.mass, a.time + b.time};
}

bool lookup_symbol(std::string_view sym, Unit& out) {
  for (const auto& b : kBaseUnits) {
    if (sym == b.symbol) {
      if (b.to_si < 1.0) {
        out.denominator = std::round(1.0 / b.to_si);
      } else {
        out.numerator = b.to_si;
      }
      out.dimension = b.dimension;
      return true;
    }
  }
  for (const auto& p : kPrefixes) {
    if (sym.size() <= p.symbol.size() || sym.substr(0, p.symbol.size()) != p.symbol) continue;
    std::string_view rest = sym.substr(p.symbol.size());
    for (const auto& b : kBaseUnits) {
      if (rest == b.symbol && b.symbol != "1" && b.symbol != "rad") {
        // Keep sub-unit factors as exact divisors: micro = 1 / 1e6.
        const double f = p.factor * b.to_si;
        if (f < 1.0) {
          out.numerator = 1.0;
          out.denominator = std::round(1.0 / f);
        } else {
          out.numerator = f;
        }
        out.dimension = b.dimension;
        return true;
      }
    }
  }
  return false;
}

bool is_unit_char(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) || static_cast<unsigned char>(c) >= 0x80;
}

}  // namespace

std::string si_symbol(const Dimension& d) {
  if (d == dim::kNone) return "";
  if (d == dim::kLength) return "m";
  if (d == dim::kMass) return "kg";
  if (d == dim::kTime) return "s";
  if (d == dim::kVelocity) return "m/s";
  if (d == dim::kAcceleration) return "m/s^2";
  if (d == dim::kDensity) return "kg/m^3";
  if (d == dim::kForce) return "N";
  if (d == dim::kPressure) return "Pa";
  if (d == dim::kEnergy) return "J";
  if (d == dim::kRate) return "1/s";
  std::string s;
  auto put = [&](const char* sym, int e) {
    if (e == 0) return;
    if (!s.empty()) s += " ";
    s += sym;
    if (e != 1) s += "^" + std::to_string(e);
  };
  put("kg", d.mass);
  put("m", d.length);
  put("s", d.time);
  return s;
}

std::string describe(const Dimension& d) {
  const char* name = nullptr;
  if (d == dim::kNone) return "dimensionless number";
  if (d == dim::kLength) name = "length";
  if (d == dim::kMass) name = "mass";
  if (d == dim::kTime) name = "time";
  if (d == dim::kVelocity) name = "velocity";
  if (d == dim::kAcceleration) name = "acceleration";
  if (d == dim::kDensity) name = "density";
  if (d == dim::kForce) name = "force";
  if (d == dim::kPressure) name = "pressure";
  if (d == dim::kEnergy) name = "energy";
  if (d == dim::kRate) name = "rate";
  std::string sym = si_symbol(d);
  return name ? std::string(name) + " (" + sym + ")" : "quantity in " + sym;
}

Unit parse_unit(std::string_view text) {
  Unit total;
  size_t i = 0;
  bool divide_next = false;
  bool expect_term = true;
  while (i < text.size()) {
    char c = text[i];
    if (c == ' ' || c == '*' || c == '.') {
      ++i;
      continue;
    }
    if (c == '/') {
      if (expect_term && i != 0) throw std::invalid_argument("misplaced '/' in unit");
      divide_next = true;
      expect_term = true;
      ++i;
      continue;
    }
    size_t start = i;
    if (c == '1') {
      ++i;
    } else {
      while (i < text.size() && is_unit_char(text[i])) ++i;
    }
    if (i == start) throw std::invalid_argument("unexpected '" + std::string(1, c) + "' in unit");
    std::string_view sym = text.substr(start, i - start);
    Unit u;
    if (!lookup_symbol(sym, u))
      throw std::invalid_argument("unknown unit '" + std::string(sym) + "'");
    int power = 1;
    if (i < text.size() && text[i] == '^') {
      ++i;
      size_t pstart = i;
      if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
      while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
      auto [ptr, ec] = std::from_chars(text.data() + (text[pstart] == '+' ? pstart + 1 : pstart),
                                       text.data() + i, power);
      if (ec != std::errc() || ptr != text.data() + i)
        throw std::invalid_argument("bad exponent in unit");
    }
    if (divide_next) power = -power;
    divide_next = false;
    expect_term = false;
    const int ap = power < 0 ? -power : power;
    const double num = std::pow(u.numerator, ap), den = std::pow(u.denominator, ap);
    if (power > 0) {
      total.numerator *= num;
      total.denominator *= den;
    } else {
      total.numerator *= den;
      total.denominator *= num;
    }
    total.dimension = add(total.dimension, scaled(u.dimension, power));
  }
  if (divide_next) throw std::invalid_argument("unit ends with '/'");
  return total;
}

double parse_quantity(std::string_view text, const Dimension& expected) {
  size_t b = text.find_first_not_of(" \t");
  if (b == std::string_view::npos) throw std::invalid_argument("empty value");
  text = text.substr(b);
  double value = 0.0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc()) throw std::invalid_argument("'" + std::string(text) + "' is not a number");
  std::string_view rest(ptr, text.data() + text.size() - ptr);
  size_t r = rest.find_first_not_of(" \t");
  if (r == std::string_view::npos) return value;  // plain SI number
  rest = rest.substr(r);
  while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t')) rest.remove_suffix(1);
  Unit u = parse_unit(rest);
  if (!(u.dimension == expected)) {
    throw std::invalid_argument("unit '" + std::string(rest) + "' is a " + describe(u.dimension) +
                                ", expected a " + describe(expected));
  }
  return u.convert(value);
}

}  // namespace aggfit
