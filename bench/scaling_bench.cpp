// Engine cost against system size, memory per particle and the two-thread efficiency of one
// large simulation. The scene is the bonded-aggregate workload at any size: a ball cut from an
// FCC lattice of 400 nm silica spheres 1 nm apart, a third of the sites empty, every pair within
// 2 nm bonded (~8 bonds per particle), vdW on (MODEL.md §1 defaults), particles shaken with
// random velocities of 0.1 m/s: the bonds swing by ~2 nm, so Hertz–Mindlin contacts open and
// close while the bonds hold.
//
//   build/release/bench/scaling_bench              all sizes (1k, 3.3k, 10k, 30k, 100k; one
//                                                  process each, so memory is measured cleanly)
//                                                  and the 50k two-thread run
//   build/release/bench/scaling_bench N [threads]  one size; with threads > 1 the same system is
//                                                  also run on that many threads and compared bit
//                                                  by bit with the one-thread run
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_util.hpp"
#include "engine/core/random.hpp"
#include "engine/packing/lattice.hpp"
#include "engine/system/system.hpp"

using namespace aggfit;

namespace {

double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

std::unique_ptr<System> make_ball(long target, int threads) {
  SystemOptions o;  // MODEL.md §1: vdW 6.5e-20 J, bonds of 20 nm, e 0.85, mu 0.4, mu_r 0.01
  o.threads = threads;
  const Material silica{2.0 * 3.1e10 * 1.17, 0.17, 2200.0};
  auto s = std::make_unique<System>(o, std::vector<Material>{silica});
  LatticeOptions l;
  l.gap = 1e-9;
  // FCC fills 0.74 of space and 2/3 of the sites stay: N = 0.74 (2/3) (R_ball / r)^3.
  l.ball_radius = 0.5 * l.diameter * std::cbrt(static_cast<double>(target) / (0.74 * 2.0 / 3.0));
  Random rng(8);
  std::vector<Vec3> sites;
  for (const Vec3& x : lattice_ball(l))
    if (rng.uniform() >= 1.0 / 3.0) sites.push_back(x);
  // IDs in random order, as an aggregate's come: the engine must not rely on their locality.
  std::vector<ParticleId> ids(sites.size());
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = static_cast<ParticleId>(k);
  for (std::size_t k = ids.size(); k > 1; --k)
    std::swap(ids[k - 1], ids[static_cast<std::size_t>(rng.uniform() * static_cast<double>(k))]);
  for (std::size_t k = 0; k < sites.size(); ++k) {
    const Vec3 v{rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)};
    s->particles().add(ids[k], sites[k], 0.5 * l.diameter, silica.density, 0, v);
  }
  s->create_bonds(2e-9);
  s->initialize();
  return s;
}

int one_size(long target, int threads) {
  const double base = resident_bytes();
  auto s = make_ball(target, 1);
  s->run(20);  // warm-up: first neighbor rebuilds and page faults
  const double memory = resident_bytes() - base;
  const std::size_t n = s->particles().size();
  const long steps = std::clamp<long>(static_cast<long>(4e7 / static_cast<double>(n)), 20, 20000);
  const bench::Timing t1 =
      bench::time_in_chunks(5, [&] { s->run(static_cast<std::uint64_t>(steps / 5)); });
  const double ns = 1e9 * t1.median_seconds / (static_cast<double>(n) * steps);
  std::printf(
      "N %7zu: %.1f ns/particle-step (%.3g particle-steps/s), %zu bonds (%.2f/particle), "
      "%zu listed pairs, %.0f bytes/particle resident\n",
      n, ns, 1e9 / ns, s->bonds().intact_count(),
      2.0 * static_cast<double>(s->bonds().intact_count()) / static_cast<double>(n),
      s->neighbors().pair_count(), memory / static_cast<double>(n));
  if (threads <= 1) return 0;
  // The same system from the same start on `threads` threads, against one thread.
  auto one = make_ball(target, 1);
  auto many = make_ball(target, threads);
  one->run(20);
  many->run(20);
  const bench::Timing a =
      bench::time_in_chunks(5, [&] { one->run(static_cast<std::uint64_t>(steps / 5)); });
  const bench::Timing b =
      bench::time_in_chunks(5, [&] { many->run(static_cast<std::uint64_t>(steps / 5)); });
  const Particles& p = one->particles();
  const Particles& q = many->particles();
  bool same = p.size() == q.size();
  std::vector<std::size_t> po = p.id_order(), qo = q.id_order();
  for (std::size_t k = 0; same && k < po.size(); ++k) {
    same = std::memcmp(&p.position[po[k]], &q.position[qo[k]], sizeof(Vec3)) == 0 &&
           std::memcmp(&p.velocity[po[k]], &q.velocity[qo[k]], sizeof(Vec3)) == 0 &&
           std::memcmp(&p.omega[po[k]], &q.omega[qo[k]], sizeof(Vec3)) == 0;
  }
  std::printf(
      "N %7zu on %d threads: %.1f ns/particle-step against %.1f on one: speed-up %.2f, "
      "efficiency %.0f %%; states after %ld steps bitwise identical: %s\n",
      n, threads, 1e9 * b.median_seconds / (static_cast<double>(n) * steps),
      1e9 * a.median_seconds / (static_cast<double>(n) * steps),
      a.median_seconds / b.median_seconds, 100.0 * a.median_seconds / b.median_seconds / threads,
      steps + 20, same ? "yes" : "NO");
  return same ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) return one_size(std::atol(argv[1]), argc > 2 ? std::atoi(argv[2]) : 1);
  std::printf("machine: %s, %u hardware threads\n", bench::cpu_model().c_str(),
              std::thread::hardware_concurrency());
  std::fflush(stdout);  // before the children's lines
  int status = 0;
  for (long n : {1000L, 3300L, 10000L, 30000L, 100000L}) {
    const std::string command = std::string(argv[0]) + " " + std::to_string(n);
    status |= std::system(command.c_str());
  }
  const std::string command = std::string(argv[0]) + " 50000 2";
  status |= std::system(command.c_str());
  return status == 0 ? 0 : 1;
}
