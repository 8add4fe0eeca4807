// Solid bond: a massless cylinder of radius R_b between two particles that carries a normal
// force, a shear force, a twisting and a bending moment, and breaks at its strength
// (MODEL.md §3, paper Eq. 8–15; parallel bond of Potyondy & Cundall 2004).
//
// Sign convention of MODEL.md §2: n from i to j, v_rel = v_cj - v_ci, omega_rel = w_j - w_i;
// returned loads act on i. The normal force uses the drift-free total form
// F_n = Nsf k_n A_b (d - L0) (tension > 0); shear force and moments are incremental, turned
// with the pair each step (unit-vector tumble plus mean spin, as exact rotations that keep
// their lengths) and re-projected onto the tangent plane.
#pragma once

#include <cmath>
#include <cstdint>

#include "engine/contact/pair.hpp"

namespace aggfit {

enum class BondBreakMode : std::uint8_t { kIntact = 0, kTension = 1, kShear = 2 };
const char* BondBreakModeToString(BondBreakMode m);

// The per-bond state the law advances (the bond table owns it).
struct BondState {
  // A stress-free bond of initial centre distance L0 along unit normal n.
  static BondState at_rest(double length0, const Vec3& n) {
    BondState s;
    s.length0 = length0;
    s.inv_length0 = 1.0 / length0;
    s.normal_prev = n;
    return s;
  }
  double length0 = 0;       // L0, centre distance at creation, m
  double inv_length0 = 0;   // 1 / L0, 1/m
  double normal_force = 0;  // F_n, tension > 0, N
  Vec3 shear_force;         // F_t, on i, N
  double twist_moment = 0;  // M_n, the twisting moment on i about n (vector M_n n), N m
  Vec3 bend_moment;         // M_t (across n), on i, N m
  Vec3 normal_prev;         // unit normal of the last step
  // The twisting moment as a vector, M_n n, with n the bond's current normal.
  Vec3 twist_vector() const { return twist_moment * normal_prev; }
};

struct BondStress {
  double sigma = 0;  // F_n / A_b + |M_t| R_b / I, Pa (Eq. 12)
  double tau = 0;    // |F_t| / A_b + |M_n| R_b / J, Pa (Eq. 13)
};

struct BondResult {
  PairLoad load;  // on i (and torque on j); j gets -load.force_i
  BondBreakMode broken = BondBreakMode::kIntact;
  // When broken: the strain energy released, U(state) - dt/2 (F_n v_n + F_t.v_t + M.w_rel):
  // with velocity Verlet the last half kick of the removed load never happens, and this is the
  // energy that keeps kinetic + strain + released constant to second order.
  double released_energy = 0;
};

// Derived constants of a bond law, as the update (bond_math.hpp) uses them.
struct BondConstants {
  double kn_l0;         // Nsf E_b = k_n L0, Pa
  double kappa;         // k_t / k_n
  double area;          // A_b
  double inv_area;      // 1 / A_b
  double inertia;       // I
  double sigma_max;     // N sigma_n,max
  double tau_max;       // N sigma_t,max
  double bend_stress;   // R_b / I
  double twist_stress;  // R_b / J
  double damping;       // zeta
};

class SolidBond {
 public:
  struct Params {
    double radius = 20e-9;                 // R_b, m, > 0
    double youngs_modulus = 7.254e10;      // E_b, Pa, >= 0; k_n = E_b / L0 (System: 0 = particle E)
    double shear_stiffness_ratio = 0.886;  // kappa: k_t = kappa k_n
    double stiffness_factor = 1.0;         // Nsf, > 0
    double normal_strength = 0.05e9;       // sigma_n,max, Pa, > 0
    double shear_strength = 1.1e9;         // sigma_t,max, Pa, > 0
    double strength_factor = 1.0;          // N, > 0: strengths are N x sigma_max
    double damping_ratio = 0.0;            // zeta >= 0: c = 2 zeta sqrt(m* k) on v_n and v_t
  };

  SolidBond() : SolidBond(Params{}) {}
  explicit SolidBond(const Params& p);

  const Params& params() const { return p_; }
  double area() const { return area_; }                   // A_b = pi R_b^2
  double second_moment() const { return inertia_; }       // I = pi R_b^4 / 4
  double polar_moment() const { return 2.0 * inertia_; }  // J = 2 I
  // Spring constants of a bond of initial length L0 (N/m and N m/rad).
  double axial_stiffness(double length0) const {
    return p_.stiffness_factor * p_.youngs_modulus / length0 * area_;
  }
  double shear_stiffness(double length0) const {
    return p_.shear_stiffness_ratio * axial_stiffness(length0);
  }
  double bending_stiffness(double length0) const {
    return p_.stiffness_factor * p_.youngs_modulus / length0 * inertia_;
  }
  double twisting_stiffness(double length0) const {
    return p_.shear_stiffness_ratio * p_.stiffness_factor * p_.youngs_modulus / length0 * 2.0 *
           inertia_;
  }

  // Advances `s` by one step of the pair described by `k` and returns the loads on the pair.
  // When the bond breaks, `broken` tells how and the returned loads are zero. The engine's bond
  // loop gets bitwise the same results four bonds at a time (bond_batch.hpp).
  BondResult evaluate(const PairKinematics& k, BondState& s) const;

  // Stresses of a bond state (Eq. 12–13).
  BondStress stresses(const BondState& s) const;
  // Breakage criterion (Eq. 14–15): sigma > N sigma_n,max (tension) or tau > N sigma_t,max
  // (shear); when both, the larger ratio names the mode.
  BondBreakMode breaks(const BondState& s) const;

  // Strain energy of a bond state: F^2 / (2 k) for each of its four springs, J.
  double energy(const BondState& s) const;
  // The force the bond exerts on i without damping, F_n n + F_t, with n its current unit normal
  // (for analysis: stresses, force chains), N.
  static Vec3 force_on_i(const BondState& s, const Vec3& n) {
    return s.normal_force * n + s.shear_force;
  }

  // The derived constants bond_math::step works with.
  const BondConstants& constants() const { return constants_; }
  // Pre-check of Eq. 14–15 without square roots (a + b <= sqrt(2 (a^2 + b^2))): true when the
  // bond certainly holds, given the room sigma_max - F_n/A left for bending, the squared bending
  // stress m2 and 2 x the sum of the squared shear and twist stresses t2w2.
  bool clearly_intact(double room, double m2, double t2w2) const {
    return room > 0.0 && m2 <= room * room && t2w2 <= tau_max_ * tau_max_;
  }
  // Completes a step computed by bond_math::step: the breakage decision (pre-check, then the
  // exact criterion), the released energy when the bond breaks, otherwise the loads.
  BondResult finish(const BondState& s, double room, double m2, double t2w2, double v_n,
                    const Vec3& v_t, double w_n, const Vec3& w_rel, double dt,
                    const PairLoad& load) const;

 private:
  BondBreakMode classify(const BondState& s) const;  // exact criterion with square roots

  Params p_;
  double area_;          // A_b
  double inv_area_;      // 1 / A_b
  double inertia_;       // I
  double kn_l0_;         // Nsf E_b = k_n L0, Pa
  double sigma_max_;     // N sigma_n,max
  double tau_max_;       // N sigma_t,max
  double bend_stress_;   // R_b / I
  double twist_stress_;  // R_b / J
  BondConstants constants_;
};

}  // namespace aggfit
