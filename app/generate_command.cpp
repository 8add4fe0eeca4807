// aggfit generate CONFIG -o DIR: build the aggregate of the `aggregate.*` block and write
// aggregate.h5, config.resolved.yaml and summary.json (MODEL.md §8).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/config_loading.hpp"
#include "app/progress.hpp"
#include "app/stop_signals.hpp"
#include "app/summary.hpp"
#include "engine/analysis/structure.hpp"
#include "engine/io/hdf5_file.hpp"
#include "engine/io/output_dir.hpp"
#include "engine/protocol/aggregate_builder.hpp"

namespace aggfit::cli {

void add_structure(nlohmann::ordered_json& j, const AggregateStructure& s, const Aggregate& a) {
  j["structure"] = a.structure;
  j["particle_count"] = s.particle_count;
  j["diameter"] = s.diameter;
  j["porosity"] = s.porosity;
  j["coordination_number"] = s.coordination_number;
  j["bond_count"] = s.bond_count;
  j["seed"] = a.seed;
}

int run_generate(const CommonOptions& o) {
  const Config config = load_config(o);
  OutputDir out(o.output, lock_mode(o.wait));
  Progress progress("generate", 1.0, "", o.progress);
  const auto t0 = std::chrono::steady_clock::now();
  StopSignals stop_signals;
  const Aggregate a = build_aggregate(config, [&](const std::string& what, double f) {
    if (stop_signalled()) {
      progress.finish();
      throw StopRequested("aggfit generate: stopped while " + what + "; nothing written");
    }
    progress.update(f, what);
  });
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const AggregateStructure s =
      measure_structure(a.position, a.radius, config.number("bond.create_gap"));
  {
    Hdf5File h5(out.stage("aggregate.h5"), Hdf5File::Mode::kCreate);
    write_aggregate(h5, "/aggregate", a);
    h5.write_attribute("/aggregate", "porosity", s.porosity, "1");
    h5.write_attribute("/aggregate", "coordination_number", s.coordination_number, "1");
    h5.write_attribute("/", "aggfit_command", "generate");
    h5.write_attribute("/", "config", config.to_yaml());
    h5.close();
  }
  write_resolved_config(out, config);
  nlohmann::ordered_json j;
  j["command"] = "generate";
  add_structure(j, s, a);
  j["aggregation_steps"] = a.steps;
  j["wall_seconds"] = wall;
  j["outputs"] = {"aggregate.h5", "config.resolved.yaml", "summary.json"};
  if (commit_with_summary(out, j, "summary.json", o.json)) {
    std::printf("aggfit generate: %s aggregate, %zu particles, diameter %.3g um\n",
                a.structure.c_str(), s.particle_count, s.diameter * 1e6);
    std::printf("  porosity %.3f, %zu bonds (coordination %.2f), %.3g s\n", s.porosity,
                s.bond_count, s.coordination_number, wall);
    std::printf("  wrote %s/{aggregate.h5, config.resolved.yaml, summary.json}\n",
                out.path().c_str());
  }
  return 0;
}

}  // namespace aggfit::cli
