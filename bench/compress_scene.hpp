// The compression scene shared by compress_bench and compare_lammps: a random packing of 3300
// silica spheres of 400 nm (the paper's aggregate size) in a 7.2 x 7.2 um box of five fixed walls,
// squeezed by a lid (the last wall) until the coordination number reaches 5. Hertz–Mindlin only.
#pragma once

#include <cstdio>
#include <memory>
#include <vector>

#include "engine/packing/random_packing.hpp"
#include "engine/system/system.hpp"

namespace aggfit::bench {

inline constexpr double kSide = 7.2e-6, kHeight = 9e-6;  // m

struct SceneOptions {
  int threads = 1;
  double rolling_friction = 0.01;  // MODEL.md §1; compare_lammps uses 0 (LAMMPS has no EDEM torque)
  bool silica_walls = false;       // walls of the particles' material (compare_lammps)
  double time_step = 0.0;          // s; 0 = 0.2 x Rayleigh time
};

inline std::unique_ptr<System> make_compress_system(const SceneOptions& options) {
  SystemOptions o;  // MODEL.md §1 silica: e = 0.85, mu_s = 0.4, mu_r = 0.01
  o.threads = options.threads;
  o.time_step = options.time_step;
  o.vdw.hamaker = 0.0;  // Hertz–Mindlin only
  o.interaction.rolling_friction = options.rolling_friction;
  const Material silica{2.0 * 3.1e10 * 1.17, 0.17, 2200.0}, glass{6.3e10, 0.22, 2500.0},
      steel{2.1e11, 0.30, 7800.0};
  auto s = std::make_unique<System>(o, std::vector<Material>{silica, glass, steel});
  auto wall = [&](Vec3 point, Vec3 normal, std::uint16_t mat) {
    PlaneWall w;
    w.point = point;
    w.normal = normal;
    w.material = options.silica_walls ? 0 : mat;
    return s->add_wall(w);
  };
  wall({0, 0, 0}, {0, 0, 1}, 1);
  wall({0, 0, 0}, {1, 0, 0}, 1);
  wall({kSide, 0, 0}, {-1, 0, 0}, 1);
  wall({0, 0, 0}, {0, 1, 0}, 1);
  wall({0, kSide, 0}, {0, -1, 0}, 1);
  wall({0, 0, kHeight}, {0, 0, -1}, 2);  // the lid: last wall
  return s;
}

// The random packing, added to `s`.
inline void add_random_packing(System& s) {
  PackingOptions p;
  p.count = 3300;
  p.diameter_min = p.diameter_max = 400e-9;
  p.box_max = {kSide, kSide, kHeight};
  p.seed = 2014;
  for (const auto& sp : random_packing(p))
    s.particles().add(static_cast<ParticleId>(s.particles().size()), sp.position, sp.radius,
                      2200.0);
}

// Squeezes fast until contacts form, then slowly until the coordination number reaches 5, then
// runs 5000 steps at 0.05 m/s, so what follows is a quasi-static compression.
inline void squeeze_to_coordination_5(System& s, bool verbose) {
  PlaneWall& lid = s.walls().back();
  auto squeeze = [&](double speed, double until_z, long max_steps) {
    lid.velocity = {0, 0, -speed};
    for (long k = 0; k < max_steps && s.coordination_number() < until_z; k += 500) {
      s.run(500);
      if (verbose)
        std::printf("  step %llu lid %.3f um Z %.2f overlap %.3g KE %.3g J\n",
                    static_cast<unsigned long long>(s.step_count()), lid.point.z * 1e6,
                    s.coordination_number(), s.max_overlap_ratio(), s.kinetic_energy());
    }
  };
  squeeze(4.0, 0.5, 1000000);
  squeeze(1.0, 4.9, 1000000);
  squeeze(0.05, 100.0, 5000);
}

}  // namespace aggfit::bench
