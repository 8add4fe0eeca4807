#include "engine/config/system_from_config.hpp"

#include "engine/core/errors.hpp"
#include "engine/system/system_binding.hpp"

namespace aggfit {

SystemOptions system_options(const Config& c) {
  SystemOptions o;
  binding::read(c, system_binding(), o);
  binding::read(c, interaction_binding(), o.interaction);
  binding::read(c, bond_binding(), o.bond);  // youngs_modulus 0: the System's particle E
  binding::read(c, vdw_binding(), o.vdw);
  o.gravity = c.vector3("gravity");
  o.threads = static_cast<int>(c.integer("parallel.threads"));
  // The bound keys were checked at load; this adds the rules across keys (vdw.cutoff >
  // vdw.min_separation), stated once, in SystemOptions::validate.
  if (const std::string error = o.validate(); !error.empty())
    throw ConfigError(c.origin() + ": " + error);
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
