// The flat-punch protocol as an updater (MODEL.md §9, §6a): between steps it sets the punch
// wall's velocity along the load axis from the trapezoidal speed profile, holds the punch while
// the aggregate is out of equilibrium (equilibrium-controlled loading), turns at h_max and says
// when the test is over (unloading until the punch has let go: no force on it, every particle
// beyond the cohesion range; or h <= 0). It owns the speed profile, the holds, the travel and
// the phase; analyzers (CurveRecorder, Snapshotter) observe the events it reports.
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
  kHoldBegan,   // the kinetic energy passed its limit: the punch stands still from now on
  kHolding,     // a step of a hold
  kHoldEnded,   // the hold is over (relaxed, or timed out: see unrelaxed_holds()); moving on
};

class PunchProtocol {
 public:
  struct Options {
    double speed = 0;             // v, m/s, > 0
    double max_displacement = 0;  // h_max, m, > 0
    double ramp = 0;              // travel over which the speed ramps up or down, m (0 = none)
    double start_gap = 0;         // punch face above the aggregate's top at the start, m
    // Equilibrium control (MODEL.md §6a, docs/decisions.md 43 and 47): the punch holds when
    // the kinetic energy exceeds max(kinetic_limit x punch work so far, kinetic_floor x 1/2 M
    // v^2, v the governed speed where the inertial governor rules) and moves on (from rest,
    // with the ramp) once it is below resume_fraction of that limit; a hold longer than
    // max_hold ends unrelaxed and is counted. The floor (the aggregate moving as a whole at
    // the punch's speed, M its mass) keeps the first touch, when the work is still nearly
    // zero, from counting as an event. kinetic_limit = 0: no holds.
    double kinetic_limit = 0;
    double kinetic_floor = 0;      // >= 0, in units of 1/2 M v^2
    double resume_fraction = 0.1;  // (0, 1]
    double max_hold = 0;           // s, > 0 when kinetic_limit > 0
    // Local damping alpha while the punch holds (docs/decisions.md 48): a hold is a relaxation
    // at fixed punch position, and a stronger damping only shortens it. < 0: the test's own
    // damping.local throughout.
    double hold_damping = -1;
    // Global viscous drag c (1/s) while the punch holds, on top of the test's: it damps the
    // slow modes (the aggregate rocking on its few substrate contacts) that local damping,
    // which takes a fixed share per cycle, leaves for microseconds. 0: none.
    double hold_drag = 0;
    // Inertial-number governor (docs/decisions.md 52). A broken aggregate flows under the
    // punch, and a granular flow is quasi-static (rate independent) only while its inertial
    // number I = (v / L) d sqrt(rho / P) is small (GDR MiDi 2004: below about 1e-3), with L the
    // aggregate's height, d the mean particle diameter, rho their density and P the punch force
    // over the aggregate's section pi L^2 / 4. On the loading leg after first contact the
    // speed is held to I <= inertial_limit, never below inertial_min_speed x speed.
    // 0: off (the speed profile alone).
    double inertial_limit = 0;
    double inertial_min_speed = 0.125;  // (0, 1]
    // The turn and the elastic recovery in equilibrium (docs/decisions.md 53). E_el is the
    // area under the unloading curve while the punch still pushes, and quasi-static the
    // aggregate is in force balance there, F_punch = F_substrate (its weight is 1e-6 of
    // them). At h_max the punch holds (a hold like the others) until the kinetic energy is
    // below the resume level and |F_punch - F_substrate| <= force_balance x F_punch; on the
    // unloading, until the punch first stops pushing, the speed share g adapts to keep the
    // imbalance (the aggregate's inertia: about its impedance times the speed) below
    // force_balance x the force at the turn: g falls while it is above, rises while it is below
    // half of it, by at most a factor e per recovery_response, within [recovery_min_speed, 1].
    // The pull-off after it runs at the profile's speed. 0: neither.
    double force_balance = 0;
    double recovery_min_speed = 0.01;  // (0, 1]
    double recovery_response = 10e-9;  // s, > 0
  };

