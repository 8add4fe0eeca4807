#include "calibrate/experiment/readers.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "calibrate/experiment/reader_parts.hpp"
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

using namespace reader_detail;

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
