// Eq. 1 energies on curves with known integrals, and breakage detection on constructed curves
// (MODEL.md §10). Tolerances: exact (1e-15 relative) where trapezoids are exact (piecewise
// linear), the trapezoid error bound h^2/12 max|f''| for the parabola.
#include "engine/analysis/curve.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/analysis/structure.hpp"

namespace aggfit {
namespace {

Branch sampled(double h0, double h1, int n, double (*f)(double)) {
  Branch b;
  for (int k = 0; k <= n; ++k) {
    const double h = h0 + (h1 - h0) * k / n;
    b.h.push_back(h);
    b.f.push_back(f(h));
  }
  return b;
}

TEST(CurveEnergies, TriangleLoadingAndLinearUnloadingAreExact) {
  // Loading F = 2 h to h = 1: E_tot = 1. Unloading from (1, 2) linearly to zero at h = 0.5:
  // E_el = 0.5, E_pl = 0.5; below 0.5 the punch has lost contact (F < 0 counts as 0).
  const Branch load = sampled(0, 1, 10, [](double h) { return 2 * h; });
  const Branch unload = sampled(1, 0, 20, [](double h) { return 4 * h - 2; });
  const CurveEnergies e = curve_energies(load, unload);
  EXPECT_NEAR(e.total, 1.0, 1e-15);
  EXPECT_NEAR(e.elastic, 0.5, 1e-15);
  EXPECT_NEAR(e.plastic, 0.5, 1e-15);
  EXPECT_NEAR(e.plastic_over_elastic(), 1.0, 1e-14);
}

TEST(CurveEnergies, AnUnloadingSegmentThroughZeroCountsToItsCrossing) {
  // The unloading of the first test, F = 4 h - 2, sampled at h = 1, 0.7, 0.4 (F = 2, 0.8,
  // -0.4): the zero at h = 0.5 lies inside the last segment. Exact E_el = 0.5; clamping the
  // samples at zero would give 0.42 + 0.3 * 0.4 = 0.54.
  const Branch unload{{1, 0.7, 0.4}, {2, 0.8, -0.4}};
  EXPECT_NEAR(integrate_positive(unload), 0.5, 1e-15);
  const Branch load = sampled(0, 1, 10, [](double h) { return 2 * h; });
  EXPECT_NEAR(curve_energies(load, unload).elastic, 0.5, 1e-15);
  // Rising through zero counts the same way; a segment below zero counts nothing.
  EXPECT_NEAR(integrate_positive(Branch{{0.4, 0.7, 1}, {-0.4, 0.8, 2}}), 0.5, 1e-15);
  EXPECT_EQ(integrate_positive(Branch{{1, 0}, {-1, -2}}), 0.0);
}

TEST(CurveEnergies, ParabolaWithinTheTrapezoidErrorBound) {
  // F = h^2 on [0, 1]: exact 1/3; the trapezoid error is (1/12) n^-2 max|F''| = 1/(6 n^2).
  const int n = 100;
  const Branch load = sampled(0, 1, n, [](double h) { return h * h; });
  const Branch unload = sampled(1, 0, n, [](double h) { return h * h * h; });
  const CurveEnergies e = curve_energies(load, unload);
  EXPECT_NEAR(e.total, 1.0 / 3.0, 1.001 / (6.0 * n * n));  // the bound is attained
  EXPECT_NEAR(e.elastic, 0.25, 1.001 / (2.0 * n * n));     // max|F''| = 6
  EXPECT_TRUE(std::isinf(curve_energies(load, Branch{{1, 0}, {-1, -1}}).plastic_over_elastic()));
}

TEST(Breakage, NoDropMeansNoBreakage) {
  const Branch b = sampled(0, 1, 50, [](double h) { return h + 0.1 * std::sin(3 * h); });
  EXPECT_FALSE(detect_breakage(b, 0.05).found);
}

TEST(Breakage, OneDropGivesTheRunningMaximumBeforeIt) {
  Branch b = sampled(0, 1, 100, [](double h) { return h < 0.6 ? h : 0.5 * h; });
  const Breakage r = detect_breakage(b, 0.05);
  ASSERT_TRUE(r.found);
  EXPECT_DOUBLE_EQ(r.force, b.f[59]);
  EXPECT_DOUBLE_EQ(r.displacement, b.h[59]);
}

TEST(Breakage, NoiseBelowTheThresholdIsIgnored) {
  // A rising curve with 2 % dips (alternating) never drops 5 % below its running maximum.
  Branch b;
  for (int k = 1; k <= 200; ++k) {
    b.h.push_back(k * 1e-9);
    b.f.push_back(k * 1e-6 * (k % 2 ? 0.98 : 1.0));
  }
  EXPECT_FALSE(detect_breakage(b, 0.05).found);
  b.f[150] *= 0.9;  // a real 10 % drop
  EXPECT_TRUE(detect_breakage(b, 0.05).found);
}

TEST(Breakage, ADropWithEveryBondIntactIsRearrangementNotBreakage) {
  // MODEL.md §10: with the simulated curve's broken-bond counts, a drop counts only if bonds
  // broke during it (from the running maximum to the drop).
  Branch b;
  b.h = {0, 1, 2, 3, 4, 5, 6};
  b.f = {0, 1, 2, 1.5, 2.5, 3, 2};
  const std::vector<std::int64_t> rearranged = {0, 0, 0, 0, 0, 0, 4};
  const Breakage r = detect_breakage(b, 0.05, rearranged);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.force, 3.0) << "the first drop (at h = 3) broke nothing; the second did";
  EXPECT_EQ(r.displacement, 5.0);
  const std::vector<std::int64_t> none = {0, 0, 0, 0, 0, 0, 0};
  EXPECT_FALSE(detect_breakage(b, 0.05, none).found) << "no bond ever broke";
  EXPECT_EQ(detect_breakage(b, 0.05).force, 2.0) << "a measured curve: every drop counts";
}

TEST(Structure, IntersectionVolumesAgainstClosedForms) {
  const double pi = 3.141592653589793;
  EXPECT_EQ(sphere_intersection_volume(1, 1, 2.5), 0.0);
  EXPECT_NEAR(sphere_intersection_volume(1, 3, 0.5), 4.0 / 3.0 * pi, 1e-14);  // contained
  // Two unit spheres at d = 1: two caps of height 1/2, each pi h^2 (3 - h)/3.
  EXPECT_NEAR(sphere_intersection_volume(1, 1, 1), 2 * pi * 0.25 * 2.5 / 3, 1e-14);
}

TEST(Structure, SingleSphereHasNoPorosity) {
  const AggregateStructure s = measure_structure({{0, 0, 0}}, {200e-9}, 4e-9);
  EXPECT_DOUBLE_EQ(s.diameter, 400e-9);
  EXPECT_NEAR(s.porosity, 0.0, 1e-12);  // the probe (0.75 R) lies inside the sphere
  EXPECT_EQ(s.bond_count, 0u);
}

}  // namespace
}  // namespace aggfit
