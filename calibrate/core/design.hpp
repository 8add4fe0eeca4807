// Space-filling designs on the unit box [0, 1]^d: Latin hypercube and the Sobol sequence
// (Joe & Kuo direction numbers). Used by the global stage of calibrations (MODEL.md §12) and
// by sweeps (§13).
#pragma once

#include <cstdint>
#include <vector>

namespace aggfit {

using Design = std::vector<std::vector<double>>;  // points, each of `dims` coordinates

// n points, one in each of the n strata of every coordinate, at a random place in it;
// deterministic for a seed.
Design latin_hypercube(int n, int dims, std::uint64_t seed);

// The Sobol points with indices skip, skip + 1, ..., skip + n - 1 (index 0 is the origin),
// in Gray-code order; dims <= kSobolMaxDims.
inline constexpr int kSobolMaxDims = 12;
Design sobol(int n, int dims, int skip = 1);

}  // namespace aggfit
