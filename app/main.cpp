// aggfit: calibrate DEM models of nanostructured aggregates against nanoindentation.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/commands.hpp"
#include "app/report.hpp"
#include "app/stop_signals.hpp"
#include "calibrate/mpi/cluster.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/suggest.hpp"
#include "engine/core/version.hpp"

#ifndef AGGFIT_VERSION
#define AGGFIT_VERSION "unknown"
#endif

namespace {

void add_common(CLI::App* cmd, aggfit::cli::CommonOptions& o) {
  cmd->add_option("CONFIG", o.config, "YAML config file")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o.output, "output directory (created if missing)")->required();
  cmd->add_option("--set", o.sets, "override a config key: dotted.key=value (repeatable)");
  cmd->add_flag("--json", o.json, "print the summary JSON to stdout instead of the text summary");
  cmd->add_option("--threads", o.threads, "OpenMP threads (overrides parallel.threads)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("!--no-progress", o.progress, "do not show progress on stderr");
  cmd->add_flag("--wait", o.wait,
                "if another aggfit run is writing to the output directory, wait for it");
}

// Studies that spread over MPI ranks (docs/cluster.md).
void add_mpi(CLI::App* cmd, aggfit::cli::CommonOptions& o) {
  cmd->add_option("--worker-timeout", o.worker_timeout,
                  "under MPI: seconds without an answer before a worker rank is declared lost "
                  "(default: automatic)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            char* end = nullptr;
            const double t = std::strtod(v.c_str(), &end);
            return end != v.c_str() && *end == '\0' && t > 0 && t < 1e9
                       ? ""
                       : "must be a number of seconds > 0";
          },
          "SECONDS"));
}

// A command-line error in one line, in aggfit's words, with the closest command or option
// when a word is misspelt ("did you mean").
std::string usage_error(CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  std::vector<std::string> commands;
  for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
    commands.push_back(c->get_name());
  const CLI::App* command = nullptr;
  for (int k = 1; k < argc && !command; ++k) {
    const std::string word = argv[k];
    if (word.empty() || word[0] == '-') continue;
    for (const CLI::App* c : app.get_subcommands([](const CLI::App*) { return true; }))
      if (c->get_name() == word) command = c;
    if (!command) {
      const std::string best = aggfit::closest(word, commands);
      std::string all;
      for (const auto& c : commands) all += (all.empty() ? "" : ", ") + c;
      return "aggfit: unknown command '" + word + "'" +
             (best.empty() ? "" : " (did you mean '" + best + "'?)") + "; the commands are " + all;
    }
    break;
  }
  if (command) {
    std::vector<std::string> options;
    for (const CLI::Option* o : command->get_options()) {
      for (const auto& n : o->get_lnames()) options.push_back("--" + n);
      for (const auto& n : o->get_snames()) options.push_back("-" + n);
    }
    for (int k = 1; k < argc; ++k) {
      std::string word = argv[k];
      if (word.size() < 2 || word[0] != '-' || word == "--") continue;
      char* end = nullptr;
      std::strtod(word.c_str(), &end);
      if (*end == '\0') continue;  // a negative number, an option's value
      if (const auto eq = word.find('='); eq != std::string::npos) word.resize(eq);
      if (std::find(options.begin(), options.end(), word) != options.end()) continue;
      if (word == "--help" || word == "-h" || word == "--version") continue;
      const std::string best = aggfit::closest(word, options);
      return "aggfit " + command->get_name() + ": unknown option '" + word + "'" +
             (best.empty() ? "" : " (did you mean '" + best + "'?)") + "; aggfit " +
             command->get_name() + " --help lists them";
    }
  }
  std::string what = e.what();
  for (char& c : what)
    if (c == '\n') c = ' ';
  while (!what.empty() && what.back() == ' ') what.pop_back();
  if (what == "A subcommand is required") what = "a command is required (aggfit --help lists them)";
  return std::string("aggfit") + (command ? " " + command->get_name() : "") +
         ": usage error: " + what;
}

}  // namespace

