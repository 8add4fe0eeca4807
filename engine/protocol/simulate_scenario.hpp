// The `aggfit simulate` scenario: particles from a random packing or a table file, plane walls
// with prescribed motion (the `simulate.*` config block), run for `simulate.duration`.
#pragma once

#include <memory>

#include "engine/config/config.hpp"
#include "engine/system/system.hpp"

namespace aggfit {

// Builds the system (not yet initialized). Throws ConfigError for inconsistent settings (a
// packing that does not fit), DataFormatError for a bad particle table.
std::unique_ptr<System> build_simulate_scenario(const Config& config);

}  // namespace aggfit
