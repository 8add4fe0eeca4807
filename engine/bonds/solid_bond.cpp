#include "engine/bonds/solid_bond.hpp"

#include <numbers>

namespace aggfit {
namespace {

// Keeps v in the plane normal to n (or along n) at its previous length |v_old|.
inline void reproject(Vec3& v, const Vec3& n, double old_len2, bool along) {
  if (old_len2 == 0.0) return;
  const double vn = dot(v, n);
  v = along ? vn * n : v - vn * n;
  const double len2 = norm2(v);
  if (len2 > 0.0) v *= std::sqrt(old_len2 / len2);
}

// Rotates v about the unit axis k by the angle with the given cosine and sine (Rodrigues).
inline Vec3 rotate(const Vec3& v, const Vec3& k, double c, double s) {
  return c * v + s * cross(k, v) + ((1.0 - c) * dot(k, v)) * k;
}

}  // namespace

const char* BondBreakModeToString(BondBreakMode m) {
  switch (m) {
    case BondBreakMode::kIntact:
      return "intact";
    case BondBreakMode::kTension:
      return "tension";
    case BondBreakMode::kShear:
      return "shear";
  }
  return "?";
}

SolidBond::SolidBond(const Params& p)
    : p_(p),
      area_(std::numbers::pi * p.radius * p.radius),
      inertia_(std::numbers::pi * p.radius * p.radius * p.radius * p.radius / 4.0) {}

BondResult SolidBond::evaluate(const PairKinematics& k, BondState& s) const {
  const Vec3& n = k.n;
  const double dt = k.dt;
  // 1. Turn the stored vectors with the pair (MODEL.md §3): the tumble n_prev -> n, then the
  //    mean spin (n . (w_i + w_j)/2) dt about n, in the sense the pair spins. Both are applied
  //    as exact rotations (Rodrigues for the tumble, whose cosine and sine are n_prev . n and
  //    |n_prev x n|; a Cayley rotation for the spin), so a rigidly rotating pair keeps its loads
  //    in the body frame to O(dt^3) per step rather than drifting at O(dt^2) as the linear
  //    update V += theta x V does. Then re-project at the old lengths.
  const double ft2 = norm2(s.shear_force), mn2 = norm2(s.twist_moment), mt2 = norm2(s.bend_moment);
  if (ft2 + mn2 + mt2 > 0.0) {
    const Vec3 axis = cross(s.normal_prev, n);
    const double sin_t = std::sqrt(norm2(axis));
    if (sin_t > 0.0) {
      const Vec3 k_t = axis * (1.0 / sin_t);
      const double cos_t = dot(s.normal_prev, n);
      s.shear_force = rotate(s.shear_force, k_t, cos_t, sin_t);
      s.twist_moment = rotate(s.twist_moment, k_t, cos_t, sin_t);
      s.bend_moment = rotate(s.bend_moment, k_t, cos_t, sin_t);
    }
    const double spin = 0.5 * dot(n, k.omega_i + k.omega_j) * dt;
    if (spin != 0.0) {
      const double h = 0.25 * spin * spin;  // Cayley: cos = (1-h)/(1+h), sin = spin/(1+h)
      const double cos_s = (1.0 - h) / (1.0 + h), sin_s = spin / (1.0 + h);
      s.shear_force = rotate(s.shear_force, n, cos_s, sin_s);
      s.bend_moment = rotate(s.bend_moment, n, cos_s, sin_s);
      // The twist lies along n: the spin leaves it unchanged.
    }
  }
  reproject(s.shear_force, n, ft2, false);
  reproject(s.bend_moment, n, mt2, false);
  reproject(s.twist_moment, n, mn2, true);
  s.normal_prev = n;

  // 2. Increments (Eq. 8–11) with Nsf-scaled stiffnesses per area k_n = E_b / L0, k_t = kappa k_n.
  const double kn = p_.stiffness_factor * p_.youngs_modulus / s.length0;
  const double kt = p_.shear_stiffness_ratio * kn;
  const double v_n = dot(k.v_rel, n);
  const Vec3 v_t = k.v_rel - v_n * n;
  const Vec3 w_rel = k.omega_j - k.omega_i;
  const double w_n = dot(w_rel, n);
  const Vec3 w_t = w_rel - w_n * n;
  s.normal_force = kn * area_ * (k.distance - s.length0);  // total form: no drift
  s.shear_force += (kt * area_ * dt) * v_t;
  s.twist_moment += (kt * 2.0 * inertia_ * w_n * dt) * n;
  s.bend_moment += (kn * inertia_ * dt) * w_t;

  // 3. Breakage (Eq. 12–15): compression (F_n < 0) lowers sigma.
  BondResult r;
  const double rb = p_.radius;
  r.sigma = s.normal_force / area_ + std::sqrt(norm2(s.bend_moment)) * rb / inertia_;
  r.tau = std::sqrt(norm2(s.shear_force)) / area_ +
          std::sqrt(norm2(s.twist_moment)) * rb / (2.0 * inertia_);
  const double sigma_max = p_.strength_factor * p_.normal_strength;
  const double tau_max = p_.strength_factor * p_.shear_strength;
  if (r.sigma > sigma_max || r.tau > tau_max) {
    r.broken =
        r.sigma / sigma_max >= r.tau / tau_max ? BondBreakMode::kTension : BondBreakMode::kShear;
    const double power =
        s.normal_force * v_n + dot(s.shear_force, v_t) + dot(s.twist_moment + s.bend_moment, w_rel);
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
  const Vec3 f = f_n * n + f_t;
  const Vec3 moment = s.twist_moment + s.bend_moment;
  const Vec3 n_x_ft = cross(n, f_t);
  r.load.force_i = f;
  r.load.torque_i = moment + k.arm_i * n_x_ft;
  r.load.torque_j = -moment + k.arm_j * n_x_ft;
  return r;
}

double SolidBond::energy(const BondState& s) const {
  const double kn = p_.stiffness_factor * p_.youngs_modulus / s.length0;
  const double kt = p_.shear_stiffness_ratio * kn;
  return 0.5 * s.normal_force * s.normal_force / (kn * area_) +
         0.5 * norm2(s.shear_force) / (kt * area_) +
         0.5 * norm2(s.twist_moment) / (kt * 2.0 * inertia_) +
         0.5 * norm2(s.bend_moment) / (kn * inertia_);
}

}  // namespace aggfit
