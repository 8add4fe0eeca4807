// aggfit indent CONFIG --speed-study: the quasi-static convergence study of MODEL.md §6a. The
// indentation runs at v, v/2, v/4, ... (v = indentation.speed) with the kinetic limit (and the
// inertial limit of the speed governor, when on) halved alongside, for each local damping and bond
// damping ratio asked for; every run is a single-threaded deterministic simulation and the runs go
// in parallel. Per speed, against the next slower one: the max |F/F_max| difference over the
// loading and unloading branches (on a 201-point grid of h/h_max), the change of Ep/Eel and of
// n/n0; and the kinetic-to-work ratio and the holds. With --replicas K every run is made K times
// with bond.stiffness_factor x (1 + k 1e-12): a breaking aggregate is chaotic, and such a change at
// round-off level gives another sawtooth, so the speeds are compared as distributions
// (docs/decisions.md 49): means and standard deviations per speed, and a difference counts only
// beyond two standard errors. The recommended speed is the fastest that meets MODEL.md §6a's
// criterion in that sense (for K = 1, the plain criterion).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.hpp"
#include "app/config_loading.hpp"
#include "app/progress.hpp"
#include "app/stop_signals.hpp"
#include "app/summary.hpp"
#include "engine/analysis/ensemble.hpp"
#include "engine/analysis/resample.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/format.hpp"
#include "engine/io/hdf5_file.hpp"
#include "engine/io/output_dir.hpp"
#include "engine/protocol/indentation.hpp"
#include "engine/protocol/indentation_summary.hpp"

namespace aggfit::cli {

int run_speed_study(const CommonOptions& o, const std::string& aggregate_file, int levels,
                    const std::vector<double>& damping_ratios,
                    const std::vector<double>& local_dampings, int replicas) {
  const Config base = load_config(o);
  // From the start: a signal during the set-up (a packing, an aggregate) stops at the first
  // progress report instead of killing the process.
  StopSignals stop_signals;
  if (levels < 2) throw ConfigError("--speed-levels: must be >= 2");
  if (replicas < 1) throw ConfigError("--replicas: must be >= 1");
  const Aggregate aggregate =
      aggregate_file.empty() ? build_aggregate(base) : load_aggregate(aggregate_file);
  std::vector<double> zetas = damping_ratios;
  if (zetas.empty()) zetas.push_back(base.number("bond.damping_ratio"));
  std::vector<double> alphas = local_dampings;
  if (alphas.empty()) alphas.push_back(base.number("damping.local"));
  const double limit = base.number("indentation.quasi_static.kinetic_limit");
  const double floor = base.number("indentation.quasi_static.kinetic_floor");
  const double inertial = base.number("indentation.quasi_static.inertial_limit");
  const double balance = base.number("indentation.quasi_static.force_balance");
  const double stiffness = base.number("bond.stiffness_factor");
  struct Case {
    double speed, kinetic_limit, kinetic_floor, inertial_limit, force_balance, zeta, alpha;
    int level, replica;
    IndentationResult result;
    std::string error;
    double wall = 0;
  };
  std::vector<Case> cases;
  // Each level halves the speed and the kinetic limit (and its floor) together (MODEL.md §6a),
  // the inertial limit (where the governor rules, the speed is proportional to it:
  // docs/decisions.md 52) and the force balance's tolerance (decision 53).
  for (double a : alphas)
    for (double z : zetas)
      for (int k = 0; k < levels; ++k)
        for (int rep = 0; rep < replicas; ++rep)
          cases.push_back({base.number("indentation.speed") / std::pow(2.0, k),
                           limit / std::pow(2.0, k),
                           floor / std::pow(2.0, k),
                           inertial / std::pow(2.0, k),
                           balance / std::pow(2.0, k),
                           z,
                           a,
                           k,
                           rep,
                           {},
                           {},
                           0.0});
  for (double z : zetas) Config(base).set_number("bond.damping_ratio", z);  // reject bad values now
  for (double a : alphas) Config(base).set_number("damping.local", a);
  OutputDir out(o.output, lock_mode(o.wait));
  const int threads =
      o.threads > 0 ? o.threads : static_cast<int>(base.integer("parallel.threads"));
  Progress progress("speed study", static_cast<double>(cases.size()), "runs", o.progress);
  int done = 0;
  // A stop signal ends the runs at their next progress report (their error, then ours).
  const auto stop_check = [](double, const IndentationResult&) {
    if (stop_signalled()) throw StopRequested("stopped");
  };
  // Slowest (longest) runs first so that the batch ends together.
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::size_t k = cases.size() - 1 - i;
    Case& c = cases[k];
    const auto t0 = std::chrono::steady_clock::now();
    try {  // nothing may escape an OpenMP region: a failed run is recorded with its message
      Config cfg = base;
      cfg.set_number("indentation.speed", c.speed);
      cfg.set_number("bond.damping_ratio", c.zeta);
      cfg.set_number("damping.local", c.alpha);
      cfg.set_number("indentation.quasi_static.kinetic_limit", c.kinetic_limit);
      cfg.set_number("indentation.quasi_static.kinetic_floor", c.kinetic_floor);
      cfg.set_number("indentation.quasi_static.inertial_limit", c.inertial_limit);
      cfg.set_number("indentation.quasi_static.force_balance", c.force_balance);
      cfg.set_number("bond.stiffness_factor", stiffness * (1.0 + 1e-12 * c.replica));
      cfg.apply_override("parallel.threads=1");
      c.result = run_indentation(cfg, aggregate, stop_check);
    } catch (const std::exception& e) {
      c.error = e.what();
    }
    c.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
#pragma omp critical
    progress.update(++done);
  }
  progress.finish();
  if (stop_signalled())
    throw StopRequested("aggfit indent --speed-study: stopped after " + std::to_string(done) +
                        " of " + std::to_string(cases.size()) + " runs; nothing written");

