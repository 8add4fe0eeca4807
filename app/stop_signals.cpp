#include "app/stop_signals.hpp"

#include <unistd.h>

#include <csignal>
#include <cstring>

#include "calibrate/mpi/cluster.hpp"

namespace aggfit::cli {
namespace {

std::atomic<bool> g_stop{false}, g_abandon{false}, g_two_stage{false};

// Only async-signal-safe work here: atomics and write(2).
void say(const char* text) {
  const ssize_t n = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)n;  // nothing to do if stderr is gone
}

extern "C" void on_stop_signal(int) {
  if (!g_two_stage.load()) {
    g_stop.store(true);
  } else if (!g_stop.exchange(true)) {
    say("\naggfit: stopping once the running indentations finish (they are journaled); "
        "signal again to abandon them\n");
  } else if (!g_abandon.exchange(true)) {
    say("\naggfit: abandoning the running indentations (a resume runs them again)\n");
  }
}

}  // namespace

std::atomic<bool>* StopSignals::flag() { return &g_stop; }
StopSignals::Mode study_stop_mode() {
  return mpi::size() > 1 ? StopSignals::kOneStage : StopSignals::kTwoStage;
}
std::atomic<bool>* StopSignals::abandon_flag() { return &g_abandon; }

StopSignals::StopSignals(Mode mode) {
  g_stop.store(false);
  g_abandon.store(false);
  g_two_stage.store(mode == kTwoStage);
  old_int_ = std::signal(SIGINT, on_stop_signal);
  old_term_ = std::signal(SIGTERM, on_stop_signal);
  old_usr1_ = std::signal(SIGUSR1, on_stop_signal);
}

StopSignals::~StopSignals() {
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
  std::signal(SIGUSR1, old_usr1_);
  g_two_stage.store(false);
}

}  // namespace aggfit::cli
