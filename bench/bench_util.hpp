// Shared pieces of the benchmark programs: the machine line and robust timing.
#pragma once

#include <algorithm>
#include <chrono>
#include <fstream>
#include <string>
#include <vector>

namespace aggfit::bench {

inline std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Timing {
  double total_seconds = 0;   // all chunks
  double median_seconds = 0;  // the median chunk times the chunk count
};

// Runs `work` in `chunks` calls and reports the total and the median-based time; this VM's
// speed varies by up to ~15 % from one second to the next, and the median resists that.
template <typename Work>
Timing time_in_chunks(int chunks, Work&& work) {
  std::vector<double> seconds;
  const auto t0 = std::chrono::steady_clock::now();
  for (int c = 0; c < chunks; ++c) {
    const auto tc = std::chrono::steady_clock::now();
    work();
    seconds.push_back(seconds_since(tc));
  }
  Timing t;
  t.total_seconds = seconds_since(t0);
  std::sort(seconds.begin(), seconds.end());
  t.median_seconds = chunks * seconds[seconds.size() / 2];
  return t;
}

}  // namespace aggfit::bench