  // Each run's normalized curve, once: the runs' rows and the speeds' ensembles both use it.
  const std::vector<double> grid = unit_grid(200);
  std::vector<std::vector<double>> curves(cases.size());
  for (std::size_t k = 0; k < cases.size(); ++k)
    if (cases[k].error.empty()) curves[k] = normalized_curve(cases[k].result);

  // What a row of either table is: its damping, speed and kinetic limit.
  const auto identity = [](const Case& c) {
    return nlohmann::ordered_json{{"local_damping", c.alpha},
                                  {"damping_ratio", c.zeta},
                                  {"speed", c.speed},
                                  {"kinetic_limit", c.kinetic_limit},
                                  {"inertial_limit", c.inertial_limit},
                                  {"force_balance", c.force_balance}};
  };
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  std::ostringstream table;
  table << "local_damping,damping_ratio,speed,kinetic_limit,max_curve_difference,Ep_over_Eel,"
           "Ep_over_Eel_change,intact_bond_fraction,intact_change,kinetic_to_work_ratio_max,holds,"
           "unrelaxed_holds,local_damping_share,kinetic_above_one_percent,quasi_static_from,"
           "max_drift_over_diameter,unsupported_samples,steps,wall_seconds,replica\n";
  nlohmann::ordered_json recommended = nlohmann::ordered_json::object();
  nlohmann::ordered_json ensembles = nlohmann::ordered_json::array();
  {
    Hdf5File h5(out.stage("speed_study.h5"), Hdf5File::Mode::kCreate);
    h5.write("/grid", grid, 1, "h / h_max");
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const Case& c = cases[k];
      nlohmann::ordered_json j = identity(c);
      j["replica"] = c.replica;
      if (!c.error.empty()) {
        j["status"] = c.error;
        runs.push_back(j);
        continue;
      }
      const IndentationResult& r = c.result;
      const std::vector<double>& mine = curves[k];
      const std::string g = "/runs/" + std::to_string(k);
      h5.create_group(g);
      h5.write_attribute(g, "speed", c.speed, "m/s");
      h5.write_attribute(g, "damping_ratio", c.zeta, "1");
      h5.write_attribute(g, "local_damping", c.alpha, "1");
      h5.write_attribute(g, "kinetic_limit", c.kinetic_limit, "1");
      h5.write_attribute(g, "inertial_limit", c.inertial_limit, "1");
      h5.write_attribute(g, "force_balance", c.force_balance, "1");
      h5.write_attribute(g, "replica", static_cast<double>(c.replica), "1");
      h5.write(g + "/normalized_force", mine, 1, "F / F_max (loading, then unloading)");
      // The same replica at the next slower speed.
      const std::size_t slower_k = k + static_cast<std::size_t>(replicas);
      const bool has_slower = c.level + 1 < levels;
      double diff = std::nan(""), ratio_change = std::nan(""), n_change = std::nan("");
      const double ratio = r.energies.plastic_over_elastic();
      const double n_rel = features_of(r).intact_fraction;
      if (has_slower && cases[slower_k].error.empty()) {
        const IndentationResult& s = cases[slower_k].result;
        const std::vector<double>& slower = curves[slower_k];
        diff = 0.0;
        for (std::size_t i = 0; i < mine.size(); ++i)
          diff = std::max(diff, std::fabs(mine[i] - slower[i]));
        ratio_change = ratio / s.energies.plastic_over_elastic() - 1.0;
        n_change = n_rel - features_of(s).intact_fraction;
      }
      const double local_share =
          r.ledger.wall_work > 0 ? r.ledger.local_damping / r.ledger.wall_work : 0.0;
      j["status"] = "ok";
      j["max_curve_difference_to_slower"] =
          std::isfinite(diff) ? nlohmann::ordered_json(diff) : nlohmann::ordered_json(nullptr);
      j["Ep_over_Eel"] = std::isfinite(ratio) ? nlohmann::ordered_json(ratio) : nullptr;
      j["Ep_over_Eel_change_to_slower"] =
          std::isfinite(ratio_change) ? nlohmann::ordered_json(ratio_change) : nullptr;
      j["intact_bond_fraction"] = n_rel;
      j["intact_change_to_slower"] =
          std::isfinite(n_change) ? nlohmann::ordered_json(n_change) : nullptr;
      j["kinetic_to_work_ratio_max"] = r.kinetic_to_work_ratio_max;
      j["inertial_number_max"] = r.inertial_number_max;
      j["inertial_above_1e-3"] = r.inertial_exceedance_fraction;
      j["holds"] = r.holds;
      j["unrelaxed_holds"] = r.unrelaxed_holds;
      j["local_damping_share_of_work"] = local_share;
      const double drift = r.max_drift_over_diameter();
      j["kinetic_above_one_percent_of_work"] = r.kinetic_exceedance_fraction;
      j["quasi_static_from"] = r.quasi_static_from;
      j["max_centre_drift_over_diameter"] = drift;
      j["unsupported_samples"] = r.unsupported_samples;
      j["F_max"] = r.max_force;
      j["E_el"] = r.energies.elastic;
      j["force_at_turn"] = r.force_at_turn();
      j["recovery_imbalance_max"] = r.recovery_imbalance_max;
      j["steps"] = r.steps;
      j["wall_seconds"] = c.wall;
      runs.push_back(j);
      table << c.alpha << "," << c.zeta << "," << c.speed << "," << c.kinetic_limit << "," << diff
            << "," << ratio << "," << ratio_change << "," << n_rel << "," << n_change << ","
            << r.kinetic_to_work_ratio_max << "," << r.holds << "," << r.unrelaxed_holds << ","
            << local_share << "," << r.kinetic_exceedance_fraction << "," << r.quasi_static_from
            << "," << drift << "," << r.unsupported_samples << "," << r.steps << "," << c.wall
            << "," << c.replica << "\n";
    }

