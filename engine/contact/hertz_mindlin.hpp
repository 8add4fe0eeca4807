// Hertz–Mindlin contact with viscoelastic damping, Coulomb-limited tangential spring and EDEM's
// constant directional rolling torque: MODEL.md §2, paper Eq. 2–7.
//
// The law is composed from slots (LAMMPS GRANULAR): a normal spring, its damping, a tangential
// spring with history and a rolling-resistance torque, each a small const evaluator whose
// derived constants are computed once in its constructor. The engine owns the history; the law
// only reads and writes the one Vec3 it is handed. No allocation, no virtual call.
#pragma once

#include <algorithm>
#include <cmath>

#include "engine/contact/pair.hpp"

namespace aggfit {

// Damping ratio of MODEL.md §2: beta = ln e / sqrt(ln^2 e + pi^2), in (-1, 0] for e in (0, 1].
double damping_ratio_from_restitution(double restitution);

// Normal spring: F_n^c = 4/3 E* sqrt(R*) delta^(3/2), S_n = 2 E* sqrt(R* delta),
// U = 8/15 E* sqrt(R*) delta^(5/2).
// The pair loop passes root = sqrt(R* delta), computed once per contact.
struct HertzNormal {
  double e_star;  // effective Young's modulus E*, Pa
  double force(double r_eff, double delta) const {
    return force_from_root(std::sqrt(r_eff * delta), delta);
  }
  double stiffness(double r_eff, double delta) const {
    return stiffness_from_root(std::sqrt(r_eff * delta));
  }
  double force_from_root(double root, double delta) const {
    return 4.0 / 3.0 * e_star * root * delta;
  }
  double stiffness_from_root(double root) const { return 2.0 * e_star * root; }
  double energy(double r_eff, double delta) const {
    return 8.0 / 15.0 * e_star * std::sqrt(r_eff * delta) * delta * delta;
  }
};

// What a contact remembers of its last step for the energy budget (MODEL.md §6): velocity
// Verlet applies each force half in the step before and half in the step after, so the energy a
// force takes from the motion in a step is the mean of its last and current values times the
// displacement. Booking c v^2 dt instead is biased by ~ c dt / m (5 % at e = 0.5).
struct ContactMemory {
  Vec3 tangential_force;        // tangential force on i, N
  double normal_damping = 0.0;  // c_n v_n, N
  // S_t |h|^2 / 2, J. While sliding the history holds (F_t - c_t v_t) / S_t, and this energy does
  // not vanish as the contact opens: the engine books what is left when it ends as friction.
  double spring_energy = 0.0;
  Vec3 rolling_i, rolling_j;  // rolling torques on i and j, N m
};

// Viscous damping c = 2 sqrt(5/6) |beta| sqrt(S m*), applied to both normal and tangential.
struct RestitutionDamping {
  double factor;  // 2 sqrt(5/6) |beta|, dimensionless
  explicit RestitutionDamping(double restitution)
      : factor(2.0 * std::sqrt(5.0 / 6.0) *
               std::fabs(damping_ratio_from_restitution(restitution))) {}
  double coefficient(double stiffness, double m_eff) const {
    return factor * std::sqrt(stiffness * m_eff);
  }
};

// Mindlin tangential spring S_t = 8 G* sqrt(R* delta) with history delta_t kept in the tangent
// plane, Coulomb limit mu_s |F_n| and a consistent history reset while sliding.
struct MindlinTangential {
  double g_star;    // effective shear modulus G*, Pa
  double friction;  // mu_s >= 0

  double stiffness(double r_eff, double delta) const {
    return stiffness_from_root(std::sqrt(r_eff * delta));
  }
  double stiffness_from_root(double root) const { return 8.0 * g_star * root; }

  // Advances `history` (j's tangential displacement relative to i) and returns the tangential
  // force on i. `normal_force_magnitude` is |F_n| of the Hertz law (spring + damping).
  // Budget (MODEL.md §6): the energy the tangential force takes from the relative motion in this
  // step, (F_prev + F)/2 . v_t dt (the trapezoid velocity Verlet applies), minus the change of
  // the spring energy S_t |h|^2 / 2 since the last step is dissipated: by the damper while
  // sticking (`damping_loss`; it also takes the small energy change of the incremental Mindlin
  // spring as S_t varies with the overlap), by friction while sliding (`slip_loss`; the damper is
  // then part of the capped force). `memory` holds the last step's force and spring energy.
  Vec3 force(const PairKinematics& k, const Vec3& v_t, double s_t, double c_t,
             double normal_force_magnitude, Vec3& history, const ContactMemory& memory,
             double& damping_loss, double& slip_loss) const {
    // Keep the stored displacement in the current tangent plane at its old length.
    const double old_len2 = norm2(history);
    if (old_len2 > 0.0) {
      history -= dot(history, k.n) * k.n;
      const double new_len2 = norm2(history);
      if (new_len2 > 0.0) history *= std::sqrt(old_len2 / new_len2);
    }
    history += v_t * k.dt;
    Vec3 f = s_t * history + c_t * v_t;
    const double cap = friction * normal_force_magnitude;
    const double f2 = norm2(f);
    const bool sliding = f2 > cap * cap;
    if (sliding) {
      f = f2 > 0.0 ? f * (cap / std::sqrt(f2)) : Vec3{};
      history = (f - c_t * v_t) * (1.0 / s_t);  // sliding stores no energy
    }
    const double loss = 0.5 * dot(memory.tangential_force + f, v_t) * k.dt -
                        (0.5 * s_t * norm2(history) - memory.spring_energy);
    (sliding ? slip_loss : damping_loss) = loss;
    return f;
  }
};

// EDEM constant directional torque: tau_k = -mu_r F_n^c R_k' omega_k/|omega_k|, limited so that
// one step never reverses omega_k: |tau_k| <= I_k |omega_k| / dt.
struct ConstantRollingTorque {
  double rolling_friction;  // mu_r >= 0

