#include "calibrate/experiment/clean.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "calibrate/experiment/text_file.hpp"
#include "engine/core/errors.hpp"

namespace aggfit {
namespace {

struct Line {
  double intercept = 0, slope = 0;
  bool ok = false;
};

// Least-squares y = a + b x over [begin, end).
Line fit_line(const std::vector<double>& x, const std::vector<double>& y, std::size_t begin,
              std::size_t end) {
  Line l;
  const double n = static_cast<double>(end - begin);
  if (end <= begin + 1) return l;
  double mx = 0, my = 0;
  for (std::size_t k = begin; k < end; ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = begin; k < end; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0)) return l;
  l.slope = sxy / sxx;
  l.intercept = my - l.slope * mx;
  l.ok = std::isfinite(l.slope) && std::isfinite(l.intercept);
  return l;
}

// The onset F - baseline = a (h - h0)^m for h > h0 and 0 before, fitted by least squares over
// [begin, end): for each (h0, m) the amplitude a is linear (closed form), so the search is over
// h0 in [h_lo, h_hi] and m in [m_lo, m_hi]: a grid, then golden-section refinement of each in
// turn. Deterministic, no tolerances to tune beyond the grid.
struct PowerLaw {
  double h0 = 0, m = 1, a = 0, sse = std::numeric_limits<double>::infinity();
  bool ok = false;
};

PowerLaw fit_power_law(const std::vector<double>& h, const std::vector<double>& f,
                       std::size_t begin, std::size_t end, double baseline, double h_lo,
                       double h_hi, double m_lo, double m_hi) {
  auto sse_at = [&](double h0, double m, double* amplitude) {
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t k = begin; k < end; ++k) {
      const double y = f[k] - baseline;
      const double x = h[k] > h0 ? std::pow(h[k] - h0, m) : 0.0;
      sxy += x * y;
      sxx += x * x;
      syy += y * y;
    }
    const double a = sxx > 0 ? std::max(sxy / sxx, 0.0) : 0.0;
    if (amplitude) *amplitude = a;
    return syy - 2 * a * sxy + a * a * sxx;
  };
  PowerLaw best;
  if (end < begin + 5 || !(h_hi > h_lo) || !(m_hi >= m_lo)) return best;
  const int nh = 64, nm = m_hi > m_lo ? 21 : 1;
  for (int i = 0; i <= nh; ++i)
    for (int j = 0; j < nm; ++j) {
      const double h0 = h_lo + (h_hi - h_lo) * i / nh;
      const double m = nm > 1 ? m_lo + (m_hi - m_lo) * j / (nm - 1) : m_lo;
      const double e = sse_at(h0, m, nullptr);
      if (e < best.sse) best.sse = e, best.h0 = h0, best.m = m;
    }
  // Golden section on one coordinate within [lo, hi], the other held.
  auto golden = [&](double lo, double hi, auto&& at) {
    const double r = 0.6180339887498949;
    double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo), f1 = at(x1), f2 = at(x2);
    for (int it = 0; it < 60; ++it) {
      if (f1 < f2) {
        hi = x2, x2 = x1, f2 = f1, x1 = hi - r * (hi - lo), f1 = at(x1);
      } else {
        lo = x1, x1 = x2, f1 = f2, x2 = lo + r * (hi - lo), f2 = at(x2);
      }
    }
    return 0.5 * (lo + hi);
  };
  const double dh = (h_hi - h_lo) / nh, dm = nm > 1 ? (m_hi - m_lo) / (nm - 1) : 0.0;
  for (int round = 0; round < 4; ++round) {
    best.h0 = golden(std::max(h_lo, best.h0 - dh), std::min(h_hi, best.h0 + dh),
                     [&](double h0) { return sse_at(h0, best.m, nullptr); });
    if (nm > 1)
      best.m = golden(std::max(m_lo, best.m - dm), std::min(m_hi, best.m + dm),
                      [&](double m) { return sse_at(best.h0, m, nullptr); });
  }
  best.sse = sse_at(best.h0, best.m, &best.a);
  best.ok = best.a > 0 && std::isfinite(best.sse);
  return best;
}

