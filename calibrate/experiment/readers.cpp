#include "calibrate/experiment/readers.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "calibrate/experiment/text_file.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/units.hpp"

namespace aggfit {

const char* SegmentKindToString(SegmentKind k) {
  switch (k) {
    case SegmentKind::kUnknown:
      return "unknown";
    case SegmentKind::kLiftOff:
      return "lift-off";
    case SegmentKind::kApproach:
      return "approach";
    case SegmentKind::kLoad:
      return "load";
    case SegmentKind::kHold:
      return "hold";
    case SegmentKind::kUnload:
      return "unload";
  }
  return "unknown";
}

const char* ImportFormatToString(ImportFormat f) {
  switch (f) {
    case ImportFormat::kAuto:
      return "auto";
    case ImportFormat::kHysitronTxt:
      return "hysitron-txt";
    case ImportFormat::kHysitronHld:
      return "hysitron-hld";
    case ImportFormat::kCsv:
      return "csv";
  }
  return "auto";
}

bool StringToImportFormat(const std::string& s, ImportFormat* f) {
  for (ImportFormat g : {ImportFormat::kAuto, ImportFormat::kHysitronTxt,
                         ImportFormat::kHysitronHld, ImportFormat::kCsv}) {
    if (s == ImportFormatToString(g)) {
      *f = g;
      return true;
    }
  }
  return false;
}

namespace {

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

// One column of a header: "Depth (nm)", "F [uN]", "Disp_nm", "h/nm".
struct Column {
  std::string header;
  std::string name;  // lower case, without unit
  std::string unit_text;
  std::optional<Unit> unit;
};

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

struct Roles {
  int depth = -1, force = -1, time = -1;
  Unit depth_unit, force_unit, time_unit;
};

struct RoleSpec {
  const char* what;  // "depth"
  const char* key;   // "import.columns.depth"
  std::vector<std::string> names;
  Dimension dimension;
  const std::string* override_name;
  const std::string* default_unit;
};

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

// Parses data records lines[first, last) into `m`. Blank lines close a segment when
// `segmented`. Stops early at a line that is not a record when `stop_at_text` (the next
// section of an .hld file); returns the index of the first line not consumed.
struct RecordParser {
  const TextFile& file;
  const std::vector<Column>& cols;
  const Roles& roles;
  char sep;
  bool decimal_comma;

  double field(const std::vector<std::string_view>& fields, int index, const TextLine& line,
               const Unit& unit) const {
    const auto& col = cols[static_cast<std::size_t>(index)];
    double v = 0;
    bool non_finite = false;
    const std::string_view text = fields[static_cast<std::size_t>(index)];
    if (!parse_number(text, decimal_comma, &v, &non_finite))
      throw DataFormatError(located(file.path, line.number,
                                    std::string(non_finite ? "non-finite" : "non-numeric") +
                                        " value '" + std::string(text) + "' in column '" +
                                        col.header + "'"));
    return unit.convert(v);
  }

