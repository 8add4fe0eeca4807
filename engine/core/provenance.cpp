#include "engine/core/provenance.hpp"

#include <mutex>

#include "engine/core/version.hpp"

namespace aggfit {

namespace {
std::mutex g_mutex;
std::string g_hash;  // guarded by g_mutex: the Python module may run commands from threads
}  // namespace

void set_config_hash(const std::string& hash) {
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_hash = hash;
}

std::string config_hash() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  return g_hash;
}

std::string provenance_line() {
  const std::string hash = config_hash();
  return std::string("aggfit ") + version() + (hash.empty() ? "" : ", config " + hash);
}

}  // namespace aggfit
