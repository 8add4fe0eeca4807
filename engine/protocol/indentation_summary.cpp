#include "engine/protocol/indentation_summary.hpp"

#include <chrono>
#include <exception>
#include <limits>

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
  return f;
}

IndentationSummary indent(const Config& config, const Aggregate& aggregate) {
  IndentationSummary s;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    IndentationResult r = run_indentation(config, aggregate);
    s.features = features_of(r);
    s.loading = std::move(r.loading);
    s.unloading = std::move(r.unloading);
    s.steps = r.steps;
    s.status = RunStatus::kOk;
  } catch (const std::exception& e) {
    s.status = RunStatus::kFailed;
    s.reason = e.what();
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace aggfit
