// The MPI backend (calibrate/mpi/cluster.hpp). Protocol on MPI_COMM_WORLD, all messages bytes:
//   worker -> 0  kHello   {usable, threads, host, error}       once, after building the study
//   0 -> worker  kWork    {dispatch id, candidate, seed k}      whenever the worker has a free slot
//   worker -> 0  kResult  {dispatch id, seed run}               as each run finishes
// The unit of work is one aggregate seed of a candidate (Objective::run_seed), as with OpenMP:
// a batch of one candidate on three seeds keeps three workers busy. Rank 0 combines a
// candidate's runs in seed order when the last one is back (Objective::combine: the bits of
// Objective::evaluate).
//   0 -> worker  kRelease {}                                    once, at the end of the command
//   worker -> 0  kReleased {}                                   the answer: nothing is in flight
// So every message has arrived when the ranks finalize, and MPI_Finalize need not wait for the
// others (Open MPI's async_mpi_finalize): a rank that died does not hold up the end.
// Rank 0 makes MPI calls from several threads (multi-start drivers call the evaluator
// concurrently), one at a time under a mutex: MPI_THREAD_SERIALIZED. A worker's MPI calls are
// all on its main thread; its other threads only simulate.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "calibrate/mpi/cluster.hpp"
#include "calibrate/mpi/wire.hpp"
#include "engine/core/errors.hpp"

