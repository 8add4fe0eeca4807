#include "engine/config/system_from_config.hpp"

#include "engine/core/errors.hpp"

namespace aggfit {

SystemOptions system_options(const Config& c) {
  SystemOptions o;
  o.time_step = c.number("time.step");
  o.rayleigh_fraction = c.number("time.rayleigh_fraction");
  o.gravity = c.vector3("gravity");
  o.global_damping = c.number("damping.global");
  o.skin = c.number("neighbor.skin");
  o.threads = static_cast<int>(c.integer("parallel.threads"));
  o.interaction.restitution = c.number("material.restitution");
  o.interaction.friction = c.number("material.friction");
  o.interaction.rolling_friction = c.number("material.rolling_friction");
  o.bond_fraction = c.number("time.bond_fraction");
  SolidBond::Params& b = o.bond;
  b.radius = c.number("bond.radius");
  b.normal_strength = c.number("bond.normal_strength");
  b.shear_strength = c.number("bond.shear_strength");
  b.strength_factor = c.number("bond.strength_factor");
  b.stiffness_factor = c.number("bond.stiffness_factor");
  b.shear_stiffness_ratio = c.number("bond.shear_stiffness_ratio");
  b.youngs_modulus = c.number("bond.youngs_modulus");
  if (b.youngs_modulus == 0.0) b.youngs_modulus = materials(c)[kParticleMaterial].youngs_modulus;
  b.damping_ratio = c.number("bond.damping_ratio");
  o.vdw.hamaker = c.number("vdw.hamaker");
  o.vdw.min_separation = c.number("vdw.min_separation");
  o.vdw.cutoff = c.number("vdw.cutoff");
  if (!(o.vdw.cutoff > o.vdw.min_separation))
    throw ConfigError(c.origin() + ": vdw.cutoff: must be larger than vdw.min_separation");
  o.wall_hamaker = c.number("vdw.wall_hamaker");
  return o;
}

std::vector<Material> materials(const Config& c) {
  Material particle;
  const double g = c.number("material.shear_modulus");
  particle.poisson_ratio = c.number("material.poisson_ratio");
  particle.youngs_modulus = 2.0 * g * (1.0 + particle.poisson_ratio);
  particle.density = c.number("material.density");
  Material substrate{c.number("substrate.youngs_modulus"), c.number("substrate.poisson_ratio"),
                     0.0};
  Material punch{c.number("punch.youngs_modulus"), c.number("punch.poisson_ratio"), 0.0};
  return {particle, substrate, punch};
}

std::uint16_t material_index(const std::string& name) {
  if (name == "particle") return kParticleMaterial;
  if (name == "substrate") return kSubstrateMaterial;
  if (name == "punch") return kPunchMaterial;
  throw ConfigError("unknown material '" + name + "'");
}

}  // namespace aggfit
