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
