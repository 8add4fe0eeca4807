// Hertz–Mindlin contact with viscoelastic damping, Coulomb-limited tangential spring and EDEM's
// constant directional rolling torque: MODEL.md §2, paper Eq. 2–7.
//
// The law is composed from slots (LAMMPS GRANULAR): a normal spring, its damping, a tangential
// spring, each a small const evaluator whose derived constants are computed once in its
// constructor (used by the energy and analysis computes). The step itself (evaluate) is written
// once in contact_math.hpp for one contact and for the engine's batches of four, so both give
// the same bits. The engine owns the history; the law only reads and writes what it is handed.
#pragma once

#include <algorithm>
#include <cmath>

#include "engine/contact/hertz_law.hpp"
#include "engine/contact/pair.hpp"

namespace aggfit {

// Damping ratio of MODEL.md §2: beta = ln e / sqrt(ln^2 e + pi^2), in (-1, 0] for e in (0, 1].
double damping_ratio_from_restitution(double restitution);

// Normal spring: F_n^c = 4/3 E* sqrt(R*) delta^(3/2), S_n = 2 E* sqrt(R* delta),
// U = 8/15 E* sqrt(R*) delta^(5/2).
struct HertzNormal {
  double e_star;  // effective Young's modulus E*, Pa
  double force(double r_eff, double delta) const {
    return hertz::normal_force(e_star, std::sqrt(r_eff * delta), delta);
  }
  double stiffness(double r_eff, double delta) const {
    return hertz::normal_stiffness(e_star, std::sqrt(r_eff * delta));
  }
  double energy(double r_eff, double delta) const {
    return hertz::normal_energy(e_star, std::sqrt(r_eff * delta), delta);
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
};

// Mindlin tangential spring S_t = 8 G* sqrt(R* delta) with history delta_t kept in the tangent
// plane, Coulomb limit mu_s |F_n| and a consistent history reset while sliding.
struct MindlinTangential {
  double g_star;    // effective shear modulus G*, Pa
  double friction;  // mu_s >= 0

  double stiffness(double r_eff, double delta) const {
    return hertz::tangential_stiffness(g_star, std::sqrt(r_eff * delta));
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
        constants_{p.e_star,   damping_.factor,    p.g_star,
                   p.friction, p.rolling_friction, std::sqrt(4.0 * p.g_star / p.e_star)} {}

  const Params& params() const { return params_; }
  const HertzNormal& normal() const { return normal_; }
  const MindlinTangential& tangential() const { return tangential_; }

  // Derived constants of the law, for the batched pair kernel (contact_batch.cpp).
  struct Constants {
    double e_star, damping_factor, g_star, friction, rolling, damping_ratio;
  };
  const Constants& constants() const { return constants_; }

  // Evaluates an overlapping pair (k.overlap > 0); `history` is its tangential displacement and
  // `memory` what the budget keeps of its last step (updated here). The same arithmetic as the
  // batched pair kernel (contact_math.hpp), so both give bitwise the same loads.
  //   - normal: F = 4/3 E* sqrt(R*) delta^1.5 minus c_n v_n, c_n = 2 sqrt(5/6) |beta|
  //     sqrt(S_n m*), S_n = 2 E* sqrt(R* delta);
  //   - tangential: Mindlin spring S_t = 8 G* sqrt(R* delta) on a history kept in the tangent
  //     plane at its old length, damper c_t = c_n sqrt(4 G*/E*), Coulomb cap mu_s |F_n| with a
  //     consistent history reset while sliding;
  //   - rolling: EDEM's constant directional torque -mu_r F_n^c R' w/|w|, limited to I |w| / dt;
  //   - budget (MODEL.md §6): each force's mean over the step times the step's displacement
  //     (velocity Verlet's trapezoid), the spring-energy change taken out of the tangential
  //     share, booked as damping while sticking and as friction while sliding.
  PairLoad evaluate(const PairKinematics& k, Vec3& history) const {
    ContactMemory memory;
    return evaluate(k, history, memory);
  }
  PairLoad evaluate(const PairKinematics& k, Vec3& history, ContactMemory& memory) const;

  // The elastic force on i (Hertz spring plus the tangential spring on `history`, no damping):
  // what analysis reads as the contact force, N.
  Vec3 elastic_force(const PairKinematics& k, const Vec3& history) const {
    return -normal_.force(k.r_eff, k.overlap) * k.n +
           tangential_.stiffness(k.r_eff, k.overlap) * history;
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
  Constants constants_;
};

}  // namespace aggfit
