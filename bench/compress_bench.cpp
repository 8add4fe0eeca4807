// Engine throughput: a dense random packing of 3300 silica spheres of 400 nm (the paper's
// aggregate size) compressed between two walls, Hertz–Mindlin only (no bonds, no vdW).
// Prints particle-steps per second and nanoseconds per particle-step on one thread (and on
// all threads), the coordination number during the timed phase, and the machine.
//
//   build/release/bench/compress_bench [timed_steps [max_threads]]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_util.hpp"
#include "bench/compress_scene.hpp"
#include "engine/system/system.hpp"

using namespace aggfit;
using aggfit::bench::cpu_model;
using aggfit::bench::seconds_since;

int main(int argc, char** argv) {
  const long timed_steps = argc > 1 ? std::atol(argv[1]) : 20000;
  const int all =
      argc > 2 ? std::atoi(argv[2]) : static_cast<int>(std::thread::hardware_concurrency());
  const bool verbose = std::getenv("BENCH_VERBOSE") != nullptr;

  // Preparation (not timed): squeeze fast until contacts form, then slowly until
  // the coordination number reaches 5, so the timed phase is a quasi-static compression.
  // Prepared on one thread: a single-thread measurement right after an OpenMP team of two ran
  // is ~15 % slower on this VM (measured; cause not pinned down), so one thread comes first.
  auto s = bench::make_compress_system({});
  bench::add_random_packing(*s);
  PlaneWall& lid = s->walls().back();
  // BENCH_STATE=file caches the prepared packing (positions, velocities, spins, lid) for quick
  // profiling runs; contact histories are not cached, so the first steps differ slightly.
  const char* cache = std::getenv("BENCH_STATE");
  bool loaded = false;
  if (cache) {
    if (FILE* f = std::fopen(cache, "rb")) {
      Particles& p = s->particles();
      loaded = std::fread(p.position.data(), sizeof(Vec3), p.size(), f) == p.size() &&
               std::fread(p.velocity.data(), sizeof(Vec3), p.size(), f) == p.size() &&
               std::fread(p.omega.data(), sizeof(Vec3), p.size(), f) == p.size() &&
               std::fread(&lid.point, sizeof(Vec3), 1, f) == 1;
      std::fclose(f);
    }
  }
  s->initialize();
  const auto t_prep = std::chrono::steady_clock::now();
  if (loaded) {
    lid.velocity = {0, 0, -0.05};
    s->run(2000);
  } else {
    bench::squeeze_to_coordination_5(*s, verbose);
    if (cache) {
      if (FILE* f = std::fopen(cache, "wb")) {
        const Particles& p = s->particles();
        // Storage is sorted spatially; save by ID, the order make_packing() creates.
        std::vector<Vec3> x(p.size()), v(p.size()), w(p.size());
        for (std::size_t a = 0; a < p.size(); ++a) {
          x[p.id[a]] = p.position[a];
          v[p.id[a]] = p.velocity[a];
          w[p.id[a]] = p.omega[a];
        }
        std::fwrite(x.data(), sizeof(Vec3), x.size(), f);
        std::fwrite(v.data(), sizeof(Vec3), v.size(), f);
        std::fwrite(w.data(), sizeof(Vec3), w.size(), f);
        std::fwrite(&lid.point, sizeof(Vec3), 1, f);
        std::fclose(f);
      }
    }
  }
  if (s->coordination_number() < 4.5) {
    std::fprintf(stderr, "compress_bench: packing did not reach coordination 5\n");
    return 1;
  }
  std::printf("prepared in %.1f s: %zu particles, coordination %.2f, lid at %.3f um, dt %.3g s\n",
              seconds_since(t_prep), s->particles().size(), s->coordination_number(),
              lid.point.z * 1e6, s->time_step());
  std::printf("machine: %s, %u hardware threads\n", cpu_model().c_str(),
              std::thread::hardware_concurrency());

  for (int threads : {1, all}) {
    s->set_threads(threads);
    const double z0 = s->coordination_number();
    const std::size_t builds0 = s->neighbors().builds();
    const bench::Timing timing =
        bench::time_in_chunks(5, [&] { s->run(static_cast<std::uint64_t>(timed_steps / 5)); });
    const double total_wall = timing.total_seconds, wall = timing.median_seconds;
    const double ps = static_cast<double>(s->particles().size()) * timed_steps;
    std::printf(
        "threads %d: %ld steps in %.2f s, median chunk: %.3g particle-steps/s, %.1f "
        "ns/particle-step "
        "(coordination %.2f -> %.2f, %zu neighbor builds, %zu listed pairs)\n",
        threads, timed_steps, total_wall, ps / wall, 1e9 * wall / ps, z0, s->coordination_number(),
        s->neighbors().builds() - builds0, s->neighbors().pair_count());
    if (threads == all) break;
  }
  return 0;
}
