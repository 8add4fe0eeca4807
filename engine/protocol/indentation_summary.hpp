// The engine's narrow face for calibration and sweeps (STYLE.md): config and aggregate in; the
// curve, the typed features and a status out. The heavy record (series, snapshots, bond table,
// ledger) stays with run_indentation and the `indent` command.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "engine/analysis/curve.hpp"
#include "engine/protocol/run_status.hpp"

namespace aggfit {

class Config;
struct Aggregate;
struct IndentationResult;

// The features of one indentation (MODEL.md §10), computed in one place (features_of).
struct Features {
  double max_force = 0;                  // F_max, N
  double max_displacement = 0;           // h_max, m
  double elastic_energy = 0;             // E_el (Eq. 1), J
  double plastic_energy = 0;             // E_pl (Eq. 1), J
  std::optional<double> breakage_force;  // N: the force before the first drop, if any
  double intact_fraction = 1;            // n / n0: intact bonds at the end over bonds made
  std::size_t bonds_initial = 0;         // n0
  // MODEL.md §6a's checks of the run (IndentationResult has the rest): the largest kinetic
  // energy over the punch work outside holds, holds that ended unrelaxed, the largest lateral
  // drift of the mass centre over the aggregate's diameter.
  double kinetic_to_work_max = 0;
  std::size_t unrelaxed_holds = 0;
  double drift_over_diameter_max = 0;
  // False where the equilibrated start stopped at indentation.equilibrate.max_steps above its
  // tolerance (MODEL.md §8): the test began from an aggregate still moving.
  bool start_converged = true;

  double plastic_over_elastic() const;  // E_pl / E_el (inf when E_el = 0)
  // F_b / F_max, or 1 without breakage (MODEL.md §10).
  double breakage_ratio() const { return breakage_force ? *breakage_force / max_force : 1.0; }
};

Features features_of(const IndentationResult& r);

struct IndentationSummary {
  RunStatus status = RunStatus::kNotRun;
  std::string reason;         // why it failed
  Branch loading, unloading;  // the curve, physical units
  Features features;
  std::uint64_t steps = 0;
  bool ok() const { return status == RunStatus::kOk; }
};

// Runs the indentation of `config` on `aggregate`. A simulation that fails (SimulationDiverged)
// is a status with its reason, not an exception; bad input (ConfigError, ...) is still thrown,
// as by run_indentation. With `abandon`, the run is given up within a few hundred steps of the
// flag being set (the equilibrated start included): status kCancelled, nothing else filled.
IndentationSummary indent(const Config& config, const Aggregate& aggregate,
                          const std::atomic<bool>* abandon = nullptr);

}  // namespace aggfit
