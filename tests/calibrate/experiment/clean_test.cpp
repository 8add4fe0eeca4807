// Cleaning and averaging against curves with a known answer: the analytic flat-punch test of
// tests/data/indentation/README.md (contact 0, h_max 100 nm, F = 0.5 µN/nm h, unloading
// 1.25 µN/nm (h - 60 nm); E_tot 2.5 pJ, E_el 1 pJ for scale 1), shifted, drifted and noised.
#include "calibrate/experiment/clean.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calibrate/experiment/dataset.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/random.hpp"
#include "tests/support/close.hpp"

namespace aggfit::testing {
namespace {

struct Analytic {
  double scale = 1;   // force scale
  double offset = 0;  // contact point in the file's frame, m
  double drift = 0;   // m/s
  double hold = 0;    // s at h_max (depth held, force constant)
  double noise_h = 0, noise_f = 0;
  std::uint64_t seed = 1;
  bool segmented = true;
  double exponent = 1;  // loading F = 50 µN (h / 100 nm)^exponent: 1.5 is a Hertz-like onset
};

double gauss(Random& r) {
  return std::sqrt(-2.0 * std::log(1.0 - r.uniform())) * std::cos(6.283185307179586 * r.uniform());
}

MeasuredCurve analytic(const Analytic& a) {
  MeasuredCurve m;
  m.name = "analytic";
  m.path = "analytic.txt";
  m.has_time = true;
  Random rng(a.seed);
  std::vector<double> h;
  std::vector<int> phase;
  for (int k = 0; k <= 40; ++k) h.push_back(-20e-9 + 0.5e-9 * k), phase.push_back(0);
  for (int k = 1; k <= 200; ++k) h.push_back(0.5e-9 * k), phase.push_back(1);
  for (int k = 0; k < static_cast<int>(a.hold / 0.1); ++k) h.push_back(100e-9), phase.push_back(2);
  for (int k = 1; k <= 100; ++k) h.push_back(100e-9 - 0.5e-9 * k), phase.push_back(3);
  std::size_t begin = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double t = 0.1 * static_cast<double>(i);
    double f = 0;
    if (phase[i] == 1) f = 50e-6 * std::pow(h[i] / 100e-9, a.exponent);
    if (phase[i] == 2) f = 50e-6;
    if (phase[i] == 3) f = h[i] > 60e-9 ? 1.25e-6 / 1e-9 * (h[i] - 60e-9) : 0.0;
    m.data.t.push_back(t);
    m.data.h.push_back(h[i] + a.offset + a.drift * t + a.noise_h * gauss(rng));
    m.data.f.push_back(a.scale * f + a.noise_f * gauss(rng));
    if (a.segmented && i + 1 < h.size() && phase[i + 1] != phase[i]) {
      m.segments.push_back({begin, i + 1, SegmentKind::kUnknown});
      begin = i + 1;
    }
  }
  if (a.segmented) m.segments.push_back({begin, h.size(), SegmentKind::kUnknown});
  return m;
}

std::string error_of(const MeasuredCurve& m, const CleanOptions& o) {
  try {
    clean_curve(m, o);
  } catch (const DataFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(Clean, ExactCurveGivesTheAnalyticAnswer) {
  Analytic a;
  a.offset = 7e-9;
  a.hold = 5;
  const CleanedCurve c = clean_curve(analytic(a), CleanOptions{});
  EXPECT_TRUE(IsClose(c.contact.depth, 7e-9, 1e-9));
  EXPECT_TRUE(IsClose(c.h_max, 100e-9, 1e-9));
  EXPECT_TRUE(IsClose(c.f_max, 50e-6, 1e-12));
  // The hold at constant depth adds no work: energies as without it.
  EXPECT_TRUE(IsClose(c.energies.total, 2.5e-12, 1e-8));
  EXPECT_TRUE(IsClose(c.energies.elastic, 1.0e-12, 1e-8));
  EXPECT_EQ(c.segments[2].kind, SegmentKind::kHold);
  EXPECT_FALSE(c.breakage.found);
}

TEST(Clean, ContactPointUnderNoiseWithinItsResolution) {
  // sigma_F = 0.05 µN on a 0.5 µN/nm slope: the threshold (5 sigma) is crossed 0.5 nm after
  // contact; the back-extrapolated line removes that lag. Depth noise 0.1 nm.
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Analytic a;
    a.offset = -4e-9;
    a.noise_h = 0.1e-9;
    a.noise_f = 0.05e-6;
    a.seed = seed;
    const CleanedCurve c = clean_curve(analytic(a), CleanOptions{});
    EXPECT_TRUE(IsClose(c.contact.depth, -4e-9, 0, 0.3e-9)) << seed << " " << c.contact.depth;
    EXPECT_GT(c.contact.threshold_depth, c.contact.depth);
    EXPECT_TRUE(IsClose(c.energies.elastic, 1.0e-12, 0.02)) << seed;
  }
}

TEST(Clean, ACurvedOnsetIsFoundByItsPowerLawWithinANanometre) {
  // F = 50 µN (h / 100 nm)^1.5 from the contact at 5 nm, 0.5 nm a point, depth noise 0.1 nm;
  // force noise 0.02, 0.05, 0.2 µN (F_max / sigma_F = 2500, 1000, 250: instrument noise on
  // aggregates of tens of µN). The threshold (5 sigma) is crossed 1.0, 1.8 and 4.5 nm after
  // contact, and a straight line through the first 5 % of F_max lands about 2 nm late: the
  // power law's h0 is within 1 nm on average over 8 seeds (and within 2 nm on each).
  for (const double noise : {0.02e-6, 0.05e-6, 0.2e-6}) {
    double bias = 0, worst = 0, exponent = 0;
    const int seeds = 8;
    for (int seed = 1; seed <= seeds; ++seed) {
      Analytic a;
      a.exponent = 1.5;
      a.offset = 5e-9;
      a.noise_h = 0.1e-9;
      a.noise_f = noise;
      a.seed = static_cast<std::uint64_t>(seed);
      const CleanedCurve c = clean_curve(analytic(a), CleanOptions{});
      EXPECT_EQ(c.contact.onset, "power-law") << noise << " " << seed;
      bias += (c.contact.depth - 5e-9) / seeds;
      worst = std::max(worst, std::fabs(c.contact.depth - 5e-9));
      exponent += c.contact.onset_exponent / seeds;
    }
    EXPECT_LT(std::fabs(bias), 1e-9) << "noise " << noise;
    EXPECT_LT(worst, 2e-9) << "noise " << noise;
    EXPECT_NEAR(exponent, 1.5, 0.15) << "noise " << noise;
  }
  // The exponent fixed at Hertz's 1.5 (import.contact.power_law_exponent): the same onset.
  Analytic a;
  a.exponent = 1.5;
  a.offset = 5e-9;
  a.noise_f = 0.05e-6;
  CleanOptions hertz;
  hertz.contact.power_law_exponent = 1.5;
  const CleanedCurve c = clean_curve(analytic(a), hertz);
  EXPECT_EQ(c.contact.onset_exponent, 1.5);
  EXPECT_TRUE(IsClose(c.contact.depth, 5e-9, 0, 0.5e-9)) << c.contact.depth;
  // A straight onset keeps the straight line (no significant curvature), as before.
  Analytic straight;
  straight.offset = 5e-9;
  straight.noise_f = 0.05e-6;
  EXPECT_EQ(clean_curve(analytic(straight), CleanOptions{}).contact.onset, "line");
}

TEST(Clean, DriftFromTheHoldIsRemoved) {
  Analytic a;
  a.hold = 10;
  a.drift = 0.2e-9;  // 0.2 nm/s: 10 s of hold would look like 2 nm of creep
  const MeasuredCurve m = analytic(a);
  const CleanedCurve raw = clean_curve(m, CleanOptions{});
  EXPECT_GT(raw.h_max, 101e-9);
  CleanOptions o;
  o.drift.correct = true;
  const CleanedCurve c = clean_curve(m, o);
  EXPECT_TRUE(c.drift_corrected);
  EXPECT_TRUE(IsClose(c.drift_rate, 0.2e-9, 1e-6));
  EXPECT_TRUE(IsClose(c.h_max, 100e-9, 1e-6));
  EXPECT_TRUE(IsClose(c.energies.elastic, 1.0e-12, 1e-5));
  a.hold = 0;
  EXPECT_NE(error_of(analytic(a), o).find("no hold segment"), std::string::npos);
}

TEST(Clean, SegmentsInferredWithoutSeparators) {
  Analytic a;
  a.hold = 5;
  a.segmented = false;
  a.noise_h = 0.1e-9;
  a.noise_f = 0.05e-6;
  const CleanedCurve c = clean_curve(analytic(a), CleanOptions{});
  ASSERT_EQ(c.segments.size(), 3u);
  EXPECT_EQ(c.segments[1].kind, SegmentKind::kHold);
  EXPECT_NEAR(static_cast<double>(c.segments[1].size()), 50.0, 12.0);  // 50 held records
}

TEST(Clean, ContactMethodsAndOverride) {
  Analytic a;
  a.offset = 3e-9;
  const MeasuredCurve m = analytic(a);
  CleanOptions o;
  o.contact.method = "fixed";
  o.contact.depth = 2e-9;
  EXPECT_DOUBLE_EQ(clean_curve(m, o).contact.depth, 2e-9);
  EXPECT_TRUE(IsClose(clean_curve(m, o).h_max, 101e-9, 1e-9));
  o.contact.method = "instrument";
  EXPECT_DOUBLE_EQ(clean_curve(m, o).contact.depth, 0.0);
  const CleanedCurve c = clean_curve(m, CleanOptions{}, 5e-9);
  EXPECT_EQ(c.contact.method, "override");
  EXPECT_DOUBLE_EQ(c.contact.depth, 5e-9);
}

TEST(Clean, BadCurvesAreNamedErrors) {
  Analytic a;
  a.noise_f = 0.05e-6;
  MeasuredCurve flat = analytic(a);
  for (double& f : flat.data.f)
    f = 0.05e-6 * std::sin(static_cast<double>(&f - flat.data.f.data()));
  EXPECT_NE(error_of(flat, CleanOptions{}).find("analytic.txt: never makes contact"),
            std::string::npos)
      << error_of(flat, CleanOptions{});
  // Starts in contact: no flat baseline.
  MeasuredCurve loaded = analytic(Analytic{});
  loaded.data.t.erase(loaded.data.t.begin(), loaded.data.t.begin() + 45);
  loaded.data.h.erase(loaded.data.h.begin(), loaded.data.h.begin() + 45);
  loaded.data.f.erase(loaded.data.f.begin(), loaded.data.f.begin() + 45);
  loaded.segments.clear();
  EXPECT_NE(error_of(loaded, CleanOptions{}).find("start in contact"), std::string::npos)
      << error_of(loaded, CleanOptions{});
  CleanOptions instrument;
  instrument.contact.method = "instrument";
  EXPECT_EQ(error_of(loaded, instrument), "");
  MeasuredCurve tiny = analytic(Analytic{});
  tiny.data.h.resize(5);
  tiny.data.f.resize(5);
  tiny.data.t.resize(5);
  tiny.segments.clear();
  EXPECT_NE(error_of(tiny, CleanOptions{}).find("too few"), std::string::npos);
}

std::vector<CleanedCurve> scaled_set(const std::vector<double>& scales) {
  std::vector<CleanedCurve> out;
  for (double s : scales) {
    Analytic a;
    a.scale = s;
    out.push_back(clean_curve(analytic(a), CleanOptions{}));
  }
  return out;
}

TEST(Dataset, PerCurveNormalizationCollapsesScaledCurves) {
  const auto curves = scaled_set({1.0, 2.0});
  const Dataset ds = build_dataset(curves, {false, false}, DatasetOptions{});
  ASSERT_EQ(ds.grid.size(), 101u);
  for (std::size_t g = 0; g < ds.grid.size(); ++g) {
    EXPECT_TRUE(IsClose(ds.loading[g], ds.grid[g], 0, 1e-9)) << g;  // F/Fmax = h/hmax
    EXPECT_TRUE(IsClose(ds.loading_sd[g], 0, 0, 1e-9)) << g;
    EXPECT_EQ(ds.loading_count[g], 2);
  }
  // Unloading: (x - 0.6) / 0.4 above 0.6, zero below (contact lost). The local line fit
  // straddles the kink at 0.6 in one grid window only.
  EXPECT_TRUE(IsClose(ds.unloading[80], 0.5, 0, 1e-9));
  EXPECT_TRUE(IsClose(ds.unloading[30], 0.0, 0, 1e-12));
  // Energies of the mean curve in units of h_ref F_ref: 1/2 and 0.2 exactly for the true
  // curve; the kink's window costs < 1e-3.
  EXPECT_TRUE(IsClose(ds.mean_energies.total, 0.5, 0, 1e-9));
  EXPECT_TRUE(IsClose(ds.mean_energies.elastic, 0.2, 0, 1e-3));
  EXPECT_TRUE(IsClose(ds.f_ref, 75e-6, 1e-12));
}

TEST(Dataset, FixedReferenceKeepsTheForceScale) {
  const auto curves = scaled_set({1.0, 2.0});
  DatasetOptions o;
  o.normalization = "fixed-reference";
  const Dataset ds = build_dataset(curves, {false, false}, o);
  // F_ref = mean F_max = 75 µN: curves 2/3 x and 4/3 x, mean x, SD sqrt(2)/3 x.
  EXPECT_TRUE(IsClose(ds.loading[50], 0.5, 1e-9));
  EXPECT_TRUE(IsClose(ds.loading_sd[50], std::sqrt(2.0) / 3.0 * 0.5, 1e-9));
  o.reference_force = 100e-6;
  const Dataset fixed = build_dataset(curves, {false, false}, o);
  EXPECT_TRUE(IsClose(fixed.loading[50], 0.375, 1e-9));
}

TEST(Dataset, OutlierIsFlaggedWithItsReasonAndExclusionRemovesIt) {
  const auto curves = scaled_set({1.0, 1.04, 0.97, 1.02, 3.0});
  const Dataset ds = build_dataset(curves, {false, false, false, false, false}, DatasetOptions{});
  for (std::size_t k = 0; k < 4; ++k) EXPECT_TRUE(ds.outliers[k].empty()) << k;
  ASSERT_FALSE(ds.outliers[4].empty());
  EXPECT_EQ(ds.outliers[4][0].substr(0, 8), "F_max = ");
  EXPECT_EQ(ds.included.size(), 5u);  // flagged, not dropped
  const Dataset without =
      build_dataset(curves, {false, false, false, false, true}, DatasetOptions{});
  EXPECT_EQ(without.included.size(), 4u);
  EXPECT_TRUE(IsClose(without.f_ref, (1.0 + 1.04 + 0.97 + 1.02) / 4 * 50e-6, 1e-12));
  EXPECT_THROW(build_dataset(curves, std::vector<bool>(5, true), DatasetOptions{}),
               DataFormatError);
}

TEST(Dataset, ResampleAveragesNoiseAndMarksWhatABranchDoesNotReach) {
  Branch b;
  Random rng(3);
  for (int k = 0; k <= 2000; ++k) {
    b.h.push_back(0.5 * k / 2000.0);
    b.f.push_back(2.0 * b.h.back() + 0.01 * gauss(rng));
  }
  const std::vector<double> grid{0.0, 0.25, 0.5, 0.75};
  const auto v = resample_measured(b, grid, 1.0, 1.0, false);
  // 80 samples per window: the local fit's error is ~0.01 / sqrt(80) ~ 1e-3.
  EXPECT_TRUE(IsClose(v[1], 0.5, 0, 4e-3));
  EXPECT_TRUE(IsClose(v[2], 1.0, 0, 6e-3));
  EXPECT_TRUE(std::isnan(v[3]));
  Branch u{{0.5, 0.4, 0.3}, {1.0, 0.5, -0.01}};
  std::vector<double> fine;
  for (int k = 0; k <= 50; ++k) fine.push_back(0.01 * k);
  const auto w = resample_measured(u, fine, 1.0, 1.0, true);
  EXPECT_EQ(w[10], 0.0);                     // below an unloading that lost contact: zero force
  EXPECT_TRUE(IsClose(w[45], 0.75, 1e-12));  // no sample within a spacing: interpolation
}

}  // namespace
}  // namespace aggfit::testing
