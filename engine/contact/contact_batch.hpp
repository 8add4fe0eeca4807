// Overlapping particle pairs evaluated four at a time: the engine's contact loop. Each lane runs
// contact_math::evaluate exactly as HertzMindlin::evaluate does for one contact, so results are
// bitwise those of the scalar law, whatever the batch composition (a test checks it). On CPUs
// with AVX2 a clone of the kernel uses 4-wide vectors (GCC target_clones, chosen at load time);
// elsewhere the same code runs on SSE2.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/contact/hertz_mindlin.hpp"
#include "engine/particles/particles.hpp"

namespace aggfit {

struct ContactBatchContext {
  const Particles* particles = nullptr;
  const HertzMindlin* laws = nullptr;  // laws[material_i * materials + material_j]
  std::size_t materials = 1;
  Vec3* history = nullptr;          // per listed pair: tangential history
  ContactMemory* memory = nullptr;  // per listed pair: the budget's memory of the last step
  double dt = 0.0;                  // s
  bool rolling = true;              // false only when every law has mu_r = 0
};

struct ContactLane {
  std::uint32_t pair = 0, i = 0, j = 0;  // listed pair and its particles (storage indices)
  bool cohesive = false;                 // the cohesion slot acts on it: geometry wanted
};

// What the cohesion slot needs of an overlapping pair: its unit normal i -> j, R* and the
// (negative) surface gap -delta, as the contact kernel computed them.
struct ContactGeometry {
  Vec3 n;
  double r_eff = 0, gap = 0;
};

// Evaluates contacts lanes[0 .. count) (1 <= count <= 4; every pair overlapping), advancing
// their history and memory, and stores each one's Hertz–Mindlin load in out[0 .. count) and,
// for cohesive lanes, its geometry in geometry[0 .. count); raises max_ratio to the largest
// delta / R*.
void evaluate_contact_batch(const ContactBatchContext& c, const ContactLane* lanes, int count,
                            PairLoad* out, ContactGeometry* geometry, double& max_ratio);

}  // namespace aggfit
