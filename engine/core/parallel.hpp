// Per-step loops over particles, split statically over OpenMP threads, that run inline when
// there is one thread. libgomp closes even a team of one with a barrier that makes a futex
// system call, so a `#pragma omp parallel for num_threads(1)` costs a system call per region:
// with four such regions a step they took a sixth of a 300-particle test's time, and
// every calibration runs its simulations on one thread each (docs/performance.md, session 22).
// The inline loop does the same operations in the same order: the results are bitwise those
// of the one-thread region.
#pragma once

#include <cstddef>

namespace aggfit {

// body(a) for a in [0, n): inline on one thread, schedule(static) on several.
template <typename Body>
inline void parallel_for(std::size_t n, int threads, const Body& body) {
  if (threads <= 1) {
    for (std::size_t a = 0; a < n; ++a) body(a);
    return;
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t a = 0; a < n; ++a) body(a);
}

// Whether test(a) holds for some a in [0, n). On one thread it stops at the first such a;
// test must have no side effects.
template <typename Test>
inline bool parallel_any(std::size_t n, int threads, const Test& test) {
  if (threads <= 1) {
    for (std::size_t a = 0; a < n; ++a)
      if (test(a)) return true;
    return false;
  }
  bool any = false;
#pragma omp parallel for schedule(static) reduction(|| : any) num_threads(threads)
  for (std::size_t a = 0; a < n; ++a) any = any || test(a);
  return any;
}

}  // namespace aggfit
