// Small systems shared by the physics tests.
#pragma once

#include <memory>

#include "engine/system/system.hpp"

namespace aggfit::testing {

// MODEL.md §1 silica (E = 2 G (1 + nu) with G = 3.1e10 Pa), glass substrate, steel punch.
Material silica();
Material glass();

// Options with the given interaction coefficients, van der Waals off, the rest at defaults.
SystemOptions options_with(double restitution, double friction, double rolling_friction);

// A system with materials {silica, glass}: particles use 0, walls 1.
std::unique_ptr<System> make_system(const SystemOptions& o);

// A gas of `count` silica spheres (diameters 0.8x..1.2x of 400 nm) with random velocities of
// `speed` in a closed box of side `side` made of six glass walls.
std::unique_ptr<System> make_gas_in_box(const SystemOptions& o, std::size_t count, double side,
                                        double speed, std::uint64_t seed);

}  // namespace aggfit::testing
