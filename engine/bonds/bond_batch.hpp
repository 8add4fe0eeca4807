// Bonds evaluated four at a time: the engine's bond loop. Each lane runs bond_math::step exactly
// as SolidBond::evaluate does for one bond, so results are bitwise those of the scalar law,
// whatever the batch composition. On CPUs with AVX2 a clone of the kernel uses 4-wide vectors
// (GCC target_clones, chosen at load time); elsewhere the same code runs on SSE2.
#pragma once

#include <cstdint>

#include "engine/bonds/bond_table.hpp"
#include "engine/bonds/solid_bond.hpp"
#include "engine/particles/particles.hpp"

namespace aggfit {

// Advances bonds list[0 .. count) (1 <= count <= 4) of `table` by one step of the particles in
// `p` and stores each one's result in out[0 .. count). Bonds must be intact.
void evaluate_bond_batch(const SolidBond& law, const Particles& p, BondTable& table,
                         const std::uint32_t* list, int count, double dt, BondResult* out);

}  // namespace aggfit