  Vec3 torque(const Vec3& omega, double inertia, double arm, double f_elastic, double dt) const {
    const double w = norm(omega);
    if (w == 0.0 || inertia == 0.0 || rolling_friction == 0.0) return {};
    const double magnitude = std::min(rolling_friction * f_elastic * arm, inertia * w / dt);
    return omega * (-magnitude / w);
  }
};

// The composed law. Params come from physical inputs; slots hold derived constants.
class HertzMindlin {
 public:
  struct Params {
    double e_star = 0;               // Pa
    double g_star = 0;               // Pa
    double restitution = 0.85;       // (0, 1]
    double friction = 0.4;           // mu_s >= 0
    double rolling_friction = 0.01;  // mu_r >= 0
  };

  HertzMindlin() : HertzMindlin(Params{1.0, 1.0, 1.0, 0.0, 0.0}) {}
  explicit HertzMindlin(const Params& p)
      : params_(p),
        normal_{p.e_star},
        damping_(p.restitution),
        tangential_{p.g_star, p.friction},
        rolling_{p.rolling_friction},
        tangential_damping_ratio_(std::sqrt(4.0 * p.g_star / p.e_star)) {}

  const Params& params() const { return params_; }
  const HertzNormal& normal() const { return normal_; }
  const MindlinTangential& tangential() const { return tangential_; }

  // Evaluates an overlapping pair (k.overlap > 0); `history` is its tangential displacement and
  // `memory` what the budget keeps of its last step (updated here). Always inlined: the pair
  // loop then keeps the kinematics in registers.
  PairLoad evaluate(const PairKinematics& k, Vec3& history) const {
    ContactMemory memory;
    return evaluate(k, history, memory);
  }
  [[gnu::always_inline]] inline PairLoad evaluate(const PairKinematics& k, Vec3& history,
                                                  ContactMemory& memory) const {
    PairLoad out;
    const double delta = k.overlap;
    const double root = std::sqrt(k.r_eff * delta);
    const double fe = normal_.force_from_root(root, delta);
    const double s_n = normal_.stiffness_from_root(root);
    const double c_n = damping_.coefficient(s_n, k.m_eff);
    const double v_n = dot(k.v_rel, k.n);
    const Vec3 f_n = (c_n * v_n - fe) * k.n;  // spring pushes i away from j; damper drags
    const Vec3 v_t = k.v_rel - v_n * k.n;
    const double s_t = tangential_.stiffness_from_root(root);
    // c_t = factor sqrt(S_t m*) = c_n sqrt(S_t / S_n) = c_n sqrt(4 G* / E*): no second sqrt.
    const double c_t = c_n * tangential_damping_ratio_;
    double tangential_damping = 0.0;
    const Vec3 f_t = tangential_.force(k, v_t, s_t, c_t, std::fabs(c_n * v_n - fe), history, memory,
                                       tangential_damping, out.friction_loss);
    memory.tangential_force = f_t;
    memory.spring_energy = 0.5 * s_t * norm2(history);
    out.force_i = f_n + f_t;
    const Vec3 n_x_ft = cross(k.n, f_t);
    const Vec3 roll_i = rolling_.torque(k.omega_i, k.inertia_i, k.arm_i, fe, k.dt);
    const Vec3 roll_j = rolling_.torque(k.omega_j, k.inertia_j, k.arm_j, fe, k.dt);
    out.torque_i = k.arm_i * n_x_ft + roll_i;
    out.torque_j = k.arm_j * n_x_ft + roll_j;
    out.normal_elastic = fe;
    // Budget (MODEL.md §6): the normal damper's mean force times the step's approach, the
    // tangential share from above and the rolling torques' mean -tau . omega dt (a torque
    // capped at I |omega| / dt would be booked twice over by -tau . omega dt alone).
    const double normal_damping = c_n * v_n;
    out.damping_loss =
        0.5 * (memory.normal_damping + normal_damping) * v_n * k.dt + tangential_damping;
    memory.normal_damping = normal_damping;
    out.rolling_loss =
        -0.5 *
        (dot(memory.rolling_i + roll_i, k.omega_i) + dot(memory.rolling_j + roll_j, k.omega_j)) *
        k.dt;
    memory.rolling_i = roll_i;
    memory.rolling_j = roll_j;
    return out;
  }

  // Strain energy stored in the contact: Hertz normal plus the tangential spring 1/2 S_t |dt|^2.
  double energy(const PairKinematics& k, const Vec3& history) const {
    return normal_.energy(k.r_eff, k.overlap) +
           0.5 * tangential_.stiffness(k.r_eff, k.overlap) * norm2(history);
  }

 private:
  Params params_;
  HertzNormal normal_;
  RestitutionDamping damping_;
  MindlinTangential tangential_;
  ConstantRollingTorque rolling_;
  double tangential_damping_ratio_;  // sqrt(S_t / S_n) = sqrt(4 G* / E*)
};

}  // namespace aggfit
