#include "calibrate/experiment/reader_parts.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "engine/core/errors.hpp"

namespace aggfit::reader_detail {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

// A record or point count: a whole number in [0, 1e12] (casting a larger double is undefined;
// fuzzing found "Number of Points = 1e30").
bool parse_count(std::string_view text, std::size_t* n) {
  double v = 0;
  bool non_finite = false;
  if (!parse_number(text, false, &v, &non_finite)) return false;
  if (!(v >= 0 && v <= 1e12) || v != std::floor(v)) return false;
  *n = static_cast<std::size_t>(v);
  return true;
}

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0) name.erase(dot);
  return name;
}

std::optional<Unit> try_unit(std::string_view text) {
  if (trim(text).empty()) return std::nullopt;
  try {
    return parse_unit(trim(text));
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

Column parse_column(std::string_view header) {
  Column c;
  header = trim(header);
  c.header = std::string(header);
  std::string_view name = header;
  std::string_view unit;
  const char close = header.empty() ? '\0' : header.back();
  const char open = close == ')' ? '(' : close == ']' ? '[' : '\0';
  if (open != '\0' && header.find_last_of(open) != std::string_view::npos) {
    const auto at = header.find_last_of(open);
    name = header.substr(0, at);
    unit = header.substr(at + 1, header.size() - at - 2);
  } else {
    for (char sep : {'/', '_'}) {
      const auto at = header.find_last_of(sep);
      if (at != std::string_view::npos && at > 0 && try_unit(header.substr(at + 1))) {
        name = header.substr(0, at);
        unit = header.substr(at + 1);
        break;
      }
    }
  }
  c.name = lower(trim(name));
  c.unit_text = std::string(trim(unit));
  c.unit = try_unit(unit);
  return c;
}

std::string header_list(const std::vector<Column>& cols) {
  std::string s;
  for (const auto& c : cols) s += (s.empty() ? "'" : ", '") + c.header + "'";
  return s;
}

// Finds the column of one role; -1 if absent (errors for a named column that is missing or
// has the wrong unit).
int find_role(const std::vector<Column>& cols, const RoleSpec& spec, const std::string& path,
              std::size_t line, Unit* unit) {
  auto unit_of = [&](const Column& c) -> std::optional<Unit> {
    if (c.unit) return c.unit;
    if (!spec.default_unit->empty()) return try_unit(*spec.default_unit);
    return std::nullopt;
  };
  int found = -1;
  if (!spec.override_name->empty()) {
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (lower(cols[k].header) == lower(*spec.override_name) ||
          cols[k].name == lower(*spec.override_name))
        found = static_cast<int>(k);
    if (found < 0)
      throw DataFormatError(located(path, line,
                                    std::string("no column '") + *spec.override_name + "' (" +
                                        spec.key + "); the header has " + header_list(cols)));
  } else {
    for (std::size_t k = 0; k < cols.size() && found < 0; ++k) {
      const auto u = unit_of(cols[k]);
      const bool named =
          std::find(spec.names.begin(), spec.names.end(), cols[k].name) != spec.names.end();
      if (named && (!u || u->dimension == spec.dimension)) found = static_cast<int>(k);
    }
    if (found < 0) return -1;
  }
  const Column& c = cols[static_cast<std::size_t>(found)];
  const auto u = unit_of(c);
  if (!u)
    throw DataFormatError(
        located(path, line,
                std::string("column '") + c.header + "' has no unit" +
                    (c.unit_text.empty() ? "" : " that aggfit knows ('" + c.unit_text + "')") +
                    "; write it in the header, e.g. '" + c.name + " [" +
                    (spec.dimension == dim::kLength  ? "nm"
                     : spec.dimension == dim::kForce ? "uN"
                                                     : "s") +
                    "]', or set " + spec.key + "_unit"));
  if (u->dimension != spec.dimension)
    throw DataFormatError(located(path, line,
                                  std::string("column '") + c.header + "' is the " + spec.what +
                                      " but its unit '" + c.unit_text + "' is not a " +
                                      describe(spec.dimension)));
  *unit = *u;
  return found;
}

Roles assign_roles(const std::vector<Column>& cols, const ColumnOptions& o, const std::string& path,
                   std::size_t line) {
  Roles r;
  const RoleSpec depth{"depth",
                       "import.columns.depth",
                       {"depth", "displacement", "disp", "h", "penetration", "indentation depth"},
                       dim::kLength,
                       &o.depth,
                       &o.depth_unit};
  const RoleSpec force{"force",  "import.columns.force", {"load", "force", "f", "p"}, dim::kForce,
                       &o.force, &o.force_unit};
  const RoleSpec time{"time",  "import.columns.time", {"time", "t"}, dim::kTime,
                      &o.time, &o.time_unit};
  r.depth = find_role(cols, depth, path, line, &r.depth_unit);
  r.force = find_role(cols, force, path, line, &r.force_unit);
  r.time = find_role(cols, time, path, line, &r.time_unit);
  if (r.depth < 0)
    throw DataFormatError(located(path, line,
                                  "no depth column (a length named depth, displacement, disp or "
                                  "h); the header has " +
                                      header_list(cols) + "; set import.columns.depth"));
  if (r.force < 0)
    throw DataFormatError(located(path, line,
                                  "no force column (a force named load, force, F or P); the "
                                  "header has " +
                                      header_list(cols) + "; set import.columns.force"));
  return r;
}

bool is_numeric_line(std::string_view text, char sep, bool decimal_comma) {
  const auto fields = split_fields(text, sep);
  if (fields.empty()) return false;
  for (auto f : fields) {
    double v;
    bool nf;
    if (!parse_number(f, decimal_comma, &v, &nf) && !nf) return false;
  }
  return true;
}

void check_has_data(const MeasuredCurve& m, const TextFile& f, std::size_t header_line) {
  if (m.data.size() == 0)
    throw DataFormatError(located(f.path, header_line, "a header but no data records after it"));
}

void set_columns(MeasuredCurve& m, const std::vector<Column>& cols, const Roles& r) {
  m.depth_column = cols[static_cast<std::size_t>(r.depth)].header;
  m.force_column = cols[static_cast<std::size_t>(r.force)].header;
  if (r.time >= 0) m.time_column = cols[static_cast<std::size_t>(r.time)].header;
  m.has_time = r.time >= 0;
}

bool looks_like_results_export(const TextFile& f) {
  for (std::size_t k = 0; k < f.lines.size() && k < 40; ++k) {
    const std::string l = lower(f.lines[k].text);
    if (starts_with(trim(l), "number of data points") || l.find("hc(nm)") != std::string::npos ||
        l.find("er(gpa)") != std::string::npos)
      return true;
  }
  return false;
}

[[noreturn]] void refuse_results_export(const TextFile& f) {
  throw DataFormatError(located(
      f.path, 1,
      "a TriboScan results export (an Oliver-Pharr table of hc, Er, H), not a "
      "force-displacement curve; export the quasi-static curve (Depth, Load, Time) instead"));
}

bool is_comment(std::string_view l) {
  l = trim(l);
  return starts_with(l, "#") || starts_with(l, "%") || starts_with(l, "//");
}

void read_records(const TextFile& f, std::size_t first, const RecordParser& parser,
                  std::size_t header_line, bool comments, MeasuredCurve& m) {
  std::size_t seg_begin = 0;
  bool blank_seen = false;
  for (std::size_t k = first; k < f.lines.size(); ++k) {
    const TextLine& line = f.lines[k];
    if (trim(line.text).empty()) {
      if (m.data.size() > seg_begin) {
        m.segments.push_back({seg_begin, m.data.size(), SegmentKind::kUnknown});
        seg_begin = m.data.size();
        blank_seen = true;
      }
      continue;
    }
    if (comments && is_comment(line.text)) continue;
    parser.record(line, m.data, m.has_time);
  }
  check_has_data(m, f, header_line);
  if (blank_seen && m.data.size() > seg_begin)
    m.segments.push_back({seg_begin, m.data.size(), SegmentKind::kUnknown});
}

}  // namespace aggfit::reader_detail
