// Progress of long work on stderr, for people and for batch logs: on a terminal one line,
// rewritten at most every 0.5 s after the first 2 s and cut to the terminal's width (80
// columns when it says nothing); otherwise (a Slurm log, a pipe) a plain line every 10 s
// after the first 10. Both say the share done, the count, the time left and `extra`.
// Library code reports progress through callbacks; only the CLI prints.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/protocol/indentation_recorders.hpp"

namespace aggfit::cli {

class Progress {
 public:
  // `what` labels the line ("simulate"), `total` counts units of work ("steps").
  Progress(std::string what, double total, std::string unit, bool enabled);
  ~Progress();
  // Reports `done` units. The time left is `seconds_left` when it is >= 0 (the caller knows
  // better, e.g. an unloading that ends with the force), else from the rate so far.
  void update(double done, const std::string& extra = "", double seconds_left = -1.0);
  // Clears the terminal line.
  void finish();
  // A new total, when the work turns out larger than planned (a driver's Jacobian stencils,
  // one-seed runs of adaptive seeds): the line never shows more done than its total.
  void set_total(double total) { total_ = total; }

  // Where progress goes instead of stderr when set (the Python module's callbacks):
  // sink(what, done, total, extra), at most every 0.5 s, from the thread that reports.
  // Process-wide; an empty function restores stderr.
  using Sink = std::function<void(const std::string& what, double done, double total,
                                  const std::string& extra)>;
  static void set_sink(Sink sink);

  // The line update() prints (without "\r" or newline), at most `width` characters.
  static std::string line(const std::string& what, double done, double total,
                          const std::string& unit, double seconds_left, const std::string& extra,
                          std::size_t width);

 private:
  std::string what_, unit_;
  double total_;
  bool enabled_, terminal_;
  bool shown_ = false;
  std::size_t width_ = 80, last_length_ = 0;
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

// The time an indentation has left, from its record so far (docs/decisions.md 64). The
// loading goes to h_max at the rate of punch travel seen so far (holds included); the
// unloading ends where the punch force does, not at h = 0: while loading it is estimated as
// h_max F / (S h) at the loading's tangent stiffness S (the share of h an elastic recovery
// at that stiffness gives back, 2/3 for Hertz, taken to hold at h_max), and once unloading
// as 1.25 F over the rate the force has fallen at in the last third of the unloading's wall
// time (a power law F ~ u^1.25 in the travel left).
class IndentationEta {
 public:
  // `h_max` in the units of the series (the similarity transform's, when on).
  explicit IndentationEta(double h_max) : h_max_(h_max) {}
  // The share of the test done (loading 0..0.5, unloading 0.5..1) and the seconds left (< 0:
  // not known yet), from the record so far and the wall time `now` since any fixed start.
  std::pair<double, double> update(const std::vector<IndentationSample>& series, double now);

 private:
  double h_max_;
  bool started_ = false, unloading_ = false;
  double t0_ = 0, h0_ = 0, turn_force_ = 0;
  std::vector<std::pair<double, double>> samples_;  // wall time, punch force
};

// "45 s", "12 min", "3.2 h", "2.5 days"; "0.96 MB", "53 MB", "2.1 GB".
std::string duration_words(double seconds);
std::string memory_words(double bytes);

}  // namespace aggfit::cli
