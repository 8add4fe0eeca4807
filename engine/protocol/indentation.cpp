#include "engine/protocol/indentation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/analysis/resample.hpp"
#include "engine/config/system_from_config.hpp"
#include "engine/core/errors.hpp"
#include "engine/protocol/punch_protocol.hpp"
#include "engine/protocol/relaxed_start.hpp"

namespace aggfit {
namespace {

// The similarity transform of MODEL.md §7 keeps density and the dimensionless groups and scales
// lengths by s, stresses by s and times by sqrt(s): so mass scales by s^3 and a quantity of
// dimension L^a M^b T^c by s^(a + 3b + c/2). Every number of the model is scaled by the power
// its schema dimension gives (in half powers of s, exact for the ones that occur), so a new key
// needs no entry of its own.
int similarity_half_powers(const Dimension& d) { return 2 * d.length + 6 * d.mass + d.time; }

// Density scaling (MODEL.md §6a's last point): density x m with every time x sqrt(m) and lengths
// kept is the same motion on a slower clock: m a and every force, stress and energy keep their
// values, so a quantity of dimension L^a M^b T^c scales by m^(b + c/2).
int density_time_half_powers(const Dimension& d) { return 2 * d.mass + d.time; }

// Every model number and vector of `config` times s^(half_powers(its dimension) / 2).
Config scaled_by_dimension(const Config& config, double s,
                           int (*half_powers_of)(const Dimension&)) {
  Config out = config;
  for (const auto& [key, node] : model_numbers(config.schema())) {
    const int half_powers = half_powers_of(node->dimension);
    if (half_powers != 0) out.set_number(key, config.number(key) * std::pow(s, 0.5 * half_powers));
  }
  for (const auto& [key, node] : model_vectors(config.schema())) {
    const int half_powers = half_powers_of(node->dimension);
    if (half_powers != 0)
      out.set_vector3(key, std::pow(s, 0.5 * half_powers) * config.vector3(key));
  }
  return out;
}

struct Scales {  // physical = scaled x factor
  double length = 1, force = 1, energy = 1, time = 1, velocity = 1, stress = 1;
  explicit Scales(double s)
      : length(1 / s),
        force(1 / (s * s * s)),
        energy(1 / (s * s * s * s)),
        time(1 / std::sqrt(s)),
        velocity(1 / std::sqrt(s)),
        stress(1 / s) {}
};

void unscale(IndentationResult& r, double s) {
  const Scales k(s);
  for (IndentationSample& x : r.series) {
    x.time *= k.time;
    x.h *= k.length;
    x.punch_force *= k.force;
    x.substrate_force *= k.force;
    x.kinetic_energy *= k.energy;
    x.work *= k.energy;
    x.drift *= k.length;
  }
  for (Snapshot& sn : r.snapshots) {
    sn.h *= k.length;
    sn.time *= k.time;
    sn.axis *= k.length;
    for (Vec3& v : sn.position) v *= k.length;
    for (Vec3& v : sn.velocity) v *= k.velocity;
    for (double& v : sn.radius) v *= k.length;
    for (double& v : sn.force_sum) v *= k.force;
    for (double& v : sn.stress) v *= k.stress;
    for (double& v : sn.stress_radial) v *= k.stress;
    for (double& v : sn.stress_hoop) v *= k.stress;
    for (double& v : sn.stress_axial) v *= k.stress;
    for (double& v : sn.bond_normal_force) v *= k.force;
    for (InteractionForce& f : sn.interactions) {
      f.force_i *= k.force;
      f.contact_point *= k.length;
    }
  }
  for (Vec3& v : r.bonds.broken_at) v *= k.length;
  for (Fragment& f : r.fragments.pieces) f.shift *= k.length;
  EnergyLedger& e = r.ledger;
  for (double* v : {&e.wall_work, &e.contact_damping, &e.friction, &e.rolling_friction,
                    &e.bond_damping, &e.global_damping, &e.local_damping, &e.bond_breakage,
                    &r.kinetic_start, &r.kinetic_end, &r.strain_start, &r.strain_end})
    *v *= k.energy;
  r.time_step *= k.time;
  r.hold_time *= k.time;
  r.top_z *= k.length;
  r.aggregate_radius *= k.length;
  r.structure.diameter *= k.length;
  r.structure.particle_diameter *= k.length;
  r.structure.probe_radius *= k.length;
  r.structure.centre *= k.length;
}

// Particle positions in the order of `order` (Particles::id_order()).
std::vector<Vec3> positions_in(const Particles& p, const std::vector<std::size_t>& order) {
  std::vector<Vec3> x;
  for (const std::size_t a : order) x.push_back(p.position[a]);
  return x;
}

// The pieces the bonds hold together at the end (engine/analysis/fragments.hpp), every array
// in ID order; `start`: the positions when the test began.
Fragments fragments_by_id(const Particles& p, const std::vector<Vec3>& start,
                          const BondTable& bonds) {
  const std::vector<std::size_t> order = p.id_order();
  std::vector<ParticleId> ids;
  std::vector<double> mass;
  for (const std::size_t a : order) {
    ids.push_back(p.id[a]);
    mass.push_back(p.mass[a]);
  }
  auto rank = [&](ParticleId id) {
    return static_cast<std::uint32_t>(std::lower_bound(ids.begin(), ids.end(), id) - ids.begin());
  };
  std::vector<std::uint32_t> bond_i, bond_j;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    bond_i.push_back(rank(bonds.id_i[b]));
    bond_j.push_back(rank(bonds.id_j[b]));
  }
  return find_fragments(mass, start, positions_in(p, order), bond_i, bond_j, bonds.intact);
}

// Branches, energies, breakage and bond counts from the recorded series (physical units).
void analyse(IndentationResult& r, double drop_fraction) {
  // Samples taken as a hold began show the aggregate out of equilibrium: the branches and the
  // quasi-static measure use the rest (a hold's relaxed end included).
  auto in_branches = [](const IndentationSample& x) { return x.hold != HoldMark::kBegan; };
  r.loading = {};
  r.unloading = {};
  r.loading.h.push_back(0.0);  // the curve starts at first contact with zero force
  r.loading.f.push_back(0.0);
  std::vector<std::int64_t> broken{0};  // bonds broken at each loading point
  std::size_t peak = 0;
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    const IndentationSample& x = r.series[k];
    if (!x.unloading && x.h > 0.0 && in_branches(x)) {
      r.loading.h.push_back(x.h);
      r.loading.f.push_back(x.punch_force);
      broken.push_back(x.broken_bonds);
      peak = k;
    }
  }
  if (!r.series.empty()) {
    r.unloading.h.push_back(r.series[peak].h);
    r.unloading.f.push_back(r.series[peak].punch_force);
  }
  for (const IndentationSample& x : r.series) {
    if (!x.unloading || !in_branches(x)) continue;
    r.unloading.h.push_back(std::max(x.h, 0.0));
    r.unloading.f.push_back(x.punch_force);
  }
  r.energies = curve_energies(r.loading, r.unloading);
  r.breakage = detect_breakage(r.loading, drop_fraction, broken);
  r.max_force = 0.0;
  for (double f : r.loading.f) r.max_force = std::max(r.max_force, f);
  r.max_displacement = r.loading.h.back();
  double work_max = 0.0;
  for (const IndentationSample& x : r.series) work_max = std::max(work_max, x.work);
  r.kinetic_to_work_ratio_max = 0.0;
  // Over the samples after the punch has done 1 % of its largest work (the first touch of a
  // resting aggregate is all kinetic and says nothing about the loading rate).
  std::size_t counted = 0, exceeding = 0;
  std::size_t loading_checked = 0, too_fast = 0;  // inertial number above 1e-3 (decision 52)
  r.quasi_static_from = 0.0;
  r.inertial_number_max = 0.0;
  const auto checked = [&](const IndentationSample& x) {
    return in_branches(x) && x.work > 1e-2 * work_max && x.work > 0.0;
  };
  for (const IndentationSample& x : r.series) {
    if (!checked(x)) continue;
    const double ratio = x.kinetic_energy / x.work;
    r.kinetic_to_work_ratio_max = std::max(r.kinetic_to_work_ratio_max, ratio);
    ++counted;
    if (ratio > 1e-2) {  // MODEL.md §6a's 1 %, whatever the configured kinetic limit
      ++exceeding;
      if (!x.unloading) r.quasi_static_from = std::max(r.quasi_static_from, x.h);
    }
    if (!x.unloading) {
      r.inertial_number_max = std::max(r.inertial_number_max, x.inertial_number);
      ++loading_checked;
      too_fast += x.inertial_number > 1e-3;
    }
  }
  r.kinetic_exceedance_fraction =
      counted ? static_cast<double>(exceeding) / static_cast<double>(counted) : 0.0;
  r.inertial_exceedance_fraction =
      loading_checked ? static_cast<double>(too_fast) / static_cast<double>(loading_checked) : 0.0;
  r.max_drift = 0.0;
  r.unsupported_samples = 0;
  for (const IndentationSample& x : r.series) {
    r.max_drift = std::max(r.max_drift, x.drift);
    // Over the same samples as the kinetic check: at the first touch the punch accelerates an
    // aggregate that the substrate's adhesion holds, before the push has reached the substrate.
    if (!x.unloading && checked(x) && x.punch_force > 0.05 * r.max_force &&
        !(x.substrate_force > 0.0))
      ++r.unsupported_samples;
  }
  r.recovery_imbalance_max = 0.0;
  const double turn_force = r.force_at_turn();
  if (turn_force > 0.0) {
    for (const IndentationSample& x : r.series) {
      if (!x.unloading || !in_branches(x)) continue;
      if (!(x.punch_force > 0.0)) break;  // the recovery is over: the pull-off follows
      r.recovery_imbalance_max = std::max(
          r.recovery_imbalance_max, std::fabs(x.punch_force - x.substrate_force) / turn_force);
    }
  }
  r.intact_final = r.bonds.intact_count();
  r.broken_tension = r.broken_shear = 0;
  for (std::size_t b = 0; b < r.bonds.size(); ++b) {
    r.broken_tension += r.bonds.mode[b] == BondBreakMode::kTension;
    r.broken_shear += r.bonds.mode[b] == BondBreakMode::kShear;
  }
  const double w = r.ledger.wall_work;
  const double imbalance = w - (r.kinetic_end - r.kinetic_start) - (r.strain_end - r.strain_start) -
                           r.ledger.dissipated();
  r.energy_balance_error = w != 0.0 ? std::fabs(imbalance) / std::fabs(w) : 0.0;
}

}  // namespace

