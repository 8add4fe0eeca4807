// aggfit simulate CONFIG -o DIR: run the simulate scenario and write simulate.h5,
// config.resolved.yaml and summary.json.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/config_loading.hpp"
#include "app/progress.hpp"
#include "app/stop_signals.hpp"
#include "app/summary.hpp"
#include "engine/analysis/series_recorder.hpp"
#include "engine/core/checked.hpp"
#include "engine/io/hdf5_file.hpp"
#include "engine/io/output_dir.hpp"
#include "engine/protocol/simulate_scenario.hpp"

namespace aggfit::cli {

int run_simulate(const CommonOptions& o) {
  const Config config = load_config(o);
  // From the start: a signal during the set-up (a packing, an aggregate) stops at the first
  // progress report instead of killing the process.
  StopSignals stop_signals;
  auto system = build_simulate_scenario(config);
  system->initialize();

  const double duration = config.number("simulate.duration");
  // ceil, forgiving round-off: 0.05 us / 1e-11 s is 5000 steps, not 5001.
  const auto steps = checked_count(duration / system->time_step() * (1.0 - 1e-12), kMaxSteps,
                                   config.origin() + ": simulate.duration", "time steps",
                                   "of " + std::to_string(system->time_step()) +
                                       " s: shorten simulate.duration or check time.step");
  const auto records = static_cast<std::uint64_t>(config.integer("simulate.records"));
  SeriesRecorder recorder(std::max<std::uint64_t>(1, steps / records));
  recorder.record(*system);

  OutputDir out(o.output, lock_mode(o.wait));  // created only once the inputs are known to be good
  Progress progress("simulate", static_cast<double>(steps), "steps", o.progress);
  LongRunNotice notice("aggfit simulate", o.progress, &progress);
  const auto t0 = std::chrono::steady_clock::now();
  system->run(steps, [&](const System& s) {
    recorder.maybe_record(s);
    if ((s.step_count() & 255u) == 0) {
      if (stop_signalled()) {
        progress.finish();
        throw StopRequested("aggfit simulate: stopped at step " + std::to_string(s.step_count()) +
                            " of " + std::to_string(steps) + "; nothing written");
      }
      notice.observe(static_cast<double>(s.step_count()), static_cast<double>(steps),
                     s.particles().size());
      progress.update(static_cast<double>(s.step_count()));
    }
  });
  recorder.record(*system);
  const double wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish();

  const Particles& p = system->particles();
  {
    Hdf5File h5(out.stage("simulate.h5"), Hdf5File::Mode::kCreate);
    recorder.write(h5, "/series");
    // Final state in particle-ID order (storage order is an engine detail).
    h5.create_group("/particles");
    const auto order = p.id_order();
    std::vector<std::int64_t> ids;
    std::vector<Vec3> x, v, w;
    std::vector<double> r;
    for (std::size_t a : order) {
      ids.push_back(p.id[a]);
      x.push_back(p.position[a]);
      v.push_back(p.velocity[a]);
      w.push_back(p.omega[a]);
      r.push_back(p.radius[a]);
    }
    h5.write("/particles/id", ids);
    h5.write("/particles/position", x, "m");
    h5.write("/particles/velocity", v, "m/s");
    h5.write("/particles/omega", w, "rad/s");
    h5.write("/particles/radius", r, 1, "m");
    // The bond table, intact and broken (MODEL.md §3: broken bonds keep step, mode, position).
    const BondTable& bt = system->bonds();
    h5.create_group("/bonds");
    h5.write("/bonds/id_i", std::vector<std::int64_t>(bt.id_i.begin(), bt.id_i.end()));
    h5.write("/bonds/id_j", std::vector<std::int64_t>(bt.id_j.begin(), bt.id_j.end()));
    h5.write("/bonds/intact", std::vector<std::int64_t>(bt.intact.begin(), bt.intact.end()));
    std::vector<std::int64_t> created, broken, mode;
    std::vector<double> length0, normal_force;
    for (std::size_t b = 0; b < bt.size(); ++b) {
      created.push_back(static_cast<std::int64_t>(bt.created_step[b]));
      broken.push_back(bt.intact[b] ? -1 : static_cast<std::int64_t>(bt.broken_step[b]));
      mode.push_back(static_cast<std::int64_t>(bt.mode[b]));
      length0.push_back(bt.state[b].length0);
      normal_force.push_back(bt.state[b].normal_force);
    }
    h5.write("/bonds/created_step", created);
    h5.write("/bonds/broken_step", broken);
    h5.write("/bonds/mode", mode);
    h5.write_attribute("/bonds/mode", "values", "0 intact, 1 tension, 2 shear");
    h5.write("/bonds/broken_at", bt.broken_at, "m");
    h5.write("/bonds/length0", length0, 1, "m");
    h5.write("/bonds/normal_force", normal_force, 1, "N");
    h5.write_attribute("/", "time_step", system->time_step(), "s");
    h5.write_attribute("/", "time_step_source", system->time_step_source());
    h5.write_attribute("/", "aggfit_command", "simulate");
    h5.close();
  }
  write_resolved_config(out, config);

  nlohmann::ordered_json j;
  j["command"] = "simulate";
  j["particle_count"] = p.size();
  j["steps"] = system->step_count();
  j["time_step"] = system->time_step();
  j["time_step_source"] = system->time_step_source();
  j["rayleigh_time"] = system->rayleigh_time();
  j["simulated_time"] = system->time();
  j["threads"] = system->options().threads;
  j["wall_seconds"] = wall_seconds;
  const double ps = static_cast<double>(p.size()) * static_cast<double>(system->step_count());
  j["particle_steps_per_second"] = wall_seconds > 0 ? ps / wall_seconds : 0.0;
  j["neighbor_builds"] = system->neighbors().builds();
  j["global_damping"] = system->options().global_damping;
  j["local_damping"] = system->options().local_damping;
  j["contact_count"] = system->contact_count();
  j["wall_contact_count"] = system->wall_contact_count();
  j["coordination_number"] = system->coordination_number();
  j["kinetic_energy"] = system->kinetic_energy();
  j["max_overlap_ratio"] = system->max_overlap_ratio();
  const BondTable& bonds = system->bonds();
  std::size_t tension = 0;
  for (std::size_t b = 0; b < bonds.size(); ++b)
    tension += bonds.mode[b] == BondBreakMode::kTension;
  j["bond_count"] = bonds.size();
  j["intact_bonds"] = bonds.intact_count();
  j["broken_bonds"] = {{"tension", tension},
                       {"shear", bonds.size() - bonds.intact_count() - tension}};
  j["bond_coordination_number"] = bonds.coordination_number(p.size());
  j["released_bond_energy"] = system->broken_bond_energy();
  const auto& z = recorder.coordination_number();
  j["peak_coordination_number"] = z.empty() ? 0.0 : *std::max_element(z.begin(), z.end());
  nlohmann::ordered_json walls = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < system->walls().size(); ++k) {
    const PlaneWall& w = system->walls()[k];
    walls.push_back({{"name", w.name},
                     {"force", {w.force.x, w.force.y, w.force.z}},
                     {"peak_push", recorder.peak_push(k, w.normal)},
                     {"position", {w.point.x, w.point.y, w.point.z}}});
  }
  j["walls"] = walls;
  j["outputs"] = {"simulate.h5", "config.resolved.yaml", "summary.json"};
  if (commit_with_summary(out, j, "summary.json", o.json)) {
    std::printf("aggfit simulate: %zu particles, %llu steps of %.3g s (%s), %.3g s simulated\n",
                p.size(), static_cast<unsigned long long>(system->step_count()),
                system->time_step(), system->time_step_source().c_str(), system->time());
    std::printf("  %.3g s wall, %.3g particle-steps/s on %d thread(s)\n", wall_seconds,
                j["particle_steps_per_second"].get<double>(), system->options().threads);
    if (system->bonds().size() > 0)
      std::printf("  bonds: %zu made, %zu intact, %zu broke\n", system->bonds().size(),
                  system->bonds().intact_count(),
                  system->bonds().size() - system->bonds().intact_count());
    std::printf("  at the end: %zu contacts (coordination %.2f; peak %.2f), %zu wall contacts\n",
                system->contact_count(), system->coordination_number(),
                j["peak_coordination_number"].get<double>(), system->wall_contact_count());
    for (const auto& w : j["walls"])
      std::printf("  wall %-10s peak push %.4g N\n", w["name"].get<std::string>().c_str(),
                  w["peak_push"].get<double>());
    std::printf("  wrote %s/{simulate.h5, config.resolved.yaml, summary.json}\n",
                out.path().c_str());
  }
  return 0;
}

}  // namespace aggfit::cli
