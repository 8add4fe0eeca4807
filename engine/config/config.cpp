#include "engine/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "engine/core/errors.hpp"
#include "engine/core/format.hpp"
#include "engine/core/hash.hpp"
#include "engine/core/suggest.hpp"

namespace aggfit {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : path) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

bool parse_index(const std::string& s, std::size_t& out) {
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

std::string join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

std::string with_unit(double v, const Dimension& d) {
  std::string sym = si_symbol(d);
  return sym.empty() ? shortest(v) : shortest(v) + " " + sym;
}

// Where a YAML node came from, for messages: "file:12: " or "file: "; an override is one line
// and has no line numbers.
std::string where(const std::string& origin, bool lines, const YAML::Node& node) {
  if (!lines) return origin + ": ";
  const YAML::Mark m = node.Mark();
  if (m.line >= 0 && !m.is_null()) return origin + ":" + std::to_string(m.line + 1) + ": ";
  return origin + ": ";
}

double parse_number_node(const YAML::Node& n, const Dimension& d) {
  if (!n.IsScalar()) throw std::invalid_argument("expected a number");
  return parse_quantity(n.Scalar(), d);
}

// Walks a YAML document against the schema and writes values into the config's maps.
class Merger {
 public:
  Merger(const std::string& origin, std::map<std::string, ConfigValue>& values,
         std::map<std::string, std::size_t>& sizes,
         std::function<void(const SchemaNode&, const std::string&)> fill, bool lines = true)
      : origin_(origin), lines_(lines), values_(values), sizes_(sizes), fill_(std::move(fill)) {}

  void merge(const YAML::Node& n, const SchemaNode& s, const std::string& path) {
    switch (s.type) {
      case SchemaNode::Type::kSection:
        merge_section(n, s, path);
        break;
      case SchemaNode::Type::kList:
        merge_list(n, s, path);
        break;
      case SchemaNode::Type::kLeaf:
        merge_leaf(n, s, path);
        break;
    }
  }

  void merge_section(const YAML::Node& n, const SchemaNode& s, const std::string& path) {
    if (n.IsNull()) return;
    if (!n.IsMap()) fail(n, path, "expected a section of keys");
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (!seen.insert(key).second)
        fail(it->first, join(path, key), "given twice (the second would silently win)");
      const SchemaNode* c = s.child(key);
      if (!c) fail(it->first, join(path, key), unknown_key_message(s, key));
      merge(it->second, *c, join(path, key));
    }
  }

  void merge_list(const YAML::Node& n, const SchemaNode& s, const std::string& path) {
    if (!n.IsSequence() && !n.IsNull()) fail(n, path, "expected a list");
    // A list in a file replaces the whole list.
    const std::string prefix = path + ".";
    for (auto it = values_.lower_bound(prefix);
         it != values_.end() && it->first.compare(0, prefix.size(), prefix) == 0;) {
      it = values_.erase(it);
    }
    std::size_t count = n.IsNull() ? 0 : n.size();
    sizes_[path] = count;
    for (std::size_t k = 0; k < count; ++k) {
      const std::string item = path + "." + std::to_string(k);
      SchemaNode item_section = s;
      item_section.type = SchemaNode::Type::kSection;
      fill_(item_section, item);
      merge_section(n[k], item_section, item);
    }
  }

  void merge_leaf(const YAML::Node& n, const SchemaNode& s, const std::string& path) {
    try {
      values_[path] = parse_leaf(n, s);
    } catch (const std::invalid_argument& e) {
      fail(n, path, e.what());
    }
  }

  static ConfigValue parse_leaf(const YAML::Node& n, const SchemaNode& s) {
    auto check = [&](double v) {
      if (!s.rule.admits(v)) throw std::invalid_argument(shortest(v) + ": " + s.rule.describe());
      return v;
    };
    switch (s.kind) {
      case ValueKind::kNumber: {
        double v = parse_number_node(n, s.dimension);
        if (!std::isfinite(v)) throw std::invalid_argument("must be finite");
        return check(v);
      }
      case ValueKind::kInteger: {
        if (!n.IsScalar()) throw std::invalid_argument("expected an integer");
        const std::string& t = n.Scalar();
        std::int64_t v = 0;
        auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || p != t.data() + t.size())
          throw std::invalid_argument("'" + t + "' is not an integer");
        check(static_cast<double>(v));
        return v;
      }
      case ValueKind::kBool: {
        bool v = false;
        if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
          throw std::invalid_argument("expected true or false");
        return v;
      }
      case ValueKind::kString:
        if (!n.IsScalar()) throw std::invalid_argument("expected a string");
        return n.Scalar();
      case ValueKind::kChoice: {
        if (!n.IsScalar()) throw std::invalid_argument("expected a name");
        const std::string& t = n.Scalar();
        if (std::find(s.choices.begin(), s.choices.end(), t) == s.choices.end()) {
          std::string all;
          for (const auto& c : s.choices) all += (all.empty() ? "" : ", ") + c;
          throw std::invalid_argument("'" + t + "' is not one of: " + all);
        }
        return t;
      }
      case ValueKind::kVector3: {
        if (!n.IsSequence() || n.size() != 3)
          throw std::invalid_argument("expected a list of three numbers, e.g. [0, 0, 1]");
        Vec3 v{parse_number_node(n[0], s.dimension), parse_number_node(n[1], s.dimension),
               parse_number_node(n[2], s.dimension)};
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
          throw std::invalid_argument("must be finite");
        return v;
      }
    }
    throw std::invalid_argument("unsupported value kind");
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& path, const std::string& msg) {
    throw ConfigError(where(origin_, lines_, n) + path + ": " + msg);
  }

  static std::string unknown_key_message(const SchemaNode& s, const std::string& key) {
    std::vector<std::string> names;
    for (const auto& c : s.children) names.push_back(c.name);
    const std::string best = closest(key, names);  // only close matches
    std::string msg = "unknown key";
    if (!best.empty()) msg += " (did you mean '" + best + "'?)";
    return msg;
  }

 private:
  const std::string& origin_;
  bool lines_;  // a file's nodes have line numbers; an override's do not
  std::map<std::string, ConfigValue>& values_;
  std::map<std::string, std::size_t>& sizes_;
  std::function<void(const SchemaNode&, const std::string&)> fill_;
};

