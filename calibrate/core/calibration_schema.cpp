// The `calibration` config section (MODEL.md §12, docs/calibration.md): a study section.
#include "calibrate/core/calibration.hpp"
#include "engine/config/schema.hpp"

namespace aggfit {

using namespace schema;

SchemaNode calibration_schema_section() {
  return study(section(
      "calibration",
      "aggfit calibrate: fit config keys to measured curves, MODEL.md §12 "
      "(docs/calibration.md)",
      {
          text("data", "",
               "data.h5 from aggfit import, or a directory / instrument file imported with the "
               "import: block; relative to the config file"),
          list("parameters", "the fitted config keys",
               {text("path", "", "dotted config key, e.g. bond.strength_factor"),
                number("lower", dim::kNone, 0.0, Rule::any(), "lower bound (SI)"),
                number("upper", dim::kNone, 0.0, Rule::any(), "upper bound (SI)"),
                choice("scale", "log", {"log", "linear"}, "log: searched in log10"),
                number("initial", dim::kNone, 0.0, Rule::any(),
                       "start (SI); 0 = the centre of the box in the search space")}),
          text("driver", "global+local",
               "global+local, bayes, ceres, or nlopt:ALGORITHM (any NLopt name)"),
          integer("aggregate_seeds", 1, Rule::closed(1, 1000),
                  "aggregates per candidate (common random numbers: the same for all)"),
          section(
              "adaptive_seeds",
              "more aggregates where the objective's Monte-Carlo error is large (MODEL.md §12a)",
              {
                  integer("max", 0, Rule::closed(0, 1000),
                          "most seeds a candidate gets, one at a time (0: off; at least "
                          "aggregate_seeds)"),
                  number("tolerance", dim::kNone, 1.0, Rule::positive(),
                         "jackknife standard error of the objective that is enough"),
                  number("relative_tolerance", dim::kNone, 0.05, Rule::nonnegative(),
                         "... or this share of the objective, if larger"),
              }),
          integer("first_seed", 1, Rule::closed(0, 9.007199254740992e15),
                  "aggregate.seed of the first; the others count up"),
          integer("fresh_seeds", 3, Rule::closed(0, 1000),
                  "aggregates the optimum is re-run on (seeds from first_seed + 1000)"),
          integer("max_evaluations", 200, Rule::closed(1, 1e7),
                  "simulated candidates the driver may run (cache hits are free)"),
          integer("threads", 0, Rule::closed(0, 1024),
                  "candidates run at once (0 = all cores); results do not depend on it"),
          integer("profile_points", 7, Rule::closed(0, 1000),
                  "1-D objective profile through the optimum, points per parameter"),
          boolean("seed_jackknife", true,
                  "widen the posterior by the spread of its mean over the fit's aggregates, "
                  "each seed left out in turn (docs/calibration.md; needs three seeds)"),
          section("objective", "residuals (docs/calibration.md)",
                  {
                      choice("model", "population", {"population", "mean"},
                             "population: measured and simulated sets compared as samples, "
                             "both spreads counted (MODEL.md §12a); mean: the simulated mean "
                             "against the measured one"),
                      choice("curve_variance", "welch", {"welch", "measured"},
                             "population: the variance of the two means' difference; welch: "
                             "s_m^2/M + s_s^2/K with the seeds' SD; measured: the measured SD for "
                             "both samples, s_m^2 (1/M + 1/K) (docs/calibration.md)"),
                      number("loading_weight", dim::kNone, 1.0, Rule::nonnegative(),
                             "weight of the loading branch (balanced by point count)"),
                      number("unloading_weight", dim::kNone, 1.0, Rule::nonnegative(),
                             "weight of the unloading branch (balanced by point count)"),
                      boolean("use_sd", true, "divide by the measured SD where the data has one"),
                      number("sd_floor", dim::kNone, 0.01, Rule::positive(),
                             "smallest SD used (normalized force units)"),
                      number("ep_over_eel_weight", dim::kNone, 0.0, Rule::nonnegative(),
                             "feature: log10(E_pl/E_el)"),
                      number("breakage_weight", dim::kNone, 0.0, Rule::nonnegative(),
                             "feature: breakage force / F_max (1 without breakage)"),
                      number("fmax_weight", dim::kNone, 0.0, Rule::nonnegative(),
                             "feature: F_max in newtons (absolute-force fitting)"),
                      number("spread_weight", dim::kNone, 1.0, Rule::nonnegative(),
                             "population: the curves' spread against the measured one"),
                      number("broken_share_weight", dim::kNone, 1.0, Rule::nonnegative(),
                             "population: the share of curves that broke"),
                  }),
          section("nlopt", "nlopt:ALGORITHM driver, and the local stage of global+local",
                  {
                      integer("starts", 2, Rule::closed(1, 1000),
                              "local runs from a Sobol design, run at the same time"),
                      number("xtol_rel", dim::kNone, 1e-3, Rule::nonnegative(),
                             "relative tolerance on the search coordinates"),
                      number("ftol_rel", dim::kNone, 1e-4, Rule::nonnegative(),
                             "relative tolerance on the objective"),
                      number("initial_step", dim::kNone, 0.1, Rule::open_closed(0.0, 1.0),
                             "first step of local algorithms, in the unit box"),
                  }),
          section(
              "ceres", "ceres driver, and the local stage of global+local",
              {
                  number("step", dim::kNone, 0.02, Rule::open_closed(0.0, 0.5),
                         "finite-difference step in the unit box (DEM curves are rough)"),
                  boolean("central", false,
                          "central differences (2n+1 runs) instead of "
                          "forward (n+1)"),
                  integer("max_iterations", 30, Rule::closed(1, 10000), "trust-region iterations"),
                  integer("starts", 1, Rule::closed(1, 1000),
                          "ceres driver: runs from the start and a Sobol design, at once"),
              }),
          section("bayes", "bayes driver (MODEL.md §12a, docs/calibration.md)",
                  {
                      integer("initial", 0, Rule::closed(0, 1e6),
                              "Sobol design points first (0: 4 (n + 1))"),
                      integer("batch", 4, Rule::closed(1, 1e4),
                              "candidates chosen per round, run at once (results do not depend "
                              "on the threads)"),
                      integer("pool", 2048, Rule::closed(16, 1e6),
                              "Sobol points the batches are chosen from"),
                  }),
          section("global", "global+local driver",
                  {
                      choice("design", "sobol", {"sobol", "latin-hypercube"}, "global design"),
                      integer("points", 12, Rule::closed(1, 1e6), "global design points"),
                      integer("refine", 1, Rule::closed(1, 1000),
                              "best design points refined by the local driver, at once"),
                      text("local", "ceres", "ceres or nlopt:ALGORITHM"),
                      integer("seed", 1, Rule::closed(0, 9.007199254740992e15),
                              "seed of the Latin hypercube"),
                  }),
      }));
}

}  // namespace aggfit