int main(int argc, char** argv) {
  // Under mpirun/srun every rank runs this same command line; rank 0 runs the command, the
  // others serve its candidates (calibrate, sweep) or wait (docs/cluster.md).
  const aggfit::mpi::Session mpi_session(argc, argv);
  CLI::App app{"aggfit " AGGFIT_VERSION
               " - DEM calibration of nanostructured aggregates against nanoindentation"};
  app.set_version_flag("--version", std::string("aggfit ") + aggfit::version());  // with the commit
  app.require_subcommand(1);

  aggfit::cli::CommonOptions simulate;
  CLI::App* sim = app.add_subcommand(
      "simulate", "run a scenario: particles (packing or table) between plane walls that move");
  add_common(sim, simulate);
  aggfit::cli::CommonOptions generate;
  CLI::App* gen = app.add_subcommand(
      "generate", "build an aggregate (random aggregation or FCC/HCP ball): aggregate.h5");
  add_common(gen, generate);
  aggfit::cli::CommonOptions indent;
  std::string aggregate_file;
  CLI::App* ind = app.add_subcommand(
      "indent", "flat-punch indentation of an aggregate with its analysis: run.h5, run.xdmf");
  add_common(ind, indent);
  ind->add_option("--aggregate", aggregate_file,
                  "aggregate.h5 or particle table (default: generate from the config)")
      ->check(CLI::ExistingFile);
  bool speed_study = false;
  int speed_levels = 4;
  std::vector<double> damping_ratios;
  ind->add_flag("--speed-study", speed_study,
                "run the quasi-static study (MODEL.md 6): speeds v, v/2, v/4, ...");
  ind->add_option("--speed-levels", speed_levels, "number of speeds in the study (default 4)")
      ->check(CLI::Range(2, 12));
  ind->add_option("--damping-ratios", damping_ratios,
                  "bond damping ratios to study (default: bond.damping_ratio)")
      ->delimiter(',');
  std::vector<double> local_dampings;
  ind->add_option("--local-damping", local_dampings,
                  "local damping alphas to study (default: damping.local)")
      ->delimiter(',');
  int replicas = 1;
  ind->add_option("--replicas", replicas,
                  "runs per speed, bond.stiffness_factor x (1 + k 1e-12): compares the "
                  "distributions of a chaotic (breaking) run (default 1)")
      ->check(CLI::Range(1, 64));

  aggfit::cli::ImportCommandOptions import;
  CLI::App* imp = app.add_subcommand(
      "import", "read measured force-displacement files, clean, normalize, average: data.h5");
  imp->add_option("FILE", import.files, "instrument exports (.txt, .hld, .csv)")->required();
  imp->add_option("-o,--output", import.output, "output directory (created if missing)")
      ->required();
  imp->add_option("--config", import.config, "YAML config with an import: block")
      ->check(CLI::ExistingFile);
  imp->add_option("--set", import.sets, "override a config key: dotted.key=value (repeatable)");
  imp->add_option("--format", import.format, "file layout (default: import.format, auto)")
      ->check(CLI::IsMember({"auto", "hysitron-txt", "hysitron-hld", "csv"}));
  imp->add_option("--exclude", import.exclude, "leave the curve NAME out of the mean (repeatable)");
  imp->add_flag("--json", import.json, "print the summary JSON to stdout");
  imp->add_flag("--wait", import.wait,
                "if another aggfit run is writing to the output directory, wait for it");

  aggfit::cli::CommonOptions synthesize;
  CLI::App* syn = app.add_subcommand(
      "synthesize", "simulated tests written as instrument .txt files with noise (known truth)");
  add_common(syn, synthesize);

  aggfit::cli::CommonOptions calibrate;
  CLI::App* cal = app.add_subcommand(
      "calibrate",
      "fit config keys to measured curves: summary.json, calibrated.yaml, report.html");
  add_common(cal, calibrate);
  add_mpi(cal, calibrate);
  aggfit::cli::CommonOptions sweep;
  CLI::App* swp = app.add_subcommand(
      "sweep",
      "sensitivity study: one-at-a-time (Table 2), grid, LHS, Sobol, Morris, Sobol indices");
  add_common(swp, sweep);
  add_mpi(swp, sweep);
  std::string report_dir;
  CLI::App* rep =
      app.add_subcommand("report", "regenerate DIR/report.html from a calibration's journal");
  rep->add_option("DIR", report_dir, "calibration output directory")->required();
  bool report_json = false;
  rep->add_flag("--json", report_json, "print the summary JSON to stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "%s\n", usage_error(app, e, argc, argv).c_str());
    return 2;
  }

  if (aggfit::mpi::active() && !cal->parsed() && !swp->parsed()) {
    if (aggfit::mpi::is_worker()) return 0;  // only calibrate and sweep use several ranks
    std::fprintf(stderr,
                 "aggfit: note: only calibrate and sweep use several MPI ranks; ranks 1..%d "
                 "stay idle\n",
                 aggfit::mpi::size() - 1);
  }
  try {
    if (sim->parsed()) return aggfit::cli::run_simulate(simulate);
    if (gen->parsed()) return aggfit::cli::run_generate(generate);
    if (ind->parsed() && speed_study)
      return aggfit::cli::run_speed_study(indent, aggregate_file, speed_levels, damping_ratios,
                                          local_dampings, replicas);
    if (ind->parsed()) return aggfit::cli::run_indent(indent, aggregate_file);
    if (imp->parsed()) return aggfit::cli::run_import(import);
    if (syn->parsed()) return aggfit::cli::run_synthesize(synthesize);
    if (cal->parsed()) return aggfit::cli::run_calibrate(calibrate);
    if (swp->parsed()) return aggfit::cli::run_sweep(sweep);
    if (rep->parsed()) return aggfit::cli::run_report(report_dir, report_json);
  } catch (const aggfit::cli::StopRequested& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 130;
  } catch (const aggfit::ConfigError& e) {
    std::fprintf(stderr, "aggfit: config error: %s\n", e.what());
    return 2;
  } catch (const aggfit::DataFormatError& e) {
    std::fprintf(stderr, "aggfit: data error: %s\n", e.what());
    return 3;
  } catch (const aggfit::SimulationDiverged& e) {
    std::fprintf(stderr, "aggfit: simulation failed: %s\n", e.what());
    return 4;
  } catch (const aggfit::IoError& e) {
    std::fprintf(stderr, "aggfit: output error: %s\n", e.what());
    return 5;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aggfit: error: %s\n", e.what());
    return 4;
  }
  return 2;
}
