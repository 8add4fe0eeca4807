#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "calibrate/experiment/reader_parts.hpp"
#include "engine/core/errors.hpp"

namespace aggfit::reader_detail {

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

}  // namespace aggfit::reader_detail
