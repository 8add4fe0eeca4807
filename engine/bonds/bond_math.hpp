// The solid-bond update (MODEL.md §3) written once as a template over the number type: `double`
// for one bond, or a 4-lane vector for four bonds at a time (bond_batch.cpp). Every lane does
// exactly the operations the scalar code does, in the same order, so the batched engine and the
// scalar law give bitwise-identical results (a test checks it). See solid_bond.hpp for the
// physics and docs/solid-bond.md for the equations. Include it only where bonds are updated:
// its 4-lane type needs -Wno-psabi, and every function here is always_inline so that lanes never
// cross a call between the AVX2 kernel clone and default-target code (their ABIs differ).
#pragma once

#include <cmath>

#include "engine/bonds/solid_bond.hpp"
#include "engine/core/lanes.hpp"

namespace aggfit::bond_math {

using simd::Lanes;
using simd::root;
using simd::V3;

using Constants = BondConstants;

template <class T>
struct Kinematics {
  V3<T> n;         // unit normal i -> j
  T distance;      // d
  T arm_i, arm_j;  // R_i', R_j'
  V3<T> v_rel;     // v_cj - v_ci
  V3<T> w_i, w_j;  // spins
  T m_eff;         // m*, read only with damping
};

template <class T>
struct State {
  T length0, inv_length0, normal_force, twist;
  V3<T> shear, bend, normal_prev;
};

template <class T>
struct Out {
  V3<T> force_i, torque_i, torque_j;  // loads (valid unless the bond breaks)
  T v_n, w_n;                         // for the released energy of a bond that breaks
  V3<T> v_t, w_rel;
  T room, m2, t2w2;  // breakage pre-check inputs (see SolidBond::breaks)
  T damping_loss;    // energy the bond's dampers dissipate this step (0 without damping)
};

// Kinematics of a pair from particle data; d2 = |x_j - x_i|^2.
template <class T>
[[gnu::always_inline]] inline void kinematics(const V3<T>& dx, const V3<T>& dv, const V3<T>& w_i,
                                              const V3<T>& w_j, const T& r_i, const T& r_j,
                                              Kinematics<T>& k) {
  const T d = root(dot(dx, dx));
  k.distance = d;
  k.n = (1.0 / d) * dx;
  const T overlap = r_i + r_j - d;
  k.arm_i = r_i - 0.5 * overlap;
  k.arm_j = r_j - 0.5 * overlap;
  // v_cj - v_ci = v_j + w_j x (-R_j' n) - v_i - w_i x (R_i' n), with one cross product.
  k.v_rel = dv - cross(k.arm_j * w_j + k.arm_i * w_i, k.n);
  k.w_i = w_i;
  k.w_j = w_j;
}

// Turns a tangent vector with the pair: minimal rotation n_prev -> n (sum = n_prev + n,
// inv_1c = 1 / (1 + n_prev . n)), round-off projection, Cayley spin about n.
template <class T>
[[gnu::always_inline]] inline V3<T> turn(V3<T> v, const V3<T>& n, const V3<T>& sum, const T& inv_1c,
                                         const T& cos_s, const T& sin_s) {
  v = v - (dot(v, n) * inv_1c) * sum;  // tumble
  v = v - dot(v, n) * n;               // round-off
  return cos_s * v + sin_s * cross(n, v);
}

// The inputs of the breakage pre-check (SolidBond::clearly_intact, Eq. 12–15 without square
// roots): the room sigma_max - F_n/A left for bending, the squared bending stress m2 and 2 x the
// sum of the squared shear and twist stresses t2w2.
template <class T>
[[gnu::always_inline]] inline void precheck(const Constants& c, const State<T>& s, T& room, T& m2,
                                            T& t2w2) {
  room = c.sigma_max - s.normal_force * c.inv_area;
  m2 = dot(s.bend, s.bend) * c.bend_stress * c.bend_stress;
  t2w2 = 2.0 * (dot(s.shear, s.shear) * c.inv_area * c.inv_area +
                s.twist * s.twist * c.twist_stress * c.twist_stress);
}

// One step of the bond: turn the stored loads with the pair, add the increments, fill the
// loads and the breakage pre-check inputs.
template <class T>
[[gnu::always_inline]] inline void step(const Constants& c, double dt, const Kinematics<T>& k,
                                        State<T>& s, Out<T>& o) {
  const V3<T>& n = k.n;
  // 1. Turning: minimal rotation n_prev -> n for tangent vectors, round-off projection, Cayley
  //    spin about n by (n . (w_i + w_j)/2) dt (docs/solid-bond.md).
  const T inv_1c = 1.0 / (1.0 + dot(s.normal_prev, n));
  const V3<T> sum = s.normal_prev + n;
  const T spin = 0.5 * dot(n, k.w_i + k.w_j) * dt;
  const T h = 0.25 * spin * spin;
  const T inv_1h = 1.0 / (1.0 + h);
  const T cos_s = (1.0 - h) * inv_1h, sin_s = spin * inv_1h;
  s.shear = turn(s.shear, n, sum, inv_1c, cos_s, sin_s);
  s.bend = turn(s.bend, n, sum, inv_1c, cos_s, sin_s);
  s.normal_prev = n;

  // 2. Increments (Eq. 8–11).
  const T kn = c.kn_l0 * s.inv_length0;
  const T kt = c.kappa * kn;
  o.v_n = dot(k.v_rel, n);
  o.v_t = k.v_rel - o.v_n * n;
  o.w_rel = k.w_j - k.w_i;
  o.w_n = dot(o.w_rel, n);
  const V3<T> w_t = o.w_rel - o.w_n * n;
  s.normal_force = kn * c.area * (k.distance - s.length0);  // total form: no drift
  s.shear = s.shear + (kt * c.area * dt) * o.v_t;
  s.twist = s.twist + kt * 2.0 * c.inertia * o.w_n * dt;
  s.bend = s.bend + (kn * c.inertia * dt) * w_t;

  // 3. Breakage pre-check inputs (Eq. 12–15).
  precheck(c, s, o.room, o.m2, o.t2w2);

  // 4. Loads on i.
  T f_n = s.normal_force;
  V3<T> f_t = s.shear;
  o.damping_loss = T{};
  if (c.damping > 0.0) {
    const T c_n = 2.0 * c.damping * root(k.m_eff * kn * c.area);
    const T c_t = 2.0 * c.damping * root(k.m_eff * kt * c.area);
    f_n = f_n + c_n * o.v_n;
    f_t = f_t + c_t * o.v_t;
    o.damping_loss = (c_n * o.v_n * o.v_n + c_t * dot(o.v_t, o.v_t)) * dt;
  }
  const V3<T> moment = s.twist * n + s.bend;
  const V3<T> n_x_ft = cross(n, f_t);
  o.force_i = f_n * n + f_t;
  o.torque_i = moment + k.arm_i * n_x_ft;
  o.torque_j = -moment + k.arm_j * n_x_ft;
}

}  // namespace aggfit::bond_math
