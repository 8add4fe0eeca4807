#include "engine/protocol/simulate_scenario.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "engine/config/system_from_config.hpp"
#include "engine/core/checked.hpp"
#include "engine/core/errors.hpp"
#include "engine/io/particle_table.hpp"
#include "engine/packing/lattice.hpp"
#include "engine/packing/random_packing.hpp"

namespace aggfit {

std::unique_ptr<System> build_simulate_scenario(const Config& c) {
  auto system = std::make_unique<System>(system_options(c), materials(c));
  const double density = c.number("material.density");
  Particles& p = system->particles();
  if (c.text("simulate.source") == "table") {
    std::string path = c.text("simulate.table");
    if (path.empty())
      throw ConfigError(c.origin() + ": simulate.table: required when source is 'table'");
    // Relative table paths are relative to the config file.
    if (std::filesystem::path(path).is_relative() && c.origin().find('/') != std::string::npos)
      path = (std::filesystem::path(c.origin()).parent_path() / path).string();
    const auto spheres = read_particle_table(path);
    for (std::size_t k = 0; k < spheres.size(); ++k)
      p.add(static_cast<ParticleId>(k), spheres[k].position, spheres[k].radius, density);
  } else if (c.text("simulate.source") == "lattice") {
    LatticeOptions o;
    o.lattice = c.text("simulate.lattice.structure") == "hcp" ? Lattice::kHcp : Lattice::kFcc;
    o.diameter = c.number("particles.diameter");
    o.gap = c.number("simulate.lattice.gap");
    o.ball_radius = c.number("simulate.lattice.ball_radius");
    o.centre = c.vector3("simulate.lattice.centre");
    const double expected = 0.74 * std::pow(2.0 * o.ball_radius / (o.diameter + o.gap), 3);
    checked_count(expected, 1e8, c.origin() + ": simulate.lattice.ball_radius", "lattice sites",
                  "");
    check_memory(expected, c.origin() + ": simulate.lattice.ball_radius");
    const auto sites = lattice_ball(o);
    if (sites.empty())
      throw ConfigError(c.origin() + ": simulate.lattice.ball_radius: the ball holds no site");
    for (std::size_t k = 0; k < sites.size(); ++k)
      p.add(static_cast<ParticleId>(k), sites[k], 0.5 * o.diameter, density);
  } else {
    PackingOptions o;
    o.count = static_cast<std::size_t>(c.integer("simulate.packing.count"));
    o.diameter_min = c.number("simulate.packing.diameter_min");
    if (o.diameter_min == 0.0) o.diameter_min = c.number("particles.diameter");
    o.diameter_max = c.number("simulate.packing.diameter_max");
    if (o.diameter_max == 0.0) o.diameter_max = o.diameter_min;
    if (o.diameter_max < o.diameter_min)
      throw ConfigError(c.origin() + ": simulate.packing.diameter_max: must be >= diameter_min");
    o.box_min = c.vector3("simulate.packing.box_min");
    o.box_max = c.vector3("simulate.packing.box_max");
    o.speed = c.number("simulate.packing.speed");
    o.seed = static_cast<std::uint64_t>(c.integer("simulate.packing.seed"));
    std::vector<PackedSphere> spheres;
    try {
      spheres = random_packing(o);
    } catch (const std::runtime_error& e) {
      throw ConfigError(c.origin() + ": simulate.packing: " + e.what());
    }
    for (std::size_t k = 0; k < spheres.size(); ++k)
      p.add(static_cast<ParticleId>(k), spheres[k].position, spheres[k].radius, density, 0,
            spheres[k].velocity);
  }
  if (c.list_size("simulate.walls") > System::kMaxWalls)
    throw ConfigError(c.origin() + ": simulate.walls: at most 64 walls");
  for (std::size_t w = 0; w < c.list_size("simulate.walls"); ++w) {
    const std::string k = "simulate.walls." + std::to_string(w) + ".";
    PlaneWall wall;
    wall.name = c.text(k + "name");
    for (std::size_t e = 0; e < w; ++e)  // the summary's forces are by wall name
      if (c.text("simulate.walls." + std::to_string(e) + ".name") == wall.name)
        throw ConfigError(c.origin() + ": " + k + "name: '" + wall.name +
                          "' is the name of simulate.walls." + std::to_string(e) + " too");
    wall.point = c.vector3(k + "point");
    wall.normal = c.vector3(k + "normal");
    if (norm(wall.normal) == 0.0)
      throw ConfigError(c.origin() + ": " + k + "normal: must not be zero");
    wall.material = material_index(c.text(k + "material"));
    const std::size_t index = system->add_wall(wall);
    const Vec3 v = c.vector3(k + "velocity");
    system->add_motion(WallMotion(index, v, c.number(k + "travel"), c.boolean(k + "reverse")));
  }
  if (c.boolean("simulate.create_bonds")) system->create_bonds(c.number("bond.create_gap"));
  return system;
}

}  // namespace aggfit
