// The `sweep` config section (MODEL.md §13, docs/sweeps.md): a study section.
#include "calibrate/sweep/sweep.hpp"
#include "engine/config/schema.hpp"

namespace aggfit {

using namespace schema;

SchemaNode sweep_schema_section() {
  return study(section(
      "sweep", "aggfit sweep: sensitivity studies, MODEL.md §13 (docs/sweeps.md)",
      {
          choice("design", "one-at-a-time",
                 {"one-at-a-time", "grid", "latin-hypercube", "sobol-sequence", "morris",
                  "sobol-indices"},
                 "how the parameter space is sampled"),
          list("parameters", "the swept config keys",
               {text("path", "", "dotted config key"),
                text("values", "", "one-at-a-time / grid: comma-separated SI values"),
                number("lower", dim::kNone, 0.0, Rule::any(), "lower bound (SI), sampled designs"),
                number("upper", dim::kNone, 0.0, Rule::any(), "upper bound (SI), sampled designs"),
                choice("scale", "log", {"log", "linear"}, "sampling scale"),
                number("reference", dim::kNone, 0.0, Rule::any(),
                       "one-at-a-time: the row others are normalized to; 0 = the config's value")}),
          text("outputs", "F_max, E_el, E_pl, Ep_over_Eel, breakage_force, intact_bond_fraction",
               "outputs analysed (comma-separated)"),
          integer("samples", 16, Rule::closed(1, 1e7),
                  "latin-hypercube / sobol-sequence points; morris trajectories; sobol-indices "
                  "base samples"),
          integer("levels", 4, Rule::closed(2, 1000), "morris grid levels"),
          integer("seed", 1, Rule::closed(0, 9.007199254740992e15), "seed of random designs"),
          integer("bootstrap", 200, Rule::closed(0, 1e6),
                  "bootstrap resamples of the Sobol indices"),
          integer("aggregate_seeds", 1, Rule::closed(1, 1000), "aggregates per run"),
          integer("first_seed", 1, Rule::closed(0, 9.007199254740992e15),
                  "aggregate.seed of the first"),
          integer("threads", 0, Rule::closed(0, 1024), "runs at once (0 = all cores)"),
      }));
}

}  // namespace aggfit