PreparedIndentation prepare_indentation(const Config& c, const Aggregate& aggregate,
                                        const IndentationProgress& progress) {
  IndentationResult r;
  RelaxedStart relaxed = relaxed_start(c, aggregate, [&](std::uint64_t steps) {
    if (!progress) return;
    r.steps = steps;
    progress(0.0, r);
  });
  r.equilibration_steps = relaxed.steps;
  r.equilibration_kinetic_ratio = relaxed.kinetic_ratio;
  r.equilibration_converged = relaxed.converged;
  PreparedIndentation t;
  t.system = std::make_unique<System>(std::move(relaxed.system));
  t.substrate = relaxed.substrate;
  t.punch = relaxed.punch;
  System& s = *t.system;
  const SystemOptions options = system_options(c);  // the test's damping, not the relaxation's
  const double gap = c.number("indentation.start_gap");
  // The punch start_gap above the relaxed top; bonds made in the relaxed state.
  std::vector<Vec3> placed;
  double top = -std::numeric_limits<double>::infinity();
  for (const std::size_t a : s.particles().id_order()) {
    placed.push_back(s.particles().position[a]);
    top = std::max(top, placed.back().z + s.particles().radius[a]);
  }
  r.top_z = top;
  s.walls()[t.punch].point = {0, 0, top + gap};
  r.structure = measure_structure(placed, aggregate.radius, c.number("bond.create_gap"));
  r.aggregate_radius = 0.5 * r.structure.diameter;
  r.bonds_initial = s.create_bonds(c.number("bond.create_gap"));
  s.set_damping(options.global_damping, options.local_damping);
  s.initialize();
  r.time_step = s.time_step();
  r.time_step_source = s.time_step_source();
  r.kinetic_start = s.kinetic_energy();
  r.strain_start = s.potential_energy();
  t.result = std::move(r);
  return t;
}

