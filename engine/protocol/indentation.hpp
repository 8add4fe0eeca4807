// The flat-punch indentation experiment (MODEL.md §9, paper §2.2): the aggregate rests on a
// substrate plane z = 0, a flat punch starts just above its top and moves down at
// indentation.speed; h = 0 at first contact; loading to h_max, unloading at the same speed until
// the punch force returns to zero (or h = 0). Records the curve and snapshots, tracks the energy
// budget (MODEL.md §6) and analyses the test (MODEL.md §10). The similarity transform of
// MODEL.md §7 (similarity.scale) runs the scaled system and reports in physical units.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/analysis/curve.hpp"
#include "engine/analysis/force_analysis.hpp"
#include "engine/analysis/fragments.hpp"
#include "engine/analysis/structure.hpp"
#include "engine/bonds/bond_table.hpp"
#include "engine/config/config.hpp"
#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation_recorders.hpp"
#include "engine/system/system.hpp"

namespace aggfit {

struct IndentationResult {
  AggregateStructure structure;  // of the aggregate as placed
  std::vector<IndentationSample> series;
  std::vector<Snapshot> snapshots;
  BondTable bonds;      // the final bond table (broken bonds: step, mode, position)
  Fragments fragments;  // what the intact bonds hold together at the end, and where it went
  Branch loading, unloading;
  CurveEnergies energies;
  Breakage breakage;
  double max_force = 0;  // N
  double max_displacement = 0;
  std::size_t bonds_initial = 0, intact_final = 0, broken_tension = 0, broken_shear = 0;
  // Energy budget since the start (J): punch work = delta kinetic + delta strain + dissipation.
  EnergyLedger ledger;
  double kinetic_start = 0, kinetic_end = 0, strain_start = 0, strain_end = 0;
  double energy_balance_error = 0;  // |imbalance| / punch work
  double kinetic_to_work_ratio_max = 0;
  // MODEL.md §6a's checks of a quasi-static test, over the samples kinetic_to_work_ratio_max
  // looks at: the share with kinetic energy above 1 % of the work, and the displacement of the
  // last such sample on the loading branch (0: none), m; the largest lateral drift of the mass
  // centre, m; loading samples where the punch pushes (F > 0.05 F_max) and the substrate does
  // not (the aggregate in the air).
  double kinetic_exceedance_fraction = 0;
  double quasi_static_from = 0;
  double max_drift = 0;
  std::size_t unsupported_samples = 0;
  // The largest inertial number on the loading branch over the same samples, and the share of
  // them above 1e-3, below which a granular flow is quasi-static (docs/decisions.md 52). The
  // largest is usually a sample right after a breakage, where the force has collapsed and the
  // governor sits on its floor; the share says how much of the loading was too fast.
  double inertial_number_max = 0;
  double inertial_exceedance_fraction = 0;
  // The elastic recovery's force balance (docs/decisions.md 53): the largest |punch force -
  // substrate force| over the unloading samples where the punch still pushes, over the force
  // at the turn. Quasi-static, the aggregate is in equilibrium between the two (its weight is
  // 1e-6 of these forces); the aggregate's inertia makes the punch force lag.
  double recovery_imbalance_max = 0;
  // The punch force at the turn, the unloading branch's first point (0 before analysis), N.
  double force_at_turn() const { return unloading.f.empty() ? 0.0 : unloading.f.front(); }
  double max_drift_over_diameter() const {
    return structure.diameter > 0 ? max_drift / structure.diameter : 0.0;
  }
  std::uint64_t steps = 0;  // of the test, after the equilibrated start
  // The least number of steps the test takes (PunchProtocol::planned_steps), known once the
  // punch starts (0 before: the equilibrated start).
  std::uint64_t planned_steps = 0;
  // The equilibrated start (MODEL.md §8): its steps and its final kinetic / cohesive energy.
  std::uint64_t equilibration_steps = 0;
  double equilibration_kinetic_ratio = 0;
  bool equilibration_converged = true;  // false: it stopped at max_steps above the tolerance
  // Equilibrium control (MODEL.md §6a): holds, those that ended unrelaxed, their total time (s).
  std::size_t holds = 0, unrelaxed_holds = 0;
  double hold_time = 0;
  double time_step = 0;
  std::string time_step_source;
  double top_z = 0;  // the aggregate's top before contact (h = top_z - punch z), m
  double aggregate_radius = 0;
  double similarity_scale = 1;
};

// Called every few hundred steps with the fraction of the protocol done (punch travel) and the
// result so far (series and snapshots; analysis not yet filled in).
using IndentationProgress = std::function<void(double fraction, const IndentationResult& partial)>;

IndentationResult run_indentation(const Config& config, const Aggregate& aggregate,
                                  const IndentationProgress& progress = {});

// The curve as the speed study compares runs (MODEL.md §6a): F / F_max on unit_grid(200) of
// h / h_max, the loading branch then the unloading branch (402 values).
std::vector<double> normalized_curve(const IndentationResult& r);

// The test's system before the punch moves (MODEL.md §8–9, physical units: similarity.scale is
// not applied): the aggregate centred on the load axis on the substrate, relaxed with every
// interaction on (the equilibrated start), bonded stress-free in that state and at rest, the
// punch start_gap above its top. `result` holds the structure, the bond count, the time step
// and the equilibration's figures.
struct PreparedIndentation {
  std::unique_ptr<System> system;
  std::size_t substrate = 0, punch = 1;  // wall indices
  IndentationResult result;
};
PreparedIndentation prepare_indentation(const Config& config, const Aggregate& aggregate,
                                        const IndentationProgress& progress = {});

// The similarity transform of MODEL.md §7 applied to a config: lengths x s, moduli and
// strengths x s, Hamaker constants x s^4, times x sqrt(s), speeds x sqrt(s), rates / sqrt(s).
Config similarity_scaled(const Config& config, double s);

// Density scaling as an exact similarity: density x m, times x sqrt(m), speeds / sqrt(m), rates
// / sqrt(m), accelerations / m; lengths, forces, stresses and energies kept. The scaled run is
// the same test on a clock sqrt(m) slower: the same steps, samples and forces. So scaling the
// density alone at a fixed speed is the same as a punch sqrt(m) times faster with every other
// time constant sqrt(m) times shorter (docs/quasi-static.md, "Density scaling").
Config density_time_scaled(const Config& config, double m);

}  // namespace aggfit
