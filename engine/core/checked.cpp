#include "engine/core/checked.hpp"

#include <unistd.h>

#include <algorithm>
#include <fstream>

namespace aggfit {

double available_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  double bytes =
      pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
  // cgroup v2 (memory.max: bytes or "max"), else v1.
  for (const char* file :
       {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(file);
    double limit = 0.0;
    if (in >> limit && limit > 0.0) {
      bytes = bytes > 0.0 ? std::min(bytes, limit) : limit;
      break;
    }
  }
  return bytes;
}

void check_memory(double particles, const std::string& what) {
  const double need = particles * kBytesPerParticle, have = available_memory();
  if (have > 0.0 && need > have) {
    char b[160];
    std::snprintf(b, sizeof b,
                  ": %.3g particles need about %.3g GB, more than the %.3g GB of memory this "
                  "machine has",
                  particles, need * 1e-9, have * 1e-9);
    throw ConfigError(what + b);
  }
}

}  // namespace aggfit
