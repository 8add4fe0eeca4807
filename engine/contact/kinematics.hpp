// Builds the PairKinematics of a particle pair or a particle–wall pair from particle state,
// with the lever arm to the contact point R_i' = R_i - delta/2 (MODEL.md §2). Inline: it runs
// in the pair loop.
#pragma once

#include <cmath>

#include "engine/contact/pair.hpp"
#include "engine/particles/particles.hpp"
#include "engine/walls/plane_wall.hpp"

namespace aggfit {

// Kinematics of pair (i, j) at centre distance d > 0 with unit normal n from i to j, without
// the effective radius and mass (two divisions a bond does not need unless it is damped:
// `with_mass`).
inline PairKinematics bond_kinematics(const Particles& p, std::size_t i, std::size_t j,
                                      const Vec3& n, double d, double dt, bool with_mass) {
  PairKinematics k;
  const double ri = p.radius[i], rj = p.radius[j];
  k.n = n;
  k.distance = d;
  k.overlap = ri + rj - d;
  k.arm_i = ri - 0.5 * k.overlap;
  k.arm_j = rj - 0.5 * k.overlap;
  // v_cj - v_ci = v_j + w_j x (-R_j' n) - v_i - w_i x (R_i' n), with one cross product.
  k.v_rel = (p.velocity[j] - p.velocity[i]) - cross(k.arm_j * p.omega[j] + k.arm_i * p.omega[i], n);
  k.omega_i = p.omega[i];
  k.omega_j = p.omega[j];
  if (with_mass) k.m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
  k.dt = dt;
  return k;
}

// Full kinematics of a contact pair: adds R*, m* and the inertias for rolling resistance.
inline PairKinematics particle_pair_kinematics(const Particles& p, std::size_t i, std::size_t j,
                                               const Vec3& n, double d, double dt) {
  PairKinematics k = bond_kinematics(p, i, j, n, d, dt, true);
  k.r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
  k.inertia_i = p.inertia[i];
  k.inertia_j = p.inertia[j];
  return k;
}

// Particle i against a wall at signed distance d (< R_i when touching). The wall is "j".
inline PairKinematics wall_pair_kinematics(const Particles& p, std::size_t i, const PlaneWall& w,
                                           double d, double dt) {
  PairKinematics k;
  const double ri = p.radius[i];
  k.n = -w.normal;
  k.distance = d;
  k.overlap = ri - d;
  k.arm_i = ri - 0.5 * k.overlap;
  k.arm_j = 0.0;
  const Vec3 vci = p.velocity[i] + cross(p.omega[i], k.arm_i * k.n);
  k.v_rel = w.velocity - vci;
  k.omega_i = p.omega[i];
  k.r_eff = ri;
  k.m_eff = p.mass[i];
  k.inertia_i = p.inertia[i];
  k.inertia_j = 0.0;
  k.dt = dt;
  return k;
}

}  // namespace aggfit
