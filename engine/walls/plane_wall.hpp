// Plane walls: infinite planes with a prescribed velocity that interact with particles through
// the same contact law as particle pairs, with R -> inf and m -> inf (LAMMPS). Each wall
// accumulates the force it receives from the particles.
#pragma once

#include <cstdint>
#include <string>

#include "engine/core/vec3.hpp"

namespace aggfit {

struct PlaneWall {
  std::string name;
  Vec3 point;                  // a point on the plane, m
  Vec3 normal{0, 0, 1};        // unit normal pointing into the particles' side
  Vec3 velocity;               // m/s; set by updaters, applied by the integrator
  std::uint16_t material = 0;  // index into the system's material table
  Vec3 force;                  // N, received from the particles in the last force compute
  double work = 0;             // J, done on the particles so far (trapezoidal in time)

  // Signed distance of x from the plane (positive on the particles' side).
  double distance(const Vec3& x) const { return dot(x - point, normal); }
};

// Moves a wall at a constant velocity until it has travelled `travel` (0: without limit);
// with `reverse`, it then goes back at the opposite velocity to its start and stops there.
class WallMotion {
 public:
  WallMotion(std::size_t wall, Vec3 velocity, double travel, bool reverse)
      : wall_(wall), velocity_(velocity), travel_(travel), reverse_(reverse) {}

  std::size_t wall() const { return wall_; }
  // Velocity for the step about to be taken, advancing the schedule by dt.
  Vec3 next_velocity(double dt);

 private:
  std::size_t wall_;
  Vec3 velocity_;
  double travel_;
  bool reverse_;
  double travelled_ = 0.0;  // along the current leg, m
  int leg_ = 0;             // 0 outbound, 1 return, 2 done
};

}  // namespace aggfit
