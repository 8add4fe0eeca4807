// Engine throughput with bonds: an FCC ball of silica spheres of 400 nm, 1 nm apart, with a
// third of the sites left empty so that ~3300 particles remain with about 8 bonds each (all
// nearest neighbors bonded), pressed between a substrate and a flat punch so that bonds break;
// Hertz–Mindlin, solid bonds and van der Waals all active. Prints particle-steps per second and ns
// per particle-step on one thread (and on all threads) with the machine.
//
//   build/release/bench/bonded_bench [timed_steps [max_threads]]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_util.hpp"
#include "engine/core/random.hpp"
#include "engine/packing/lattice.hpp"
#include "engine/system/system.hpp"

using namespace aggfit;
using aggfit::bench::cpu_model;
using aggfit::bench::seconds_since;

int main(int argc, char** argv) {
  const long timed_steps = argc > 1 ? std::atol(argv[1]) : 20000;
  const int all =
      argc > 2 ? std::atoi(argv[2]) : static_cast<int>(std::thread::hardware_concurrency());

  SystemOptions o;               // MODEL.md §1 defaults: vdW 6.5e-20 J, bonds R_b = 20 nm
  o.bond.strength_factor = 1.0;  // MODEL.md §1 default; bonds under the punch break
  const Material silica{2.0 * 3.1e10 * 1.17, 0.17, 2200.0}, glass{6.3e10, 0.22, 2500.0},
      steel{2.1e11, 0.30, 7800.0};
  System s(o, {silica, glass, steel});
  LatticeOptions l;
  l.gap = 1e-9;
  l.ball_radius = 3.75e-6;
  std::vector<Vec3> sites;
  Random rng(8);
  for (const Vec3& x : lattice_ball(l))
    if (rng.uniform() >= 1.0 / 3.0) sites.push_back(x);  // vacancies: 12 x 2/3 = 8 neighbors
  for (std::size_t k = 0; k < sites.size(); ++k)
    s.particles().add(static_cast<ParticleId>(k), sites[k], 0.5 * l.diameter, silica.density);
  s.create_bonds(2e-9);

  double zmin = 1e300, zmax = -1e300;
  for (const Vec3& x : sites) {
    zmin = std::min(zmin, x.z);
    zmax = std::max(zmax, x.z);
  }
  PlaneWall floor, punch;
  floor.point = {0, 0, zmin - 0.5 * l.diameter};
  floor.material = 1;
  punch.point = {0, 0, zmax + 0.5 * l.diameter};
  punch.normal = {0, 0, -1};
  punch.velocity = {0, 0, -0.05};
  punch.material = 2;
  s.add_wall(floor);
  s.add_wall(punch);
  s.initialize();
  std::printf("bonded ball: %zu particles, %zu bonds (coordination %.2f), dt %.3g s (%s)\n",
              s.particles().size(), s.bonds().size(),
              s.bonds().coordination_number(s.particles().size()), s.time_step(),
              s.time_step_source().c_str());
  std::printf("machine: %s, %u hardware threads\n", cpu_model().c_str(),
              std::thread::hardware_concurrency());
  for (int threads : {1, all}) {
    s.set_threads(threads);
    const std::size_t intact0 = s.bonds().intact_count();
    const bench::Timing timing =
        bench::time_in_chunks(5, [&] { s.run(static_cast<std::uint64_t>(timed_steps / 5)); });
    const double total_wall = timing.total_seconds, wall = timing.median_seconds;
    const double ps = static_cast<double>(s.particles().size()) * timed_steps;
    std::printf(
        "threads %d: %ld steps in %.2f s, median chunk: %.3g particle-steps/s, %.1f "
        "ns/particle-step "
        "(%zu bonds broke, %zu contacts, punch force %.3g N)\n",
        threads, timed_steps, total_wall, ps / wall, 1e9 * wall / ps,
        intact0 - s.bonds().intact_count(), s.contact_count(), s.walls()[1].force.z);
    if (threads == all) break;
  }
  return 0;
}
