#include "engine/bonds/solid_bond.hpp"

#include <numbers>

#include "engine/bonds/bond_math.hpp"

namespace aggfit {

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
      inv_area_(1.0 / area_),
      inertia_(std::numbers::pi * p.radius * p.radius * p.radius * p.radius / 4.0),
      kn_l0_(p.stiffness_factor * p.youngs_modulus),
      sigma_max_(p.strength_factor * p.normal_strength),
      tau_max_(p.strength_factor * p.shear_strength),
      bend_stress_(p.radius / inertia_),
      twist_stress_(p.radius / (2.0 * inertia_)),
      constants_{kn_l0_,        p.shear_stiffness_ratio,
                 area_,         inv_area_,
                 inertia_,      sigma_max_,
                 tau_max_,      bend_stress_,
                 twist_stress_, p.damping_ratio} {}

BondStress SolidBond::stresses(const BondState& s) const {
  const double rb = p_.radius;
  return {
      s.normal_force / area_ + std::sqrt(norm2(s.bend_moment)) * rb / inertia_,
      std::sqrt(norm2(s.shear_force)) / area_ + std::fabs(s.twist_moment) * rb / (2.0 * inertia_)};
}

BondBreakMode SolidBond::classify(const BondState& s) const {
  const BondStress st = stresses(s);
  if (!(st.sigma > sigma_max_) && !(st.tau > tau_max_)) return BondBreakMode::kIntact;
  return st.sigma / sigma_max_ >= st.tau / tau_max_ ? BondBreakMode::kTension
                                                    : BondBreakMode::kShear;
}

double SolidBond::energy(const BondState& s) const {
  const double kn = p_.stiffness_factor * p_.youngs_modulus / s.length0;
  const double kt = p_.shear_stiffness_ratio * kn;
  return 0.5 * s.normal_force * s.normal_force / (kn * area_) +
         0.5 * norm2(s.shear_force) / (kt * area_) +
         0.5 * s.twist_moment * s.twist_moment / (kt * 2.0 * inertia_) +
         0.5 * norm2(s.bend_moment) / (kn * inertia_);
}

namespace {
inline bond_math::V3<double> v3(const Vec3& v) { return {v.x, v.y, v.z}; }
inline Vec3 vec(const bond_math::V3<double>& v) { return {v.x, v.y, v.z}; }
inline bond_math::State<double> state_of(const BondState& s) {
  return {s.length0,         s.inv_length0,     s.normal_force,   s.twist_moment,
          v3(s.shear_force), v3(s.bend_moment), v3(s.normal_prev)};
}
}  // namespace

BondResult SolidBond::evaluate(const PairKinematics& k, BondState& s) const {
  // The update itself is bond_math::step (shared with the batched engine loop).
  bond_math::Kinematics<double> bk{v3(k.n),     k.distance,    k.arm_i,       k.arm_j,
                                   v3(k.v_rel), v3(k.omega_i), v3(k.omega_j), k.m_eff};
  bond_math::State<double> bs = state_of(s);
  bond_math::Out<double> o;
  bond_math::step(constants_, k.dt, bk, bs, o);
  s.normal_force = bs.normal_force;
  s.twist_moment = bs.twist;
  s.shear_force = vec(bs.shear);
  s.bend_moment = vec(bs.bend);
  s.normal_prev = vec(bs.normal_prev);
  PairLoad load{vec(o.force_i), vec(o.torque_i), vec(o.torque_j)};
  load.damping_loss = o.damping_loss;
  return finish(s, o.room, o.m2, o.t2w2, o.v_n, vec(o.v_t), o.w_n, vec(o.w_rel), k.dt, load);
}

BondResult SolidBond::finish(const BondState& s, double room, double m2, double t2w2, double v_n,
                             const Vec3& v_t, double w_n, const Vec3& w_rel, double dt,
                             const PairLoad& load) const {
  BondResult r;
  r.broken = clearly_intact(room, m2, t2w2) ? BondBreakMode::kIntact : classify(s);
  if (r.broken == BondBreakMode::kIntact) {
    r.load = load;
    return r;
  }
  const double power = s.normal_force * v_n + dot(s.shear_force, v_t) + s.twist_moment * w_n +
                       dot(s.bend_moment, w_rel);
  r.released_energy = energy(s) - 0.5 * dt * power;
  return r;
}

BondBreakMode SolidBond::breaks(const BondState& s) const {
  // The criterion of a step (bond_math::precheck, clearly_intact, classify) on a stored state.
  double room, m2, t2w2;
  bond_math::precheck(constants_, state_of(s), room, m2, t2w2);
  if (clearly_intact(room, m2, t2w2)) return BondBreakMode::kIntact;
  return classify(s);
}

}  // namespace aggfit
