#include "app/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "engine/core/checked.hpp"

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

LongRunNotice::LongRunNotice(std::string what, bool enabled, Progress* progress, double threshold)
    : what_(std::move(what)), enabled_(enabled), progress_(progress), threshold_(threshold) {}

void LongRunNotice::observe(double done, double planned, std::size_t particles,
                            const std::string& note) {
  if (!enabled_ || printed_ || !(planned > 0.0)) return;
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    start_ = now;
    done0_ = done;
    return;
  }
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 2.0 || !(done > done0_)) return;
  const double rate = (done - done0_) / elapsed;  // steps per second
  const double total = planned / rate;
  printed_ = true;  // judged once, on the first measured rate
  if (!(total > threshold_)) return;
  if (progress_) progress_->finish();
  std::fprintf(stderr,
               "%s: %zu particles (about %s), %.3g steps: about %s at this "
               "run's %.3g steps/s (%.3g particle-steps/s)%s%s\n",
               what_.c_str(), particles,
               memory_words(static_cast<double>(particles) * kBytesPerParticle).c_str(), planned,
               duration_words(total).c_str(), rate, rate * static_cast<double>(particles),
               note.empty() ? "" : "; ", note.c_str());
  std::fflush(stderr);
}

std::string memory_words(double bytes) {
  char b[32];
  if (bytes < 1e9)
    std::snprintf(b, sizeof b, "%.2g MB", bytes * 1e-6);
  else
    std::snprintf(b, sizeof b, "%.2g GB", bytes * 1e-9);
  return b;
}

std::string duration_words(double seconds) {
  char b[32];
  if (seconds < 90.0)
    std::snprintf(b, sizeof b, "%.0f s", seconds);
  else if (seconds < 5400.0)
    std::snprintf(b, sizeof b, "%.0f min", seconds / 60.0);
  else if (seconds < 2.0 * 86400.0)
    std::snprintf(b, sizeof b, "%.2g h", seconds / 3600.0);
  else
    std::snprintf(b, sizeof b, "%.2g days", seconds / 86400.0);
  return b;
}

}  // namespace aggfit::cli
