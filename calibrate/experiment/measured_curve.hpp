// A measured force–displacement test as read from an instrument export (MODEL.md §11): time,
// depth and force in SI, the file's segments when it has them, and its metadata with the
// original units. Readers fill it; `clean_curve` turns it into branches.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace aggfit {

// What a segment of a test does. Stable names: "unknown", "lift-off", "approach", "load",
// "hold", "unload".
enum class SegmentKind { kUnknown, kLiftOff, kApproach, kLoad, kHold, kUnload };
const char* SegmentKindToString(SegmentKind k);

// Points [begin, end) of a curve.
struct Segment {
  std::size_t begin = 0;
  std::size_t end = 0;
  SegmentKind kind = SegmentKind::kUnknown;
  std::size_t size() const { return end - begin; }
};

// Columns of one curve in SI (s, m, N), in recording order.
struct CurveData {
  std::vector<double> t, h, f;
  std::size_t size() const { return h.size(); }
};

struct MeasuredCurve {
  std::string name;    // file name without directory and extension: the curve's name
  std::string path;    // as given
  std::string format;  // reader and layout, e.g. "hysitron-txt (5 columns, segmented)"
  CurveData data;
  bool has_time = false;
  // Segments as the file delimits them (empty lines, an .hld segment table); empty if the
  // file has none, in which case `clean_curve` infers them.
  std::vector<Segment> segments;
  // A drift measurement recorded apart from the test (.hld), time and depth in SI.
  CurveData drift;
  // Header entries in file order ("Contact Threshold" → "250 µN"; units as written, µ as
  // UTF-8), plus the original column names with their units.
  std::vector<std::pair<std::string, std::string>> metadata;
  std::string depth_column, force_column, time_column;
};

}  // namespace aggfit
