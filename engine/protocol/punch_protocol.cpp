#include "engine/protocol/punch_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/core/errors.hpp"
#include "engine/system/system.hpp"

namespace aggfit {

PunchProtocol::PunchProtocol(const Options& o, std::size_t punch, double top_z)
    : o_(o),
      punch_(punch),
      top_z_(top_z),
      leg1_(o.start_gap + o.max_displacement),
      total_(o.start_gap + 2.0 * o.max_displacement) {}

double PunchProtocol::speed(double into_leg, double left_in_leg) const {
  const double v = o_.speed, ramp = o_.ramp;
  if (!(ramp > 0.0)) return v;
  const double start = std::sqrt((into_leg + 1e-4 * ramp) / ramp);
  const double stop = std::sqrt((std::max(left_in_leg, 0.0) + 1e-4 * ramp) / ramp);
  return v * std::min({1.0, start, stop});
}

void PunchProtocol::set_velocity(System& s) const {
  s.walls()[punch_].velocity = {0, 0, unloading_ ? vp_ : -vp_};
}

double PunchProtocol::h(const System& s) const { return top_z_ - s.walls()[punch_].point.z; }

double PunchProtocol::fraction() const { return std::min(1.0, travelled_ / total_); }

void PunchProtocol::start(System& s) {
  travelled_ = leg_start_ = 0.0;
  unloading_ = finished_ = false;
  vp_ = speed(0.0, leg1_);
  set_velocity(s);
  max_steps_ =
      static_cast<std::uint64_t>(4.0 * (total_ + 3.0 * o_.ramp) / (o_.speed * s.time_step())) +
      1000;
}

PunchEvent PunchProtocol::advance(System& s) {
  travelled_ += vp_ * s.time_step();
  const double h_now = h(s);
  if (!unloading_) {
    if (h_now >= o_.max_displacement) {  // turn round
      unloading_ = true;
      leg_start_ = travelled_;
      vp_ = speed(0.0, o_.max_displacement);
      set_velocity(s);
      return PunchEvent::kTurned;
    }
  } else if (s.walls()[punch_].force.z <= 0.0 || h_now <= 0.0) {
    finished_ = true;
    return PunchEvent::kFinished;
  }
  vp_ = unloading_ ? speed(travelled_ - leg_start_, o_.max_displacement)
                   : speed(travelled_, leg1_ - travelled_);
  set_velocity(s);
  if (s.step_count() > max_steps_)
    throw SimulationDiverged("indentation did not finish within " + std::to_string(max_steps_) +
                             " steps");
  return PunchEvent::kMoving;
}

}  // namespace aggfit
