#include "engine/system/system_binding.hpp"

namespace aggfit {

const BindingTable<SystemOptions>& system_binding() {
  using O = SystemOptions;
  static const BindingTable<O> table = {
      {"time.step", &O::time_step, dim::kTime, Rule::nonnegative(),
       "time step; 0 = rayleigh_fraction x Rayleigh time"},
      {"time.rayleigh_fraction", &O::rayleigh_fraction, dim::kNone, Rule::open_closed(0.0, 1.0),
       "fraction of the Rayleigh time of the smallest particle"},
      {"time.bond_fraction", &O::bond_fraction, dim::kNone, Rule::open_closed(0.0, 1.0),
       "fraction of the bond limit 2/sqrt(k/m*) (the smaller step wins)"},
      {"damping.global", &O::global_damping, dim::kRate, Rule::nonnegative(),
       "viscous drag coefficient c in F = -c m v"},
      // The engine's default is no damping (SystemOptions); the config's is the quasi-static
      // protocol's choice (docs/quasi-static.md).
      {"damping.local", &O::local_damping, dim::kNone, Rule::closed_open(0.0, 1.0),
       "local (Cundall) damping alpha: F_d = -alpha |F_unbalanced| sign(v) per component", 0.3},
      {"neighbor.skin", &O::skin, dim::kLength, Rule::positive(),
       "Verlet skin; the list is rebuilt after skin/2 of motion"},
      // The sentinel < 0 is resolved by SystemOptions::resolved_wall_hamaker.
      {"vdw.wall_hamaker", &O::wall_hamaker, dim::kEnergy, Rule::any(),
       "particle-wall (substrate and punch) Hamaker constant; < 0 (-1) = vdw.hamaker, 0 = off"},
  };
  return table;
}

const BindingTable<InteractionOptions>& interaction_binding() {
  using O = InteractionOptions;
  static const BindingTable<O> table = {
      {"material.restitution", &O::restitution, dim::kNone, Rule::open_closed(0.0, 1.0),
       "coefficient of restitution e, particle-particle and particle-wall"},
      {"material.friction", &O::friction, dim::kNone, Rule::nonnegative(),
       "static friction coefficient mu_s"},
      {"material.rolling_friction", &O::rolling_friction, dim::kNone, Rule::nonnegative(),
       "rolling friction coefficient mu_r (EDEM constant torque)"},
  };
  return table;
}

const BindingTable<SolidBond::Params>& bond_binding() {
  using O = SolidBond::Params;
  static const BindingTable<O> table = {
      {"bond.radius", &O::radius, dim::kLength, Rule::positive(), "bond radius R_b"},
      {"bond.normal_strength", &O::normal_strength, dim::kPressure, Rule::positive(),
       "tensile strength sigma_n,max (multiplied by strength_factor)"},
      {"bond.shear_strength", &O::shear_strength, dim::kPressure, Rule::positive(),
       "shear strength sigma_t,max (multiplied by strength_factor)"},
      {"bond.strength_factor", &O::strength_factor, dim::kNone, Rule::positive(),
       "bond strength proportionality N"},
      {"bond.stiffness_factor", &O::stiffness_factor, dim::kNone, Rule::positive(),
       "bond stiffness proportionality Nsf"},
      {"bond.shear_stiffness_ratio", &O::shear_stiffness_ratio, dim::kNone, Rule::positive(),
       "k_t / k_n (Saint-Venant factor for glass)"},
      // The sentinel 0 is resolved by the System, from its particle material (materials[0]).
      {"bond.youngs_modulus", &O::youngs_modulus, dim::kPressure, Rule::nonnegative(),
       "E_b in k_n = E_b / L0; 0 = the particles' E = 2 G (1 + nu)", 0.0},
      {"bond.damping_ratio", &O::damping_ratio, dim::kNone, Rule::nonnegative(),
       "viscous bond damping zeta, c = 2 zeta sqrt(m* k) (MODEL.md §6; default off)"},
  };
  return table;
}

const BindingTable<VanDerWaals>& vdw_binding() {
  using O = VanDerWaals;
  static const BindingTable<O> table = {
      {"vdw.hamaker", &O::hamaker, dim::kEnergy, Rule::nonnegative(),
       "Hamaker constant A_H (silica in air); 0 switches vdW off"},
      {"vdw.min_separation", &O::min_separation, dim::kLength, Rule::positive(),
       "minimum separation z: a' = max(a, z)"},
      {"vdw.cutoff", &O::cutoff, dim::kLength, Rule::positive(),
       "surface gap beyond which vdW is zero"},
  };
  return table;
}

}  // namespace aggfit
