// The engine's keys: the whole model (MODEL.md §1 defaults, units, rules, docs) and the
// simulation's threads. configs/paper.yaml writes the model defaults out; the resolved config of
// every run lists them. The calibration layer adds its study sections (calibrate/schema.cpp).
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
                      number("inertial_limit", dim::kNone, 2.5e-4, Rule::closed(0.0, 1.0),
                             "loading: the speed keeps the inertial number (v/L) d "
                             "sqrt(rho/P) of the flow below this (P: punch force over the "
                             "section); 0 = off (docs/decisions.md 52)"),
                      number("inertial_min_speed", dim::kNone, 0.125, Rule::open_closed(0.0, 1.0),
                             "the governed speed never falls below this fraction of speed"),
                      number("force_balance", dim::kNone, 0.01, Rule::closed_open(0.0, 1.0),
                             "the turn and the elastic recovery in equilibrium: at h_max the "
                             "punch holds (unless kinetic_limit is 0) until |F_punch - "
                             "F_substrate| <= this x F_punch, and "
                             "while the unloading punch still pushes its speed keeps the "
                             "imbalance below this x the force at the turn; 0 = off "
                             "(docs/decisions.md 53)"),
                      number("recovery_min_speed", dim::kNone, 0.01, Rule::open_closed(0.0, 1.0),
                             "the balanced recovery's speed never falls below this fraction "
                             "of speed"),
                      number("recovery_response", dim::kTime, 10e-9, Rule::positive(),
                             "the balanced recovery's speed changes by at most a factor e "
                             "over this time"),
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
                      integer("quench_interval", 2000, Rule::closed(0, 1e9),
                              "set every velocity to zero every this many steps (0: never; "
                              "docs/quasi-static.md)"),
                  }),
          list("snapshots", "extra snapshots on the loading branch (max and end always)",
               {number("at", dim::kNone, 0.5, Rule::closed(0.0, 1.0), "h / h_max")}),
          number("layer_spacing", dim::kNone, 0.1, Rule::open_closed(0.0, 1.0),
                 "layer force distribution: slice spacing in aggregate radii (Fig. 8)"),
          integer("layers", 5, Rule::closed(1, 100), "number of slices below the punch"),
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
          section("similarity", "similarity transform of MODEL.md §7 (paper §2.4)",
                  {number("scale", dim::kNone, 1.0, Rule::positive(),
                          "s: lengths x s, moduli and strengths x s, A_H x s^4, times x "
                          "sqrt(s); outputs are reported back in physical units")}),
      });
}

}  // namespace

const SchemaNode& engine_schema() {
  static const SchemaNode root = build_schema();
  return root;
}

}  // namespace aggfit
