#include "engine/protocol/indentation_summary.hpp"

#include <limits>

#include "engine/core/errors.hpp"
#include "engine/protocol/indentation.hpp"

namespace aggfit {

double Features::plastic_over_elastic() const {
  return elastic_energy > 0 ? plastic_energy / elastic_energy
                            : std::numeric_limits<double>::infinity();
}

Features features_of(const IndentationResult& r) {
  Features f;
  f.max_force = r.max_force;
  f.max_displacement = r.max_displacement;
  f.elastic_energy = r.energies.elastic;
  f.plastic_energy = r.energies.plastic;
  if (r.breakage.found) f.breakage_force = r.breakage.force;
  f.bonds_initial = r.bonds_initial;
  f.intact_fraction =
      r.bonds_initial ? static_cast<double>(r.intact_final) / static_cast<double>(r.bonds_initial)
                      : 1.0;
  f.kinetic_to_work_max = r.kinetic_to_work_ratio_max;
  f.unrelaxed_holds = r.unrelaxed_holds;
  f.drift_over_diameter_max = r.max_drift_over_diameter();
  f.start_converged = r.equilibration_converged;
  return f;
}

namespace {

// Thrown out of the progress callback to give a run up (never seen outside indent()).
struct Abandoned {};

}  // namespace

IndentationSummary indent(const Config& config, const Aggregate& aggregate,
                          const std::atomic<bool>* abandon) {
  IndentationSummary s;
  IndentationProgress check;
  if (abandon)
    check = [abandon](double, const IndentationResult&) {
      if (abandon->load()) throw Abandoned{};
    };
  try {
    IndentationResult r = run_indentation(config, aggregate, check);
    s.features = features_of(r);
    s.loading = std::move(r.loading);
    s.unloading = std::move(r.unloading);
    s.steps = r.steps;
    s.status = RunStatus::kOk;
  } catch (const SimulationDiverged& e) {
    s.status = RunStatus::kFailed;
    s.reason = e.what();
  } catch (const Abandoned&) {
    s.status = RunStatus::kCancelled;
    s.reason = "abandoned";
  }
  return s;
}

}  // namespace aggfit
