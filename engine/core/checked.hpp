// Counts computed from user input in floating point (steps of a duration, sites of a ball),
// converted to integers only when they are finite and plausible: a float-to-integer
// conversion out of range is undefined behaviour, and a count of 1e300 is a typo, not a run.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "engine/core/errors.hpp"

namespace aggfit {

// The most time steps aggfit starts: 1e9 steps of the paper's 3300 particles are about a week
// of one core (docs/performance.md); anything beyond is a unit or a typo.
inline constexpr double kMaxSteps = 1e9;

// `value` rounded up, if it is finite, >= 0 and <= limit; otherwise ConfigError "WHAT: is
// VALUE UNIT, more than LIMIT (HINT)". what names the key (or keys) that decide it.
inline std::uint64_t checked_count(double value, double limit, const std::string& what,
                                   const char* unit, const std::string& hint) {
  if (!(value >= 0.0 && value <= limit)) {
    char b[96];
    std::snprintf(b, sizeof b, ": gives %.3g %s, more than the %.3g aggfit runs", value, unit,
                  limit);
    throw ConfigError(what + b + (hint.empty() ? "" : " (" + hint + ")"));
  }
  return static_cast<std::uint64_t>(std::ceil(value));
}

// The memory a run needs per primary particle, bytes: 12.8 kB measured (maximum resident set
// of `aggfit indent`, 3,000 against 12,000 particles of 400 nm FCC, 5.6 bonds each, with the
// run's record and a snapshot), rounded up (docs/decisions.md 63).
inline constexpr double kBytesPerParticle = 16e3;

// The memory aggfit may plan on: the machine's physical memory, or the cgroup's limit where
// one is set (a container, a Slurm job), bytes.
double available_memory();

// ConfigError "WHAT: N particles need about X GB, more than this machine's Y GB" when
// `particles` x kBytesPerParticle exceeds available_memory(); the run would otherwise
// swap or be killed hours in. what names the key (or keys) that decide the count.
void check_memory(double particles, const std::string& what);

}  // namespace aggfit
