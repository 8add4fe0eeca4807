// What every pair law (contact, bond, vdW) sees and returns, in the sign convention of
// MODEL.md §2: n points from i to j, v_rel is the velocity of j's contact point relative to
// i's, and every returned force and moment is the one acting on i (j receives -force_i).
#pragma once

#include "engine/core/vec3.hpp"

namespace aggfit {

struct PairKinematics {
  Vec3 n;               // unit normal from i to j
  double distance = 0;  // centre distance d, m (walls: centre-to-plane distance)
  double overlap = 0;   // delta_n = R_i + R_j - d, m (walls: R_i - d)
  double arm_i = 0;     // R_i' = R_i - delta_n / 2, lever arm from i's centre to the contact point
  double arm_j = 0;     // R_j' (walls: unused)
  Vec3 v_rel;           // v_cj - v_ci, m/s
  Vec3 omega_i, omega_j;  // rad/s
  double r_eff = 0;       // R* = R_i R_j / (R_i + R_j) (walls: R_i)
  double m_eff = 0;       // m* (walls: m_i)
  double inertia_i = 0;   // kg m^2, for the rolling no-reversal limit
  double inertia_j = 0;   // 0 for a wall: it takes no torque
  double dt = 0;          // s
};

struct PairLoad {
  Vec3 force_i;               // N, on i; j gets -force_i
  Vec3 torque_i;              // N m, about i's centre
  Vec3 torque_j;              // N m, about j's centre
  double normal_elastic = 0;  // |F_n^c|, the Hertz spring force magnitude, N
  // Energy the pair dissipated in this step (MODEL.md §6 budget), J, each >= 0: viscous damping
  // (contact or bond), sliding friction and rolling friction.
  double damping_loss = 0;
  double friction_loss = 0;
  double rolling_loss = 0;
};

}  // namespace aggfit