  // Record of one line into curve `out`.
  void record(const TextLine& line, CurveData& out, bool has_time) const {
    auto fields = split_fields(line.text, sep);
    if (sep != '\0' && fields.size() == cols.size() + 1 && fields.back().empty())
      fields.pop_back();  // a trailing separator
    if (fields.size() != cols.size())
      throw DataFormatError(located(file.path, line.number,
                                    std::to_string(fields.size()) + " fields, the header has " +
                                        std::to_string(cols.size()) + " columns"));
    const double h = field(fields, roles.depth, line, roles.depth_unit);
    const double f = field(fields, roles.force, line, roles.force_unit);
    if (has_time) {
      const double t = field(fields, roles.time, line, roles.time_unit);
      if (!out.t.empty() && t < out.t.back())
        throw DataFormatError(located(
            file.path, line.number,
            "time goes backwards (" + std::string(fields[static_cast<std::size_t>(roles.time)]) +
                " after a later time): not one monotonic test"));
      out.t.push_back(t);
    }
    out.h.push_back(h);
    out.f.push_back(f);
  }
};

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

// Hysitron TriboScan quasi-static .txt: optional date line, "Number of Points = N", a tab
// separated header, records; empty lines between segments in older exports.
MeasuredCurve read_hysitron_txt(const TextFile& f, const ColumnOptions& o) {
  if (looks_like_results_export(f)) refuse_results_export(f);
  MeasuredCurve m;
  std::size_t expected = 0, count_line = 0, k = 0;
  for (; k < f.lines.size(); ++k) {
    const std::string_view l = trim(f.lines[k].text);
    if (l.empty()) continue;
    if (starts_with(lower(l), "number of points")) {
      const auto eq = l.find('=');
      if (eq == std::string_view::npos || !parse_count(l.substr(eq + 1), &expected))
        throw DataFormatError(located(
            f.path, f.lines[k].number,
            "cannot read the point count of '" + std::string(l) + "' (a whole number up to 1e12)"));
      count_line = f.lines[k].number;
      m.metadata.push_back({"Number of Points", std::to_string(expected)});
      continue;
    }
    if (count_line == 0) {
      m.metadata.push_back({k == 0 ? "Date" : "Header", std::string(l)});
      continue;
    }
    break;  // the column header
  }
  if (count_line == 0)
    throw DataFormatError(
        located(f.path, 0, "no 'Number of Points =' line: not a TriboScan curve export"));
  if (k == f.lines.size())
    throw DataFormatError(located(f.path, count_line, "no column header after the point count"));
  const TextLine& header = f.lines[k];
  const char sep = header.text.find('\t') != std::string::npos ? '\t' : '\0';
  std::vector<Column> cols;
  for (auto h : split_fields(header.text, sep)) cols.push_back(parse_column(h));
  const Roles roles = assign_roles(cols, o, f.path, header.number);
  set_columns(m, cols, roles);
  const RecordParser parser{f, cols, roles, sep, false};
  std::size_t seg_begin = 0;
  bool blank_seen = false;
  for (++k; k < f.lines.size(); ++k) {
    const TextLine& line = f.lines[k];
    if (trim(line.text).empty()) {
      if (m.data.size() > seg_begin) {
        m.segments.push_back({seg_begin, m.data.size(), SegmentKind::kUnknown});
        seg_begin = m.data.size();
        blank_seen = true;
      }
      continue;
    }
    parser.record(line, m.data, m.has_time);
  }
  check_has_data(m, f, header.number);
  if (blank_seen && m.data.size() > seg_begin)
    m.segments.push_back({seg_begin, m.data.size(), SegmentKind::kUnknown});
  if (m.data.size() != expected)
    throw DataFormatError(located(f.path, f.lines.back().number,
                                  "the header promises " + std::to_string(expected) +
                                      " points (line " + std::to_string(count_line) +
                                      ") but the file has " + std::to_string(m.data.size()) +
                                      (m.data.size() < expected ? ": truncated?" : "")));
  m.format = std::string("hysitron-txt (") + std::to_string(cols.size()) + " columns, " +
             (m.segments.empty() ? "no segment separators" : "segmented by empty lines") + ")";
  return m;
}

// Hysitron .hld: "Key: value unit" metadata with a segment table, then counted sections
// "<Name> Data Points: N" each with a header line and N records.
MeasuredCurve read_hysitron_hld(const TextFile& f, const ColumnOptions& o) {
  MeasuredCurve m;
  struct SegmentRow {
    double begin_time = -1;
    long points = -1;
  };
  std::vector<SegmentRow> table;
  bool test_found = false;
  std::size_t k = 0;
  while (k < f.lines.size()) {
    const TextLine& line = f.lines[k];
    const std::string_view l = trim(line.text);
    if (l.empty()) {
      ++k;
      continue;
    }
    const auto colon = l.find(':');
    if (colon == std::string_view::npos)
      throw DataFormatError(located(
          f.path, line.number,
          "expected 'Key: value' or a data section, found '" + std::string(l.substr(0, 40)) + "'"));
    const std::string key(trim(l.substr(0, colon)));
    const std::string value(trim(l.substr(colon + 1)));
    ++k;
    if (key.size() > 12 && key.compare(key.size() - 12, 12, " Data Points") == 0) {
      const std::string section = key.substr(0, key.size() - 12);
      std::size_t count = 0;
      if (!parse_count(value, &count))
        throw DataFormatError(
            located(f.path, line.number,
                    "cannot read the count of '" + key + "' (a whole number up to 1e12)"));
      m.metadata.push_back({key, value});
      if (k >= f.lines.size())
        throw DataFormatError(
            located(f.path, line.number, "section '" + section + "' has no header: truncated?"));
      const TextLine& header = f.lines[k++];
      const char sep = header.text.find('\t') != std::string::npos ? '\t' : '\0';
      std::vector<Column> cols;
      for (auto h : split_fields(header.text, sep)) cols.push_back(parse_column(h));
      const bool is_test = section == "Test";
      const bool is_drift = section == "Drift Measurement";
      CurveData* target = nullptr;
      Roles roles;
      if (is_test) {
        roles = assign_roles(cols, o, f.path, header.number);
        if (roles.time < 0)
          throw DataFormatError(
              located(f.path, header.number, "the test section has no time column"));
        set_columns(m, cols, roles);
        target = &m.data;
      } else if (is_drift) {
        ColumnOptions drift_columns;  // the drift section has time and depth only
        const RoleSpec depth{"depth",      "import.columns.depth", {"disp", "depth"},
                             dim::kLength, &drift_columns.depth,   &drift_columns.depth_unit};
        const RoleSpec time{"time",     "import.columns.time", {"time"},
                            dim::kTime, &drift_columns.time,   &drift_columns.time_unit};
        roles.depth = find_role(cols, depth, f.path, header.number, &roles.depth_unit);
        roles.time = find_role(cols, time, f.path, header.number, &roles.time_unit);
        if (roles.depth >= 0 && roles.time >= 0) target = &m.drift;
      }
      const RecordParser parser{f, cols, roles, sep, false};
      for (std::size_t r = 0; r < count; ++r, ++k) {
        if (k >= f.lines.size())
          throw DataFormatError(
              located(f.path, f.lines.back().number,
                      "section '" + section + "' promises " + std::to_string(count) +
                          " records (line " + std::to_string(line.number) +
                          "), the file ends after " + std::to_string(r) + ": truncated?"));
        const TextLine& rec = f.lines[k];
        if (target == nullptr) {
          if (!is_numeric_line(rec.text, sep, false))
            throw DataFormatError(
                located(f.path, rec.number, "a record of section '" + section + "' expected"));
          continue;
        }
        if (target == &m.drift) {
          const auto fields = split_fields(rec.text, sep);
          if (fields.size() != cols.size())
            throw DataFormatError(located(f.path, rec.number,
                                          std::to_string(fields.size()) +
                                              " fields, the header has " +
                                              std::to_string(cols.size()) + " columns"));
          double t = 0, h = 0;
          bool bad = false;
          if (!parse_number(fields[static_cast<std::size_t>(roles.time)], false, &t, &bad) ||
              !parse_number(fields[static_cast<std::size_t>(roles.depth)], false, &h, &bad))
            throw DataFormatError(located(f.path, rec.number, "non-numeric drift record"));
          m.drift.t.push_back(roles.time_unit.convert(t));
          m.drift.h.push_back(roles.depth_unit.convert(h));
          m.drift.f.push_back(0.0);
          continue;
        }
        parser.record(rec, m.data, true);
      }
      if (is_test) {
        test_found = true;
        if (count == 0) check_has_data(m, f, header.number);
      }
      continue;
    }
    m.metadata.push_back({key, value});
    double v = 0;
    bool nf = false;
    const std::string number = value.substr(0, value.find(' '));
    if (key == "Segment Number") table.emplace_back();
    if (key == "Segment Begin Time" && !table.empty() && parse_number(number, false, &v, &nf))
      table.back().begin_time = v;
    std::size_t points = 0;
    if (key == "Segment Points" && !table.empty() && parse_count(number, &points))
      table.back().points = static_cast<long>(points);
  }
  if (!test_found)
    throw DataFormatError(
        located(f.path, 0, "no 'Test Data Points' section: not an indentation .hld file"));
  // Segments: by the table's point counts when they add up, else by begin times.
  long total = 0;
  bool counts = !table.empty();
  for (const auto& s : table) {
    if (s.points < 0) counts = false;
    total += s.points;
  }
  if (counts && static_cast<std::size_t>(total) == m.data.size()) {
    std::size_t begin = 0;
    for (const auto& s : table) {
      m.segments.push_back(
          {begin, begin + static_cast<std::size_t>(s.points), SegmentKind::kUnknown});
      begin += static_cast<std::size_t>(s.points);
    }
  } else if (!table.empty()) {
    std::size_t begin = 0;
    for (std::size_t s = 1; s <= table.size(); ++s) {
      std::size_t end = m.data.size();
      if (s < table.size())
        end = static_cast<std::size_t>(
            std::lower_bound(m.data.t.begin(), m.data.t.end(), table[s].begin_time) -
            m.data.t.begin());
      if (end > begin) m.segments.push_back({begin, end, SegmentKind::kUnknown});
      begin = std::max(begin, end);
    }
  }
  m.format = "hysitron-hld";
  return m;
}

// Generic CSV/TSV: comment lines (#, %, //), metadata lines, one header with units, records;
// separator tab, ';', ',' or blanks; decimal point or comma.
MeasuredCurve read_csv(const TextFile& f, const ColumnOptions& o) {
  if (looks_like_results_export(f)) refuse_results_export(f);
  MeasuredCurve m;
  auto is_comment = [](std::string_view l) {
    l = trim(l);
    return starts_with(l, "#") || starts_with(l, "%") || starts_with(l, "//");
  };
  // The header is the last non-comment text line before the first numeric one.
  std::size_t header = f.lines.size(), first_data = f.lines.size();
  for (std::size_t k = 0; k < f.lines.size(); ++k) {
    const std::string_view l = trim(f.lines[k].text);
    if (l.empty() || is_comment(l)) continue;
    const char sep = l.find('\t') != std::string_view::npos  ? '\t'
                     : l.find(';') != std::string_view::npos ? ';'
                     : l.find(',') != std::string_view::npos ? ','
                                                             : '\0';
    if (is_numeric_line(l, sep, sep != ',')) {
      first_data = k;
      break;
    }
    header = k;
  }
  if (header == f.lines.size())
    throw DataFormatError(located(f.path,
                                  first_data < f.lines.size() ? f.lines[first_data].number : 0,
                                  "no header line with column names before the data"));
  for (std::size_t k = 0; k < header; ++k) {
    const std::string_view l = trim(f.lines[k].text);
    if (l.empty()) continue;
    const auto colon = l.find_first_of(":=");
    if (colon != std::string_view::npos && !is_comment(l))
      m.metadata.push_back(
          {std::string(trim(l.substr(0, colon))), std::string(trim(l.substr(colon + 1)))});
    else
      m.metadata.push_back({"Comment", std::string(l)});
  }
  const TextLine& head = f.lines[header];
  const std::string& ht = head.text;
  const char sep = ht.find('\t') != std::string::npos  ? '\t'
                   : ht.find(';') != std::string::npos ? ';'
                   : ht.find(',') != std::string::npos ? ','
                                                       : '\0';
  std::vector<Column> cols;
  for (auto h : split_fields(ht, sep)) cols.push_back(parse_column(h));
  const Roles roles = assign_roles(cols, o, f.path, head.number);
  set_columns(m, cols, roles);
  bool comma = false;
  if (o.decimal == "comma") {
    comma = true;
  } else if (o.decimal == "auto" && sep != ',' && first_data < f.lines.size()) {
    const std::string& d = f.lines[first_data].text;
    comma = d.find(',') != std::string::npos && d.find('.') == std::string::npos;
  }
  const RecordParser parser{f, cols, roles, sep, comma};
  std::size_t seg_begin = 0;
  bool blank_seen = false;
  for (std::size_t k = header + 1; k < f.lines.size(); ++k) {
    const TextLine& line = f.lines[k];
    if (trim(line.text).empty()) {
      if (m.data.size() > seg_begin) {
        m.segments.push_back({seg_begin, m.data.size(), SegmentKind::kUnknown});
        seg_begin = m.data.size();
        blank_seen = true;
      }
      continue;
    }
    if (is_comment(line.text)) continue;
    parser.record(line, m.data, m.has_time);
  }
  check_has_data(m, f, head.number);
  if (blank_seen && m.data.size() > seg_begin)
    m.segments.push_back({seg_begin, m.data.size(), SegmentKind::kUnknown});
  const char* sep_name = sep == '\t' ? "tab" : sep == ';' ? "';'" : sep == ',' ? "','" : "blank";
  m.format =
      std::string("csv (") + sep_name + " separated, decimal " + (comma ? "comma" : "point") + ")";
  return m;
}

ImportFormat detect(const TextFile& f, const std::string& path) {
  if (path.size() > 4 && lower(path.substr(path.size() - 4)) == ".hld")
    return ImportFormat::kHysitronHld;
  for (std::size_t k = 0; k < f.lines.size() && k < 10; ++k) {
    const std::string l = lower(trim(f.lines[k].text));
    if (starts_with(l, "file version: hysitron")) return ImportFormat::kHysitronHld;
    if (starts_with(l, "number of points")) return ImportFormat::kHysitronTxt;
    if (starts_with(l, "number of data points")) refuse_results_export(f);
  }
  return ImportFormat::kCsv;
}

MeasuredCurve parse_measured_curve_text(const TextFile& file, const std::string& path,
                                        ImportFormat format, const ColumnOptions& columns) {
  if (format == ImportFormat::kAuto) format = detect(file, path);
  MeasuredCurve m;
  switch (format) {
    case ImportFormat::kHysitronTxt:
      m = read_hysitron_txt(file, columns);
      break;
    case ImportFormat::kHysitronHld:
      m = read_hysitron_hld(file, columns);
      break;
    default:
      m = read_csv(file, columns);
      break;
  }
  m.name = base_name(path);
  m.path = path;
  m.metadata.push_back({"Encoding", file.encoding});
  m.metadata.push_back({"Line ends", file.line_ending});
  return m;
}

}  // namespace

MeasuredCurve read_measured_curve(const std::string& path, ImportFormat format,
                                  const ColumnOptions& columns) {
  return parse_measured_curve_text(read_text_file(path), path, format, columns);
}

MeasuredCurve parse_measured_curve(std::string bytes, const std::string& path, ImportFormat format,
                                   const ColumnOptions& columns) {
  return parse_measured_curve_text(decode_text(std::move(bytes), path), path, format, columns);
}

}  // namespace aggfit
