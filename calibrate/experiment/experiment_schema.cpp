// The experiment layer's config sections: `import` (reading, cleaning and normalizing measured
// curves, MODEL.md §11) and `synthetic` (simulated tests written as instrument files). Both are
// study sections: they steer what is compared with the model, not the model.
#include "calibrate/experiment/import.hpp"
#include "engine/config/schema.hpp"

namespace aggfit {

using namespace schema;

SchemaNode import_schema_section() {
  return study(section(
      "import",
      "experimental curves: reading, cleaning, normalization, MODEL.md §11 "
      "(docs/experimental-data.md)",
      {
          choice("format", "auto", {"auto", "hysitron-txt", "hysitron-hld", "csv"},
                 "file layout; auto: by extension and content"),
          section("columns", "which columns are depth, force and time (CSV and odd headers)",
                  {
                      text("depth", "", "depth column name; empty: found by name and unit"),
                      text("force", "", "force column name; empty: found by name and unit"),
                      text("time", "", "time column name; empty: found by name and unit"),
                      text("depth_unit", "", "unit of a depth column whose header has none"),
                      text("force_unit", "", "unit of a force column whose header has none"),
                      text("time_unit", "", "unit of a time column whose header has none"),
                      choice("decimal", "auto", {"auto", "point", "comma"},
                             "decimal separator; auto: comma when fields look like 1,5"),
                  }),
          section(
              "contact", "contact point (h = 0)",
              {
                  choice("method", "auto", {"auto", "threshold", "fixed", "instrument"},
                         "auto: baseline threshold refined by back-extrapolation; threshold: "
                         "the crossing only; fixed: contact.depth; instrument: the file's zero"),
                  integer("baseline_points", 20, Rule::closed(3, 1e6),
                          "baseline window: the first points of the approach"),
                  number("sigma_factor", dim::kNone, 5.0, Rule::positive(),
                         "k: threshold = baseline mean + k sigma"),
                  integer("persist_points", 3, Rule::closed(1, 1000),
                          "points the force must stay above the threshold"),
                  number("fit_fraction", dim::kNone, 0.05, Rule::open_closed(0.0, 1.0),
                         "back-extrapolation fits the loading up to this fraction of F_max"),
                  number("power_law_exponent", dim::kNone, 0.0, Rule::closed(0.0, 3.0),
                         "curved onsets: F - baseline = a (h - h0)^m fitted when the line fails "
                         "or the curvature is significant; 0: m free in [1, 3], else m fixed"),
                  number("depth", dim::kLength, 0.0, Rule::any(),
                         "contact depth in the file's frame, for method fixed"),
              }),
          list("contact_overrides", "contact depth of single curves, by curve name",
               {text("curve", "", "curve name (file name without extension)"),
                number("depth", dim::kLength, 0.0, Rule::any(), "contact depth, file's frame")}),
          section("drift", "thermal drift correction (linear fit of depth against time)",
                  {
                      boolean("correct", false, "subtract the fitted drift"),
                      choice("source", "auto", {"auto", "hold", "drift-section"},
                             "auto: the file's drift measurement (.hld), else its hold"),
                      number("discard_fraction", dim::kNone, 0.2, Rule::closed_open(0.0, 1.0),
                             "fraction of the hold (creep) skipped before the fit"),
                  }),
          number("hold_tolerance", dim::kNone, 0.1, Rule::open_closed(0.0, 1.0),
                 "a hold changes depth or force by less than this fraction of its range"),
          choice("normalization", "per-curve", {"per-curve", "fixed-reference"},
                 "per-curve: h/h_max, F/F_max; fixed-reference: h/h_ref, F/F_ref"),
          number("reference_depth", dim::kLength, 0.0, Rule::nonnegative(),
                 "h_ref; 0 = mean h_max of the set"),
          number("reference_force", dim::kForce, 0.0, Rule::nonnegative(),
                 "F_ref; 0 = mean F_max of the set"),
          integer("grid_intervals", 100, Rule::closed(4, 100000),
                  "intervals of the common normalized-displacement grid"),
          number("outlier_limit", dim::kNone, 3.5, Rule::positive(),
                 "robust z-score (median, MAD) beyond which a curve is flagged"),
      }));
}

SchemaNode synthetic_schema_section() {
  return study(section(
      "synthetic",
      "aggfit synthesize: simulated tests written as instrument files with a noise model "
      "(docs/experimental-data.md)",
      {
          integer("curves", 5, Rule::closed(1, 10000), "number of tests (aggregates)"),
          integer("first_seed", 101, Rule::closed(0, 9.007199254740992e15),
                  "aggregate.seed of the first test; the others count up from it"),
          integer("noise_seed", 7, Rule::closed(0, 9.007199254740992e15), "seed of the noise"),
          text("name", "synthetic", "file name prefix: NAME_SEED.txt"),
          number("approach", dim::kLength, 30e-9, Rule::positive(),
                 "free travel recorded before contact"),
          number("rate", dim::kVelocity, 10e-9, Rule::positive(),
                 "displacement rate of the instrument (time axis of the file)"),
          number("sample_interval", dim::kTime, 0.02, Rule::positive(), "time between records"),
          number("hold", dim::kTime, 2.0, Rule::nonnegative(),
                 "hold at h_max (force held: the model is rate independent)"),
          number("depth_noise", dim::kLength, 0.2e-9, Rule::nonnegative(),
                 "standard deviation of the depth sensor noise (white)"),
          number("force_noise", dim::kForce, 0.1e-6, Rule::nonnegative(),
                 "standard deviation of the force sensor noise (white)"),
          number("force_offset", dim::kForce, 0.5e-6, Rule::any(),
                 "constant load-cell offset added to every force"),
          number("contact_scatter", dim::kLength, 3e-9, Rule::nonnegative(),
                 "standard deviation of the contact point in the file's depth frame"),
          number("drift_rate", dim::kVelocity, 0.05e-9, Rule::nonnegative(),
                 "standard deviation of a constant thermal drift rate of the depth"),
      }));
}

}  // namespace aggfit
