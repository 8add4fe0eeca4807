// The clean stop of long runs (calibrate, sweep, indent): while a StopSignals guard lives, SIGINT,
// SIGTERM and SIGUSR1 (which mpirun forwards while it ends every rank on the other two;
// docs/cluster.md) set the process's stop flag, and the study finishes with the best so far.
#pragma once

#include <atomic>

namespace aggfit::cli {

class StopSignals {
 public:
  // The flag the handlers set; hand it to the study before the guard exists.
  static std::atomic<bool>* flag();
  StopSignals();   // clears the flag and installs the handlers
  ~StopSignals();  // restores the previous handlers
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  using Handler = void (*)(int);
  Handler old_int_, old_term_, old_usr1_;
};

}  // namespace aggfit::cli
