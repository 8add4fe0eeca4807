// Calibrations and sweeps on an MPI cluster (docs/cluster.md). Under an MPI launcher
// (`mpirun -n K aggfit calibrate ...`, `srun aggfit sweep ...`) every rank runs the same
// command line: rank 0 runs the study (driver, journal, report) exactly as without MPI, but
// its evaluator hands candidates to ranks 1..K-1 one at a time as they become free (a slow
// candidate holds up nobody); each worker rank runs as many candidates at once as it has
// threads. Candidates are deterministic and the journal is in canonical order, so the study's
// results are those of the OpenMP backend, bit for bit.
//
// A worker that gives no answer within the timeout is declared lost: rank 0 says so on stderr,
// sends it nothing more and runs its candidates on the others (a candidate lost twice comes
// back "lost: ..." and is not journaled, so a resumed study runs it). Whether the other ranks
// survive a rank's death is the launcher's choice (Open MPI: `mpirun --enable-recovery`);
// without it the job ends and the study resumes from the journal.
//
// Built without MPI (AGGFIT_WITH_MPI off), no process is ever an MPI rank and this is inert.
// mpi.h stays in the implementation.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "calibrate/core/evaluator.hpp"

namespace aggfit::mpi {

// Whether this build has the MPI backend.
bool built_with_mpi();

// One per process, in main(): initializes MPI when an MPI launcher started the process
// (Open MPI, PMI or PMIx in the environment) and finalizes it at the end; rank 0 first
// releases the workers, whatever way the command ended.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

// Under an MPI launcher with more than one rank.
bool active();
int rank();  // 0 without MPI
int size();  // 1 without MPI
inline bool is_worker() { return active() && rank() > 0; }

struct Options {
  // Seconds without an answer after which a worker is declared lost; 0: automatic (20 times
  // the slowest candidate so far, at least 60 s; an hour before any candidate finished).
  double worker_timeout = 0;
};

// Rank 0 of an active session: the factory of the evaluator over the worker ranks (it waits for
// every worker to report in). Otherwise empty: the study keeps its OpenMP default.
EvaluatorFactory backend(const Options& options);

// What a worker serves: the study built from the same command line as rank 0's. `owner` keeps
// whatever owns `objective` alive.
struct WorkerStudy {
  std::shared_ptr<const void> owner;
  const Objective* objective = nullptr;
  int threads = 1;  // candidates at once on this rank
};

// A worker rank's whole command: builds the study (an exception is reported to rank 0, which
// leaves this rank out), then runs the candidates rank 0 sends until it is released.
// Returns the exit code (0).
int serve(const std::function<WorkerStudy()>& build);

}  // namespace aggfit::mpi