std::string si(double v, const char* unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g %s", v, unit);
  return buf;
}

std::size_t argmax(const std::vector<double>& v, std::size_t begin, std::size_t end) {
  return static_cast<std::size_t>(
      std::max_element(v.begin() + static_cast<long>(begin), v.begin() + static_cast<long>(end)) -
      v.begin());
}

// Kinds of the file's own segments, from what depth and force do in them.
void classify(std::vector<Segment>& segments, const CurveData& d, double tol) {
  const auto [hmin, hmax] = std::minmax_element(d.h.begin(), d.h.end());
  const auto [fmin, fmax] = std::minmax_element(d.f.begin(), d.f.end());
  const double h_range = *hmax - *hmin, f_range = *fmax - *fmin;
  for (Segment& s : segments) {
    const double dh = d.h[s.end - 1] - d.h[s.begin];
    const double df = d.f[s.end - 1] - d.f[s.begin];
    const double top = *std::max_element(d.f.begin() + static_cast<long>(s.begin),
                                         d.f.begin() + static_cast<long>(s.end));
    if (top - *fmin < 0.05 * f_range)
      s.kind = dh < 0 ? SegmentKind::kLiftOff : SegmentKind::kApproach;
    else if (std::fabs(dh) <= tol * h_range ||
             (std::fabs(df) <= tol * f_range && std::fabs(dh) <= 0.25 * h_range))
      s.kind = SegmentKind::kHold;  // depth held, or force held with creep (not a loading
                                    // that ends where it began after breakage)
    else
      s.kind = dh > 0 ? SegmentKind::kLoad : SegmentKind::kUnload;
  }
}

// Segments of a file without separators: a leading lift-off, the test up to the maximum depth,
// a hold around it (where depth and force both change at less than `tol` of their loading
// rates), the unloading.
std::vector<Segment> infer(const CurveData& d, bool has_time, double tol) {
  const std::size_t n = d.size();
  const std::size_t i_hmax = argmax(d.h, 0, n);
  std::vector<Segment> out;
  std::size_t start = 0;
  const std::size_t i_min = static_cast<std::size_t>(
      std::min_element(d.h.begin(), d.h.begin() + static_cast<long>(i_hmax) + 1) - d.h.begin());
  if (i_min > 0 && d.h[0] - d.h[i_min] > 0.05 * (d.h[i_hmax] - d.h[i_min])) {
    out.push_back({0, i_min, SegmentKind::kLiftOff});
    start = i_min;
  }
  std::size_t hold_begin = i_hmax, hold_end = i_hmax + 1;
  if (has_time && i_hmax > start + 4) {
    const std::size_t i_fmax = argmax(d.f, start, n);
    const double t_load_h = d.t[i_hmax] - d.t[start];
    const double t_load_f = d.t[std::min(i_fmax, i_hmax)] - d.t[start];
    const double rate_h = t_load_h > 0 ? (d.h[i_hmax] - d.h[start]) / t_load_h : 0;
    const double rate_f =
        t_load_f > 0 ? (d.f[std::min(i_fmax, i_hmax)] - d.f[start]) / t_load_f : 0;
    const std::size_t w = std::max<std::size_t>(5, n / 100);
    const double f_top = d.f[i_fmax];
    // A hold keeps the controlled quantity at its top value: the force (load control, the
    // depth creeps) or the depth (displacement control, the force relaxes).
    // Least-squares slope over the window: sensor noise averages out.
    auto rate = [&](const std::vector<double>& x, std::size_t i) {
      const std::size_t a = i >= w ? i - w : 0, b = std::min(n, i + w + 1);
      const Line l = fit_line(d.t, x, a, b);
      return l.ok ? std::fabs(l.slope) : std::numeric_limits<double>::infinity();
    };
    auto held_f = [&](std::size_t i) {
      return rate_f > 0 && rate(d.f, i) < tol * rate_f && d.f[i] >= (1 - tol) * f_top;
    };
    auto held_h = [&](std::size_t i) {
      return rate_h > 0 && rate(d.h, i) < tol * rate_h &&
             d.h[i] >= d.h[i_hmax] - tol * (d.h[i_hmax] - d.h[start]);
    };
    auto run = [&](auto held) -> std::pair<std::size_t, std::size_t> {
      // The hold must reach the maximum depth (within one window).
      for (std::size_t i = i_hmax >= w ? i_hmax - w : 0; i <= std::min(n - 1, i_hmax + w); ++i) {
        if (!held(i)) continue;
        std::size_t b = i, e = i + 1;
        while (b > start + 1 && held(b - 1)) --b;
        while (e < n && held(e)) ++e;
        return {b, e};
      }
      return {i_hmax, i_hmax + 1};
    };
    const auto by_force = run(held_f), by_depth = run(held_h);
    const auto best =
        by_force.second - by_force.first > by_depth.second - by_depth.first ? by_force : by_depth;
    if (best.second - best.first >= 2 * w) {
      hold_begin = best.first;
      hold_end = best.second;
    }
  }
  if (hold_end - hold_begin > 1) {
    out.push_back({start, hold_begin, SegmentKind::kLoad});
    out.push_back({hold_begin, hold_end, SegmentKind::kHold});
    if (hold_end < n) out.push_back({hold_end, n, SegmentKind::kUnload});
  } else {
    out.push_back({start, i_hmax + 1, SegmentKind::kLoad});
    if (i_hmax + 1 < n) out.push_back({i_hmax + 1, n, SegmentKind::kUnload});
  }
  return out;
}