namespace {

IndentationResult run_physical(const Config& c, const Aggregate& aggregate,
                               const IndentationProgress& progress) {
  PreparedIndentation t = prepare_indentation(c, aggregate, progress);
  System& s = *t.system;
  IndentationResult r = std::move(t.result);
  const std::size_t pw = t.punch;
  const double top = r.top_z, gap = c.number("indentation.start_gap");
  const EnergyLedger ledger_start = s.energy_ledger();
  const std::uint64_t step0 = s.step_count();

  // The test: the integrator steps, the punch protocol (an updater) moves the punch, the curve
  // recorder and the snapshotter (analyzers) observe.
  PunchProtocol::Options po;
  po.speed = c.number("indentation.speed");
  po.max_displacement = c.number("indentation.max_displacement");
  po.ramp = c.number("indentation.ramp");
  po.start_gap = gap;
  po.kinetic_limit = c.number("indentation.quasi_static.kinetic_limit");
  po.kinetic_floor = c.number("indentation.quasi_static.kinetic_floor");
  po.resume_fraction = c.number("indentation.quasi_static.resume_fraction");
  po.max_hold = c.number("indentation.quasi_static.max_hold");
  po.hold_damping = c.number("indentation.quasi_static.hold_damping");
  po.hold_drag = c.number("indentation.quasi_static.hold_drag");
  po.inertial_limit = c.number("indentation.quasi_static.inertial_limit");
  po.inertial_min_speed = c.number("indentation.quasi_static.inertial_min_speed");
  po.force_balance = c.number("indentation.quasi_static.force_balance");
  po.recovery_min_speed = c.number("indentation.quasi_static.recovery_min_speed");
  po.recovery_response = c.number("indentation.quasi_static.recovery_response");
  PunchProtocol protocol(po, pw, t.substrate, top);
  // For the fragments' shifts.
  const std::vector<Vec3> start = positions_in(s.particles(), s.particles().id_order());
  CurveRecorder curve(t.substrate, c.number("indentation.record_interval"),
                      c.number("indentation.record_force_step"), s.time(), r.series);
  std::vector<double> marks;  // snapshot displacements on the loading branch
  for (std::size_t k = 0; k < c.list_size("indentation.snapshots"); ++k)
    marks.push_back(c.number("indentation.snapshots." + std::to_string(k) + ".at") *
                    po.max_displacement);
  Snapshotter snapshots(std::move(marks), po.max_displacement, r.snapshots);
  protocol.start(s);
  r.planned_steps = protocol.planned_steps();
  curve.record(s, protocol, false);
  while (!protocol.finished()) {
    s.step();
    const PunchEvent event = protocol.advance(s);
    snapshots.observe(s, protocol, event);
    curve.observe(s, protocol, event);
    if (progress && (s.step_count() & 511u) == 0) {
      r.steps = s.step_count() - step0;
      progress(protocol.fraction(), r);
    }
  }
  snapshots.take(s, protocol, "end");
  r.steps = s.step_count() - step0;
  r.holds = protocol.holds();
  r.unrelaxed_holds = protocol.unrelaxed_holds();
  r.hold_time = protocol.hold_time();
  r.bonds = s.bonds();
  r.fragments = fragments_by_id(s.particles(), start, r.bonds);
  r.ledger = s.energy_ledger().since(ledger_start);
  r.kinetic_end = s.kinetic_energy();
  r.strain_end = s.potential_energy();
  return r;
}

}  // namespace

