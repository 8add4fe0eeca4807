#include "calibrate/core/evaluator.hpp"

#include <omp.h>

#include <map>
#include <mutex>
#include <utility>

#include "engine/core/first_error.hpp"

namespace aggfit {

Evaluator::Evaluator(const Objective& objective, Journal& journal, const std::atomic<bool>* stop)
    : objective_(objective), journal_(journal), stop_(stop) {
  for (const std::uint64_t key : journal_.keys()) opened_with_.insert(key);
}

std::vector<Evaluation> Evaluator::evaluate(const std::vector<Candidate>& batch,
                                            const OnEvaluated& on_evaluated) {
  // Adaptive seeds judge a candidate by its objective against data: a sweep has none.
  const bool adaptive = objective_.options().adaptive() && objective_.target().curves() > 0;
  return adaptive ? evaluate_adaptive(batch, on_evaluated) : evaluate_plain(batch, on_evaluated);
}

std::vector<Evaluation> Evaluator::evaluate_adaptive(const std::vector<Candidate>& batch,
                                                     const OnEvaluated& on_evaluated) {
  const std::size_t G = objective_.target().grid.size();
  std::vector<Candidate> current = batch;  // their seeds grow
  std::vector<Evaluation> out(batch.size());
  std::vector<bool> open(batch.size(), true);
  // A finite-difference stencil compares its points: they keep common seeds, so all of the
  // batch gets another seed when one of them needs it.
  bool common = false;
  for (const Candidate& c : batch) common |= c.phase == "jacobian";
  for (;;) {
    // The open candidates' seeds as one-seed candidates, each once; cached ones are free.
    std::vector<Candidate> singles;
    std::map<std::uint64_t, std::size_t> index;
    std::vector<std::vector<std::size_t>> of(batch.size());
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (!open[i]) continue;
      for (std::int64_t seed : current[i].seeds) {
        Candidate one = current[i].part(seed);
        const std::uint64_t key = objective_.key(one);
        auto [it, added] = index.emplace(key, singles.size());
        if (added) singles.push_back(std::move(one));
        of[i].push_back(it->second);
      }
    }
    const std::vector<Evaluation> runs = evaluate_plain(singles, {});
    std::vector<bool> more(batch.size(), false);
    bool any = false;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (!open[i]) continue;
      std::vector<SeedRun> r;
      Evaluation abandoned;
      for (std::size_t s : of[i]) {
        const RunStatus st = runs[s].status;
        if (st == RunStatus::kCancelled || st == RunStatus::kLost) abandoned = runs[s];
        r.push_back(Objective::seed_run_of(runs[s], G));
      }
      if (abandoned.status != RunStatus::kNotRun) {
        out[i] = abandoned;  // not journaled: a resumed study runs it again
        open[i] = false;
        continue;
      }
      out[i] = objective_.combine(current[i], r);
      more[i] = !stopped() && current[i].phase != "fresh-seed" &&
                objective_.needs_more_seeds(current[i], out[i], r);
      any |= more[i];
    }
    if (!any) break;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (!open[i]) continue;
      const bool grow = more[i] || (common && out[i].ok() &&
                                    current[i].seeds.size() < objective_.options().max_seeds);
      if (grow)
        current[i].seeds.push_back(current[i].seeds.back() + 1);
      else
        open[i] = false;
    }
  }
  for (std::size_t i = 0; i < batch.size(); ++i) {
    // The candidate as evaluated, under its final seeds, for reports; its runs are in the
    // journal already as one-seed entries.
    const RunStatus st = out[i].status;
    if (st != RunStatus::kCancelled && st != RunStatus::kLost && current[i].seeds.size() > 1)
      journal_.add(objective_.key(current[i]), current[i], out[i]);
    if (on_evaluated) on_evaluated(i, current[i], out[i]);
  }
  return out;
}

