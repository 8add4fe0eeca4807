#include "app/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace aggfit::cli {

Progress::Progress(std::string what, double total, std::string unit, bool enabled)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(enabled && isatty(2)) {
  start_ = last_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { finish(); }

void Progress::update(double done, const std::string& extra) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 2.0 || std::chrono::duration<double>(now - last_).count() < 0.5) return;
  last_ = now;
  const double rate = done / elapsed;
  const double left = rate > 0 ? (total_ - done) / rate : 0.0;
  std::fprintf(stderr, "\r%s: %5.1f%%  %.0f/%.0f %s  %.3g %s/s  %.0f s left%s%s   ", what_.c_str(),
               100.0 * done / total_, done, total_, unit_.c_str(), rate, unit_.c_str(), left,
               extra.empty() ? "" : "  ", extra.c_str());
  std::fflush(stderr);
  shown_ = true;
}

void Progress::finish() {
  if (shown_) {
    std::fprintf(stderr, "\r%*s\r", 100, "");
    std::fflush(stderr);
  }
  shown_ = false;
}

}  // namespace aggfit::cli
