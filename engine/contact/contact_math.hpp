// The Hertz–Mindlin contact (MODEL.md §2, paper Eq. 2–7) written once as a template over the
// number type: `double` for one contact (HertzMindlin::evaluate, walls), or simd::Lanes for four
// particle pairs at a time (contact_batch.cpp). Branches are selects, so every lane does exactly
// the operations of the scalar code in the same order: a batch gives bitwise the scalar results,
// whatever its composition. hertz_mindlin.hpp documents the physics of each term; include this
// file only in kernels (see engine/core/lanes.hpp).
#pragma once

#include "engine/contact/hertz_law.hpp"
#include "engine/core/lanes.hpp"

namespace aggfit::contact_math {

using simd::V3;

// Derived constants of a material pair's law (HertzMindlin::constants()).
template <class T>
struct Law {
  T e_star;          // E*, Pa
  T damping_factor;  // 2 sqrt(5/6) |beta|
  T g_star;          // G*, Pa
  T friction;        // mu_s
  T rolling;         // mu_r
  T damping_ratio;   // c_t / c_n = sqrt(4 G* / E*)
};

template <class T>
struct Kinematics {
  V3<T> n;                 // unit normal i -> j
  T overlap;               // delta > 0
  T arm_i, arm_j;          // R_i', R_j' (walls: arm_j unused)
  V3<T> v_rel;             // v_cj - v_ci
  V3<T> w_i, w_j;          // spins (walls: w_j = 0)
  T r_eff, m_eff;          // R*, m*
  T inertia_i, inertia_j;  // walls: inertia_j = 0, so no rolling torque on the wall
};

// What a contact remembers of its last step (ContactMemory).
template <class T>
struct Memory {
  V3<T> tangential_force;
  T normal_damping, spring_energy;
  V3<T> rolling_i, rolling_j;
};

template <class T>
struct Out {
  V3<T> force_i, torque_i, torque_j;
  T normal_elastic, damping_loss, friction_loss, rolling_loss;
};

// EDEM constant directional torque, limited so one step never reverses the spin; zero (exactly
// +0) without spin, inertia or rolling friction.
template <class T>
[[gnu::always_inline]] inline V3<T> rolling_torque(const V3<T>& omega, const T& inertia,
                                                   const T& arm, const T& f_elastic,
                                                   const T& rolling, double dt) {
  const T w = simd::root(dot(omega, omega));
  const T magnitude = simd::min(rolling * f_elastic * arm, inertia * w * (1.0 / dt));
  const auto on = simd::both(simd::both(w > 0.0, inertia > 0.0), rolling > 0.0);
  return simd::select(on, (-magnitude / w) * omega, V3<T>{T{}, T{}, T{}});
}

// One step of an overlapping contact: advances `h` (the tangential displacement) and `m`.
// `with_rolling` = false skips the rolling terms, valid only when every lane has mu_r = 0 (they
// would be exactly zero).
template <class T>
[[gnu::always_inline]] inline void evaluate(const Law<T>& law, const Kinematics<T>& k, double dt,
                                            bool with_rolling, V3<T>& h, Memory<T>& m, Out<T>& o) {
  const T delta = k.overlap;
  const T root = simd::root(k.r_eff * delta);
  const T fe = hertz::normal_force(law.e_star, root, delta);  // Hertz spring
  const T s_n = hertz::normal_stiffness(law.e_star, root);
  const T c_n = law.damping_factor * simd::root(s_n * k.m_eff);
  const T v_n = dot(k.v_rel, k.n);
  const T normal = c_n * v_n - fe;  // spring pushes i away from j; damper drags
  const V3<T> v_t = k.v_rel - v_n * k.n;
  const T s_t = hertz::tangential_stiffness(law.g_star, root);
  // c_t = factor sqrt(S_t m*) = c_n sqrt(S_t / S_n) = c_n sqrt(4 G* / E*): no second sqrt.
  const T c_t = c_n * law.damping_ratio;

  // Tangential spring: keep the history in the tangent plane at its old length, add v_t dt,
  // cap at mu_s |F_n| and reset the history consistently while sliding.
  const T old2 = dot(h, h);
  const V3<T> h_plane = h - dot(h, k.n) * k.n;
  const T new2 = dot(h_plane, h_plane);
  const T keep =
      simd::select(simd::both(old2 > 0.0, new2 > 0.0), simd::root(old2 / new2), T{} + 1.0);
  h = keep * h_plane + (T{} + dt) * v_t;
  V3<T> f_t = s_t * h + c_t * v_t;
  const T cap = law.friction * simd::abs(normal);
  const T f2 = dot(f_t, f_t);
  const auto sliding = f2 > cap * cap;
  f_t = simd::select(sliding, cap / simd::root(f2), T{} + 1.0) * f_t;
  h = simd::select(sliding, (1.0 / s_t) * (f_t - c_t * v_t), h);  // sliding stores no energy
  const T spring = 0.5 * s_t * dot(h, h);
  // Budget (MODEL.md §6): the mean tangential force times the step's displacement (the
  // trapezoid velocity Verlet applies), minus the change of the spring energy, is dissipated by
  // the damper while sticking (which also takes the small energy change of the incremental
  // Mindlin spring as S_t varies with the overlap), by friction while sliding (the damper is
  // then part of the capped force).
  const T loss = 0.5 * dt * dot(m.tangential_force + f_t, v_t) - (spring - m.spring_energy);
  o.friction_loss = simd::select(sliding, loss, T{});
  const T tangential_damping = simd::select(sliding, T{}, loss);
  m.tangential_force = f_t;
  m.spring_energy = spring;

  o.force_i = normal * k.n + f_t;
  const V3<T> n_x_ft = cross(k.n, f_t);
  o.torque_i = k.arm_i * n_x_ft;
  o.torque_j = k.arm_j * n_x_ft;
  o.normal_elastic = fe;
  const T normal_damping = c_n * v_n;
  o.damping_loss = 0.5 * dt * (m.normal_damping + normal_damping) * v_n + tangential_damping;
  m.normal_damping = normal_damping;
  // The rolling torques' budget is their mean -tau . omega dt: a torque capped at I |omega| / dt
  // would be booked twice over by -tau . omega dt alone.
  o.rolling_loss = T{};
  if (with_rolling) {
    const V3<T> roll_i = rolling_torque(k.w_i, k.inertia_i, k.arm_i, fe, law.rolling, dt);
    const V3<T> roll_j = rolling_torque(k.w_j, k.inertia_j, k.arm_j, fe, law.rolling, dt);
    o.torque_i = o.torque_i + roll_i;
    o.torque_j = o.torque_j + roll_j;
    o.rolling_loss =
        -0.5 * dt * (dot(m.rolling_i + roll_i, k.w_i) + dot(m.rolling_j + roll_j, k.w_j));
    m.rolling_i = roll_i;
    m.rolling_j = roll_j;
  }
}

}  // namespace aggfit::contact_math