void emit_node(YAML::Emitter& out, const SchemaNode& s, const std::string& path,
               const std::map<std::string, ConfigValue>& values,
               const std::map<std::string, std::size_t>& sizes);

void emit_section_body(YAML::Emitter& out, const SchemaNode& s, const std::string& path,
                       const std::map<std::string, ConfigValue>& values,
                       const std::map<std::string, std::size_t>& sizes) {
  out << YAML::BeginMap;
  for (const auto& c : s.children) {
    out << YAML::Key << c.name << YAML::Value;
    emit_node(out, c, join(path, c.name), values, sizes);
  }
  out << YAML::EndMap;
}

void emit_node(YAML::Emitter& out, const SchemaNode& s, const std::string& path,
               const std::map<std::string, ConfigValue>& values,
               const std::map<std::string, std::size_t>& sizes) {
  if (s.type == SchemaNode::Type::kSection) {
    emit_section_body(out, s, path, values, sizes);
    return;
  }
  if (s.type == SchemaNode::Type::kList) {
    auto it = sizes.find(path);
    std::size_t count = it == sizes.end() ? 0 : it->second;
    out << YAML::BeginSeq;
    for (std::size_t k = 0; k < count; ++k)
      emit_section_body(out, s, path + "." + std::to_string(k), values, sizes);
    out << YAML::EndSeq;
    return;
  }
  const ConfigValue& v = values.at(path);
  switch (s.kind) {
    case ValueKind::kNumber:
      if (s.dimension == dim::kNone)
        out << shortest(std::get<double>(v));
      else
        out << with_unit(std::get<double>(v), s.dimension);
      break;
    case ValueKind::kInteger:
      out << std::get<std::int64_t>(v);
      break;
    case ValueKind::kBool:
      out << std::get<bool>(v);
      break;
    case ValueKind::kString:
    case ValueKind::kChoice:
      out << YAML::DoubleQuoted << std::get<std::string>(v);
      break;
    case ValueKind::kVector3: {
      const Vec3& a = std::get<Vec3>(v);
      out << YAML::Flow << YAML::BeginSeq;
      for (int k = 0; k < 3; ++k) {
        if (s.dimension == dim::kNone)
          out << shortest(a[k]);
        else
          out << with_unit(a[k], s.dimension);
      }
      out << YAML::EndSeq;
      break;
    }
  }
}

}  // namespace

