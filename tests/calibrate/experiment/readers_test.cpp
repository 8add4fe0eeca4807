// The readers on real instrument exports and on hand-made files of every other layout
// (tests/data/indentation/README.md has the provenance and the values checked by hand).
#include "calibrate/experiment/readers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calibrate/experiment/clean.hpp"
#include "calibrate/experiment/text_file.hpp"
#include "engine/core/errors.hpp"
#include "tests/support/close.hpp"

namespace aggfit::testing {
namespace {

std::string data(const std::string& name) {
  return std::string(AGGFIT_SOURCE_DIR) + "/tests/data/indentation/" + name;
}

std::string meta(const MeasuredCurve& m, const std::string& key) {
  for (const auto& [k, v] : m.metadata)
    if (k == key) return v;
  return "";
}

std::vector<SegmentKind> kinds(const CleanedCurve& c) {
  std::vector<SegmentKind> k;
  for (const Segment& s : c.segments) k.push_back(s.kind);
  return k;
}

TEST(TextFile, LineEndsAndEncodings) {
  const TextFile lf = read_text_file(data("hysitron_RobinSteel0000LC.txt"));
  EXPECT_EQ(lf.encoding, "Latin-1");
  EXPECT_EQ(lf.line_ending, "LF");
  EXPECT_EQ(lf.lines[3].text.substr(0, 21), "Depth (nm)\tLoad (\xC2\xB5N)");  // decoded to UTF-8
  const TextFile cr = read_text_file(data("triboscan12_steel_3col_cr.txt"));
  EXPECT_EQ(cr.line_ending, "mixed");  // CRLF header, bare-CR records
  EXPECT_EQ(cr.lines.size(), 4u + 5304u);
  EXPECT_EQ(read_text_file(data("triboscan12_steel_3col_utf8_lf.txt")).encoding, "UTF-8");
  EXPECT_EQ(read_text_file(data("hysitron_steel_5col_crlf.txt")).line_ending, "CRLF");
}

TEST(HysitronTxt, RealFiveColumnExport) {
  const MeasuredCurve m =
      read_measured_curve(data("hysitron_RobinSteel0000LC.txt"), ImportFormat::kAuto);
  EXPECT_EQ(m.name, "hysitron_RobinSteel0000LC");
  EXPECT_EQ(m.data.size(), 5304u);
  EXPECT_TRUE(m.has_time);
  EXPECT_EQ(m.force_column, "Load (\xC2\xB5N)");
  ASSERT_EQ(m.segments.size(), 5u);
  const std::size_t sizes[] = {201, 104, 2000, 1000, 1999};
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(m.segments[k].size(), sizes[k]) << k;
  // First record 0.814723 nm, 1.836146 µN, 0 s: converted to SI once.
  EXPECT_TRUE(IsClose(m.data.h[0], 0.814723e-9, 1e-15));
  EXPECT_TRUE(IsClose(m.data.f[0], 1.836146e-6, 1e-15));
  EXPECT_EQ(meta(m, "Date"), "Mon Apr 29 10:41:06 2019");

  const CleanedCurve c = clean_curve(m, CleanOptions{});
  EXPECT_EQ(kinds(c), (std::vector<SegmentKind>{SegmentKind::kLiftOff, SegmentKind::kApproach,
                                                SegmentKind::kLoad, SegmentKind::kHold,
                                                SegmentKind::kUnload}));
  // By hand (README): baseline 0.26276145 µN, threshold crossing at -1.2947 nm.
  EXPECT_TRUE(IsClose(c.contact.baseline_force, 0.26276145e-6, 1e-9));
  EXPECT_TRUE(IsClose(c.contact.threshold_depth, -1.2947e-9, 0, 0.0005e-9));
  // The curved onset (the line lands past the crossing) is fitted by its power law (decision
  // 65): contact 0.07 nm before the crossing, less than the 0.38 nm between records there, at
  // m = 1.52; h_max = 159.745188 nm (in the hold) - h0.
  EXPECT_EQ(c.contact.onset, "power-law");
  EXPECT_NEAR(c.contact.onset_exponent, 1.52, 0.01);
  EXPECT_LT(c.contact.depth, c.contact.threshold_depth);
  EXPECT_GT(c.contact.depth, c.contact.threshold_depth - 0.38e-9);
  EXPECT_TRUE(IsClose(c.contact.depth, -1.364e-9, 0, 0.001e-9));
  EXPECT_TRUE(IsClose(c.h_max, 159.745188e-9 - c.contact.depth, 0, 1e-15));
  EXPECT_TRUE(IsClose(c.f_max, 2999.764e-6, 0, 0.001e-6));
  EXPECT_EQ(c.hold.size(), 1000u);  // the hold segment's records
}

TEST(HysitronTxt, ThreeColumnLayoutsAgreeWithTheFiveColumnExport) {
  const MeasuredCurve five =
      read_measured_curve(data("hysitron_RobinSteel0000LC.txt"), ImportFormat::kAuto);
  const MeasuredCurve cr =
      read_measured_curve(data("triboscan12_steel_3col_cr.txt"), ImportFormat::kAuto);
  const MeasuredCurve utf8 =
      read_measured_curve(data("triboscan12_steel_3col_utf8_lf.txt"), ImportFormat::kAuto);
  const MeasuredCurve crlf =
      read_measured_curve(data("hysitron_steel_5col_crlf.txt"), ImportFormat::kHysitronTxt);
  EXPECT_TRUE(cr.segments.empty());  // no separators: cleaning infers the segments
  for (const MeasuredCurve* m : {&cr, &utf8, &crlf}) {
    EXPECT_EQ(m->data.h, five.data.h) << m->path;
    EXPECT_EQ(m->data.f, five.data.f) << m->path;
    EXPECT_EQ(m->data.t, five.data.t) << m->path;
  }
  EXPECT_EQ(crlf.segments.size(), 5u);
  // Inferred segments: lift-off up to the minimum depth (one record earlier than the file's
  // own re-approach), the hold found from the force rate. The contact point moves by the
  // one-record shift of the baseline window only.
  const CleanedCurve c = clean_curve(cr, CleanOptions{});
  ASSERT_EQ(c.segments.size(), 4u);
  EXPECT_EQ(c.segments[0].kind, SegmentKind::kLiftOff);
  EXPECT_EQ(c.segments[0].size(), 200u);
  EXPECT_EQ(c.segments[2].kind, SegmentKind::kHold);
  EXPECT_GT(c.segments[2].size(), 900u);  // of the 1000 records held at 3000 µN
  EXPECT_TRUE(IsClose(c.contact.threshold_depth, -1.2947e-9, 0, 0.01e-9));
  EXPECT_TRUE(IsClose(c.contact.depth, -1.364e-9, 0, 0.01e-9));
  EXPECT_TRUE(IsClose(c.h_max, 161.11e-9, 0, 0.01e-9));
}

TEST(HysitronHld, RealRawFile) {
  const MeasuredCurve m =
      read_measured_curve(data("hysitron_Exp-50mN_0000.hld"), ImportFormat::kAuto);
  EXPECT_EQ(m.format, "hysitron-hld");
  EXPECT_EQ(m.data.size(), 1068u);
  EXPECT_EQ(m.drift.size(), 913u);
  EXPECT_EQ(meta(m, "Contact Threshold"), "250 \xC2\xB5N");
  EXPECT_EQ(meta(m, "Sample Approach Data Points"), "312");
  ASSERT_EQ(m.segments.size(), 4u);  // from the segment table's point counts
  EXPECT_EQ(m.segments[2].size(), 200u);
  EXPECT_EQ(m.force_column, "Force_\xC2\xB5N");
  EXPECT_TRUE(IsClose(m.data.f[0], 204.644060e-6, 1e-14));

  const CleanedCurve c = clean_curve(m, CleanOptions{});
  EXPECT_EQ(kinds(c), (std::vector<SegmentKind>{SegmentKind::kLiftOff, SegmentKind::kApproach,
                                                SegmentKind::kLoad, SegmentKind::kUnload}));
  EXPECT_TRUE(IsClose(c.contact.baseline_force, -50.815330e-6, 1e-8));
  EXPECT_TRUE(IsClose(c.contact.threshold_depth, -7.292e-9, 0, 0.001e-9));
  // The line lands past the crossing here too; the power law (m = 1.59, between a sphere's
  // 1.5 and a Berkovich's 2) puts the contact 4.1 nm, six records, before the crossing, where
  // the force is still within 5 sigma (14 µN) of the baseline: 0.7 % of h_max.
  EXPECT_EQ(c.contact.onset, "power-law");
  EXPECT_NEAR(c.contact.onset_exponent, 1.59, 0.01);
  EXPECT_TRUE(IsClose(c.contact.depth, -11.366e-9, 0, 0.001e-9));
  EXPECT_TRUE(IsClose(c.h_max, 568.333078e-9 - c.contact.depth, 0, 1e-15));
  EXPECT_TRUE(IsClose(c.f_max, 50264.53e-6, 0, 0.01e-6));

  // Drift from the drift section's last 20 s; the header's own estimate has the same size.
  CleanOptions o;
  o.drift.correct = true;
  const CleanedCurve d = clean_curve(m, o);
  EXPECT_TRUE(IsClose(d.drift_rate, -0.035244e-9, 1e-4));
  EXPECT_TRUE(IsClose(std::fabs(d.drift_rate), 0.03648e-9, 0.05));
}

TEST(Csv, DecimalCommaSemicolonsAndBracketUnitsGiveTheAnalyticCurve) {
  for (const char* name : {"flat_punch_semicolon_comma.csv", "flat_punch_brackets.csv"}) {
    SCOPED_TRACE(name);
    const MeasuredCurve m = read_measured_curve(data(name), ImportFormat::kAuto);
    EXPECT_EQ(m.data.size(), 341u);
    const CleanedCurve c = clean_curve(m, CleanOptions{});
    // By hand: F = 0.5 µN/nm h, unloading 1.25 µN/nm (h - 60 nm). Rounding of the file's
    // digits (1e-4 nm, 1e-9 mN) bounds the tolerances.
    EXPECT_TRUE(IsClose(c.contact.depth, 0.0, 0, 1e-13));
    EXPECT_TRUE(IsClose(c.h_max, 100e-9, 1e-9));
    EXPECT_TRUE(IsClose(c.f_max, 50e-6, 1e-6));
    EXPECT_TRUE(IsClose(c.energies.total, 2.5e-12, 1e-6));
    EXPECT_TRUE(IsClose(c.energies.elastic, 1.0e-12, 1e-6));
    EXPECT_TRUE(IsClose(c.energies.plastic, 1.5e-12, 1e-6));
  }
  const MeasuredCurve m =
      read_measured_curve(data("flat_punch_semicolon_comma.csv"), ImportFormat::kAuto);
  EXPECT_EQ(m.format, "csv (';' separated, decimal comma)");
  EXPECT_EQ(meta(m, "Sample"), "analytic; operator: aggfit tests");
  EXPECT_TRUE(m.has_time);
}

TEST(Csv, ColumnsAndUnitsFromOptions) {
  const std::string path = ::testing::TempDir() + "aggfit_plain.csv";
  {
    FILE* f = std::fopen(path.c_str(), "wb");
    std::fputs("depth,load\n0,0\n1,2\n2,4\n", f);
    std::fclose(f);
  }
  try {
    read_measured_curve(path, ImportFormat::kCsv);
    FAIL() << "no units must be an error";
  } catch (const DataFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("has no unit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("import.columns.depth_unit"), std::string::npos);
  }
  ColumnOptions o;
  o.depth_unit = "nm";
  o.force_unit = "mN";
  const MeasuredCurve m = read_measured_curve(path, ImportFormat::kCsv, o);
  EXPECT_TRUE(IsClose(m.data.h[2], 2e-9, 1e-15));
  EXPECT_TRUE(IsClose(m.data.f[2], 4e-3, 1e-15));
}

TEST(HysitronTxt, ResultsExportIsRefused) {
  try {
    read_measured_curve(data("triboscan_results_export.txt"), ImportFormat::kAuto);
    FAIL();
  } catch (const DataFormatError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("triboscan_results_export.txt:1: a TriboScan results export"),
              std::string::npos)
        << w;
  }
}

}  // namespace
}  // namespace aggfit::testing