  // `punch` and `substrate` are the walls' indices in `s`; `top_z` the aggregate's top (h =
  // top_z - punch z).
  PunchProtocol(const Options& o, std::size_t punch, std::size_t substrate, double top_z);

  // Sets the punch's first velocity; `s` must be initialized (the step limit uses its dt).
  void start(System& s);
  // After each step of `s`: advances the travel and sets the velocity of the next step.
  // Throws SimulationDiverged when the test runs far beyond its planned number of steps.
  PunchEvent advance(System& s);

  double h(const System& s) const;  // m, punch displacement since first contact (< 0 before)
  bool unloading() const { return unloading_; }
  bool finished() const { return finished_; }
  bool holding() const { return holding_; }
  bool turn_held() const { return turn_held_; }    // the punch relaxed at h_max (force_balance)
  double travelled() const { return travelled_; }  // m, punch travel so far
  double fraction() const;                         // of the protocol's whole travel, in [0, 1]
  std::size_t punch() const { return punch_; }
  // Holds so far, those that ended by max_hold instead of relaxing, and their total time, s.
  std::size_t holds() const { return holds_; }
  std::size_t unrelaxed_holds() const { return unrelaxed_; }
  double hold_time() const { return hold_time_; }
  // The least number of steps the test takes (the loading leg at full speed; holds, the
  // governor, the recovery's slower legs and the unloading add to it), set by start().
  std::uint64_t planned_steps() const { return planned_steps_; }
  // The punch speed of the coming step, m/s, and the inertial number of the flow it drives
  // now (the definition above; 0 with no push on the punch or standing still).
  double current_speed() const { return vp_; }
  double inertial_number(const System& s) const;

 private:
  // The speed `into_leg` into the leg with `left_in_leg` to go: constant acceleration from
  // (nearly) rest over `ramp` of travel, v^2 = 2 a s, full speed, and the mirror image at the
  // leg's end. A punch that hits at full speed sends a shock through the stiff bonded network.
  double speed(double into_leg, double left_in_leg) const;
  void set_velocity(System& s) const;
  bool changes_damping() const { return o_.hold_damping >= 0.0 || o_.hold_drag > 0.0; }
  // The hold logic after a step; kMoving when the punch is free to move on.
  PunchEvent control(System& s);
  // The governor's share of the speed profile's speed for a punch force f (1 when off).
  double governed(double f) const;
  // |F_punch - F_substrate|, N: the aggregate's net force along the load axis.
  double imbalance(const System& s) const;
  void begin_hold(System& s);

  Options o_;
  std::size_t punch_, substrate_;
  double top_z_;
  double leg1_;    // travel of the loading leg: start gap + h_max
  double total_;   // planned travel: start gap + 2 h_max
  double vp_ = 0;  // punch speed of the coming step
  double travelled_ = 0, leg_start_ = 0;
  double resumed_at_ = -1e300;  // travel when the punch last moved on after a hold
  double kinetic_floor_ = 0;    // 1/2 M v^2, J
  // I = inertial_per_speed_ x v / sqrt(F), F = P x section: L, d and rho of the aggregate at
  // the start.
  double inertial_per_speed_ = 0;  // d sqrt(rho section) / L, s sqrt(N) / m
  double governor_ = 1;            // governed() of the last step's punch force
  bool unloading_ = false, finished_ = false;
  bool recovering_ = false;  // unloading and the punch has pushed ever since the turn
  bool turn_holding_ = false, turn_held_ = false;  // the hold at h_max: on, over
  double turn_force_ = 0;                          // punch force when it turned, N
  double recovery_share_ = 1;                      // the recovery's speed share g
  double recovery_rate_ = 1;             // g's largest change in a step, e^(dt / recovery_response)
  bool holding_ = false, armed_ = true;  // armed: a new hold may begin
  double hold_began_ = 0;                // s
  double moving_local_ = 0, moving_global_ = 0;  // the test's damping, restored after a hold
  std::size_t holds_ = 0, unrelaxed_ = 0;
  double hold_time_ = 0;
  std::uint64_t moving_steps_ = 0, max_steps_ = 0, planned_steps_ = 0;
};

}  // namespace aggfit
