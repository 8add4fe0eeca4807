// Every key an aggfit config may hold, with its default (MODEL.md §1), unit, rule and doc.
// configs/paper.yaml writes these defaults out; the resolved config of every run lists them.
#include "engine/config/schema.hpp"
#include "engine/system/system_binding.hpp"

namespace aggfit {
namespace {

using namespace schema;

// The keys of a section bound to an options struct (engine/system/system_binding.cpp) follow
// its own keys.
std::vector<SchemaNode> with(std::vector<SchemaNode> own, std::vector<SchemaNode> bound) {
  own.insert(own.end(), bound.begin(), bound.end());
  return own;
}

SchemaNode material_section() {
  return section("material", "primary particles (silica), MODEL.md §1",
                 with(
                     {
                         number("shear_modulus", dim::kPressure, 3.1e10, Rule::positive(),
                                "shear modulus G; E = 2 G (1 + nu)"),
                         number("poisson_ratio", dim::kNone, 0.17, Rule::closed_open(0.0, 0.5),
                                "Poisson's ratio nu"),
                         number("density", dim::kDensity, 2200.0, Rule::positive(), "density rho"),
                     },
                     binding::schema_leaves(interaction_binding(), "material")));
}

SchemaNode wall_material(const char* name, const char* doc, double e, double nu) {
  return section(
      name, doc,
      {
          number("youngs_modulus", dim::kPressure, e, Rule::positive(), "Young's modulus E"),
          number("poisson_ratio", dim::kNone, nu, Rule::closed_open(0.0, 0.5),
                 "Poisson's ratio nu"),
      });
}

SchemaNode bond_section() {
  // create_gap is the protocol's (bonds are made before the run), between two law keys.
  std::vector<SchemaNode> keys = binding::schema_leaves(bond_binding(), "bond");
  keys.insert(keys.end() - 1,
              number("create_gap", dim::kLength, 4e-9, Rule::nonnegative(),
                     "bonds join pairs whose surface gap is at most this (0.01 x 400 nm)"));
  return section("bond", "solid bonds, MODEL.md §3 (paper Eq. 8-15)", std::move(keys));
}

SchemaNode vdw_section() {
  return section("vdw", "van der Waals attraction between unbonded particles, MODEL.md §4 (Eq. 16)",
                 with(binding::schema_leaves(vdw_binding(), "vdw"),
                      binding::schema_leaves(system_binding(), "vdw")));
}

SchemaNode simulate_section() {
  return section(
      "simulate", "aggfit simulate: particles between plane walls with prescribed motion",
      {
          choice("source", "packing", {"packing", "table", "lattice"},
                 "where the particles come from: a random packing, a table file or a lattice ball"),
          text("table", "", "particle table (x y z radius with units in the header)"),
          section("packing", "random sequential addition in a box",
                  {
                      integer("count", 500, Rule::closed(1, 1e7), "number of particles"),
                      number("diameter_min", dim::kLength, 0.0, Rule::nonnegative(),
                             "smallest diameter; 0 = particles.diameter"),
                      number("diameter_max", dim::kLength, 0.0, Rule::nonnegative(),
                             "largest diameter; 0 = diameter_min"),
                      vector3("box_min", dim::kLength, {0, 0, 0}, "lower box corner"),
                      vector3("box_max", dim::kLength, {8e-6, 8e-6, 8e-6}, "upper box corner"),
                      number("speed", dim::kVelocity, 0.0, Rule::nonnegative(),
                             "initial speed in random directions"),
                      integer("seed", 1, Rule::closed(0, 9.007199254740992e15), "random seed"),
                  }),
          section("lattice", "a ball cut from an FCC or HCP lattice of particles.diameter spheres",
                  {
                      choice("structure", "fcc", {"fcc", "hcp"}, "lattice"),
                      number("gap", dim::kLength, 1e-9, Rule::nonnegative(),
                             "surface gap between nearest neighbors"),
                      number("ball_radius", dim::kLength, 1e-6, Rule::positive(),
                             "keep sites within this distance of the centre"),
                      vector3("centre", dim::kLength, {0, 0, 0}, "ball centre"),
                  }),
          list("walls", "plane walls (normal points to the particles' side)",
               {
                   text("name", "wall", "label used in outputs"),
                   vector3("point", dim::kLength, {0, 0, 0}, "a point on the plane"),
                   vector3("normal", dim::kNone, {0, 0, 1}, "normal towards the particles"),
                   choice("material", "substrate", {"substrate", "punch", "particle"},
                          "elastic material of the wall"),
                   vector3("velocity", dim::kVelocity, {0, 0, 0}, "prescribed velocity"),
                   number("travel", dim::kLength, 0.0, Rule::nonnegative(),
                          "distance after which the wall stops (0 = never)"),
                   boolean("reverse", false, "after `travel`, move back to the start and stop"),
               }),
          boolean("create_bonds", false,
                  "bond all pairs within bond.create_gap of touching before the run"),
          number("duration", dim::kTime, 1e-8, Rule::positive(), "simulated time"),
          integer("records", 200, Rule::closed(1, 1e7), "number of recorded samples"),
      });
}

SchemaNode aggregate_section() {
  return section(
      "aggregate", "the aggregate, MODEL.md §8 (aggfit generate; indent builds one if not given)",
      {
          choice("structure", "random", {"random", "fcc", "hcp"},
                 "random: centripetal aggregation; fcc/hcp: a ball cut from the lattice"),
          integer("particle_count", 3300, Rule::closed(1, 1e7), "number of primary particles"),
          number("particle_diameter", dim::kLength, 400e-9, Rule::positive(),
                 "primary particle diameter x (mean of the size distribution)"),
          number("diameter_spread", dim::kNone, 0.0, Rule::closed_open(0.0, 1.0),
                 "size distribution: diameters uniform in x (1 +- spread); 0 = monodisperse"),
          integer("seed", 1, Rule::closed(0, 9.007199254740992e15), "random seed"),
          number("friction", dim::kNone, 0.0, Rule::nonnegative(),
                 "friction during aggregation (higher: more porous, fewer bonds)"),
          number("hamaker", dim::kEnergy, 6.5e-20, Rule::nonnegative(),
                 "attraction (vdW Hamaker constant) during aggregation"),
          number("drift_speed", dim::kVelocity, 5.0, Rule::positive(),
                 "terminal speed of the centripetal drift (pull = drift_speed x damping)"),
          number("damping", dim::kRate, 1e7, Rule::positive(),
                 "viscous drag during aggregation only (never in the indentation)"),
          number("cloud_fraction", dim::kNone, 0.1, Rule::open_closed(0.0, 0.3),
                 "solid fraction of the initial random cloud"),
          number("settle_energy", dim::kNone, 1e-4, Rule::open_closed(0.0, 1.0),
                 "aggregation stops when the kinetic energy is this fraction of the drift energy"),
          integer("max_steps", 1000000, Rule::closed(1000, 1e9),
                  "aggregation gives up (with an error) after this many steps"),
          number("vacancy_fraction", dim::kNone, 0.0, Rule::closed_open(0.0, 1.0),
                 "fraction of lattice sites left empty (fcc/hcp), chosen by the seed"),
          number("lattice_gap", dim::kLength, 0.0, Rule::nonnegative(),
                 "surface gap between lattice neighbors (fcc/hcp)"),
      });
}

SchemaNode indentation_section() {
  return section(
      "indentation", "flat-punch indentation, MODEL.md §9 (paper §2.2)",
      {
          number("speed", dim::kVelocity, 0.25, Rule::positive(),
                 "punch speed, loading and unloading (docs/quasi-static.md chose it)"),
          number("max_displacement", dim::kLength, 600e-9, Rule::positive(),
                 "h_max, displacement after first contact"),
          number("record_interval", dim::kLength, 1e-9, Rule::positive(),
                 "punch travel between recorded samples"),
          number("record_force_step", dim::kNone, 0.005, Rule::closed(0.0, 1.0),
                 "also record when the punch force has moved by this fraction of F_max "
                 "(of the force at the turn while the unloading punch is pushed back), or "
                 "changed sign (docs/decisions.md 51); 0 = travel only"),
          number("start_gap", dim::kLength, 12e-9, Rule::nonnegative(),
                 "gap between punch and aggregate top at the start (beyond the vdW "
                 "cut-off: the approach begins with nothing acting)"),
          number("ramp", dim::kLength, 20e-9, Rule::nonnegative(),
                 "punch travel over which it speeds up from rest (start, turn) and "
                 "slows down before h_max; 0 = instant start (a shock)"),
          section("quasi_static",
                  "equilibrium-controlled loading, MODEL.md §6a (docs/quasi-static.md)",
                  {
                      number("kinetic_limit", dim::kNone, 1e-2, Rule::closed(0.0, 1.0),
                             "the punch holds while the kinetic energy exceeds this "
                             "fraction of the punch work (and the floor); 0 = never holds"),
                      number("kinetic_floor", dim::kNone, 1e-2, Rule::closed(0.0, 1e3),
                             "the limit is at least this fraction of 1/2 M v^2, the "
                             "aggregate moving at the punch's speed (docs/decisions.md 47)"),
                      number("resume_fraction", dim::kNone, 0.1, Rule::open_closed(0.0, 1.0),
                             "and moves on once it is below this fraction of the limit"),
                      number("max_hold", dim::kTime, 1e-6, Rule::positive(),
                             "a hold that has not relaxed after this long ends, flagged"),
                      number("hold_damping", dim::kNone, 0.9, Rule::closed_open(-1.0, 1.0),
                             "local damping alpha while the punch holds; < 0: damping.local "
                             "throughout (docs/decisions.md 48)"),
                      number("hold_drag", dim::kRate, 1e8, Rule::nonnegative(),
                             "global viscous drag added while the punch holds, 1/s "
                             "(docs/decisions.md 48)"),
                  }),
          section("equilibrate",
                  "the equilibrated start, MODEL.md §8: relax on the substrate with "
                  "every interaction on, then bond",
                  {
                      number("local_damping", dim::kNone, 0.7, Rule::closed_open(0.0, 1.0),
                             "local damping alpha during the relaxation only"),
                      number("kinetic_tolerance", dim::kNone, 1e-14, Rule::open_closed(0.0, 1.0),
                             "relaxed when the kinetic energy is below this fraction of "
                             "the cohesive energy"),
                      integer("min_steps", 2000, Rule::closed(0, 1e9),
                              "relax at least this many steps"),
                      integer("max_steps", 200000, Rule::closed(1, 1e9),
                              "stop there, reported as not converged"),
                  }),
          list("snapshots", "extra snapshots on the loading branch (max and end always)",
               {number("at", dim::kNone, 0.5, Rule::closed(0.0, 1.0), "h / h_max")}),
          number("layer_spacing", dim::kNone, 0.1, Rule::open_closed(0.0, 1.0),
                 "layer force distribution: slice spacing in aggregate radii (Fig. 8)"),
          integer("layers", 5, Rule::closed(1, 100), "number of slices below the punch"),
      });
}

SchemaNode import_section() {
  return section(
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
      });
}

SchemaNode synthetic_section() {
  return section(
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
      });
}

