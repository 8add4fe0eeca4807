// How a simulated run ended, with a stable name for configs, journals and reports (Ceres
// ...ToString / StringTo...). A failed run is a status, not a crash.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace aggfit {

enum class RunStatus : std::uint8_t {
  kNotRun = 0,  // not run yet
  kOk,          // finished
  kFailed,      // the simulation or its analysis failed (the reason says why)
  kCancelled,   // stopped before it ran (Ctrl-C, SIGUSR1)
  kLost,        // its MPI worker was lost (the reason says which)
};

// "not run", "ok", "failed", "cancelled", "lost".
const char* RunStatusToString(RunStatus s);
// False when `name` is none of those.
bool StringToRunStatus(std::string_view name, RunStatus* s);

// A status with its reason as one text: "ok", "failed: <reason>", "lost: <reason>" (journals,
// summaries, logs), and back. Text that names no status reads as failed with the text as reason.
std::string status_text(RunStatus s, const std::string& reason);
RunStatus parse_status_text(std::string_view text, std::string* reason);

}  // namespace aggfit
