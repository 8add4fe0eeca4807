// The searched parameters (MODEL.md §12): named config keys with bounds and a scale.
// Optimizers work in the unit box u in [0, 1]^n (log10 for log-scaled parameters, then scaled
// to the box); reports are always in physical units.
#pragma once

#include <string>
#include <vector>

namespace aggfit {

class Config;

struct Parameter {
  std::string path;  // dotted config key
  double lower = 0, upper = 0;
  bool log = true;
  double initial = 0;  // physical; 0 = centre of the box
};

class ParameterSpace {
 public:
  ParameterSpace() = default;
  // Checks every parameter against the schema (a numeric key, bounds admitted by its rule,
  // lower < upper, positive for log). Throws ConfigError naming
  // calibration.parameters.K.<field>.
  ParameterSpace(std::vector<Parameter> p, const Config& base);
  static ParameterSpace from_config(const Config& c);

  std::size_t size() const { return p_.size(); }
  const Parameter& operator[](std::size_t k) const { return p_[k]; }
  const std::vector<Parameter>& parameters() const { return p_; }

  double to_physical(std::size_t k, double u) const;
  double to_unit(std::size_t k, double x) const;
  std::vector<double> to_physical(const std::vector<double>& u) const;
  std::vector<double> to_unit(const std::vector<double>& x) const;
  // d x / d u at u: for converting standard errors.
  double derivative(std::size_t k, double u) const;
  std::vector<double> initial_unit() const;

  // `base` with the parameters set to x (physical).
  Config apply(const Config& base, const std::vector<double>& x) const;

 private:
  std::vector<Parameter> p_;
};

}  // namespace aggfit
