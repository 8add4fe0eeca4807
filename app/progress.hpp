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

// One line on stderr, once, before a long run gets far: what it will take at the rate this
// machine shows in its first seconds. Unlike Progress it prints whatever stderr is (a Slurm
// log, a pipe): a run of hours is announced, not discovered (--no-progress silences it).
class LongRunNotice {
 public:
  // Announces runs whose estimate exceeds `threshold` seconds; clears `progress`'s line first.
  LongRunNotice(std::string what, bool enabled, Progress* progress = nullptr,
                double threshold = 60.0);
  // `done` of `planned` steps (planned: at least), `particles` in the system. Measures the
  // rate from the first call on; after 2 s of it, prints once if planned steps at that rate
  // take longer than the threshold.
  void observe(double done, double planned, std::size_t particles, const std::string& note = "");
  bool printed() const { return printed_; }

 private:
  std::string what_;
  bool enabled_;
  Progress* progress_;
  double threshold_;
  bool started_ = false, printed_ = false;
  double done0_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// "45 s", "12 min", "3.2 h", "2.5 days"; "0.96 MB", "53 MB", "2.1 GB".
std::string duration_words(double seconds);
std::string memory_words(double bytes);

}  // namespace aggfit::cli