SchemaNode calibration_section() {
  return section(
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
               "global+local, ceres, or nlopt:ALGORITHM (any NLopt name)"),
          integer("aggregate_seeds", 1, Rule::closed(1, 1000),
                  "aggregates per candidate (common random numbers: the same for all)"),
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
          section("objective", "residuals (docs/calibration.md)",
                  {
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
      });
}

SchemaNode sweep_section() {
  return section(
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
      });
}

SchemaNode build_schema() {
  return section(
      "", "aggfit config",
      {
          material_section(),
          section("particles", "primary particles",
                  {number("diameter", dim::kLength, 400e-9, Rule::positive(),
                          "primary particle diameter x = 2R")}),
          bond_section(),
          vdw_section(),
          wall_material("substrate", "substrate plane (glass), not in the paper", 6.3e10, 0.22),
          [] {
            SchemaNode punch = wall_material(
                "punch", "flat punch (hardened steel), not in the paper", 2.1e11, 0.30);
            punch.children.push_back(number(
                "diameter", dim::kLength, 50e-6, Rule::positive(),
                "punch diameter; the face is modelled as an infinite plane (50 um >> 7 um)"));
            return punch;
          }(),
          section("time", "time integration, MODEL.md §6",
                  binding::schema_leaves(system_binding(), "time")),
          vector3("gravity", dim::kAcceleration, {0, 0, 0}, "body acceleration"),
          section("damping", "numerical damping (off by default; never silent)",
                  binding::schema_leaves(system_binding(), "damping")),
          section("neighbor", "neighbor search",
                  binding::schema_leaves(system_binding(), "neighbor")),
          study(section("parallel", "threads",
                        {integer("threads", 1, Rule::closed(1, 1024),
                                 "OpenMP threads per simulation; results do not depend on it")})),
          simulate_section(),
          aggregate_section(),
          indentation_section(),
          section("breakage", "breakage detection on the loading curve, MODEL.md §10",
                  {number("drop_fraction", dim::kNone, 0.05, Rule::open_closed(0.0, 1.0),
                          "a drop of this fraction below the running maximum is breakage")}),
          study(import_section()),
          study(synthetic_section()),
          study(calibration_section()),
          study(sweep_section()),
          section("similarity", "similarity transform of MODEL.md §7 (paper §2.4)",
                  {number("scale", dim::kNone, 1.0, Rule::positive(),
                          "s: lengths x s, moduli and strengths x s, A_H x s^4, times x "
                          "sqrt(s); outputs are reported back in physical units")}),
      });
}

}  // namespace

const SchemaNode& aggfit_schema() {
  static const SchemaNode root = build_schema();
  return root;
}

}  // namespace aggfit
