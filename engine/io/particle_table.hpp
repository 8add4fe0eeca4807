// Plain-text particle tables: one sphere per line, columns x, y, z and radius (or diameter),
// separated by whitespace, commas or semicolons; '#' starts a comment. The first non-comment
// line is the header and gives each column's unit in brackets:
//   x [nm]  y [nm]  z [nm]  radius [nm]
// Errors throw DataFormatError naming the file and line.
#pragma once

#include <string>
#include <vector>

#include "engine/core/vec3.hpp"

namespace aggfit {

struct TableSphere {
  Vec3 position;  // m
  double radius;  // m
};

std::vector<TableSphere> read_particle_table(const std::string& path);

}  // namespace aggfit
