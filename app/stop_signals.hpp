// The clean stop of long runs: while a StopSignals guard lives, SIGINT, SIGTERM and SIGUSR1
// (which mpirun forwards while it ends every rank on the other two; docs/cluster.md) set the
// process's stop flag. Studies (calibrate, sweep) finish with the best so far and their
// journal; indent keeps its record so far in run.partial.h5; simulate, generate, synthesize
// and the speed study stop at their next progress report with StopRequested, which main()
// prints in one line before exit code 130 (their outputs appear only when a run completes,
// so nothing is half-written).
//
// A study's guard is made `kTwoStage`: the first signal lets the running indentations finish
// (their results are journaled), which on a paper-size aggregate can take many minutes, and
// says so on stderr; a second one sets the abandon flag, and they are given up within a few
// hundred steps (not journaled: a resume runs them again).
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace aggfit::cli {

class StopSignals {
 public:
  enum Mode { kOneStage, kTwoStage };
  // The flags the handlers set; hand them to the study before the guard exists.
  static std::atomic<bool>* flag();
  static std::atomic<bool>* abandon_flag();  // the second signal of a kTwoStage guard
  // Clears the flags and installs the handlers.
  explicit StopSignals(Mode mode = kOneStage);
  ~StopSignals();  // restores the previous handlers
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  using Handler = void (*)(int);
  Handler old_int_, old_term_, old_usr1_;
};

class StopRequested : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A study's (calibrate, sweep) guard: kTwoStage without MPI; kOneStage under mpirun, where the
// worker ranks run the indentations and mpirun ends the ranks on its own signals
// (docs/cluster.md), so a second signal here could abandon nothing.
StopSignals::Mode study_stop_mode();

// Whether a stop signal has come since the guard was made.
inline bool stop_signalled() { return StopSignals::flag()->load(); }

}  // namespace aggfit::cli