    // Per speed, the replicas as a distribution; against the next slower speed, a difference
    // of means counts beyond the tolerance plus two standard errors (decision 49).
    struct Speed {
      std::vector<Spread> curve;
      Spread ratio, intact, fmax;
      double kinetic_max = 0;
      std::size_t unrelaxed = 0, ok = 0;
      bool finite_ratio = true;
    };
    const std::size_t groups = cases.size() / static_cast<std::size_t>(replicas);
    std::vector<Speed> speeds(groups);
    for (std::size_t gi = 0; gi < groups; ++gi) {
      std::vector<std::vector<double>> replica_curves;
      std::vector<double> ratios, intacts, fmaxes;
      Speed& e = speeds[gi];
      for (int rep = 0; rep < replicas; ++rep) {
        const std::size_t k = gi * static_cast<std::size_t>(replicas) + rep;
        const Case& c = cases[k];
        if (!c.error.empty()) continue;
        ++e.ok;
        replica_curves.push_back(curves[k]);
        const double ratio = c.result.energies.plastic_over_elastic();
        e.finite_ratio = e.finite_ratio && std::isfinite(ratio);
        ratios.push_back(ratio);
        intacts.push_back(features_of(c.result).intact_fraction);
        fmaxes.push_back(c.result.max_force);
        e.kinetic_max = std::max(e.kinetic_max, c.result.kinetic_to_work_ratio_max);
        e.unrelaxed += c.result.unrelaxed_holds;
      }
      e.curve = pointwise_spread(replica_curves);
      e.ratio = spread_of(ratios);
      e.intact = spread_of(intacts);
      e.fmax = spread_of(fmaxes);
    }
    const auto spread_json = [](const Spread& x) {
      return nlohmann::ordered_json{{"mean", x.mean}, {"sd", x.sd}};
    };
    for (std::size_t gi = 0; gi < groups; ++gi) {
      const Case& c = cases[gi * static_cast<std::size_t>(replicas)];
      const Speed& e = speeds[gi];
      nlohmann::ordered_json j = identity(c);
      j["replicas"] = e.ok;
      j["F_max"] = spread_json(e.fmax);
      j["Ep_over_Eel"] = e.finite_ratio ? spread_json(e.ratio) : nlohmann::ordered_json(nullptr);
      j["intact_bond_fraction"] = spread_json(e.intact);
      j["kinetic_to_work_ratio_max"] = e.kinetic_max;
      j["unrelaxed_holds"] = e.unrelaxed;
      const bool has_slower = c.level + 1 < levels && e.ok == static_cast<std::size_t>(replicas) &&
                              speeds[gi + 1].ok == static_cast<std::size_t>(replicas);
      bool converged = false;
      if (has_slower) {
        const Speed& f = speeds[gi + 1];
        double mean_diff = 0.0;
        for (std::size_t i = 0; i < e.curve.size(); ++i)
          mean_diff = std::max(mean_diff, std::fabs(e.curve[i].mean - f.curve[i].mean));
        const double unexplained = largest_unexplained_difference(e.curve, f.curve);
        // Ep/Eel relative: the ratio of means, its standard error by propagation.
        const double q = e.ratio.mean / f.ratio.mean;
        const auto relative = [](const Spread& x) {
          return x.standard_error() > 0.0 ? x.standard_error() / x.mean : 0.0;
        };
        const double q_se = std::fabs(q) * std::hypot(relative(e.ratio), relative(f.ratio));
        const bool finite = e.finite_ratio && f.finite_ratio && std::isfinite(q);
        nlohmann::ordered_json d;
        d["mean_curve_difference"] = mean_diff;
        d["curve_difference_beyond_two_se"] = unexplained;
        d["Ep_over_Eel_change"] = finite ? nlohmann::ordered_json(q - 1.0) : nullptr;
        d["Ep_over_Eel_change_se"] = finite ? nlohmann::ordered_json(q_se) : nullptr;
        d["intact_change"] = e.intact.mean - f.intact.mean;
        d["intact_change_se"] = difference_standard_error(e.intact, f.intact);
        j["to_slower"] = d;
        converged = unexplained <= 0.02 && finite && std::fabs(q - 1.0) <= 0.05 + 2.0 * q_se &&
                    agree(e.intact, f.intact, 0.02) && e.kinetic_max <= 0.01 && e.unrelaxed == 0;
      }
      j["converged"] = converged;
      ensembles.push_back(j);
      const std::string g = "/speeds/" + std::to_string(gi);
      h5.create_group(g);
      h5.write_attribute(g, "speed", c.speed, "m/s");
      h5.write_attribute(g, "local_damping", c.alpha, "1");
      h5.write_attribute(g, "damping_ratio", c.zeta, "1");
      h5.write_attribute(g, "replicas", static_cast<double>(e.ok), "1");
      std::vector<double> mean, sd;
      for (const Spread& x : e.curve) {
        mean.push_back(x.mean);
        sd.push_back(x.sd);
      }
      h5.write(g + "/mean_normalized_force", mean, 1, "mean F / F_max over the replicas");
      h5.write(g + "/sd_normalized_force", sd, 1, "its standard deviation");
      // "local 0.3, zeta 0", not "0.300000"
      const std::string key = "local " + shortest(c.alpha) + ", zeta " + shortest(c.zeta);
      if (converged && !recommended.contains(key)) recommended[key] = c.speed;
    }
    h5.close();
  }
  nlohmann::ordered_json j;
  j["command"] = "indent --speed-study";
  j["criterion"] =
      "fastest speed whose runs, against the next slower ones (speed and kinetic limit halved), "
      "move the normalized curve by <= 0.02, Ep/Eel by <= 5 %, n/n0 by <= 0.02, with kinetic "
      "energy <= 1 % of the work outside holds and every hold relaxed (MODEL.md 6a); with "
      "replicas, each difference of means beyond two standard errors (docs/decisions.md 49)";
  j["replicas"] = replicas;
  j["recommended_speed"] = recommended;  // per damping; absent = none converged
  j["speeds"] = ensembles;
  j["runs"] = runs;
  j["outputs"] = {"speed_study.json", "speed_study.csv", "speed_study.h5", "config.resolved.yaml"};
  out.write_text("speed_study.csv", table.str());
  out.write_text("config.resolved.yaml", base.to_yaml());
  if (commit_with_summary(out, j, "speed_study.json", o.json)) {
    std::printf("aggfit indent --speed-study: %zu runs on %d thread(s)\n", cases.size(), threads);
    std::printf("  %-6s %-6s %-8s %-11s %-10s %-8s %-9s %-6s\n", "alpha", "zeta", "speed",
                "max dF/Fmax", "Ep/Eel", "n/n0", "Ek/W max", "holds");
    for (const auto& r : runs) {
      if (r["status"] != "ok") {
        std::printf("  %-6g %-6g %-8g failed: %s\n", r["local_damping"].get<double>(),
                    r["damping_ratio"].get<double>(), r["speed"].get<double>(),
                    r["status"].get<std::string>().c_str());
        continue;
      }
      const auto num = [](const nlohmann::ordered_json& v) {
        return v.is_null() ? std::nan("") : v.get<double>();
      };
      std::printf("  %-6g %-6g %-8g %-11.4g %-10.4g %-8.4g %-9.3g %zu/%zu\n",
                  r["local_damping"].get<double>(), r["damping_ratio"].get<double>(),
                  r["speed"].get<double>(), num(r["max_curve_difference_to_slower"]),
                  num(r["Ep_over_Eel"]), r["intact_bond_fraction"].get<double>(),
                  r["kinetic_to_work_ratio_max"].get<double>(), r["holds"].get<std::size_t>(),
                  r["unrelaxed_holds"].get<std::size_t>());
    }
    if (replicas > 1) {
      std::printf(
          "  per speed, %d replicas: mean (sd); against the slower speed, the largest mean "
          "curve difference and what of it exceeds 2 SE\n",
          replicas);
      std::printf("  %-6s %-6s %-8s %-19s %-21s %-17s %-8s %-8s %s\n", "alpha", "zeta", "speed",
                  "F_max (uN)", "Ep/Eel", "n/n0", "dF", "dF-2SE", "converged");
      for (const auto& e : ensembles) {
        const auto ms = [](const nlohmann::ordered_json& v, double scale) {
          if (v.is_null()) return std::string("-");
          char b[64];
          std::snprintf(b, sizeof b, "%.4g (%.2g)", v["mean"].get<double>() * scale,
                        v["sd"].get<double>() * scale);
          return std::string(b);
        };
        const bool slower = e.contains("to_slower");
        std::printf(
            "  %-6g %-6g %-8g %-19s %-21s %-17s %-8.3g %-8.3g %s\n",
            e["local_damping"].get<double>(), e["damping_ratio"].get<double>(),
            e["speed"].get<double>(), ms(e["F_max"], 1e6).c_str(),
            ms(e["Ep_over_Eel"], 1.0).c_str(), ms(e["intact_bond_fraction"], 1.0).c_str(),
            slower ? e["to_slower"]["mean_curve_difference"].get<double>() : std::nan(""),
            slower ? e["to_slower"]["curve_difference_beyond_two_se"].get<double>() : std::nan(""),
            slower ? (e["converged"].get<bool>() ? "yes" : "no") : "-");
      }
    }
    for (const auto& [key, v] : recommended.items())
      std::printf("  recommended speed at %s: %g m/s\n", key.c_str(), v.get<double>());
    if (recommended.empty()) std::printf("  no speed met the criterion\n");
    std::printf("  wrote %s/{speed_study.json, speed_study.csv, speed_study.h5}\n",
                out.path().c_str());
  }
  return 0;
}

}  // namespace aggfit::cli
