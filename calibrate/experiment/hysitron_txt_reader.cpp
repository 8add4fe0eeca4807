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
  read_records(f, k + 1, parser, header.number, false, m);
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

}  // namespace aggfit::reader_detail
