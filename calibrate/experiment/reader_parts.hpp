// Parts shared by the instrument readers (hysitron_txt_reader.cpp, hysitron_hld_reader.cpp,
// csv_reader.cpp): column headers with units, column roles, record parsing, the refusal of
// results exports. Internal to calibrate/experiment.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "calibrate/experiment/readers.hpp"
#include "calibrate/experiment/text_file.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/units.hpp"

namespace aggfit::reader_detail {

std::string lower(std::string_view s);

bool starts_with(std::string_view s, std::string_view p);

// A record or point count: a whole number in [0, 1e12] (casting a larger double is undefined;
// fuzzing found "Number of Points = 1e30").
bool parse_count(std::string_view text, std::size_t* n);

std::string base_name(const std::string& path);

// One column of a header: "Depth (nm)", "F [uN]", "Disp_nm", "h/nm".
struct Column {
  std::string header;
  std::string name;  // lower case, without unit
  std::string unit_text;
  std::optional<Unit> unit;
};

std::optional<Unit> try_unit(std::string_view text);

Column parse_column(std::string_view header);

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

std::string header_list(const std::vector<Column>& cols);

// Finds the column of one role; -1 if absent (errors for a named column that is missing or
// has the wrong unit).
int find_role(const std::vector<Column>& cols, const RoleSpec& spec, const std::string& path,
              std::size_t line, Unit* unit);

Roles assign_roles(const std::vector<Column>& cols, const ColumnOptions& o, const std::string& path,
                   std::size_t line);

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

// A CSV comment line: starts with #, % or // (after blanks).
bool is_comment(std::string_view line);

// Records from line index `first` to the end into m.data; empty lines between records split
// segments (older exports), `comments` skips comment lines. Refuses a file without records.
void read_records(const TextFile& f, std::size_t first, const RecordParser& parser,
                  std::size_t header_line, bool comments, MeasuredCurve& m);

bool is_numeric_line(std::string_view text, char sep, bool decimal_comma);

void check_has_data(const MeasuredCurve& m, const TextFile& f, std::size_t header_line);

void set_columns(MeasuredCurve& m, const std::vector<Column>& cols, const Roles& r);

bool looks_like_results_export(const TextFile& f);

[[noreturn]] void refuse_results_export(const TextFile& f);

// The readers of each format.
MeasuredCurve read_hysitron_txt(const TextFile& f, const ColumnOptions& o);
MeasuredCurve read_hysitron_hld(const TextFile& f, const ColumnOptions& o);
MeasuredCurve read_csv(const TextFile& f, const ColumnOptions& o);

}  // namespace aggfit::reader_detail