Branch branch(const CurveData& c, std::size_t first, std::size_t last) {
  Branch b;
  for (std::size_t k = first; k <= last && k < c.size(); ++k) {
    b.h.push_back(c.h[k]);
    b.f.push_back(c.f[k]);
  }
  return b;
}

// A cleaned curve must be one indentation: a depth of nanometres to micrometres, a loading
// branch up to h_max and an unloading branch back from it, each one sweep rather than several
// cycles, and a work that the unloading does not exceed. Anything else (a depth column in
// other units, a loading-only record, a cyclic test, all depths negative) is refused with the
// reason instead of giving energies that mean nothing.
// `returned`: how far the raw depth comes back after its maximum, over h_max (the unloading
// of a fragmented aggregate carries no force and is cut as lift-off, but its depth returns).
template <class Fail>
void check_is_an_indentation(const CleanedCurve& c, double returned, const Fail& fail) {
  if (!(c.h_max > 0.0)) fail("the depth never rises above the contact point: not an indentation");
  if (c.h_max > 1e-3)
    fail("the maximum depth " + si(c.h_max, "m") +
         " is beyond a millimetre: check the depth unit (import.columns.depth_unit)");
  if (!(c.f_max > 0.0)) fail("the force never rises above the baseline: not an indentation");
  if (c.loading.size() < 3) fail("no loading branch (fewer than 3 points up to h_max)");
  // The unloading must come back by a tenth of h_max at least (the record may stop early).
  if (!(returned >= 0.1))
    fail("no unloading branch: the depth comes back by " +
         std::to_string(static_cast<int>(100 * std::max(0.0, returned))) +
         " % of h_max after it (a loading-only record?)");
  // One sweep each way: the loading may not fall back (nor the unloading rise again) by more
  // than a fifth of h_max, which no drift or noise does and a second cycle always does.
  auto backtrack = [](const std::vector<double>& h, double sign) {
    double extreme = h.empty() ? 0.0 : h[0], worst = 0.0;
    for (double x : h) {
      extreme = sign > 0 ? std::max(extreme, x) : std::min(extreme, x);
      worst = std::max(worst, sign * (extreme - x));
    }
    return worst;
  };
  if (backtrack(c.loading.h, 1.0) > 0.2 * c.h_max || backtrack(c.unloading.h, -1.0) > 0.2 * c.h_max)
    fail(
        "the depth goes down and up again by more than a fifth of h_max: more than one "
        "loading cycle in one file");
  if (c.energies.plastic < -0.05 * c.energies.total)
    fail("the unloading branch returns more work than the loading put in (E_pl " +
         si(c.energies.plastic, "J") + "): not an indentation");
}

}  // namespace

