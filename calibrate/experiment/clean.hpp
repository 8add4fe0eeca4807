// Cleaning of one measured test (MODEL.md §11, docs/experimental-data.md): segments recognized,
// lift-off and re-approach removed, optional thermal drift correction, contact point found,
// loading / hold / unloading branches split at the maximum displacement, and the §10 analysis
// (energies, breakage) on the result.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/experiment/measured_curve.hpp"
#include "engine/analysis/curve.hpp"

namespace aggfit {

struct ContactOptions {
  // "auto": baseline threshold refined by back-extrapolation of the initial loading;
  // "threshold": the threshold crossing only; "fixed": `depth` for every curve;
  // "instrument": the file's own zero (h = 0, no force offset).
  std::string method = "auto";
  int baseline_points = 20;    // the baseline window: the first points of the approach, >= 3
  double sigma_factor = 5.0;   // k in threshold = mean + k sigma, > 0
  int persist_points = 3;      // the force must stay above the threshold this many points
  double fit_fraction = 0.05;  // back-extrapolation fits F up to this fraction of F_max
  // A curved (Hertz-like) onset: F - baseline = a (h - h0)^m is fitted over the same window
  // and replaces the straight line where the line fails or the curvature is significant
  // (docs/decisions.md 65). 0: m free in [1, 3]; otherwise m fixed (1.5: Hertz).
  double power_law_exponent = 0.0;
  double depth = 0.0;  // m, for "fixed"
};

struct DriftOptions {
  bool correct = false;
  // "auto" (the file's drift section if it has one, else its last hold), "hold",
  // "drift-section".
  std::string source = "auto";
  double discard_fraction = 0.2;  // of a hold's duration, skipped before the fit (creep)
};

struct CleanOptions {
  ContactOptions contact;
  DriftOptions drift;
  // A segment (or, in files without segments, a stretch around the maximum depth) is a hold
  // when depth and force change by less than this fraction of their range (rate).
  double hold_tolerance = 0.1;
  double breakage_drop_fraction = 0.05;  // MODEL.md §10
};

struct ContactPoint {
  std::string method;          // as used: "auto", "threshold", "fixed", "instrument", "override"
  double depth = 0;            // h0 in the file's depth frame (after drift correction), m
  double time = 0;             // s (0 without a time column)
  double baseline_force = 0;   // mean force over the baseline window, N (subtracted)
  double baseline_sigma = 0;   // its standard deviation, N
  double threshold = 0;        // force threshold, N
  double threshold_depth = 0;  // h where the force first stays above it, m
  // "line" (back-extrapolated), "power-law" (the curved onset's fit), "crossing" (neither
  // held) for method "auto"; "" for the others. The power law's exponent, NaN when not used.
  std::string onset = "";
  double onset_exponent = std::numeric_limits<double>::quiet_NaN();
};

struct CleanedCurve {
  std::string name;
  std::vector<Segment> segments;  // of the raw curve, with their kinds
  ContactPoint contact;
  bool drift_corrected = false;
  double drift_rate = 0;  // m/s, subtracted as h -= rate (t - t_first)
  std::string drift_source;
  // From the contact point on: h - h0 (m) and F - baseline (N); starts at (0, 0).
  CurveData curve;
  Branch loading, hold, unloading;  // consecutive branches share their end points
  double h_max = 0, f_max = 0;
  CurveEnergies energies;  // E_tot includes the work done during a hold
  Breakage breakage;
  std::vector<std::string> notes;  // what cleaning did that a reader should know
};

// Throws DataFormatError naming the file when the curve cannot be cleaned (too short, never
// makes contact, starts in contact for "auto", no drift source when one is asked for).
// A `contact_override` replaces the contact options' method by that depth (m).
CleanedCurve clean_curve(const MeasuredCurve& m, const CleanOptions& o,
                         std::optional<double> contact_override = std::nullopt);

}  // namespace aggfit
