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

// Generic CSV/TSV: comment lines (#, %, //), metadata lines, one header with units, records;
// separator tab, ';', ',' or blanks; decimal point or comma.
MeasuredCurve read_csv(const TextFile& f, const ColumnOptions& o) {
  if (looks_like_results_export(f)) refuse_results_export(f);
  MeasuredCurve m;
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
  read_records(f, header + 1, parser, head.number, true, m);
  const char* sep_name = sep == '\t' ? "tab" : sep == ';' ? "';'" : sep == ',' ? "','" : "blank";
  m.format =
      std::string("csv (") + sep_name + " separated, decimal " + (comma ? "comma" : "point") + ")";
  return m;
}

}  // namespace aggfit::reader_detail
