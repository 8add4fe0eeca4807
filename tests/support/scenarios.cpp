#include "tests/support/scenarios.hpp"

#include "engine/packing/random_packing.hpp"

namespace aggfit::testing {

Material silica() { return {2.0 * 3.1e10 * 1.17, 0.17, 2200.0}; }
Material glass() { return {6.3e10, 0.22, 2500.0}; }

SystemOptions options_with(double restitution, double friction, double rolling_friction) {
  SystemOptions o;
  o.interaction.restitution = restitution;
  o.interaction.friction = friction;
  o.interaction.rolling_friction = rolling_friction;
  o.vdw.hamaker = 0.0;  // Hertz–Mindlin only unless a test switches vdW on
  return o;
}

std::unique_ptr<System> make_system(const SystemOptions& o) {
  return std::make_unique<System>(o, std::vector<Material>{silica(), glass()});
}

std::unique_ptr<System> make_gas_in_box(const SystemOptions& o, std::size_t count, double side,
                                        double speed, std::uint64_t seed) {
  auto s = make_system(o);
  PackingOptions p;
  p.count = count;
  p.diameter_min = 0.8 * 400e-9;
  p.diameter_max = 1.2 * 400e-9;
  p.box_min = {0, 0, 0};
  p.box_max = {side, side, side};
  p.speed = speed;
  p.seed = seed;
  const auto spheres = random_packing(p);
  for (std::size_t k = 0; k < spheres.size(); ++k)
    s->particles().add(static_cast<ParticleId>(k), spheres[k].position, spheres[k].radius,
                       silica().density, 0, spheres[k].velocity);
  const Vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const Vec3& n : normals) {
    PlaneWall w;
    w.normal = n;
    w.point = Vec3{n.x < 0 ? side : 0.0, n.y < 0 ? side : 0.0, n.z < 0 ? side : 0.0};
    w.material = 1;
    s->add_wall(w);
  }
  return s;
}

}  // namespace aggfit::testing
