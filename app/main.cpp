// aggfit: calibrate DEM models of nanostructured aggregates against nanoindentation.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "app/commands.hpp"
#include "engine/core/errors.hpp"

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
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aggfit " AGGFIT_VERSION
               " - DEM calibration of nanostructured aggregates against nanoindentation"};
  app.set_version_flag("--version", std::string("aggfit ") + AGGFIT_VERSION);
  app.require_subcommand(1);

  aggfit::cli::CommonOptions simulate;
  CLI::App* sim = app.add_subcommand(
      "simulate", "run a scenario: particles (packing or table) between plane walls that move");
  add_common(sim, simulate);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  try {
    if (sim->parsed()) return aggfit::cli::run_simulate(simulate);
  } catch (const aggfit::ConfigError& e) {
    std::fprintf(stderr, "aggfit: config error: %s\n", e.what());
    return 2;
  } catch (const aggfit::DataFormatError& e) {
    std::fprintf(stderr, "aggfit: data error: %s\n", e.what());
    return 3;
  } catch (const aggfit::SimulationDiverged& e) {
    std::fprintf(stderr, "aggfit: simulation failed: %s\n", e.what());
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aggfit: error: %s\n", e.what());
    return 4;
  }
  return 2;
}
