#include "engine/protocol/indentation_recorders.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/system/system.hpp"

namespace aggfit {

void CurveRecorder::record(const System& s, const PunchProtocol& punch, bool unloading,
                           HoldMark hold) {
  const PlaneWall& punch_wall = s.walls()[punch.punch()];
  IndentationSample x;
  x.time = s.time() - time0_;
  x.h = punch.h(s);
  x.punch_force = punch_wall.force.z;
  x.substrate_force = -s.walls()[substrate_].force.z;
  x.intact_bonds = static_cast<std::int64_t>(s.bonds().intact_count());
  x.broken_bonds = static_cast<std::int64_t>(s.bonds().size() - s.bonds().intact_count());
  x.kinetic_energy = s.kinetic_energy();
  x.work = punch_wall.work;
  const Vec3 centre = s.mass_centre();
  if (series_.empty()) centre0_ = centre;
  x.drift = std::hypot(centre.x - centre0_.x, centre.y - centre0_.y);
  x.unloading = unloading;
  x.hold = hold;
  series_.push_back(x);
  last_record_ = punch.travelled();
}

void CurveRecorder::observe(const System& s, const PunchProtocol& punch, PunchEvent event) {
  switch (event) {
    case PunchEvent::kTurned:
      record(s, punch, false);  // the peak belongs to the loading branch
      return;
    case PunchEvent::kFinished:
      record(s, punch, true);
      return;
    case PunchEvent::kHoldBegan:
      record(s, punch, punch.unloading(), HoldMark::kBegan);
      return;
    case PunchEvent::kHoldEnded:
      record(s, punch, punch.unloading(), HoldMark::kEnded);
      return;
    case PunchEvent::kHolding:
      return;
    case PunchEvent::kMoving:
      if (punch.travelled() - last_record_ >= interval_) record(s, punch, punch.unloading());
      return;
  }
}

Snapshotter::Snapshotter(std::vector<double> marks, double max_displacement,
                         std::vector<Snapshot>& out)
    : marks_(std::move(marks)), max_displacement_(max_displacement), snapshots_(out) {
  std::sort(marks_.begin(), marks_.end());
}

void Snapshotter::take(const System& s, const PunchProtocol& punch, const std::string& label) {
  snapshots_.push_back(take_snapshot(s, label, punch.h(s), {0, 0, 0}));
}

void Snapshotter::observe(const System& s, const PunchProtocol& punch, PunchEvent event) {
  const bool loading_step =
      event == PunchEvent::kTurned ||
      ((event == PunchEvent::kMoving || event == PunchEvent::kHoldEnded) && !punch.unloading());
  if (!loading_step) return;
  const double h = punch.h(s);
  while (next_ < marks_.size() && h >= marks_[next_]) {
    char label[32];
    std::snprintf(label, sizeof label, "h=%.3f", marks_[next_] / max_displacement_);
    take(s, punch, label);
    ++next_;
  }
  if (event == PunchEvent::kTurned) take(s, punch, "max");
}

}  // namespace aggfit