Config::Config(const SchemaNode& root) : root_(&root) { fill_defaults(root, ""); }

void Config::fill_defaults(const SchemaNode& node, const std::string& prefix) {
  for (const auto& c : node.children) {
    const std::string path = join(prefix, c.name);
    switch (c.type) {
      case SchemaNode::Type::kSection:
        fill_defaults(c, path);
        break;
      case SchemaNode::Type::kList:
        list_sizes_[path] = 0;
        break;
      case SchemaNode::Type::kLeaf:
        values_[path] = c.default_value;
        break;
    }
  }
}

Config Config::from_file(const std::string& path, const SchemaNode& root) {
  // A device or a FIFO would be read forever or block: a config is a regular file of text.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw ConfigError(path + ": cannot open config file (no such file)");
  if (!std::filesystem::is_regular_file(status))
    throw ConfigError(path +
                      ": not a regular file (a directory, device or pipe): a config is a "
                      "YAML file");
  constexpr std::uintmax_t kMaxBytes = 1 << 20;
  if (std::filesystem::file_size(path, ec) > kMaxBytes)
    throw ConfigError(path + ": larger than 1 MiB: not a config file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return from_yaml(ss.str(), path, root);
}

Config Config::from_yaml(const std::string& text, const std::string& origin,
                         const SchemaNode& root) {
  Config c(root);
  c.origin_ = origin;
  c.merge_yaml(text);
  return c;
}

void Config::merge_yaml(const std::string& text) {
  YAML::Node doc;
  try {
    const std::vector<YAML::Node> docs = YAML::LoadAll(text);
    if (docs.size() > 1)
      throw ConfigError(origin_ + ":" + std::to_string(docs[1].Mark().line + 1) +
                        ": a second YAML document (after ---): a config is one document");
    if (!docs.empty()) doc = docs[0];
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin_ + ":" + std::to_string(e.mark.line + 1) +
                      ": YAML syntax error: " + e.msg);
  }
  if (!doc.IsNull() && !doc.IsMap())
    throw ConfigError(origin_ + ": expected a mapping of sections at the top level");
  Merger m(origin_, values_, list_sizes_,
           [this](const SchemaNode& s, const std::string& p) { fill_defaults(s, p); });
  m.merge_section(doc, *root_, "");
}

void Config::apply_override(const std::string& assignment, const std::string& source) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(source + " '" + assignment + "': expected dotted.key=value");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  // Resolve the path in the schema, creating list items on append (index == size).
  const SchemaNode* node = root_;
  std::string walked;
  bool ends_at_item = false;  // the path names a list item ("walls.1"), not a key
  for (const std::string& part : split_path(path)) {
    if (node->type == SchemaNode::Type::kList && !ends_at_item) {
      std::size_t idx = 0;
      std::size_t& size = list_sizes_[walked];
      if (!parse_index(part, idx) || idx > size) {
        throw ConfigError(source + ": " + join(walked, part) + ": list index must be 0.." +
                          std::to_string(size) + " (" + std::to_string(size) + " appends an item)");
      }
      if (idx == size) {
        fill_defaults(*node, join(walked, part));
        ++size;
      }
      walked = join(walked, part);
      ends_at_item = true;
      continue;
    }
    ends_at_item = false;
    const SchemaNode* c = node->type == SchemaNode::Type::kLeaf ? nullptr : node->child(part);
    if (!c)
      throw ConfigError(source + ": " + join(walked, part) + ": " +
                        Merger::unknown_key_message(*node, part));
    node = c;
    walked = join(walked, part);
  }
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": " + path + ": YAML syntax error in value: " + e.msg);
  }
  // The Merger keeps a reference to source, which outlives it.
  Merger m(
      source, values_, list_sizes_,
      [this](const SchemaNode& s, const std::string& p) { fill_defaults(s, p); }, false);
  if (ends_at_item) {
    // An item was addressed by index: the value is that item's section of keys.
    SchemaNode item = *node;
    item.type = SchemaNode::Type::kSection;
    m.merge_section(value, item, path);
  } else {
    m.merge(value, *node, path);
  }
}

