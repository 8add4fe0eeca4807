// Typed options bound once to the config schema (Ceres Solver::Options + IsValid): each options
// struct has one table of its numeric fields with the dotted config key, dimension, rule and
// doc. The default is the field's in-class initializer, so it is written once, in the struct;
// the table generates the struct's part of the schema, reads a config into the struct and
// validates a struct built in code, all with the same rule. A field whose config key takes a
// sentinel (bond.youngs_modulus: 0 = the particles' E) says so with `config_default` and its
// doc; whoever resolves the sentinel is named there.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/config/config.hpp"
#include "engine/config/schema.hpp"
#include "engine/core/format.hpp"

namespace aggfit {

template <class Options>
struct Binding {
  const char* key;         // dotted config key, e.g. "bond.strength_factor"
  double Options::*field;  // the struct's field
  Dimension dimension;     // SI dimension of the value
  Rule rule;               // valid range, for the config and for the struct
  const char* doc;         // one line for the schema and the resolved config
  std::optional<double> config_default = std::nullopt;  // a sentinel instead of the field's default
};

template <class Options>
using BindingTable = std::vector<Binding<Options>>;

namespace binding {

// The key's last part ("strength_factor" of "bond.strength_factor").
inline std::string leaf_name(const char* key) {
  const std::string_view k(key);
  const std::size_t dot = k.rfind('.');
  return std::string(dot == std::string_view::npos ? k : k.substr(dot + 1));
}

// Schema leaves of the table's keys in `section` (the key's part before its last dot), in table
// order, with the struct's defaults.
template <class Options>
std::vector<SchemaNode> schema_leaves(const BindingTable<Options>& table,
                                      std::string_view section) {
  const Options defaults{};
  std::vector<SchemaNode> out;
  for (const Binding<Options>& b : table) {
    const std::string_view k(b.key);
    const std::size_t dot = k.rfind('.');
    if ((dot == std::string_view::npos ? std::string_view{} : k.substr(0, dot)) != section)
      continue;
    out.push_back(schema::number(leaf_name(b.key), b.dimension,
                                 b.config_default.value_or(defaults.*b.field), b.rule, b.doc));
  }
  return out;
}

// Reads every bound key of `c` into `o`.
template <class Options>
void read(const Config& c, const BindingTable<Options>& table, Options& o) {
  for (const Binding<Options>& b : table) o.*b.field = c.number(b.key);
}

// The first bound field of `o` out of its rule, as "key = value: rule", or "".
template <class Options>
std::string validate(const Options& o, const BindingTable<Options>& table) {
  for (const Binding<Options>& b : table) {
    const double v = o.*b.field;
    if (!(std::isfinite(v) && b.rule.admits(v)))
      return std::string(b.key) + " = " + shortest(v) + ": " + b.rule.describe();
  }
  return "";
}

}  // namespace binding
}  // namespace aggfit
