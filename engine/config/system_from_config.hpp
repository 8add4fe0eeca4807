// Translates a validated Config into engine options: the one place where config keys meet the
// engine's Options structs.
#pragma once

#include <vector>

#include "engine/config/config.hpp"
#include "engine/contact/material.hpp"
#include "engine/system/system.hpp"

namespace aggfit {

// Material table indices used by configs.
enum MaterialIndex : std::uint16_t {
  kParticleMaterial = 0,
  kSubstrateMaterial = 1,
  kPunchMaterial = 2
};

SystemOptions system_options(const Config& c);
// [particles, substrate, punch].
std::vector<Material> materials(const Config& c);
// "substrate" -> kSubstrateMaterial, ...
std::uint16_t material_index(const std::string& name);

}  // namespace aggfit
