// The aggfit subcommands. Each returns the process exit code (0 success, 2 usage or config
// error, 3 data error, 4 simulation failure, 5 output or I/O error, 130 stopped by a signal);
// errors are printed by main().
#pragma once

#include <string>
#include <vector>

#include "engine/io/output_dir.hpp"

namespace aggfit::cli {

// Options every subcommand shares.
struct CommonOptions {
  std::string config;  // CONFIG file
  // The config as YAML text instead of the file (the Python module); `config` then names its
  // origin, whose directory relative paths in it are resolved against.
  std::string config_text;
  std::string output;             // -o DIR
  std::vector<std::string> sets;  // --set dotted.key=value
  bool json = false;              // --json: summary JSON on stdout
  int threads = 0;                // --threads (0: from config)
  bool progress = true;           // --no-progress disables it
  double worker_timeout = 0;      // --worker-timeout (calibrate, sweep under MPI; 0: automatic)
  bool wait = false;              // --wait: wait for another run's lock on -o instead of failing
};

// `aggfit import FILE... -o DIR`: the config is optional (--config).
struct ImportCommandOptions {
  std::vector<std::string> files;
  std::string config;
  std::string config_text;  // as CommonOptions::config_text
  std::string output;
  std::vector<std::string> sets;
  std::string format;                // --format (empty: from config)
  std::vector<std::string> exclude;  // --exclude NAME
  bool json = false;
  bool wait = false;  // --wait
};

inline OutputDir::Lock lock_mode(bool wait) {
  return wait ? OutputDir::Lock::kWait : OutputDir::Lock::kExclusive;
}

int run_simulate(const CommonOptions& options);
int run_generate(const CommonOptions& options);
// `aggregate_file` (--aggregate): an aggregate.h5 or particle table; empty = generate one.
int run_indent(const CommonOptions& options, const std::string& aggregate_file);
// The quasi-static study of MODEL.md §6a: `levels` speeds (and kinetic limits) halving from the
// config's, for each local damping and bond damping ratio (empty: the config's), `replicas`
// runs each (bond.stiffness_factor x (1 + k 1e-12), k = 0 .. replicas - 1; docs/decisions.md 49).
int run_speed_study(const CommonOptions& options, const std::string& aggregate_file, int levels,
                    const std::vector<double>& damping_ratios,
                    const std::vector<double>& local_dampings, int replicas = 1);
int run_import(const ImportCommandOptions& options);
int run_synthesize(const CommonOptions& options);
int run_calibrate(const CommonOptions& options);
int run_sweep(const CommonOptions& options);

}  // namespace aggfit::cli
