#include "calibrate/core/parameter_space.hpp"

#include <algorithm>
#include <cmath>

#include "engine/config/config.hpp"
#include "engine/core/errors.hpp"

namespace aggfit {

ParameterSpace::ParameterSpace(std::vector<Parameter> p, const Config& base) : p_(std::move(p)) {
  if (p_.empty()) throw ConfigError("calibration.parameters: at least one parameter is needed");
  for (std::size_t k = 0; k < p_.size(); ++k) {
    const std::string key = "calibration.parameters." + std::to_string(k) + ".";
    const Parameter& q = p_[k];
    if (q.path.empty()) throw ConfigError(key + "path: empty");
    if (q.path.rfind("calibration.", 0) == 0 || q.path.rfind("parallel.", 0) == 0)
      throw ConfigError(key + "path: " + q.path + " is not a model parameter");
    for (std::size_t j = 0; j < k; ++j)
      if (p_[j].path == q.path) throw ConfigError(key + "path: " + q.path + " is listed twice");
    try {
      if (!base.is_number(q.path))
        throw ConfigError(key + "path: " + q.path + " is not a numeric config key");
    } catch (const ConfigError& e) {
      throw ConfigError(key + "path: " + q.path + ": " + e.what());
    }
    if (!(q.lower < q.upper))
      throw ConfigError(key + "upper: must be > lower (" + std::to_string(q.lower) + ")");
    if (q.log && !(q.lower > 0)) throw ConfigError(key + "lower: must be > 0 for scale log");
    if (q.initial != 0 && (q.initial < q.lower || q.initial > q.upper))
      throw ConfigError(key + "initial: must be within [lower, upper]");
    for (double v : {q.lower, q.upper}) {
      Config probe = base;
      try {
        probe.set_number(q.path, v);
      } catch (const ConfigError& e) {
        throw ConfigError(key + (v == q.lower ? "lower: " : "upper: ") + e.what());
      }
    }
  }
}

ParameterSpace ParameterSpace::from_config(const Config& c) {
  std::vector<Parameter> p;
  for (std::size_t k = 0; k < c.list_size("calibration.parameters"); ++k) {
    const std::string key = "calibration.parameters." + std::to_string(k) + ".";
    Parameter q;
    q.path = c.text(key + "path");
    q.lower = c.number(key + "lower");
    q.upper = c.number(key + "upper");
    q.log = c.text(key + "scale") == "log";
    q.initial = c.number(key + "initial");
    p.push_back(q);
  }
  return ParameterSpace(std::move(p), c);
}

double ParameterSpace::to_physical(std::size_t k, double u) const {
  const Parameter& q = p_[k];
  u = std::clamp(u, 0.0, 1.0);
  if (!q.log) return q.lower + u * (q.upper - q.lower);
  const double a = std::log10(q.lower), b = std::log10(q.upper);
  if (u == 0.0) return q.lower;  // exact at the bounds
  if (u == 1.0) return q.upper;
  return std::pow(10.0, a + u * (b - a));
}

double ParameterSpace::to_unit(std::size_t k, double x) const {
  const Parameter& q = p_[k];
  if (!q.log) return (x - q.lower) / (q.upper - q.lower);
  const double a = std::log10(q.lower), b = std::log10(q.upper);
  return (std::log10(x) - a) / (b - a);
}

std::vector<double> ParameterSpace::to_physical(const std::vector<double>& u) const {
  std::vector<double> x;
  for (std::size_t k = 0; k < u.size(); ++k) x.push_back(to_physical(k, u[k]));
  return x;
}

std::vector<double> ParameterSpace::to_unit(const std::vector<double>& x) const {
  std::vector<double> u;
  for (std::size_t k = 0; k < x.size(); ++k) u.push_back(to_unit(k, x[k]));
  return u;
}

double ParameterSpace::derivative(std::size_t k, double u) const {
  const Parameter& q = p_[k];
  if (!q.log) return q.upper - q.lower;
  return to_physical(k, u) * std::log(10.0) * (std::log10(q.upper) - std::log10(q.lower));
}

std::vector<double> ParameterSpace::initial_unit() const {
  std::vector<double> u;
  for (std::size_t k = 0; k < p_.size(); ++k)
    u.push_back(p_[k].initial != 0 ? to_unit(k, p_[k].initial) : 0.5);
  return u;
}

Config ParameterSpace::apply(const Config& base, const std::vector<double>& x) const {
  Config c = base;
  for (std::size_t k = 0; k < p_.size(); ++k) c.set_number(p_[k].path, x[k]);
  return c;
}

}  // namespace aggfit