CleanedCurve clean_curve(const MeasuredCurve& m, const CleanOptions& o,
                         std::optional<double> contact_override) {
  const std::string& path = m.path;
  auto fail = [&](const std::string& what) { throw DataFormatError(located(path, 0, what)); };
  CleanedCurve c;
  c.name = m.name;
  CurveData d = m.data;
  const std::size_t n = d.size();
  if (n < 10) fail("only " + std::to_string(n) + " points: too few for a test");
  if (!m.has_time) {
    d.t.resize(n);
    std::iota(d.t.begin(), d.t.end(), 0.0);  // sample index stands in for time
  }

  // Segments and the test range [s, e): leading lift-off and trailing lift-off/approach dropped.
  c.segments = m.segments;
  if (c.segments.empty()) {
    c.segments = infer(d, m.has_time, o.hold_tolerance);
  } else {
    classify(c.segments, d, o.hold_tolerance);
  }
  std::size_t s = 0, e = n;
  for (const Segment& g : c.segments) {
    if (g.kind != SegmentKind::kLiftOff) break;
    s = g.end;
  }
  for (auto g = c.segments.rbegin(); g != c.segments.rend(); ++g) {
    if (g->kind != SegmentKind::kLiftOff && g->kind != SegmentKind::kApproach) break;
    if (g->begin <= s) break;
    e = g->begin;
  }
  if (s > 0) c.notes.push_back("lift-off removed (" + std::to_string(s) + " points)");
  if (e < n) c.notes.push_back("final lift-off removed (" + std::to_string(n - e) + " points)");
  if (e <= s + 10) fail("too few points between lift-off and the end of the unloading");

  // Hold: the longest hold segment in the test.
  const Segment* hold = nullptr;
  for (const Segment& g : c.segments)
    if (g.kind == SegmentKind::kHold && g.begin >= s && g.end <= e &&
        (hold == nullptr || g.size() > hold->size()))
      hold = &g;

  // Thermal drift: a line h = a + r t fitted to the drift section or the hold.
  if (o.drift.correct) {
    if (!m.has_time) fail("import.drift.correct needs a time column");
    const bool section = !m.drift.h.empty() && o.drift.source != "hold";
    if (o.drift.source == "drift-section" && m.drift.h.empty())
      fail("import.drift.source is drift-section but the file has no drift measurement");
    Line fit;
    if (section) {
      const CurveData& dr = m.drift;
      double window = (dr.t.back() - dr.t.front()) * (1.0 - o.drift.discard_fraction);
      for (const auto& [key, value] : m.metadata)
        if (key == "Drift Analysis Time") window = std::atof(value.c_str());
      const std::size_t b = static_cast<std::size_t>(
          std::lower_bound(dr.t.begin(), dr.t.end(), dr.t.back() - window) - dr.t.begin());
      fit = fit_line(dr.t, dr.h, b, dr.size());
      c.drift_source = "drift measurement section (last " + si(window, "s") + ")";
    } else {
      if (hold == nullptr) fail("import.drift.correct is on but the test has no hold segment");
      const double t0 = d.t[hold->begin], t1 = d.t[hold->end - 1];
      const std::size_t b =
          static_cast<std::size_t>(std::lower_bound(d.t.begin() + static_cast<long>(hold->begin),
                                                    d.t.begin() + static_cast<long>(hold->end),
                                                    t0 + o.drift.discard_fraction * (t1 - t0)) -
                                   d.t.begin());
      fit = fit_line(d.t, d.h, b, hold->end);
      c.drift_source = "hold segment";
    }
    if (!fit.ok) fail("cannot fit the drift rate (" + c.drift_source + ")");
    c.drift_corrected = true;
    c.drift_rate = fit.slope;
    const double t_first = d.t[0];
    for (std::size_t k = 0; k < n; ++k) d.h[k] -= fit.slope * (d.t[k] - t_first);
    c.notes.push_back("drift " + si(fit.slope * 1e9, "nm/s") + " subtracted (" + c.drift_source +
                      ")");
  }

  // Contact point.
  const std::size_t i_hmax = argmax(d.h, s, e);
  const double f_top = d.f[argmax(d.f, s, e)];
  ContactPoint& cp = c.contact;
  std::string method = o.contact.method;
  if (contact_override) method = "override";
  cp.method = method;
  std::size_t i_c = i_hmax;
  if (method == "auto" || method == "threshold") {
    const auto B = static_cast<std::size_t>(o.contact.baseline_points);
    const auto P = static_cast<std::size_t>(o.contact.persist_points);
    if (i_hmax < s + B + P + 2)
      fail("only " + std::to_string(i_hmax - s) +
           " points before the maximum depth: too few for a " + std::to_string(B) +
           "-point baseline (import.contact.baseline_points)");
    double mean = 0, var = 0;
    for (std::size_t k = s; k < s + B; ++k) mean += d.f[k];
    mean /= static_cast<double>(B);
    for (std::size_t k = s; k < s + B; ++k) var += (d.f[k] - mean) * (d.f[k] - mean);
    const double sigma = std::sqrt(var / static_cast<double>(B - 1));
    cp.baseline_force = mean;
    cp.baseline_sigma = sigma;
    // The floor only matters for noiseless (simulated) records, where sigma = 0.
    cp.threshold = mean + std::max(o.contact.sigma_factor * sigma, 1e-6 * (f_top - mean));
    std::vector<double> index(n);
    std::iota(index.begin(), index.end(), 0.0);
    // A baseline that rises by more than its own (detrended) noise is already in contact.
    const Line trend = fit_line(index, d.f, s, s + B);
    double resid = 0;
    for (std::size_t k = s; k < s + B; ++k) {
      const double r = d.f[k] - trend.intercept - trend.slope * index[k];
      resid += r * r;
    }
    resid = std::sqrt(resid / static_cast<double>(B - 2));
    const double rise = trend.slope * static_cast<double>(B);
    if (trend.ok && rise > std::max(o.contact.sigma_factor * resid, 1e-3 * (f_top - mean)))
      fail("the force rises through the baseline window (" +
           si(trend.slope * static_cast<double>(B), "N") + " over " + std::to_string(B) +
           " points): the test seems to start in contact; set import.contact.method to "
           "instrument or fixed");
    i_c = n;
    for (std::size_t k = s + B; k + P <= i_hmax + 1; ++k) {
      bool above = true;
      for (std::size_t j = k; j < k + P && above; ++j) above = d.f[j] > cp.threshold;
      if (above) {
        i_c = k;
        break;
      }
    }
    if (i_c == n)
      fail("never makes contact: the force never stays above the threshold " +
           si(cp.threshold, "N") + " (baseline " + si(mean, "N") + " + " +
           std::to_string(o.contact.sigma_factor).substr(0, 4) +
           " sigma) before the maximum depth");
    // Threshold crossing, interpolated between the last point below and the first above.
    cp.threshold_depth = d.h[i_c];
    if (i_c > s && d.f[i_c] > d.f[i_c - 1]) {
      const double w = (cp.threshold - d.f[i_c - 1]) / (d.f[i_c] - d.f[i_c - 1]);
      cp.threshold_depth = d.h[i_c - 1] + std::clamp(w, 0.0, 1.0) * (d.h[i_c] - d.h[i_c - 1]);
    }
    cp.depth = cp.threshold_depth;
    if (method == "auto") {
      // Back-extrapolate the initial loading (threshold to fit_fraction of F_max) to F = mean.
      std::size_t i_f = i_c;
      const double f_fit = mean + o.contact.fit_fraction * (f_top - mean);
      while (i_f < i_hmax && d.f[i_f] < f_fit) ++i_f;
      i_f = std::min(std::max(i_f + 1, i_c + 4), i_hmax + 1);
      // Bounded by the threshold crossing and the last baseline-level point before it.
      double h_lo = d.h[s];
      std::size_t i_lo = s;
      for (std::size_t k = i_c; k-- > s;)
        if (d.f[k] <= mean) {
          h_lo = d.h[k];
          i_lo = k;
          break;
        }
      const Line l = fit_line(d.h, d.f, i_c, i_f);
      const bool rising = l.ok && l.slope > 0;
      const double h_line = rising ? (mean - l.intercept) / l.slope : cp.threshold_depth;
      // (Within round-off of the depth range: a noiseless straight record's line lands on its
      // last baseline point to the last digit.)
      const double slack = 1e-9 * std::fabs(d.h[i_hmax] - d.h[s]);
      const bool line_holds =
          rising && h_line <= cp.threshold_depth + slack && h_line >= h_lo - slack;
      // The power law (decision 65) over the rise and as many approach points before the last
      // baseline-level one, its h0 anywhere in that stretch up to the crossing.
      const std::size_t back = (i_c - i_lo) + P;
      const std::size_t i_b = i_lo > s + back ? i_lo - back : s;
      const double fixed_m = o.contact.power_law_exponent;
      const double m_lo = fixed_m > 0 ? fixed_m : 1.0, m_hi = fixed_m > 0 ? fixed_m : 3.0;
      // Three parameters need the rise well above the noise: up to fit_fraction of F_max or
      // ten thresholds (50 sigma by default), whichever is higher.
      std::size_t i_p = i_f;
      const double f_power = std::max(f_fit, mean + 10.0 * (cp.threshold - mean));
      while (i_p < i_hmax && d.f[i_p] < f_power) ++i_p;
      i_p = std::min(std::max(i_p + 1, i_f), i_hmax + 1);
      const PowerLaw curved = fit_power_law(d.h, d.f, i_b, i_p, mean, std::min(d.h[i_b], h_lo),
                                            cp.threshold_depth, m_lo, m_hi);
      // Significant curvature: the free exponent lowers the residual sum against m = 1 (h0 free
      // in both) by more than F(1, n - 3) = 10.8 residual variances allow at p = 0.001.
      bool significant = fixed_m > 0;
      if (!significant && curved.ok) {
        const PowerLaw straight = fit_power_law(d.h, d.f, i_b, i_p, mean, std::min(d.h[i_b], h_lo),
                                                cp.threshold_depth, 1.0, 1.0);
        // The residual variance is never taken below the baseline's own (a noiseless record's
        // round-off would make any difference significant) nor below the threshold's floor.
        const double dof = static_cast<double>(i_p - i_b) - 3.0;
        const double floor = std::max(sigma, 1e-6 * (f_top - mean));
        const double variance = dof > 0 ? std::max(curved.sse / dof, floor * floor) : 0.0;
        significant = dof > 0 && (straight.sse - curved.sse) / variance > 10.8;
      }
      char m_text[32];
      std::snprintf(m_text, sizeof m_text, "%.2f", curved.m);
      if (curved.ok && (significant || !line_holds)) {
        cp.depth = curved.h0;
        cp.onset = "power-law";
        cp.onset_exponent = curved.m;
        c.notes.push_back(std::string(line_holds ? "curved initial loading"
                                                 : "back-extrapolation failed (curved initial "
                                                   "loading)") +
                          ": power-law onset fit, m = " + m_text);
      } else if (line_holds) {
        cp.depth = h_line;
        cp.onset = "line";
      } else if (rising) {
        c.notes.push_back(h_line > cp.threshold_depth
                              ? "back-extrapolation lands past the threshold crossing and the "
                                "power-law fit failed: the crossing is used"
                              : "back-extrapolation lands before the last baseline-level "
                                "point: that point is used");
        cp.depth = std::clamp(h_line, std::min(h_lo, cp.threshold_depth), cp.threshold_depth);
        cp.onset = "crossing";
      } else {
        c.notes.push_back(
            "back-extrapolation failed (no rising initial loading): threshold crossing used");
        cp.onset = "crossing";
      }
    }
  } else if (method == "fixed" || method == "override") {
    cp.depth = contact_override ? *contact_override : o.contact.depth;
  } else if (method == "instrument") {
    cp.depth = 0.0;
  } else {
    fail("unknown import.contact.method '" + method + "'");
  }
  // The first point of the cleaned curve: after the last point before i_c still short of h0.
  std::size_t i0 = s;
  for (std::size_t k = std::min(i_c, i_hmax); k-- > s;)
    if (d.h[k] < cp.depth) {
      i0 = k + 1;
      break;
    }
  if (d.h[i_hmax] <= cp.depth)
    fail("the contact point " + si(cp.depth, "m") + " is at or beyond the maximum depth " +
         si(d.h[i_hmax], "m"));
  cp.time = d.t[i0];
  if (i0 > s && d.h[i0] > d.h[i0 - 1])
    cp.time =
        d.t[i0 - 1] + (d.t[i0] - d.t[i0 - 1]) * (cp.depth - d.h[i0 - 1]) / (d.h[i0] - d.h[i0 - 1]);
  if (!m.has_time) cp.time = 0;

  // The cleaned curve, starting at (0, 0).
  CurveData& out = c.curve;
  out.t.push_back(m.has_time ? cp.time : 0.0);
  out.h.push_back(0.0);
  out.f.push_back(0.0);
  for (std::size_t k = i0; k < e; ++k) {
    out.t.push_back(m.has_time ? d.t[k] : 0.0);
    out.h.push_back(d.h[k] - cp.depth);
    out.f.push_back(d.f[k] - cp.baseline_force);
  }
  auto cleaned = [&](std::size_t raw) { return raw < i0 ? 1 : raw - i0 + 1; };

  // Branches: split at the maximum depth, or around the hold.
  std::size_t a = cleaned(i_hmax), b = a;
  if (hold != nullptr && hold->begin >= i0) {
    a = cleaned(hold->begin);
    b = cleaned(hold->end - 1);
  }
  c.loading = branch(out, 0, a);
  c.hold = a < b ? branch(out, a, b) : Branch{};
  c.unloading = branch(out, b, out.size() - 1);
  c.h_max = *std::max_element(out.h.begin(), out.h.end());
  c.f_max = *std::max_element(out.f.begin(), out.f.end());
  Branch work = c.loading;
  for (std::size_t k = 1; k < c.hold.size(); ++k) {
    work.h.push_back(c.hold.h[k]);
    work.f.push_back(c.hold.f[k]);
  }
  c.energies = curve_energies(work, c.unloading);
  c.breakage = detect_breakage(c.loading, o.breakage_drop_fraction);
  double lowest_after = d.h[i_hmax];
  for (std::size_t k = i_hmax; k < n; ++k) lowest_after = std::min(lowest_after, d.h[k]);
  check_is_an_indentation(c, (d.h[i_hmax] - lowest_after) / (d.h[i_hmax] - cp.depth), fail);
  return c;
}

}  // namespace aggfit
