// A sensitivity sweep (MODEL.md §13): a design over config keys, every run through the same
// evaluator and journal as a calibration (parallel, cached, resumable, extendable), and the
// analysis: the paper's Table 2 layout for one-at-a-time sweeps, Morris elementary effects,
// Sobol indices.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "calibrate/core/evaluator.hpp"
#include "calibrate/sweep/sensitivity.hpp"

namespace aggfit {

struct SchemaNode;

// The `sweep` config section (a study section; calibrate/schema.hpp).
SchemaNode sweep_schema_section();

struct SweepParameter {
  std::string path;
  std::vector<double> values;  // one-at-a-time / grid
  double lower = 0, upper = 0;
  bool log = true;
  double reference = 0;
};

struct SweepRun {
  Candidate candidate;
  Evaluation evaluation;
  int parameter = -1;  // one-at-a-time: which parameter this row varies (-1: the reference)
};

// One row of the Table 2 layout.
struct Table2Row {
  std::string path;
  double value = 0;
  bool reference = false;
  double ep_ratio = 0, eel_ratio = 0, ep_over_eel = 0, intact = 0;
  double breakage_over_fmax_ref = 0;  // 0: no breakage
  bool breakage = false;
};

struct SweepResult {
  std::string design;
  std::vector<SweepParameter> parameters;
  std::vector<std::string> outputs;
  std::vector<SweepRun> runs;
  std::vector<Table2Row> table;       // one-at-a-time
  std::vector<MorrisIndices> morris;  // per output
  std::vector<SobolIndices> sobol;    // per output
  int sobol_base = 0;
  long simulated = 0, cache_hits = 0, resumed = 0, failed = 0;
  std::size_t journal_loaded = 0;
  double wall_seconds = 0;
  int threads = 1;      // candidates at once
  std::string backend;  // "openmp", "mpi"
  long lost_workers = 0, lost_runs = 0;
  bool stopped = false;
};

// The value of output `name` (kFeatureNames) of an evaluation.
double output_value(const Evaluation& e, const std::string& name);

class Sweep {
 public:
  // `backend` builds the evaluator (default: OpenMP threads; calibrate/mpi: worker ranks).
  Sweep(const Config& config, const std::string& journal_path, int threads,
        const std::atomic<bool>* stop = nullptr, const EvaluatorFactory& backend = {});
  ~Sweep();
  // How many runs the design costs (printed before it starts).
  std::size_t run_count() const { return candidates_.size(); }
  SweepResult run(const std::function<void(long done, std::size_t total)>& progress = {});
  const Objective& objective() const { return *objective_; }
  int threads() const { return threads_; }  // candidates at once in this process
  // As Calibration::set_abandon_flag.
  void set_abandon_flag(const std::atomic<bool>* abandon) { objective_->set_abandon_flag(abandon); }

 private:
  Config config_;
  std::vector<SweepParameter> parameters_;
  std::vector<std::string> outputs_;
  std::string design_;
  std::vector<Candidate> candidates_;
  std::vector<int> varied_;  // per candidate: one-at-a-time parameter index (-1 reference)
  Design unit_points_;
  int samples_, bootstrap_;
  std::uint64_t seed_;
  std::unique_ptr<Objective> objective_;
  std::unique_ptr<Journal> journal_;
  std::unique_ptr<Evaluator> evaluator_;
  int threads_;
  const std::atomic<bool>* stop_;
};

}  // namespace aggfit
