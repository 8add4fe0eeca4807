// Terminal progress for long work: percent, rate and time left on one rewritten stderr line,
// shown only once a task has run for a couple of seconds. Library code reports progress
// through callbacks; only the CLI prints.
#pragma once

#include <chrono>
#include <string>

namespace aggfit::cli {

class Progress {
 public:
  // `what` labels the line ("simulate"), `total` counts units of work ("steps").
  Progress(std::string what, double total, std::string unit, bool enabled);
  ~Progress();
  // Reports `done` units; prints at most every 0.5 s, after the first 2 s.
  void update(double done, const std::string& extra = "");
  // Clears the line.
  void finish();

 private:
  std::string what_, unit_;
  double total_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace aggfit::cli
