#include "engine/protocol/run_status.hpp"

namespace aggfit {

const char* RunStatusToString(RunStatus s) {
  switch (s) {
    case RunStatus::kNotRun:
      return "not run";
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kCancelled:
      return "cancelled";
    case RunStatus::kLost:
      return "lost";
  }
  return "?";
}

bool StringToRunStatus(std::string_view name, RunStatus* s) {
  for (RunStatus c : {RunStatus::kNotRun, RunStatus::kOk, RunStatus::kFailed, RunStatus::kCancelled,
                      RunStatus::kLost}) {
    if (name == RunStatusToString(c)) {
      *s = c;
      return true;
    }
  }
  return false;
}

std::string status_text(RunStatus s, const std::string& reason) {
  std::string out = RunStatusToString(s);
  if (!reason.empty()) out += ": " + reason;
  return out;
}

RunStatus parse_status_text(std::string_view text, std::string* reason) {
  const std::size_t colon = text.find(": ");
  RunStatus s;
  if (StringToRunStatus(text.substr(0, colon), &s)) {
    *reason = colon == std::string_view::npos ? "" : std::string(text.substr(colon + 2));
    return s;
  }
  *reason = std::string(text);
  return RunStatus::kFailed;
}

}  // namespace aggfit