const SchemaNode& Config::leaf(const std::string& path) const {
  const SchemaNode* node = root_;
  bool at_item = false;
  for (const auto& part : split_path(path)) {
    if (node->type == SchemaNode::Type::kList && !at_item) {
      std::size_t idx = 0;
      if (!parse_index(part, idx)) throw ConfigError("config: " + path + ": expected a list index");
      at_item = true;
      continue;
    }
    at_item = false;
    node = node->type == SchemaNode::Type::kLeaf ? nullptr : node->child(part);
    if (!node) throw ConfigError("config: unknown key '" + path + "'");
  }
  if (node->type != SchemaNode::Type::kLeaf)
    throw ConfigError("config: '" + path + "' is a section, not a value");
  return *node;
}

const ConfigValue& Config::value(const std::string& path, ValueKind kind) const {
  const SchemaNode& s = leaf(path);
  bool ok = s.kind == kind || (kind == ValueKind::kString && s.kind == ValueKind::kChoice);
  if (!ok) throw ConfigError("config: " + path + ": is not " + ValueKindToString(kind));
  auto it = values_.find(path);
  if (it == values_.end()) throw ConfigError("config: " + path + ": no such list item");
  return it->second;
}

double Config::number(const std::string& path) const {
  return std::get<double>(value(path, ValueKind::kNumber));
}
std::int64_t Config::integer(const std::string& path) const {
  return std::get<std::int64_t>(value(path, ValueKind::kInteger));
}
bool Config::boolean(const std::string& path) const {
  return std::get<bool>(value(path, ValueKind::kBool));
}
const std::string& Config::text(const std::string& path) const {
  return std::get<std::string>(value(path, ValueKind::kString));
}
Vec3 Config::vector3(const std::string& path) const {
  return std::get<Vec3>(value(path, ValueKind::kVector3));
}
std::size_t Config::list_size(const std::string& path) const {
  auto it = list_sizes_.find(path);
  if (it == list_sizes_.end()) throw ConfigError("config: '" + path + "' is not a list");
  return it->second;
}
bool Config::is_number(const std::string& path) const {
  try {
    return leaf(path).kind == ValueKind::kNumber;
  } catch (const ConfigError&) {
    return false;
  }
}

void Config::set_number(const std::string& path, double v) {
  const SchemaNode& s = leaf(path);
  if (s.kind != ValueKind::kNumber) throw ConfigError("config: " + path + ": is not a number");
  if (!std::isfinite(v) || !s.rule.admits(v))
    throw ConfigError("config: " + path + " = " + shortest(v) + ": " + s.rule.describe());
  values_[path] = v;
}

void Config::set_vector3(const std::string& path, const Vec3& v) {
  if (leaf(path).kind != ValueKind::kVector3)
    throw ConfigError("config: " + path + ": is not a vector");
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw ConfigError("config: " + path + ": must be finite");
  values_[path] = v;
}

std::string Config::to_yaml() const {
  YAML::Emitter out;
  out << YAML::Comment("aggfit resolved config: every key, SI values with their unit");
  emit_section_body(out, *root_, "", values_, list_sizes_);
  return std::string(out.c_str()) + "\n";
}

std::uint64_t Config::yaml_hash(const std::vector<std::string>& skipped) const {
  std::istringstream in(to_yaml());
  std::string line;
  bool skip = false;
  Fnv1a h;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ' && line[0] != '#') {
      const std::string section = line.substr(0, line.find(':'));
      skip = std::find(skipped.begin(), skipped.end(), section) != skipped.end();
    }
    if (!skip) h.add(line);
  }
  return h.value();
}

std::string Config::hash() const {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx",
                static_cast<unsigned long long>(yaml_hash({"parallel"})));
  return text;
}

}  // namespace aggfit
