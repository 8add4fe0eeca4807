// The one interface between drivers and simulations: evaluate a batch of candidates, get each
// result as it finishes. Backend here: OpenMP threads, one single-threaded deterministic
// simulation per candidate, so a result never depends on what runs beside it (an MPI backend
// goes behind the same interface). Every evaluation goes through the journal: cached
// candidates are not run again, finished ones are journaled at once.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "calibrate/core/journal.hpp"
#include "calibrate/core/objective.hpp"

namespace aggfit {

// Called once per candidate of a batch, from the thread that finished it, one at a time.
using OnEvaluated = std::function<void(std::size_t index, const Candidate&, const Evaluation&)>;

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // Results in batch order. May be called concurrently (multi-start drivers).
  virtual std::vector<Evaluation> evaluate(const std::vector<Candidate>& batch,
                                           const OnEvaluated& on_evaluated = {}) = 0;
  // Threads (or workers) that run candidates at once.
  virtual int width() const = 0;
};

struct EvaluatorStats {
  std::atomic<long> simulated{0}, cache_hits{0}, failed{0};
};

// OpenMP backend with the journal as cache. `stop` (SIGINT, budget) makes candidates not yet
// started come back "cancelled"; those already running finish and are journaled.
class OpenMpEvaluator : public Evaluator {
 public:
  OpenMpEvaluator(const Objective& objective, Journal& journal, int threads,
                  const std::atomic<bool>* stop = nullptr);
  std::vector<Evaluation> evaluate(const std::vector<Candidate>& batch,
                                   const OnEvaluated& on_evaluated = {}) override;
  int width() const override { return threads_; }
  const EvaluatorStats& stats() const { return stats_; }

 private:
  const Objective& objective_;
  Journal& journal_;
  int threads_;
  const std::atomic<bool>* stop_;
  EvaluatorStats stats_;
};

}  // namespace aggfit
