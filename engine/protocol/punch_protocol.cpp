#include "engine/protocol/punch_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "engine/core/checked.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/format.hpp"
#include "engine/system/system.hpp"

namespace aggfit {

PunchProtocol::PunchProtocol(const Options& o, std::size_t punch, std::size_t substrate,
                             double top_z)
    : o_(o),
      punch_(punch),
      substrate_(substrate),
      top_z_(top_z),
      leg1_(o.start_gap + o.max_displacement),
      total_(o.start_gap + 2.0 * o.max_displacement) {}

double PunchProtocol::speed(double into_leg, double left_in_leg) const {
  const double v = o_.speed, ramp = o_.ramp;
  if (!(ramp > 0.0)) return v;
  const double start = std::sqrt((into_leg + 1e-4 * ramp) / ramp);
  const double stop = std::sqrt((std::max(left_in_leg, 0.0) + 1e-4 * ramp) / ramp);
  const double resume = std::sqrt((std::max(travelled_ - resumed_at_, 0.0) + 1e-4 * ramp) / ramp);
  // The governor's share and the balanced recovery's scale the profile, its ramps included: a
  // slow punch that jumped to its speed from rest would ring the aggregate (decision 53).
  const double share = unloading_ ? (recovering_ ? recovery_share_ : 1.0) : governor_;
  return v * std::min({1.0, start, stop, resume}) * share;
}

double PunchProtocol::inertial_number(const System& s) const {
  const double f = s.walls()[punch_].force.z;
  return f > 0.0 ? inertial_per_speed_ * vp_ / std::sqrt(f) : 0.0;
}

double PunchProtocol::imbalance(const System& s) const {
  // The punch's force is +z when pushed, the substrate's -z when it carries.
  return std::fabs(s.walls()[punch_].force.z + s.walls()[substrate_].force.z);
}

double PunchProtocol::governed(double f) const {
  if (!(o_.inertial_limit > 0.0) || !(inertial_per_speed_ > 0.0)) return 1.0;
  // The speed at which I = inertial_limit for this force, as a share of the profile's speed.
  const double v_limit = o_.inertial_limit * std::sqrt(std::max(f, 0.0)) / inertial_per_speed_;
  return std::clamp(v_limit / o_.speed, o_.inertial_min_speed, 1.0);
}

void PunchProtocol::set_velocity(System& s) const {
  s.walls()[punch_].velocity = {0, 0, unloading_ ? vp_ : -vp_};
}

double PunchProtocol::h(const System& s) const { return top_z_ - s.walls()[punch_].point.z; }

double PunchProtocol::fraction() const { return std::min(1.0, travelled_ / total_); }

void PunchProtocol::start(System& s) {
  travelled_ = leg_start_ = 0.0;
  resumed_at_ = -1e300;
  unloading_ = finished_ = holding_ = recovering_ = turn_holding_ = turn_held_ = false;
  turn_force_ = 0.0;
  recovery_share_ = 1.0;
  recovery_rate_ = std::exp(s.time_step() / o_.recovery_response);
  armed_ = true;
  holds_ = unrelaxed_ = 0;
  hold_time_ = 0.0;
  vp_ = speed(0.0, leg1_);
  set_velocity(s);
  double mass = 0.0;
  for (const double m : s.particles().mass) mass += m;
  kinetic_floor_ = 0.5 * mass * o_.speed * o_.speed;
  // The inertial number's scales: the aggregate's height above the substrate (z = 0), its
  // particles' mean diameter and density (mass over volume).
  double volume = 0.0, diameters = 0.0;
  for (const double r : s.particles().radius) {
    volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    diameters += 2.0 * r;
  }
  const std::size_t n = s.particles().radius.size();
  const double height = top_z_, d = n ? diameters / static_cast<double>(n) : 0.0;
  const double rho = volume > 0.0 ? mass / volume : 0.0;
  inertial_per_speed_ =
      height > 0.0 ? d * std::sqrt(rho * std::numbers::pi * height * height / 4.0) / height : 0.0;
  governor_ = 1.0;
  moving_steps_ = 0;
  // Steps of the planned travel at full speed, x 4 for the ramps and slower legs; holds are
  // bounded by max_hold each and not counted here.
  const double slowest = o_.inertial_limit > 0.0 ? o_.inertial_min_speed : 1.0;
  const double slowest_back = o_.force_balance > 0.0 ? o_.recovery_min_speed : 1.0;
  const double planned = (leg1_ / slowest + o_.max_displacement / slowest_back + 3.0 * o_.ramp) /
                         (o_.speed * s.time_step());
  max_steps_ =
      checked_count(
          4.0 * planned, kMaxSteps,
          "indentation.speed, indentation.max_displacement, indentation.ramp, time.step",
          "time steps",
          "the punch's travel over its speed, in steps of " + shortest(s.time_step()) + " s") +
      1000;
  // The least the test takes: the loading leg at full speed, its two ramps (constant
  // acceleration) at half of it; the unloading ends where the force does, often early. At
  // most the planned steps just checked, so the conversion is in range.
  planned_steps_ =
      static_cast<std::uint64_t>(std::ceil((leg1_ + 2.0 * o_.ramp) / (o_.speed * s.time_step())));
}

void PunchProtocol::begin_hold(System& s) {
  holding_ = true;
  ++holds_;
  hold_began_ = s.time();
  if (changes_damping()) {
    moving_global_ = s.options().global_damping;
    moving_local_ = s.options().local_damping;
    s.set_damping(moving_global_ + o_.hold_drag,
                  o_.hold_damping >= 0.0 ? o_.hold_damping : moving_local_);
  }
  vp_ = 0.0;
  set_velocity(s);
}

PunchEvent PunchProtocol::control(System& s) {
  if (!(o_.kinetic_limit > 0.0)) return PunchEvent::kMoving;
  const double work = s.walls()[punch_].work;
  // The floor is the aggregate moving at the punch's speed: the governed one where the
  // governor rules (decision 52), since the flow it drives moves that fast, not at v.
  const double limit =
      std::max(o_.kinetic_limit * work, o_.kinetic_floor * kinetic_floor_ * governor_ * governor_);
  const double ke = s.kinetic_energy();
  if (holding_) {
    const double held = s.time() - hold_began_;
    bool relaxed = ke < o_.resume_fraction * limit;
    if (turn_holding_)  // and in force balance
      relaxed = relaxed && imbalance(s) <= o_.force_balance * std::fabs(s.walls()[punch_].force.z);
    if (!relaxed && held < o_.max_hold) return PunchEvent::kHolding;
    holding_ = false;
    hold_time_ += held;
    if (changes_damping()) s.set_damping(moving_global_, moving_local_);
    if (turn_holding_) {
      turn_holding_ = false;
      turn_held_ = true;
    }
    if (!relaxed) {
      ++unrelaxed_;
      armed_ = false;  // no new hold until the kinetic energy has been below its limit once
    }
    resumed_at_ = travelled_;
    return PunchEvent::kHoldEnded;
  }
  if (!armed_) {
    armed_ = ke < limit;
    return PunchEvent::kMoving;
  }
  // Holds begin once the punch touches (h > 0): before that nothing it does moves particles.
  if (ke > limit && h(s) > 0.0) {
    begin_hold(s);
    return PunchEvent::kHoldBegan;
  }
  return PunchEvent::kMoving;
}

PunchEvent PunchProtocol::advance(System& s) {
  travelled_ += vp_ * s.time_step();
  const PunchEvent held = control(s);
  if (held == PunchEvent::kHoldBegan || held == PunchEvent::kHolding) return held;
  ++moving_steps_;
  const double h_now = h(s);
  const PlaneWall& punch = s.walls()[punch_];
  if (!unloading_) {
    // A free-running punch (kinetic_limit 0) holds nowhere, the turn included.
    if (h_now >= o_.max_displacement && o_.force_balance > 0.0 && o_.kinetic_limit > 0.0 &&
        !turn_held_) {
      turn_holding_ = true;  // relax at h_max before the unloading
      begin_hold(s);
      return PunchEvent::kHoldBegan;
    }
    if (h_now >= o_.max_displacement) {  // turn round
      unloading_ = true;
      recovering_ = true;
      turn_force_ = punch.force.z;
      // The recovery starts slow and speeds up while the aggregate keeps up with it.
      recovery_share_ = o_.force_balance > 0.0 ? o_.recovery_min_speed : 1.0;
      leg_start_ = travelled_;
      vp_ = speed(0.0, o_.max_displacement);
      set_velocity(s);
      return PunchEvent::kTurned;
    }
  } else if (norm2(punch.force) == 0.0 || h_now <= 0.0) {
    // Let go: after any adhesive pull-off no particle is within the punch's reach any more.
    finished_ = true;
    return PunchEvent::kFinished;
  }
  if (unloading_ && !(punch.force.z > 0.0)) recovering_ = false;
  if (recovering_ && o_.force_balance > 0.0) {
    const double target = o_.force_balance * turn_force_, off = imbalance(s);
    if (off > target)
      recovery_share_ = std::max(o_.recovery_min_speed, recovery_share_ / recovery_rate_);
    else if (off < 0.5 * target)
      recovery_share_ = std::min(1.0, recovery_share_ * recovery_rate_);
  }
  // The governor acts once the punch touches: before that nothing it does drives a flow.
  governor_ = !unloading_ && h_now > 0.0 ? governed(punch.force.z) : 1.0;
  vp_ = unloading_ ? speed(travelled_ - leg_start_, o_.max_displacement)
                   : speed(travelled_, leg1_ - travelled_);
  set_velocity(s);
  if (moving_steps_ > max_steps_)
    throw SimulationDiverged("indentation did not finish within " + std::to_string(max_steps_) +
                             " steps of punch motion");
  return held;
}

}  // namespace aggfit