std::vector<Evaluation> Evaluator::evaluate_plain(const std::vector<Candidate>& batch,
                                                  const OnEvaluated& on_evaluated) {
  std::vector<Evaluation> out(batch.size());
  std::vector<std::size_t> todo;
  std::vector<std::pair<std::size_t, std::size_t>> repeats;  // (index, first index of its key)
  std::map<std::uint64_t, std::size_t> first_of;
  std::mutex report;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const std::uint64_t key = objective_.key(batch[i]);
    const auto seen = first_of.find(key);
    if (seen != first_of.end()) {  // the same candidate twice in a batch runs once
      repeats.push_back({i, seen->second});
      continue;
    }
    first_of.emplace(key, i);
    auto hit = journal_.find(key);
    // A journal entry from before the population objective lacks the seeds' spread: run again.
    if (hit && hit->ok() && !objective_.scorable(*hit, batch[i].seeds.size())) hit.reset();
    if (hit) {
      out[i] = *hit;
      out[i].cached = true;
      if (out[i].ok()) objective_.score(out[i], batch[i].seeds.size());  // weights may differ
      ++stats_.cache_hits;
      if (opened_with_.count(key)) ++stats_.resumed;
      if (on_evaluated) on_evaluated(i, batch[i], out[i]);
    } else {
      todo.push_back(i);
    }
  }
  if (!todo.empty()) {
    // A calibration keeps its candidates' seed runs (the seed jackknife recombines them); a
    // sweep, which has no data to score a part against, does not need them.
    const bool parts = objective_.target().curves() > 0;
    run(batch, todo, [&](std::size_t i, Evaluation e, std::vector<SeedRun> runs) {
      // Only finished simulations are journaled: not "cancelled", not "lost" (a worker that
      // died), so a resumed study runs those again.
      if (e.status != RunStatus::kCancelled && e.status != RunStatus::kLost) {
        std::vector<JournalEntry> records;
        if (parts && runs.size() >= 2 && runs.size() == batch[i].seeds.size())
          for (std::size_t k = 0; k < runs.size(); ++k) {
            Candidate one = batch[i].part(batch[i].seeds[k]);
            Evaluation part = objective_.combine(one, {runs[k]});
            records.push_back({objective_.key(one), std::move(one), std::move(part)});
          }
        records.push_back({objective_.key(batch[i]), batch[i], e});
        journal_.add(records);
        ++stats_.simulated;
        if (!e.ok()) ++stats_.failed;
      }
      std::lock_guard<std::mutex> lock(report);
      out[i] = std::move(e);
      if (on_evaluated) on_evaluated(i, batch[i], out[i]);
    });
  }
  for (const auto& [i, first] : repeats) {
    out[i] = out[first];
    out[i].cached = true;
    ++stats_.cache_hits;
    if (on_evaluated) on_evaluated(i, batch[i], out[i]);
  }
  return out;
}

OpenMpEvaluator::OpenMpEvaluator(const Objective& objective, Journal& journal, int threads,
                                 const std::atomic<bool>* stop)
    : Evaluator(objective, journal, stop), threads_(threads) {}

void OpenMpEvaluator::run(const std::vector<Candidate>& batch, const std::vector<std::size_t>& todo,
                          const Finished& finished) {
  // Tasks are (candidate, seed) pairs, candidate after candidate: a batch of one candidate with
  // three seeds (a Ceres trial step) keeps every thread busy too. The thread that finishes a
  // candidate's last seed combines its runs in seed order, so the bits are those of
  // Objective::evaluate.
  struct Task {
    std::size_t job, seed;
  };
  std::vector<Task> tasks;
  std::vector<std::vector<SeedRun>> runs(todo.size());
  std::vector<std::atomic<std::size_t>> left(todo.size());
  std::vector<std::atomic<bool>> cancelled(todo.size());
  for (std::size_t j = 0; j < todo.size(); ++j) {
    const std::size_t seeds = std::max<std::size_t>(1, batch[todo[j]].seeds.size());
    runs[j].resize(batch[todo[j]].seeds.size());
    left[j] = seeds;
    cancelled[j] = false;
    for (std::size_t k = 0; k < seeds; ++k) tasks.push_back({j, k});
  }
  // Inside another parallel region (a multi-start driver) this runs on the calling thread.
  const int threads =
      omp_in_parallel() ? 1 : std::max(1, std::min<int>(threads_, static_cast<int>(tasks.size())));
  // A failure to journal (a full disk) stops the batch: the first error is raised after it.
  FirstError error;
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    error.run([&] {
      const auto [j, k] = tasks[t];
      const Candidate& c = batch[todo[j]];
      if (stopped())
        cancelled[j] = true;
      else if (k < c.seeds.size()) {
        runs[j][k] = objective_.run_seed(c, k);
        if (runs[j][k].cancelled) cancelled[j] = true;  // abandoned while it ran
      }
      if (left[j].fetch_sub(1) != 1) return;  // not the candidate's last seed
      Evaluation e;
      std::vector<SeedRun> parts;
      if (cancelled[j]) {
        e.set_status(RunStatus::kCancelled);
      } else {
        e = objective_.combine(c, runs[j]);
        parts = std::move(runs[j]);
      }
      runs[j].clear();
      finished(todo[j], std::move(e), std::move(parts));
    });
  }
  error.rethrow();
}

EvaluatorFactory openmp_evaluator() {
  return [](const Objective& objective, Journal& journal, int threads,
            const std::atomic<bool>* stop) -> std::unique_ptr<Evaluator> {
    return std::make_unique<OpenMpEvaluator>(objective, journal, threads, stop);
  };
}

}  // namespace aggfit
