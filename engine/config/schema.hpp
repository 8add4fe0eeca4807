// The declared shape of an aggfit config: every key, its type, unit, default, rule and doc.
// A config file may only contain keys declared here; every key has a default.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "engine/core/units.hpp"
#include "engine/core/vec3.hpp"

namespace aggfit {

using ConfigValue = std::variant<double, std::int64_t, bool, std::string, Vec3>;

enum class ValueKind { kNumber, kInteger, kBool, kString, kChoice, kVector3 };

// Stable names used in error messages ("a number", "an integer", ...).
const char* ValueKindToString(ValueKind k);

// A closed or open interval a numeric value must lie in.
struct Rule {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Rule any() { return {}; }
  static Rule positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Rule nonnegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Rule closed(double a, double b) { return {a, b, false, false}; }
  static Rule open_closed(double a, double b) { return {a, b, true, false}; }
  static Rule closed_open(double a, double b) { return {a, b, false, true}; }

  bool admits(double v) const;
  // "must be > 0", "must be in [0, 1]".
  std::string describe() const;
};

struct SchemaNode {
  enum class Type { kSection, kList, kLeaf };

  std::string name;
  Type type = Type::kLeaf;
  std::string doc;
  // Top-level sections only: the section steers studies (calibration, sweeps, import, threads)
  // and is not part of the model: journals' model hashes and the similarity transform skip it.
  bool study = false;
  // Sections: their keys. Lists: the keys of one item.
  std::vector<SchemaNode> children;
  // Leaves only.
  ValueKind kind = ValueKind::kNumber;
  Dimension dimension;
  ConfigValue default_value;
  Rule rule;
  std::vector<std::string> choices;

  const SchemaNode* child(const std::string& key) const;
};

// Builders used by the schema definitions (engine/config/engine_schema.cpp and each layer's own
// sections, e.g. calibrate/experiment/experiment_schema.cpp).
namespace schema {
SchemaNode section(std::string name, std::string doc, std::vector<SchemaNode> children);
SchemaNode list(std::string name, std::string doc, std::vector<SchemaNode> item);
SchemaNode number(std::string name, Dimension d, double def, Rule rule, std::string doc);
SchemaNode integer(std::string name, std::int64_t def, Rule rule, std::string doc);
SchemaNode boolean(std::string name, bool def, std::string doc);
SchemaNode text(std::string name, std::string def, std::string doc);
SchemaNode choice(std::string name, std::string def, std::vector<std::string> choices,
                  std::string doc);
SchemaNode vector3(std::string name, Dimension d, Vec3 def, std::string doc);
// Marks a top-level section as a study section (SchemaNode::study).
SchemaNode study(SchemaNode section);
// `base` (a root) with a layer's own top-level sections appended. A layer above the engine adds
// only study sections (the model is the engine's, so what a model hash or the similarity
// transform covers cannot depend on which layer loaded the config) and no name twice: throws
// std::logic_error otherwise.
SchemaNode extended(const SchemaNode& base, std::vector<SchemaNode> sections);
}  // namespace schema

// Every number leaf of the model (top-level sections not marked study, lists excluded), as its
// dotted path and node, in schema order.
std::vector<std::pair<std::string, const SchemaNode*>> model_numbers(const SchemaNode& root);
// The same for the vector leaves (gravity, the packing box, ...).
std::vector<std::pair<std::string, const SchemaNode*>> model_vectors(const SchemaNode& root);

// The SI unit of the number leaf at `dotted_path` ("m", "Pa", "1" for a dimensionless key), as
// output files record it; "?" where the path names no number leaf of `root`.
std::string si_unit_of(const SchemaNode& root, const std::string& dotted_path);
// The units of a study's parameters, joined by ", ": the `unit` of a dataset with one column
// per parameter.
std::string si_units_of(const SchemaNode& root, const std::vector<std::string>& dotted_paths);

// The engine's schema (root section): every model key and `parallel`. The full schema of an
// aggfit config, with the study sections of the layers above, is calibrate/schema.hpp's
// aggfit_schema().
const SchemaNode& engine_schema();

}  // namespace aggfit
