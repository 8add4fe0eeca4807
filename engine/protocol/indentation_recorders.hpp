// The indentation's analyzers: they observe the system after each step and the events of the
// PunchProtocol, and change nothing. CurveRecorder samples the force–displacement curve every
// `record_interval` of punch travel, whenever the punch force has moved by `record_force_step`
// of its largest value so far or changed sign (a drop, the steep start of the unloading, the
// loss of contact: docs/decisions.md 51), and at the turn, the end and both ends of every hold;
// Snapshotter takes the
// particle snapshots of MODEL.md §10 at given displacements of the loading branch and at h_max.
// The energy ledger is the system's own analyzer (System::energy_ledger).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/analysis/force_analysis.hpp"
#include "engine/core/vec3.hpp"
#include "engine/protocol/punch_protocol.hpp"

namespace aggfit {

class System;

// Where a sample stands relative to the protocol's holds (MODEL.md §6a).
enum class HoldMark : std::uint8_t {
  kNone = 0,   // the punch was moving
  kBegan = 1,  // a hold began: the aggregate out of equilibrium (not part of the branches)
  kEnded = 2,  // a hold ended: the relaxed state at that displacement
};

struct IndentationSample {
  double time = 0;             // s since the test began (after the equilibrated start)
  double h = 0;                // m, punch displacement since first contact (< 0 before)
  double punch_force = 0;      // N, the aggregate's push on the punch
  double substrate_force = 0;  // N, its push on the substrate
  std::int64_t intact_bonds = 0, broken_bonds = 0;
  double kinetic_energy = 0;  // J
  double work = 0;            // J, done by the punch on the particles
  double drift = 0;  // m, lateral distance of the mass centre from where it was at the start
  // The punch's speed from this sample on (m/s) and the inertial number of the flow it drives
  // (PunchProtocol::inertial_number).
  double punch_speed = 0, inertial_number = 0;
  bool unloading = false;
  HoldMark hold = HoldMark::kNone;
};

class CurveRecorder {
 public:
  // `substrate`: the substrate wall's index; `interval`: punch travel between samples, m;
  // `force_step`: a sample also when the punch force has moved by this fraction of its largest
  // magnitude on the loading branch (of the force at the turn while the unloading punch is
  // still pushed back), or changed sign, since the last sample (0: never; not within
  // interval / 100 of punch travel of the last sample, which bounds the count; not before
  // first contact);
  // `time0`: the system's time at the start of the test, s; samples are appended to `out`.
  CurveRecorder(std::size_t substrate, double interval, double force_step, double time0,
                std::vector<IndentationSample>& out)
      : substrate_(substrate),
        interval_(interval),
        force_step_(force_step),
        time0_(time0),
        series_(out) {}

  // Records one sample now (the start of the test).
  void record(const System& s, const PunchProtocol& punch, bool unloading,
              HoldMark hold = HoldMark::kNone);
  // After a step: a sample at the turn (still on the loading branch), at the end, whenever
  // the punch has travelled `interval` since the last one, and where the force moved (above).
  void observe(const System& s, const PunchProtocol& punch, PunchEvent event);

 private:
  std::size_t substrate_;
  double interval_;
  double force_step_;
  double time0_;
  double last_record_ = 0.0;  // punch travel at the last sample, m
  double last_force_ = 0.0;   // punch force at the last sample, N
  double peak_force_ = 0.0;   // largest |punch force| on the loading branch so far, N
  double turn_force_ = 0.0;   // punch force at the turn, N
  Vec3 centre0_;              // mass centre at the first sample, m
  std::vector<IndentationSample>& series_;

  bool force_moved(double f, bool unloading) const;  // the force trigger, for a force f now
};

class Snapshotter {
 public:
  // Snapshots at displacements `marks` (m) of the loading branch, labelled by h / h_max,
  // appended to `out`.
  Snapshotter(std::vector<double> marks, double max_displacement, std::vector<Snapshot>& out);

  void take(const System& s, const PunchProtocol& punch, const std::string& label);
  // After a step: marks the loading branch has passed, and "max" at the turn.
  void observe(const System& s, const PunchProtocol& punch, PunchEvent event);

 private:
  std::vector<double> marks_;  // sorted
  double max_displacement_;
  std::size_t next_ = 0;
  std::vector<Snapshot>& snapshots_;
};

}  // namespace aggfit
