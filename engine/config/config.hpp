// A resolved, validated aggfit config: values in SI keyed by dotted path
// ("material.shear_modulus", "simulate.walls.1.velocity"). Built from the schema defaults,
// a YAML file and `--set dotted.key=value` overrides; every error names the file (and line),
// the dotted key and the rule broken.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/config/schema.hpp"

namespace aggfit {

class Config {
 public:
  // All defaults of `root` (lists empty). The engine's schema by default; a layer that adds
  // sections passes its own root (calibrate/schema.hpp's aggfit_schema()).
  explicit Config(const SchemaNode& root = engine_schema());

  // Defaults overlaid with the YAML file. Throws ConfigError naming file, line and key.
  static Config from_file(const std::string& path, const SchemaNode& root = engine_schema());
  // Defaults overlaid with YAML text; `origin` names it in messages.
  static Config from_yaml(const std::string& text, const std::string& origin,
                          const SchemaNode& root = engine_schema());

  // Applies "dotted.key=value"; value is YAML ("400 nm", "[0, 0, -1]", "true"). `source` names
  // where the assignment came from in messages ("--set: bond.radius: must be positive").
  void apply_override(const std::string& assignment, const std::string& source = "--set");

  double number(const std::string& path) const;
  std::int64_t integer(const std::string& path) const;
  bool boolean(const std::string& path) const;
  const std::string& text(const std::string& path) const;  // strings and choices
  Vec3 vector3(const std::string& path) const;
  std::size_t list_size(const std::string& path) const;
  bool is_number(const std::string& path) const;

  // Sets a numeric key, checking its rule (used by calibration and sweeps).
  void set_number(const std::string& path, double value);
  // Sets a vector key (used by the similarity transforms).
  void set_vector3(const std::string& path, const Vec3& value);

  // The resolved config as YAML, SI values with their unit, keys in schema order.
  std::string to_yaml() const;
  // What every output file records as `config_hash`: FNV-1a (64 bit, 16 hex digits) over
  // to_yaml() without its `parallel` section (how a run is spread over threads and ranks does
  // not change its numbers). The same config and overrides give the same hash on any machine.
  std::string hash() const;
  // FNV-1a over to_yaml() without the top-level sections named in `skipped`: hash() skips
  // `parallel`, a journal's model hash every study section.
  std::uint64_t yaml_hash(const std::vector<std::string>& skipped) const;
  const std::string& origin() const { return origin_; }
  // The schema the config was loaded against (its keys, their dimensions, which sections are
  // study sections).
  const SchemaNode& schema() const { return *root_; }

 private:
  void merge_yaml(const std::string& text);
  const SchemaNode& leaf(const std::string& path) const;
  const ConfigValue& value(const std::string& path, ValueKind kind) const;
  void fill_defaults(const SchemaNode& node, const std::string& prefix);

  const SchemaNode* root_;
  std::string origin_ = "<defaults>";
  std::map<std::string, ConfigValue> values_;
  std::map<std::string, std::size_t> list_sizes_;
};

}  // namespace aggfit
