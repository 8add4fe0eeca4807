// The one interface between drivers and simulations: evaluate a batch of candidates, get each
// result as it finishes. Every candidate is deterministic (one single-threaded indentation per
// aggregate seed, combined in seed order), so a result never depends on where or beside what
// it ran. Every evaluation goes through the journal: cached candidates are not run again, the
// same candidate twice in a batch runs once, finished ones are journaled at once. Backends:
// OpenMP threads (here) and MPI worker ranks (calibrate/mpi).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <unordered_set>
#include <vector>

#include "calibrate/core/journal.hpp"
#include "calibrate/core/objective.hpp"

namespace aggfit {

// Called once per candidate of a batch, from the thread that evaluated or received it, one
// at a time.
using OnEvaluated = std::function<void(std::size_t index, const Candidate&, const Evaluation&)>;

struct EvaluatorStats {
  // cache_hits: candidates not simulated because their result was known; of them, resumed
  // came from the journal as it was when the study opened (an earlier run), the others are
  // this run's own repeats (a driver asking for a point again, a duplicate in a batch).
  std::atomic<long> simulated{0}, cache_hits{0}, resumed{0}, failed{0};
  // MPI: workers declared lost (no answer within the timeout) and the seed runs they lost
  // (run again elsewhere; a candidate with a run lost twice comes back "lost: ..." and is not
  // journaled).
  std::atomic<long> lost_workers{0}, lost_runs{0};
};

class Evaluator {
 public:
  // `stop` (SIGINT, budget): candidates not yet started come back "cancelled"; those already
  // running finish and are journaled, unless the objective's abandon flag is set
  // (Objective::set_abandon_flag): then they come back "cancelled" too, not journaled.
  Evaluator(const Objective& objective, Journal& journal, const std::atomic<bool>* stop);
  virtual ~Evaluator() = default;
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

  // Results in batch order. May be called concurrently (multi-start drivers). With adaptive
  // seeds (ObjectiveOptions::adaptive) a candidate's seeds run as one-seed candidates of their
  // own, each journaled as it finishes, and the candidate gets one more seed at a time while
  // its objective's standard error is too large; its evaluation is then of the seeds it got
  // (the journal holds it under those seeds), and `on_evaluated` is called when it is final.
  // Without them, a calibration's candidate of two seeds or more has its seeds' runs journaled
  // beside it as one-seed entries (phase "seed") too: the seed jackknife of the intervals
  // recombines them (Calibration; docs/calibration.md).
  std::vector<Evaluation> evaluate(const std::vector<Candidate>& batch,
                                   const OnEvaluated& on_evaluated = {});
  // Candidates run at once (threads, or the worker ranks' threads).
  virtual int width() const = 0;
  virtual std::string backend() const = 0;  // "openmp", "mpi"
  const EvaluatorStats& stats() const { return stats_; }

 protected:
  // Runs batch[i] for every i in `todo` (none cached, no repeats) and calls `finished` once
  // for each, with its evaluation ("cancelled" when stopped before it started) and the runs of
  // its seeds it was combined from (in seed order; empty when it was not combined).
  using Finished = std::function<void(std::size_t i, Evaluation e, std::vector<SeedRun> runs)>;
  virtual void run(const std::vector<Candidate>& batch, const std::vector<std::size_t>& todo,
                   const Finished& finished) = 0;
  bool stopped() const { return stop_ && stop_->load(); }

  const Objective& objective_;
  Journal& journal_;
  EvaluatorStats stats_;

 private:
  std::vector<Evaluation> evaluate_plain(const std::vector<Candidate>& batch,
                                         const OnEvaluated& on_evaluated);
  std::vector<Evaluation> evaluate_adaptive(const std::vector<Candidate>& batch,
                                            const OnEvaluated& on_evaluated);
  const std::atomic<bool>* stop_;
  std::unordered_set<std::uint64_t> opened_with_;  // keys in the journal when the study began
};

// Builds the evaluator of a study (Calibration, Sweep): `threads` candidates at once.
using EvaluatorFactory = std::function<std::unique_ptr<Evaluator>(
    const Objective&, Journal&, int threads, const std::atomic<bool>* stop)>;

// OpenMP backend: a candidate's aggregate seeds are tasks of their own (dynamic schedule), so
// even a batch of one candidate uses several threads; each seed is one single-threaded
// simulation, combined in seed order (bitwise Objective::evaluate).
class OpenMpEvaluator : public Evaluator {
 public:
  OpenMpEvaluator(const Objective& objective, Journal& journal, int threads,
                  const std::atomic<bool>* stop = nullptr);
  int width() const override { return threads_; }
  std::string backend() const override { return "openmp"; }

 private:
  void run(const std::vector<Candidate>& batch, const std::vector<std::size_t>& todo,
           const Finished& finished) override;
  int threads_;
};

// The factory of OpenMpEvaluator (the default of every study).
EvaluatorFactory openmp_evaluator();

}  // namespace aggfit
