// The equilibrated start of the indentation (MODEL.md §8, decision 10), before any bond exists:
// the aggregate placed on the load axis on the substrate, relaxed there with every interaction
// of the test on (Hertz–Mindlin, vdW between all pairs and with the substrate, gravity) under
// local damping until its kinetic energy is negligible, and stopped. prepare_indentation()
// bonds it and places the punch.
//
// Nothing of the relaxation depends on the bonds (made after it), the test's damping, the
// breakage analysis or the punch protocol, so a calibration of N and Nsf relaxes its aggregate
// once: a process-wide cache keeps the recent relaxed systems (every one up to 100,000 particles
// in all, the four latest whatever their size), keyed by the aggregate and
// every model number the relaxation reads, and hands out copies. A copy continues bitwise as
// the relaxed system itself would (System is a value type), so a hit changes no result, only
// the time: test RelaxedStartCache.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>

#include "engine/system/system.hpp"

namespace aggfit {

class Config;
struct Aggregate;

struct RelaxedStart {
  System system;  // relaxed, at rest, no bonds; the punch out of reach above it
  std::size_t substrate = 0, punch = 1;  // wall indices
  std::uint64_t steps = 0;               // steps of the relaxation
  double kinetic_ratio = 0;              // kinetic over cohesive energy at its end
  bool converged = true;                 // false: it stopped at max_steps above the tolerance
};

// Called every 200 steps of the relaxation with the steps so far.
using RelaxationProgress = std::function<void(std::uint64_t steps)>;

// The relaxed start of `aggregate` under `config` (physical units), from the cache when the
// same aggregate and model numbers were relaxed before. The system has the config's bond law
// and thread count.
RelaxedStart relaxed_start(const Config& config, const Aggregate& aggregate,
                           const RelaxationProgress& progress = {});

// The cache's counters since the last clear, and clearing it (tests, memory).
struct RelaxedStartCacheStats {
  std::size_t hits = 0, misses = 0, entries = 0;
};
RelaxedStartCacheStats relaxed_start_cache_stats();
void clear_relaxed_start_cache();

}  // namespace aggfit
