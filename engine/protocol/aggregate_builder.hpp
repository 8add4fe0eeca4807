// Aggregates (MODEL.md §8): random aggregates by centripetal aggregation (paper §2.3) and balls
// cut from FCC/HCP lattices with optional vacancies, built from the `aggregate.*` config block;
// loaded from HDF5 (aggregate.h5 of `aggfit generate`) or a plain particle table.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/config/config.hpp"
#include "engine/core/vec3.hpp"

namespace aggfit {

class Hdf5File;

// Spheres in ID order (ID = index), centred on their centroid, radii in m.
struct Aggregate {
  std::vector<Vec3> position;  // m
  std::vector<double> radius;  // m
  std::string structure;       // "random", "fcc", "hcp", "file"
  std::uint64_t seed = 0;
  std::string source;       // where it came from (config or file)
  std::uint64_t steps = 0;  // DEM steps the aggregation took (random only)
  std::size_t size() const { return position.size(); }
};

// Progress of a build: what is happening and a fraction in [0, 1] when known (else < 0).
using BuildProgress = std::function<void(const std::string& what, double fraction)>;

// Builds the aggregate the config describes. Bit-for-bit reproducible from config and seed.
// Throws ConfigError for impossible settings, SimulationDiverged when aggregation does not
// settle within aggregate.max_steps.
Aggregate build_aggregate(const Config& config, const BuildProgress& progress = {});

// HDF5: group `group` with id, position [N, 3] (m) and radius (m), and its attributes.
void write_aggregate(Hdf5File& file, const std::string& group, const Aggregate& a);
// Loads an aggregate from an HDF5 file (`/aggregate` of aggregate.h5 or run.h5) or, for any
// other extension, a particle table (x y z radius, units in the header). Throws
// DataFormatError naming the file.
Aggregate load_aggregate(const std::string& path);

}  // namespace aggfit
