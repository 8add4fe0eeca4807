#include "engine/bonds/solid_bond.hpp"

#include <numbers>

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
      twist_stress_(p.radius / (2.0 * inertia_)) {}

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

}  // namespace aggfit