namespace aggfit::mpi {
namespace {

using Clock = std::chrono::steady_clock;

enum Tag : int { kHello = 1, kWork = 2, kResult = 3, kRelease = 4, kReleased = 5 };

void send(const Writer& w, int to, Tag tag) {
  MPI_Send(w.bytes().data(), static_cast<int>(w.bytes().size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

// Receives the message `status` announced (after a probe).
std::vector<char> receive(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::vector<char> b(static_cast<std::size_t>(std::max(count, 0)));
  MPI_Recv(b.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return b;
}

// Probes without blocking; true and `status` set when a message is waiting.
bool probe(int from, int tag, MPI_Status& status) {
  int flag = 0;
  if (MPI_Iprobe(from, tag, MPI_COMM_WORLD, &flag, &status) != MPI_SUCCESS) return false;
  return flag != 0;
}

std::string processor_name() {
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  int length = 0;
  MPI_Get_processor_name(name, &length);
  return std::string(name, static_cast<std::size_t>(std::max(length, 0)));
}

// Polling without burning a core: waits that grow from 0.1 ms to 10 ms while nothing happens
// and start over when something does (a run takes 0.1 s at the very least).
class Backoff {
 public:
  void idle() { std::this_thread::sleep_for(next()); }
  std::chrono::microseconds next() {  // the wait to make now
    const int w = wait_us_;
    wait_us_ = std::min(2 * wait_us_, 10000);
    return std::chrono::microseconds(w);
  }
  void busy() { wait_us_ = 100; }

 private:
  int wait_us_ = 100;
};

// ---- The process's state.

struct Worker {
  int rank = 0;
  int threads = 0;
  std::string host;
  bool reported = false;  // its kHello arrived
  bool usable = false;    // set up the study
  bool lost = false;      // declared lost: gets nothing more
  int busy = 0;           // runs in flight
};

struct State {
  bool initialized = false;  // MPI_Init_thread called by the Session
  int rank = 0, size = 1;
  bool released = false;  // rank 0: kRelease sent to the workers; a worker: received
  bool hello_done = false;
  std::vector<Worker> workers;  // rank 0: ranks 1..size-1
  std::mutex mutex;             // rank 0: every MPI call and the dispatch state
};

State& state() {
  static State s;
  return s;
}

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

// Rank 0: waits for every worker's kHello (once per process).
void collect_hellos(State& s) {
  if (s.hello_done) return;
  s.hello_done = true;
  s.workers.resize(static_cast<std::size_t>(s.size - 1));
  for (int r = 1; r < s.size; ++r) s.workers[static_cast<std::size_t>(r - 1)].rank = r;
  const auto deadline = Clock::now() + std::chrono::minutes(10);
  int heard = 0;
  std::string first_error;
  while (heard < s.size - 1) {
    MPI_Status st;
    if (!probe(MPI_ANY_SOURCE, kHello, st)) {
      if (Clock::now() > deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    const std::vector<char> b = receive(st);
    Worker& w = s.workers[static_cast<std::size_t>(st.MPI_SOURCE - 1)];
    Reader r(b);
    std::uint8_t usable = 0;
    std::int32_t threads = 0;
    std::string error;
    r.get(usable);
    r.get(threads);
    r.get(w.host);
    r.get(error);
    w.reported = true;
    w.usable = usable != 0 && threads > 0;
    w.threads = threads;
    ++heard;
    if (!w.usable) {
      std::fprintf(stderr, "aggfit: MPI rank %d on %s cannot run the study (%s): left out\n",
                   w.rank, w.host.c_str(), error.c_str());
      if (first_error.empty()) first_error = "rank " + std::to_string(w.rank) + ": " + error;
    }
  }
  int usable = 0;
  for (Worker& w : s.workers) {
    if (!w.reported) {
      w.lost = true;
      std::fprintf(stderr, "aggfit: MPI rank %d did not report in within 10 minutes: left out\n",
                   w.rank);
    }
    usable += w.usable ? 1 : 0;
  }
  if (usable == 0)
    throw ConfigError("no MPI worker rank could run the study" +
                      (first_error.empty() ? std::string() : " (" + first_error + ")"));
}

// Rank 0: releases every worker and waits for the answers of those not declared lost.
void release_workers(State& s) {
  if (s.released) return;
  s.released = true;
  const Writer empty;
  for (int r = 1; r < s.size; ++r) send(empty, r, kRelease);
  std::vector<bool> waiting(static_cast<std::size_t>(s.size), true);
  waiting[0] = false;
  for (const Worker& w : s.workers)
    if (w.lost) waiting[static_cast<std::size_t>(w.rank)] = false;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (std::find(waiting.begin(), waiting.end(), true) != waiting.end() &&
         Clock::now() < deadline) {
    MPI_Status st;
    if (probe(MPI_ANY_SOURCE, MPI_ANY_TAG, st)) {
      receive(st);  // late results and hellos are dropped
      if (st.MPI_TAG == kReleased) waiting[static_cast<std::size_t>(st.MPI_SOURCE)] = false;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
}

// A worker: answers rank 0's release.
void answer_release(State& s) {
  s.released = true;
  send(Writer(), 0, kReleased);
}

// ---- Rank 0's evaluator.

class MpiEvaluator : public Evaluator {
 public:
  MpiEvaluator(const Objective& objective, Journal& journal, const std::atomic<bool>* stop,
               const Options& options)
      : Evaluator(objective, journal, stop), options_(options) {
    State& s = state();
    std::lock_guard<std::mutex> lock(s.mutex);
    collect_hellos(s);
    for (const Worker& w : s.workers)
      if (w.usable && !w.lost) width_ += w.threads;
  }
  int width() const override { return width_; }
  std::string backend() const override { return "mpi"; }

 private:
  // A candidate of a batch, waiting for its seeds' runs.
  struct Group {
    const Candidate* candidate = nullptr;
    std::size_t index = 0;  // in the batch
    std::vector<SeedRun> runs;
    std::size_t left = 0;   // runs not back yet
    std::string abandoned;  // "cancelled" or "lost: ..." when one of its runs did not happen
    bool done = false;
    Evaluation result;
  };
  struct Task {
    Group* group = nullptr;
    std::size_t seed = 0;
    int attempts = 0;  // dispatches so far
  };
  struct InFlight {
    Task* task;
    int worker;  // index into State::workers
    Clock::time_point sent;
  };

  void run(const std::vector<Candidate>& batch, const std::vector<std::size_t>& todo,
           const Finished& finished) override {
    std::vector<Group> groups(todo.size());
    std::vector<Task> tasks;
    for (std::size_t j = 0; j < todo.size(); ++j) {
      Group& g = groups[j];
      g.candidate = &batch[todo[j]];
      g.index = todo[j];
      g.runs.resize(g.candidate->seeds.size());
      g.left = std::max<std::size_t>(1, g.runs.size());
      for (std::size_t k = 0; k < g.left; ++k) tasks.push_back({&g, k, 0});
    }
    State& s = state();
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      for (Task& t : tasks) queue_.push_back(&t);  // `tasks` does not grow from here on
    }
    std::size_t reported = 0;
    std::vector<bool> told(groups.size(), false);
    Backoff backoff;
    while (reported < groups.size()) {
      std::vector<std::size_t> ready;
      {
        std::lock_guard<std::mutex> lock(s.mutex);
        pump(s);
        for (std::size_t j = 0; j < groups.size(); ++j)
          if (groups[j].done && !told[j]) ready.push_back(j), told[j] = true;
      }
      for (std::size_t j : ready)
        finished(groups[j].index, std::move(groups[j].result), std::move(groups[j].runs));
      reported += ready.size();
      if (ready.empty())
        backoff.idle();
      else
        backoff.busy();
    }
  }

  // Under the state's mutex: one of a group's runs is back (`abandoned` empty) or will not be.
  void settle(Task& t, SeedRun run, const std::string& abandoned) {
    Group& g = *t.group;
    if (!abandoned.empty()) {
      if (g.abandoned.empty()) g.abandoned = abandoned;
    } else if (t.seed < g.runs.size()) {
      g.runs[t.seed] = std::move(run);
    }
    if (--g.left > 0) return;
    if (!g.abandoned.empty()) {
      g.result.status = parse_status_text(g.abandoned, &g.result.reason);
      g.runs.clear();
    } else {
      g.result = objective_.combine(*g.candidate, g.runs);  // the runs go to `finished`
    }
    g.done = true;
  }

  double timeout() const {
    if (options_.worker_timeout > 0) return options_.worker_timeout;
    if (slowest_ <= 0) return 3600;
    return std::max(60.0, 20 * slowest_);
  }

  // Under the state's mutex: results in, lost workers out, new candidates out.
  void pump(State& s) {
    const Clock::time_point now = Clock::now();
    MPI_Status st;
    while (probe(MPI_ANY_SOURCE, kResult, st)) {
      const std::vector<char> b = receive(st);
      Reader r(b);
      std::uint64_t id = 0;
      r.get(id);
      const auto it = in_flight_.find(id);
      if (it == in_flight_.end()) continue;  // from a worker already declared lost
      SeedRun run;
      get(r, run);
      --s.workers[static_cast<std::size_t>(it->second.worker)].busy;
      slowest_ = std::max(slowest_, std::chrono::duration<double>(now - it->second.sent).count());
      Task& t = *it->second.task;
      in_flight_.erase(it);
      settle(t, std::move(run), "");
    }
    const double limit = timeout();
    for (std::size_t w = 0; w < s.workers.size(); ++w) {
      bool overdue = false;
      for (const auto& [id, f] : in_flight_)
        overdue |= f.worker == static_cast<int>(w) &&
                   std::chrono::duration<double>(now - f.sent).count() > limit;
      if (overdue) declare_lost(s, static_cast<int>(w), limit);
    }
    if (stopped()) {
      for (Task* t : queue_) settle(*t, {}, "cancelled");
      queue_.clear();
    }
    while (!queue_.empty()) {
      int best = -1;
      for (std::size_t w = 0; w < s.workers.size(); ++w) {
        const Worker& k = s.workers[w];
        if (!k.usable || k.lost || k.busy >= k.threads) continue;
        if (best < 0 || k.busy < s.workers[static_cast<std::size_t>(best)].busy)
          best = static_cast<int>(w);
      }
      if (best < 0) break;
      Task* t = queue_.front();
      queue_.pop_front();
      const std::uint64_t id = next_id_++;
      Writer msg;
      msg.put(id);
      put(msg, *t->group->candidate);
      msg.put(static_cast<std::uint64_t>(t->seed));
      Worker& k = s.workers[static_cast<std::size_t>(best)];
      send(msg, k.rank, kWork);
      ++k.busy;
      ++t->attempts;
      in_flight_.emplace(id, InFlight{t, best, now});
    }
    bool any_worker = false;
    for (const Worker& k : s.workers) any_worker |= k.usable && !k.lost;
    if (!any_worker) {
      for (Task* t : queue_) settle(*t, {}, "lost: no MPI worker rank is left");
      queue_.clear();
    }
  }

  void declare_lost(State& s, int w, double limit) {
    Worker& k = s.workers[static_cast<std::size_t>(w)];
    k.lost = true;
    ++stats_.lost_workers;
    int rerun = 0, given_up = 0;
    for (auto it = in_flight_.begin(); it != in_flight_.end();) {
      if (it->second.worker != w) {
        ++it;
        continue;
      }
      Task* t = it->second.task;
      ++stats_.lost_runs;
      it = in_flight_.erase(it);
      if (t->attempts >= 2) {
        settle(*t, {}, "lost: no answer from two MPI worker ranks");
        ++given_up;
      } else {
        queue_.push_front(t);  // first in line: it has waited longest
        ++rerun;
      }
    }
    k.busy = 0;
    width_ -= k.threads;
    std::fprintf(stderr,
                 "aggfit: MPI rank %d on %s gave no answer in %.3g s: declared lost; %d of its "
                 "runs go again elsewhere, %d given up (their candidates are not journaled)\n",
                 k.rank, k.host.c_str(), limit, rerun, given_up);
  }

  Options options_;
  int width_ = 0;
  // Under State::mutex:
  std::deque<Task*> queue_;
  std::map<std::uint64_t, InFlight> in_flight_;
  std::uint64_t next_id_ = 1;
  double slowest_ = 0;
};

// ---- A worker's runs: the main thread talks to rank 0, the others simulate.

struct WorkQueue {
  std::mutex mutex;
  std::condition_variable wake;      // simulators: a run, or quit
  std::condition_variable finished;  // the talking thread: a result
  struct Job {
    std::uint64_t id = 0;
    Candidate candidate;
    std::uint64_t seed = 0;
  };
  std::deque<Job> todo;
  std::deque<std::pair<std::uint64_t, SeedRun>> results;
  bool quit = false;
};

void simulate_jobs(const Objective& objective, WorkQueue& q) {
  for (;;) {
    WorkQueue::Job job;
    {
      std::unique_lock<std::mutex> lock(q.mutex);
      q.wake.wait(lock, [&] { return q.quit || !q.todo.empty(); });
      if (q.todo.empty()) return;
      job = std::move(q.todo.front());
      q.todo.pop_front();
    }
    SeedRun run = objective.run_seed(job.candidate, job.seed);  // a failure is in run.error
    std::lock_guard<std::mutex> lock(q.mutex);
    q.results.emplace_back(job.id, std::move(run));
    q.finished.notify_one();
  }
}

void talk_to_rank0(WorkQueue& q) {
  Backoff backoff;
  for (;;) {
    bool idle = true;
    MPI_Status st;
    if (probe(0, MPI_ANY_TAG, st)) {
      idle = false;
      const std::vector<char> b = receive(st);
      if (st.MPI_TAG == kRelease) break;
      if (st.MPI_TAG == kWork) {
        Reader r(b);
        WorkQueue::Job job;
        r.get(job.id);
        get(r, job.candidate);
        r.get(job.seed);
        std::lock_guard<std::mutex> lock(q.mutex);
        q.todo.push_back(std::move(job));
        q.wake.notify_one();
      }
    }
    std::deque<std::pair<std::uint64_t, SeedRun>> done;
    {
      std::lock_guard<std::mutex> lock(q.mutex);
      done.swap(q.results);
    }
    for (const auto& [id, run] : done) {
      Writer w;
      w.put(id);
      put(w, run);
      send(w, 0, kResult);
      idle = false;
    }
    if (idle) {  // a result wakes the wait at once; rank 0's messages within 10 ms
      std::unique_lock<std::mutex> lock(q.mutex);
      q.finished.wait_for(lock, backoff.next(), [&] { return !q.results.empty(); });
    } else {
      backoff.busy();
    }
  }
  std::lock_guard<std::mutex> lock(q.mutex);
  q.quit = true;
  q.todo.clear();  // rank 0 has every result it needs
  q.wake.notify_all();
}

}  // namespace

bool built_with_mpi() { return true; }

Session::Session(int& argc, char**& argv) {
  State& s = state();
  if (!launched_by_mpi()) return;
  // The release handshake has delivered every message before the end (see the top): Open MPI
  // need not fence all ranks in MPI_Finalize, where a dead rank would hold the others forever.
  setenv("OMPI_MCA_async_mpi_finalize", "1", 0);
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  s.initialized = true;
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &s.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &s.size);
  // mpirun forwards SIGUSR1 to every rank: rank 0's study stops cleanly on it (the commands'
  // handlers); a worker finishes its runs and waits for the release instead of dying.
  if (s.rank > 0) std::signal(SIGUSR1, SIG_IGN);
  if (provided < MPI_THREAD_SERIALIZED && s.size > 1) {
    if (s.rank == 0)
      std::fprintf(stderr,
                   "aggfit: this MPI library does not provide MPI_THREAD_SERIALIZED, which "
                   "the MPI backend needs\n");
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
}

Session::~Session() {
  State& s = state();
  if (!s.initialized) return;
  if (s.rank == 0 && s.size > 1) {
    std::lock_guard<std::mutex> lock(s.mutex);
    release_workers(s);
  } else if (s.rank > 0 && !s.released) {
    // Every worker ends on rank 0's release, whatever its command did (nothing is ever sent
    // to a rank that has finalized).
    MPI_Status st;
    MPI_Probe(0, kRelease, MPI_COMM_WORLD, &st);
    receive(st);
    answer_release(s);
  }
  MPI_Finalize();
}

bool active() { return state().initialized && state().size > 1; }
int rank() { return state().rank; }
int size() { return state().size; }

EvaluatorFactory backend(const Options& options) {
  if (!active() || rank() != 0) return {};
  return [options](const Objective& objective, Journal& journal, int,
                   const std::atomic<bool>* stop) -> std::unique_ptr<Evaluator> {
    return std::make_unique<MpiEvaluator>(objective, journal, stop, options);
  };
}

int serve(const std::function<WorkerStudy()>& build) {
  WorkerStudy study;
  std::string error;
  try {
    study = build();
  } catch (const std::exception& e) {
    error = e.what();
  }
  const bool usable = error.empty() && study.objective && study.threads > 0;
  Writer hello;
  hello.put(static_cast<std::uint8_t>(usable ? 1 : 0));
  hello.put(static_cast<std::int32_t>(usable ? study.threads : 0));
  hello.put(processor_name());
  hello.put(error);
  send(hello, 0, kHello);
  if (!usable) return 0;  // rank 0 leaves this rank out; the Session waits to be released
  WorkQueue q;
  std::vector<std::thread> simulators;
  for (int t = 0; t < study.threads; ++t)
    simulators.emplace_back([&] { simulate_jobs(*study.objective, q); });
  talk_to_rank0(q);  // on the thread that initialized MPI
  for (std::thread& t : simulators) t.join();
  answer_release(state());
  return 0;
}

}  // namespace aggfit::mpi