std::vector<double> normalized_curve(const IndentationResult& r) {
  const std::vector<double> grid = unit_grid(200);
  std::vector<double> v = resample(r.loading, grid, r.max_displacement, r.max_force);
  const std::vector<double> u = resample(r.unloading, grid, r.max_displacement, r.max_force);
  v.insert(v.end(), u.begin(), u.end());
  return v;
}

Config similarity_scaled(const Config& config, double s) {
  Config out = scaled_by_dimension(config, s, similarity_half_powers);
  out.set_number("similarity.scale", 1.0);
  return out;
}

Config density_time_scaled(const Config& config, double m) {
  return scaled_by_dimension(config, m, density_time_half_powers);
}

IndentationResult run_indentation(const Config& c, const Aggregate& aggregate,
                                  const IndentationProgress& progress) {
  if (aggregate.size() == 0) throw ConfigError("indentation: the aggregate holds no particle");
  const double s = c.number("similarity.scale");
  IndentationResult r;
  if (s == 1.0) {
    r = run_physical(c, aggregate, progress);
  } else {
    Aggregate scaled = aggregate;
    for (Vec3& x : scaled.position) x *= s;
    for (double& x : scaled.radius) x *= s;
    r = run_physical(similarity_scaled(c, s), scaled, progress);
    unscale(r, s);
    r.similarity_scale = s;
  }
  analyse(r, c.number("breakage.drop_fraction"));
  return r;
}

}  // namespace aggfit
