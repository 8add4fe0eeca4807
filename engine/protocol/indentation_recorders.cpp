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
  x.punch_speed = punch.current_speed();
  x.inertial_number = punch.inertial_number(s);
  x.unloading = unloading;
  x.hold = hold;
  series_.push_back(x);
  last_record_ = punch.travelled();
  last_force_ = x.punch_force;
  if (!unloading) peak_force_ = std::max(peak_force_, std::fabs(x.punch_force));
}

bool CurveRecorder::force_moved(double f, bool unloading) const {
  if (force_step_ <= 0.0 || f == last_force_) return false;
  if ((f > 0.0 && last_force_ < 0.0) || (f < 0.0 && last_force_ > 0.0)) return true;
  // The step's scale: the loading's largest force, except while the unloading punch is pushed
  // back, where it is the force at the turn (after a collapse that can be a small fraction of
  // F_max, and its recovery a fraction of a nanometre: the whole of E_el).
  const bool recovering = unloading && (f > 0.0 || last_force_ > 0.0) && turn_force_ > 0.0;
  const double scale = recovering ? turn_force_ : peak_force_;  // the turn is a loading sample
  return std::fabs(f - last_force_) >= force_step_ * scale;
}

void CurveRecorder::observe(const System& s, const PunchProtocol& punch, PunchEvent event) {
  switch (event) {
    case PunchEvent::kTurned:
      // The peak belongs to the loading branch; after a hold at h_max it ends that hold.
      record(s, punch, false, punch.turn_held() ? HoldMark::kEnded : HoldMark::kNone);
      turn_force_ = last_force_;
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
    case PunchEvent::kMoving: {
      const double travel = punch.travelled() - last_record_;
      const double f = s.walls()[punch.punch()].force.z;
      if (!punch.unloading()) peak_force_ = std::max(peak_force_, std::fabs(f));
      // Force triggers from first contact on (before it the force is the punch's vdW pull on
      // an aggregate it does not touch, and not part of either branch).
      if (travel >= interval_ ||
          (travel >= 0.01 * interval_ && punch.h(s) > 0.0 && force_moved(f, punch.unloading())))
        record(s, punch, punch.unloading());
      return;
    }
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
