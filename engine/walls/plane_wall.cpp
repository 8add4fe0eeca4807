#include "engine/walls/plane_wall.hpp"

namespace aggfit {

Vec3 WallMotion::next_velocity(double dt) {
  if (travel_ <= 0.0) return velocity_;
  const double speed = norm(velocity_);
  if (leg_ == 2 || speed == 0.0) return {};
  // The last step of a leg is shortened by scaling its velocity so the wall lands on the mark.
  const double step = speed * dt;
  const double left = travel_ - travelled_;
  const double scale = step <= left ? 1.0 : left / step;
  travelled_ += scale * step;
  const Vec3 v = (leg_ == 0 ? velocity_ : -velocity_) * scale;
  if (travelled_ >= travel_) {
    travelled_ = 0.0;
    leg_ = (leg_ == 0 && reverse_) ? 1 : 2;
  }
  return v;
}

}  // namespace aggfit
