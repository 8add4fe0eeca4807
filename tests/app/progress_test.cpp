// The progress line (80 columns on a terminal) and the indentation's time left (issue 20:
// "the paper run's ETA was twice too long, the unloading ends early").
#include "app/progress.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace aggfit::cli {
namespace {

TEST(Progress, TheLineFitsItsWidthAndSaysShareCountAndTimeLeft) {
  const std::string extra(200, 'x');
  const std::string l = Progress::line("calibrate", 12, 40, "candidates", 95.0, extra, 79);
  EXPECT_EQ(l.size(), 79u);
  EXPECT_EQ(l.rfind("calibrate 30.0% (12/40 candidates), 2 min left; xxx", 0), 0u) << l;
  EXPECT_EQ(Progress::line("indent", 45.2, 100, "%", -1.0, "loading", 79), "indent 45.2%; loading");
  EXPECT_EQ(duration_words(45), "45 s");
  EXPECT_EQ(duration_words(600), "10 min");
  EXPECT_EQ(duration_words(7200), "2 h");
  EXPECT_EQ(duration_words(3 * 86400), "3 days");
  EXPECT_EQ(memory_words(5.3e7), "53 MB");
  EXPECT_EQ(memory_words(2.1e9), "2.1 GB");
}

// A test at constant punch speed, wall time proportional to travel: from a gap of 10 nm to
// h_max = 100 nm on a Hertzian loading F ~ h^1.5, unloaded on F ~ ((h - hp) / (h_max -
// hp))^1.5 until the force is gone at h = hp. The predicted end (now + time left) against the
// true one: within 30 % halfway through the loading (the recovery is estimated from the tangent
// stiffness, 2 h / 3 for Hertz), within 10 % once half the unloading's force is gone. The
// earlier estimate, travel over the whole planned path (gap + 2 h_max), is 50 % long at hp = 0.7
// h_max.
double predicted_end_error(double hp, double at_loading, double at_unloading_force) {
  const double h_max = 100e-9, gap = 10e-9, dh = 0.2e-9, per_metre = 1e9;  // 1 s per nm
  const double true_end = (gap + h_max + (h_max - hp)) * per_metre;
  IndentationEta eta(h_max);
  std::vector<IndentationSample> series;
  double now = 0, worst = 0;
  bool checked_loading = false, checked_unloading = false;
  for (double h = -gap; h <= h_max + 1e-15; h += dh, now += dh * per_metre) {
    IndentationSample s;
    s.h = h;
    s.punch_force = h > 0 ? 1e-3 * std::pow(h / h_max, 1.5) : 0.0;
    series.push_back(s);
    const auto [done, left] = eta.update(series, now);
    if (!checked_loading && h >= at_loading * h_max) {
      checked_loading = true;
      EXPECT_GE(left, 0.0);
      EXPECT_NEAR(done, 0.5 * (h + gap) / (h_max + gap), 0.01);
      worst = std::max(worst, std::fabs(now + left - true_end) / true_end / 0.30);
    }
  }
  for (double h = h_max - dh; h >= hp; h -= dh, now += dh * per_metre) {
    IndentationSample s;
    s.h = h;
    s.unloading = true;
    s.punch_force = 1e-3 * std::pow((h - hp) / (h_max - hp), 1.5);
    series.push_back(s);
    const auto [done, left] = eta.update(series, now);
    if (!checked_unloading && s.punch_force <= at_unloading_force * 1e-3) {
      checked_unloading = true;
      EXPECT_GE(left, 0.0);
      EXPECT_GT(done, 0.5);
      worst = std::max(worst, std::fabs(now + left - true_end) / true_end / 0.10);
    }
  }
  EXPECT_TRUE(checked_loading && checked_unloading);
  return worst;  // <= 1: within the tolerances
}

TEST(IndentationEta, PredictsTheEndOfAnElasticAndOfAPlasticTest) {
  EXPECT_LE(predicted_end_error(0.0, 0.5, 0.5), 1.0);    // elastic: back to h = 0
  EXPECT_LE(predicted_end_error(70e-9, 0.5, 0.5), 1.0);  // plastic: the force ends at 70 nm
  EXPECT_LE(predicted_end_error(70e-9, 0.9, 0.25), 1.0);
}

}  // namespace
}  // namespace aggfit::cli
