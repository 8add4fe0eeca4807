// libFuzzer harness for the instrument readers and the cleaning (scripts/fuzz.sh builds it
// with clang, ASan and UBSan). Any input must import or raise DataFormatError; anything else
// (a crash, a sanitizer report, another exception) is a bug. Inputs that found one are kept
// in tests/data/indentation/fuzz/ and replayed by the test suite.
#include <cstddef>
#include <cstdint>
#include <string>

#include "calibrate/experiment/clean.hpp"
#include "calibrate/experiment/readers.hpp"
#include "engine/core/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The input is a whole file, as the test suite replays it (layout auto-detected).
  std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const aggfit::MeasuredCurve m =
        aggfit::parse_measured_curve(bytes, "fuzz", aggfit::ImportFormat::kAuto);
    aggfit::CleanOptions o;
    o.drift.correct = size % 2 == 1;
    aggfit::clean_curve(m, o);
  } catch (const aggfit::DataFormatError&) {
  }
  return 0;
}
