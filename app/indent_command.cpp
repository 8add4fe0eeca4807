// aggfit indent CONFIG [--aggregate FILE] -o DIR: the flat-punch indentation of MODEL.md §9
// with the analysis of §10; writes run.h5, run.xdmf, config.resolved.yaml and summary.json.
// While it runs, DIR/run.partial.h5 holds what was recorded so far (replaced atomically every
// few seconds, removed when the run completes or fails). Ctrl-C or SIGTERM writes it one last
// time and ends with exit code 130.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "app/commands.hpp"
#include "app/config_loading.hpp"
#include "app/progress.hpp"
#include "app/run_file.hpp"
#include "app/stop_signals.hpp"
#include "app/summary.hpp"
#include "engine/io/output_dir.hpp"
#include "engine/protocol/indentation.hpp"
#include "engine/protocol/indentation_summary.hpp"

namespace aggfit::cli {
namespace {

nlohmann::ordered_json number_or_null(bool valid, double v) {
  return valid && std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json indentation_summary(const IndentationResult& r, const Config& c,
                                           double wall_seconds) {
  nlohmann::ordered_json j;
  j["command"] = "indent";
  j["particle_count"] = r.structure.particle_count;
  j["aggregate_diameter"] = r.structure.diameter;
  j["porosity"] = r.structure.porosity;
  j["coordination_number"] = r.structure.coordination_number;
  j["F_max"] = r.max_force;
  j["h_max"] = r.max_displacement;
  j["E_tot"] = r.energies.total;
  j["E_el"] = r.energies.elastic;
  j["E_pl"] = r.energies.plastic;
  j["Ep_over_Eel"] = number_or_null(true, r.energies.plastic_over_elastic());
  j["breakage_force"] = number_or_null(r.breakage.found, r.breakage.force);
  j["breakage_relative_displacement"] =
      number_or_null(r.breakage.found, r.breakage.displacement / r.max_displacement);
  j["bond_count_initial"] = r.bonds_initial;
  j["intact_bond_fraction"] = features_of(r).intact_fraction;
  j["broken_bonds_tension"] = r.broken_tension;
  j["broken_bonds_shear"] = r.broken_shear;
  // The pieces the intact bonds hold together (docs/decisions.md 68): the drift criterion's
  // 0.1 D tells pieces pushed out from under the punch from an aggregate that moved as a whole.
  const Fragments& fr = r.fragments;
  j["fragments"] = {
      {"count", fr.count()},
      {"initial_count", fr.initial_count},
      {"largest_mass_share", fr.largest_share()},
      {"largest_particles", fr.pieces.empty() ? 0 : fr.pieces.front().particles},
      {"largest_lateral_shift_over_diameter",
       fr.pieces.empty() || !(r.structure.diameter > 0)
           ? 0.0
           : fr.pieces.front().lateral_shift() / r.structure.diameter},
      {"mass_share_moved_over_0.1_diameter", fr.moved_share(0.1 * r.structure.diameter)}};
  j["steps"] = r.steps;
  j["time_step"] = r.time_step;
  j["time_step_source"] = r.time_step_source;
  j["wall_seconds"] = wall_seconds;
  j["particle_steps_per_second"] =
      wall_seconds > 0 ? static_cast<double>(r.steps) * r.structure.particle_count / wall_seconds
                       : 0.0;
  j["kinetic_to_work_ratio_max"] = r.kinetic_to_work_ratio_max;
  j["quasi_static"] = {{"holds", r.holds},
                       {"unrelaxed_holds", r.unrelaxed_holds},
                       {"hold_time", r.hold_time},
                       {"kinetic_limit", c.number("indentation.quasi_static.kinetic_limit")},
                       {"kinetic_floor", c.number("indentation.quasi_static.kinetic_floor")},
                       {"hold_damping", c.number("indentation.quasi_static.hold_damping")},
                       {"hold_drag", c.number("indentation.quasi_static.hold_drag")},
                       {"kinetic_above_one_percent_of_work", r.kinetic_exceedance_fraction},
                       {"quasi_static_from", r.quasi_static_from},
                       {"max_centre_drift_over_diameter", r.max_drift_over_diameter()},
                       {"unsupported_samples", r.unsupported_samples},
                       {"inertial_limit", c.number("indentation.quasi_static.inertial_limit")},
                       {"inertial_number_max", r.inertial_number_max},
                       {"inertial_above_1e-3", r.inertial_exceedance_fraction},
                       {"force_balance", c.number("indentation.quasi_static.force_balance")},
                       {"recovery_imbalance_max", r.recovery_imbalance_max}};
  j["equilibration"] = {{"steps", r.equilibration_steps},
                        {"kinetic_over_cohesive_energy", r.equilibration_kinetic_ratio},
                        {"converged", r.equilibration_converged}};
  const EnergyLedger& e = r.ledger;
  j["punch_work"] = e.wall_work;
  j["dissipation"] = {{"friction", e.friction},
                      {"contact_damping", e.contact_damping},
                      {"rolling_friction", e.rolling_friction},
                      {"bond_breakage", e.bond_breakage},
                      {"bond_damping", e.bond_damping},
                      {"global_damping", e.global_damping},
                      {"local_damping", e.local_damping}};
  j["stored_energy_change"] = (r.strain_end - r.strain_start);
  j["kinetic_energy_change"] = (r.kinetic_end - r.kinetic_start);
  j["energy_balance_error"] = r.energy_balance_error;
  // Rumpf (Eq. 19–20): sigma = (1 - eps) k F_primary / (pi x^2), F_primary = pi R_b^2 N sigma_n.
  const double x = r.structure.particle_diameter;
  const double rb = c.number("bond.radius");
  const double f_primary = std::numbers::pi * rb * rb * c.number("bond.strength_factor") *
                           c.number("bond.normal_strength");
  const double sigma = (1.0 - r.structure.porosity) * r.structure.coordination_number * f_primary /
                       (std::numbers::pi * x * x);
  const double area = std::numbers::pi * 0.25 * r.structure.diameter * r.structure.diameter;
  j["rumpf"] = {{"primary_force", f_primary},
                {"stress", sigma},
                {"force", sigma * area},
                {"breakage_force_over_rumpf_force",
                 number_or_null(r.breakage.found, r.breakage.force / (sigma * area))}};
  j["similarity_scale"] = r.similarity_scale;
  j["indentation_speed"] = c.number("indentation.speed");
  j["threads"] = c.integer("parallel.threads");
  return j;
}

int run_indent(const CommonOptions& o, const std::string& aggregate_file) {
  const Config config = load_config(o);
  const auto t0 = std::chrono::steady_clock::now();
  Aggregate aggregate;
  OutputDir out(o.output, lock_mode(o.wait));
  // From here on Ctrl-C stops the run at its next progress report (see below).
  std::optional<StopSignals> stop_signals(std::in_place);
  Progress progress("indent", 100.0, "%", o.progress);
  LongRunNotice notice("aggfit indent", o.progress, &progress);
  // The progress callback sees the system it runs: under the similarity transform (MODEL.md
  // §7) lengths are x s and forces x s^2; shown in physical units.
  const double scale = config.number("similarity.scale");
  IndentationEta eta(config.number("indentation.max_displacement") * scale);
  if (!aggregate_file.empty()) {
    aggregate = load_aggregate(aggregate_file);
  } else {
    aggregate = build_aggregate(config, [&](const std::string& what, double f) {
      progress.update(0.0, what + " " + std::to_string(static_cast<int>(100 * f)) + "%");
    });
  }
  namespace fs = std::filesystem;
  const fs::path partial = fs::path(out.path()) / "run.partial.h5";
  auto last_partial = std::chrono::steady_clock::now();
  // run.partial.h5 is the record of a run that is going or was killed; a run that fails in
  // process says why and takes its partial record with it.
  struct PartialCleanup {
    const fs::path& p;
    bool keep = false;
    ~PartialCleanup() {
      std::error_code ignored;
      if (!keep) fs::remove(p, ignored);
    }
  } cleanup{partial};
  // Ctrl-C or SIGTERM: the record so far goes to run.partial.h5, the run ends with 130.
  struct Stopped {
    std::uint64_t steps;
    double h;
  };
  IndentationResult r;
  try {
    r = run_indentation(config, aggregate, [&](double, const IndentationResult& so_far) {
      if (StopSignals::flag()->load()) {
        write_run_h5(partial.string(), config, aggregate, so_far, false);
        throw Stopped{so_far.steps, so_far.series.empty() ? 0.0 : so_far.series.back().h};
      }
      if (so_far.planned_steps > 0)
        notice.observe(static_cast<double>(so_far.steps), static_cast<double>(so_far.planned_steps),
                       so_far.structure.particle_count,
                       "at least: holds, slowed legs and the unloading add to it");
      char extra[160] = "";
      double done = 0.0, left = -1.0;
      if (so_far.planned_steps == 0) {
        std::snprintf(extra, sizeof extra, "equilibrating, step %llu",
                      static_cast<unsigned long long>(so_far.steps));
      } else if (!so_far.series.empty()) {
        const IndentationSample& x = so_far.series.back();
        const double now =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::tie(done, left) = eta.update(so_far.series, now);
        std::snprintf(extra, sizeof extra, "%s h %.1f nm F %.3g N bonds %lld",
                      x.unloading ? "unloading" : "loading", x.h / scale * 1e9,
                      x.punch_force / (scale * scale), static_cast<long long>(x.intact_bonds));
      }
      progress.update(100.0 * done, extra, left);
      const auto now = std::chrono::steady_clock::now();
      if (now - last_partial > std::chrono::seconds(3)) {
        // Atomic (Hdf5File::close): a reader sees the old or the new file.
        write_run_h5(partial.string(), config, aggregate, so_far, false);
        last_partial = now;
      }
    });
  } catch (const Stopped& s) {
    progress.finish();
    cleanup.keep = true;
    std::fprintf(stderr,
                 "aggfit indent: stopped at step %llu (h = %.1f nm); the record so far is in "
                 "%s\n",
                 static_cast<unsigned long long>(s.steps), s.h * 1e9, partial.c_str());
    return 130;
  }
  stop_signals.reset();
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_run_h5(out.stage("run.h5"), config, aggregate, r, true);
  for (const XdmfFile& x : run_xdmf("run.h5", r)) out.write_text(x.name, x.text);
  out.write_text("run.csv", run_csv(r));
  write_resolved_config(out, config);
  nlohmann::ordered_json j = indentation_summary(r, config, wall);
  j["outputs"] = {"run.h5",         "run.csv",        "run.xdmf",
                  "run-bonds.xdmf", "run-walls.xdmf", "config.resolved.yaml",
                  "summary.json"};
  const bool text = commit_with_summary(out, j, "summary.json", o.json);
  if (text) {
    std::printf("aggfit indent: %zu particles, %zu bonds, %llu steps of %.3g s (%s), %.3g s\n",
                r.structure.particle_count, r.bonds_initial,
                static_cast<unsigned long long>(r.steps), r.time_step, r.time_step_source.c_str(),
                wall);
    std::printf("  F_max %.4g N, h_max %.4g nm; E_el %.4g J, E_pl %.4g J, Ep/Eel %.4g\n",
                r.max_force, r.max_displacement * 1e9, r.energies.elastic, r.energies.plastic,
                r.energies.plastic_over_elastic());
    if (r.breakage.found)
      std::printf("  breakage at %.4g N (h/hmax %.3f)\n", r.breakage.force,
                  r.breakage.displacement / r.max_displacement);
    else
      std::printf("  no breakage\n");
    std::printf("  bonds intact %zu / %zu; energy balance error %.2g\n", r.intact_final,
                r.bonds_initial, r.energy_balance_error);
    const Fragments& fr = r.fragments;
    if (fr.count() > fr.initial_count)
      std::printf(
          "  %zu pieces (from %zu): the largest %.1f %% of the mass; %.1f %% of it in pieces that "
          "moved over 0.1 D sideways\n",
          fr.count(), fr.initial_count, 100.0 * fr.largest_share(),
          100.0 * fr.moved_share(0.1 * r.structure.diameter));
    std::printf("  equilibrated start %llu steps; %zu holds (%.3g s)%s; max kinetic / work %.2g\n",
                static_cast<unsigned long long>(r.equilibration_steps), r.holds, r.hold_time,
                r.unrelaxed_holds > 0 ? ", SOME DID NOT RELAX" : "", r.kinetic_to_work_ratio_max);
    if (!r.equilibration_converged)
      std::fprintf(stderr,
                   "aggfit indent: warning: the equilibrated start stopped at "
                   "indentation.equilibrate.max_steps with kinetic energy %.2g of the cohesive "
                   "energy (tolerance %.2g): weak bonds may break before the punch arrives\n",
                   r.equilibration_kinetic_ratio,
                   config.number("indentation.equilibrate.kinetic_tolerance"));
    if (r.unrelaxed_holds > 0)
      std::fprintf(stderr,
                   "aggfit indent: warning: %zu holds did not relax within "
                   "indentation.quasi_static.max_hold: the curve is not quasi-static there\n",
                   r.unrelaxed_holds);
    std::printf("  wrote %s/{run.h5, run.csv, run*.xdmf, config.resolved.yaml, summary.json}\n",
                out.path().c_str());
  }
  return 0;
}

}  // namespace aggfit::cli
