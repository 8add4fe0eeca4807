// The flat-punch protocol as an updater (MODEL.md §9): between steps it sets the punch wall's
// velocity along the load axis from the trapezoidal speed profile, turns at h_max and says when
// the test is over (unloading until the punch force is <= 0 or h <= 0). It owns the speed
// profile, the travel and the phase; analyzers (CurveRecorder, Snapshotter) observe the events
// it reports. Holds (Step 10) belong here too.
#pragma once

#include <cstddef>
#include <cstdint>

namespace aggfit {

class System;

// What the protocol did in a step.
enum class PunchEvent : std::uint8_t {
  kMoving = 0,  // loading or unloading, nothing else happened
  kTurned,      // reached h_max this step: the punch now moves back up
  kFinished,    // the unloading ended: the test is over
};

class PunchProtocol {
 public:
  struct Options {
    double speed = 0;             // v, m/s, > 0
    double max_displacement = 0;  // h_max, m, > 0
    double ramp = 0;              // travel over which the speed ramps up or down, m (0 = none)
    double start_gap = 0;         // punch face above the aggregate's top at the start, m
  };

  // `punch` is the punch wall's index in `s`; `top_z` the aggregate's top (h = top_z - punch z).
  PunchProtocol(const Options& o, std::size_t punch, double top_z);

  // Sets the punch's first velocity; `s` must be initialized (the step limit uses its dt).
  void start(System& s);
  // After each step of `s`: advances the travel and sets the velocity of the next step.
  // Throws SimulationDiverged when the test runs far beyond its planned number of steps.
  PunchEvent advance(System& s);

  double h(const System& s) const;  // m, punch displacement since first contact (< 0 before)
  bool unloading() const { return unloading_; }
  bool finished() const { return finished_; }
  double travelled() const { return travelled_; }  // m, punch travel so far
  double fraction() const;                         // of the protocol's whole travel, in [0, 1]
  std::size_t punch() const { return punch_; }

 private:
  // The speed `into_leg` into the leg with `left_in_leg` to go: constant acceleration from
  // (nearly) rest over `ramp` of travel, v^2 = 2 a s, full speed, and the mirror image at the
  // leg's end. A punch that hits at full speed sends a shock through the stiff bonded network.
  double speed(double into_leg, double left_in_leg) const;
  void set_velocity(System& s) const;

  Options o_;
  std::size_t punch_;
  double top_z_;
  double leg1_;    // travel of the loading leg: start gap + h_max
  double total_;   // planned travel: start gap + 2 h_max
  double vp_ = 0;  // punch speed of the coming step
  double travelled_ = 0, leg_start_ = 0;
  bool unloading_ = false, finished_ = false;
  std::uint64_t max_steps_ = 0;
};

}  // namespace aggfit
