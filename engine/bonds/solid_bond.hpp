// Solid bond: a massless cylinder of radius R_b between two particles that carries a normal
// force, a shear force, a twisting and a bending moment, and breaks at its strength
// (MODEL.md §3, paper Eq. 8–15; parallel bond of Potyondy & Cundall 2004).
//
// Sign convention of MODEL.md §2: n from i to j, v_rel = v_cj - v_ci, omega_rel = w_j - w_i;
// returned loads act on i. The normal force uses the drift-free total form
// F_n = Nsf k_n A_b (d - L0) (tension > 0); shear force and moments are incremental, turned
// with the pair each step (unit-vector tumble plus mean spin) and re-projected at their length.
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

class SolidBond {
 public:
  struct Params {
    double radius = 20e-9;                 // R_b, m, > 0
    double youngs_modulus = 7.254e10;      // E_b, Pa, > 0; k_n = E_b / L0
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
  // When the bond breaks, `broken` tells how and the returned loads are zero. Inline: it runs
  // in the bond loop.
  [[gnu::always_inline]] inline BondResult evaluate(const PairKinematics& k, BondState& s) const;

  // Stresses of a bond state (Eq. 12–13).
  BondStress stresses(const BondState& s) const;
  // Breakage criterion (Eq. 14–15): sigma > N sigma_n,max (tension) or tau > N sigma_t,max
  // (shear); when both, the larger ratio names the mode.
  [[gnu::always_inline]] inline BondBreakMode breaks(const BondState& s) const;

  // Strain energy of a bond state: F^2 / (2 k) for each of its four springs, J.
  double energy(const BondState& s) const;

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
};

// ---- inline implementation -------------------------------------------------------------

BondResult SolidBond::evaluate(const PairKinematics& k, BondState& s) const {
  const Vec3& n = k.n;
  const double dt = k.dt;
  // 1. Turn the stored vectors with the pair (MODEL.md §3): the tumble n_prev -> n, then the
  //    mean spin (n . (w_i + w_j)/2) dt about n, in the sense the pair spins. Both are exact
  //    rotations, so vectors keep their lengths: the tumble is the minimal rotation taking
  //    n_prev to n, which maps a vector v normal to n_prev to v - (v.n)/(1 + c) (n_prev + n)
  //    with c = n_prev . n (Rodrigues restricted to the tangent plane); the spin is a Cayley
  //    rotation about n. The re-projection onto the tangent plane then removes round-off only,
  //    and a rigidly rotating pair keeps its loads in the body frame to O(dt^3) per step (the
  //    linear update V += theta x V drifts at O(dt^2)). The twist M_n is stored as a scalar
  //    along n, which every rotation of the pair leaves unchanged.
  const double inv_1c = 1.0 / (1.0 + dot(s.normal_prev, n));
  const Vec3 sum = s.normal_prev + n;
  const double spin = 0.5 * dot(n, k.omega_i + k.omega_j) * dt;
  const double h = 0.25 * spin * spin;
  const double inv_1h = 1.0 / (1.0 + h);
  const double cos_s = (1.0 - h) * inv_1h, sin_s = spin * inv_1h;
  auto turn = [&](Vec3 v) {
    v -= (dot(v, n) * inv_1c) * sum;         // tumble
    v -= dot(v, n) * n;                      // round-off
    return cos_s * v + sin_s * cross(n, v);  // spin
  };
  s.shear_force = turn(s.shear_force);
  s.bend_moment = turn(s.bend_moment);
  s.normal_prev = n;

  // 2. Increments (Eq. 8–11), stiffnesses per area k_n = Nsf E_b / L0 and k_t = kappa k_n.
  const double kn = kn_l0_ * s.inv_length0;
  const double kt = p_.shear_stiffness_ratio * kn;
  const double v_n = dot(k.v_rel, n);
  const Vec3 v_t = k.v_rel - v_n * n;
  const Vec3 w_rel = k.omega_j - k.omega_i;
  const double w_n = dot(w_rel, n);
  const Vec3 w_t = w_rel - w_n * n;
  s.normal_force = kn * area_ * (k.distance - s.length0);  // total form: no drift
  s.shear_force += (kt * area_ * dt) * v_t;
  s.twist_moment += kt * 2.0 * inertia_ * w_n * dt;
  s.bend_moment += (kn * inertia_ * dt) * w_t;

  // 3. Breakage (Eq. 12–15): compression (F_n < 0) lowers sigma.
  BondResult r;
  r.broken = breaks(s);
  if (r.broken != BondBreakMode::kIntact) {
    const double power = s.normal_force * v_n + dot(s.shear_force, v_t) + s.twist_moment * w_n +
                         dot(s.bend_moment, w_rel);
    r.released_energy = energy(s) - 0.5 * dt * power;
    return r;
  }

  // 4. Loads on i: tension pulls i towards j; shear and moments drag i along with j.
  double f_n = s.normal_force;
  Vec3 f_t = s.shear_force;
  if (p_.damping_ratio > 0.0) {  // optional viscous bond damping (MODEL.md §6), off by default
    f_n += 2.0 * p_.damping_ratio * std::sqrt(k.m_eff * kn * area_) * v_n;
    f_t += (2.0 * p_.damping_ratio * std::sqrt(k.m_eff * kt * area_)) * v_t;
  }
  // (k.m_eff is read only here: bond kinematics may leave it unset when damping is off.)
  const Vec3 moment = s.twist_moment * n + s.bend_moment;
  const Vec3 n_x_ft = cross(n, f_t);
  r.load.force_i = f_n * n + f_t;
  r.load.torque_i = moment + k.arm_i * n_x_ft;
  r.load.torque_j = -moment + k.arm_j * n_x_ft;
  return r;
}

BondBreakMode SolidBond::breaks(const BondState& s) const {
  // sigma = F_n/A + |M_t| R_b/I and tau = |F_t|/A + |M_n| R_b/J against N x strength. Bonds far
  // from breaking are cleared without square roots, using a + b <= sqrt(2 (a^2 + b^2)).
  const double sigma_room = sigma_max_ - s.normal_force * inv_area_;  // room left for bending
  const double m2 = norm2(s.bend_moment) * bend_stress_ * bend_stress_;
  const double t2 = norm2(s.shear_force) * inv_area_ * inv_area_;
  const double w2 = s.twist_moment * s.twist_moment * twist_stress_ * twist_stress_;
  if (sigma_room > 0.0 && m2 <= sigma_room * sigma_room && 2.0 * (t2 + w2) <= tau_max_ * tau_max_)
    return BondBreakMode::kIntact;
  return classify(s);
}

}  // namespace aggfit
