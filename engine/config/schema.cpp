#include "engine/config/schema.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "engine/core/format.hpp"

namespace aggfit {
const char* ValueKindToString(ValueKind k) {
  switch (k) {
    case ValueKind::kNumber:
      return "a number";
    case ValueKind::kInteger:
      return "an integer";
    case ValueKind::kBool:
      return "true or false";
    case ValueKind::kString:
      return "a string";
    case ValueKind::kChoice:
      return "one of the listed names";
    case ValueKind::kVector3:
      return "a list of three numbers";
  }
  return "?";
}

bool Rule::admits(double v) const {
  if (std::isnan(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Rule::describe() const {
  bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string("must be in ") + (lo_open ? "(" : "[") + shortest(lo) + ", " + shortest(hi) +
           (hi_open ? ")" : "]");
  }
  if (has_lo) return std::string("must be ") + (lo_open ? "> " : ">= ") + shortest(lo);
  if (has_hi) return std::string("must be ") + (hi_open ? "< " : "<= ") + shortest(hi);
  return "must be a finite number";
}

const SchemaNode* SchemaNode::child(const std::string& key) const {
  for (const auto& c : children)
    if (c.name == key) return &c;
  return nullptr;
}

namespace {

void collect_leaves(const SchemaNode& n, const std::string& path, ValueKind kind,
                    std::vector<std::pair<std::string, const SchemaNode*>>& out) {
  for (const SchemaNode& c : n.children) {
    const std::string key = path.empty() ? c.name : path + "." + c.name;
    if (c.type == SchemaNode::Type::kSection) {
      if (!(path.empty() && c.study)) collect_leaves(c, key, kind, out);
    } else if (c.type == SchemaNode::Type::kLeaf && c.kind == kind) {
      out.emplace_back(key, &c);
    }
  }
}

}  // namespace

std::vector<std::pair<std::string, const SchemaNode*>> model_numbers(const SchemaNode& root) {
  std::vector<std::pair<std::string, const SchemaNode*>> out;
  collect_leaves(root, "", ValueKind::kNumber, out);
  return out;
}

std::vector<std::pair<std::string, const SchemaNode*>> model_vectors(const SchemaNode& root) {
  std::vector<std::pair<std::string, const SchemaNode*>> out;
  collect_leaves(root, "", ValueKind::kVector3, out);
  return out;
}

namespace schema {

SchemaNode study(SchemaNode section) {
  section.study = true;
  return section;
}

SchemaNode extended(const SchemaNode& base, std::vector<SchemaNode> sections) {
  SchemaNode root = base;
  for (SchemaNode& s : sections) {
    if (!s.study)
      throw std::logic_error("schema: section " + s.name +
                             " is added above the engine but not marked study");
    if (root.child(s.name) != nullptr)
      throw std::logic_error("schema: section " + s.name + " is declared twice");
    root.children.push_back(std::move(s));
  }
  return root;
}

SchemaNode section(std::string name, std::string doc, std::vector<SchemaNode> children) {
  SchemaNode n;
  n.name = std::move(name);
  n.type = SchemaNode::Type::kSection;
  n.doc = std::move(doc);
  n.children = std::move(children);
  return n;
}

SchemaNode list(std::string name, std::string doc, std::vector<SchemaNode> item) {
  SchemaNode n = section(std::move(name), std::move(doc), std::move(item));
  n.type = SchemaNode::Type::kList;
  return n;
}

static SchemaNode leaf(std::string name, ValueKind kind, ConfigValue def, std::string doc) {
  SchemaNode n;
  n.name = std::move(name);
  n.type = SchemaNode::Type::kLeaf;
  n.kind = kind;
  n.default_value = std::move(def);
  n.doc = std::move(doc);
  return n;
}

SchemaNode number(std::string name, Dimension d, double def, Rule rule, std::string doc) {
  SchemaNode n = leaf(std::move(name), ValueKind::kNumber, def, std::move(doc));
  n.dimension = d;
  n.rule = rule;
  return n;
}

SchemaNode integer(std::string name, std::int64_t def, Rule rule, std::string doc) {
  SchemaNode n = leaf(std::move(name), ValueKind::kInteger, def, std::move(doc));
  n.rule = rule;
  return n;
}

SchemaNode boolean(std::string name, bool def, std::string doc) {
  return leaf(std::move(name), ValueKind::kBool, def, std::move(doc));
}

SchemaNode text(std::string name, std::string def, std::string doc) {
  return leaf(std::move(name), ValueKind::kString, std::move(def), std::move(doc));
}

SchemaNode choice(std::string name, std::string def, std::vector<std::string> choices,
                  std::string doc) {
  SchemaNode n = leaf(std::move(name), ValueKind::kChoice, std::move(def), std::move(doc));
  n.choices = std::move(choices);
  return n;
}

SchemaNode vector3(std::string name, Dimension d, Vec3 def, std::string doc) {
  SchemaNode n = leaf(std::move(name), ValueKind::kVector3, def, std::move(doc));
  n.dimension = d;
  return n;
}

}  // namespace schema
std::string si_unit_of(const SchemaNode& root, const std::string& dotted_path) {
  const SchemaNode* node = &root;
  std::size_t begin = 0;
  while (node != nullptr && begin <= dotted_path.size()) {
    const std::size_t dot = dotted_path.find('.', begin);
    const std::string key = dotted_path.substr(begin, dot - begin);
    // A list item's index ("walls.1.velocity") steps into the list's item keys.
    const bool index = node->type == SchemaNode::Type::kList && !key.empty() &&
                       key.find_first_not_of("0123456789") == std::string::npos;
    if (!index) node = node->child(key);
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  if (node == nullptr || node->type != SchemaNode::Type::kLeaf) return "?";
  if (node->kind == ValueKind::kInteger) return "1";
  if (node->kind != ValueKind::kNumber) return "?";
  const std::string symbol = si_symbol(node->dimension);
  return symbol.empty() ? "1" : symbol;
}

std::string si_units_of(const SchemaNode& root, const std::vector<std::string>& dotted_paths) {
  std::string units;
  for (const std::string& p : dotted_paths)
    units += (units.empty() ? "" : ", ") + si_unit_of(root, p);
  return units;
}

}  // namespace aggfit
