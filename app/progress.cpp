#include "app/progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/checked.hpp"

namespace aggfit::cli {

namespace {
Progress::Sink& sink() {
  static Progress::Sink s;
  return s;
}
}  // namespace

void Progress::set_sink(Sink s) { sink() = std::move(s); }

Progress::Progress(std::string what, double total, std::string unit, bool enabled)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(enabled),
      terminal_(isatty(2) != 0) {
  start_ = last_ = std::chrono::steady_clock::now();
  if (terminal_) {
    winsize w{};
    if (ioctl(2, TIOCGWINSZ, &w) == 0 && w.ws_col >= 40) width_ = w.ws_col;
  }
}

Progress::~Progress() { finish(); }

std::string Progress::line(const std::string& what, double done, double total,
                           const std::string& unit, double seconds_left, const std::string& extra,
                           std::size_t width) {
  char b[160];
  const double share = total > 0 ? 100.0 * done / total : 0.0;
  if (unit == "%" || unit.empty())
    std::snprintf(b, sizeof b, "%s %.1f%%", what.c_str(), share);
  else
    std::snprintf(b, sizeof b, "%s %.1f%% (%.0f/%.0f %s)", what.c_str(), share, done, total,
                  unit.c_str());
  std::string out = b;
  if (seconds_left >= 0.0 && std::isfinite(seconds_left))
    out += ", " + duration_words(seconds_left) + " left";
  if (!extra.empty()) out += "; " + extra;
  if (out.size() > width) out.resize(width);
  return out;
}

void Progress::update(double done, const std::string& extra, double seconds_left) {
  const auto now = std::chrono::steady_clock::now();
  if (sink()) {
    if (std::chrono::duration<double>(now - last_).count() < 0.5 && done < total_) return;
    last_ = now;
    sink()(what_, done, total_, extra);
    return;
  }
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double first = terminal_ ? 2.0 : 10.0, every = terminal_ ? 0.5 : 10.0;
  if (elapsed < first || std::chrono::duration<double>(now - last_).count() < every) return;
  last_ = now;
  if (seconds_left < 0.0) {
    const double rate = done / elapsed;
    seconds_left = rate > 0 ? (total_ - done) / rate : -1.0;
  }
  if (terminal_) {
    const std::string text =
        line(what_, done, total_, unit_, seconds_left, extra, width_ > 1 ? width_ - 1 : 1);
    // Spaces over what is left of a longer previous line.
    std::fprintf(stderr, "\r%s%*s", text.c_str(),
                 static_cast<int>(last_length_ > text.size() ? last_length_ - text.size() : 0), "");
    last_length_ = text.size();
    shown_ = true;
  } else {
    std::fprintf(
        stderr, "%s\n",
        line("aggfit " + what_ + ":", done, total_, unit_, seconds_left, extra, 150).c_str());
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (shown_) {
    std::fprintf(stderr, "\r%*s\r", static_cast<int>(last_length_), "");
    std::fflush(stderr);
  }
  shown_ = false;
  last_length_ = 0;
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

std::pair<double, double> IndentationEta::update(const std::vector<IndentationSample>& series,
                                                 double now) {
  if (series.size() < 2) return {0.0, -1.0};
  const IndentationSample& last = series.back();
  if (!started_) {
    started_ = true;
    t0_ = now;
    h0_ = last.h;
  }
  const double span = h_max_ - h0_;
  if (!last.unloading) {
    const double f = std::clamp((last.h - h0_) / span, 0.0, 1.0);
    const double elapsed = now - t0_;
    if (!(f > 0.02) || elapsed <= 0) return {0.5 * f, -1.0};
    const double per_metre = elapsed / (last.h - h0_);
    // Tangent stiffness over the last 5 % of h_max of the record.
    std::size_t k = series.size() - 1;
    while (k > 0 && last.h - series[k].h < 0.05 * h_max_) --k;
    const double dh = last.h - series[k].h;
    const double stiffness = dh > 0 ? (last.punch_force - series[k].punch_force) / dh : 0.0;
    // The share of h that comes back, at the tangent stiffness, taken to hold at h_max.
    const double h_now = std::max(last.h, 0.0);
    const double back = stiffness > 0 && h_now > 0
                            ? std::clamp(last.punch_force / (stiffness * h_now), 0.0, 1.0)
                            : 1.0;
    const double recovery = back * h_max_;
    const double left = ((h_max_ - last.h) + recovery) * per_metre;
    return {0.5 * f, left};
  }
  if (!unloading_) {
    unloading_ = true;
    turn_force_ = std::max(last.punch_force, 1e-300);
    samples_.clear();
  }
  samples_.push_back({now, last.punch_force});
  const double f = std::clamp(1.0 - last.punch_force / turn_force_, 0.0, 1.0);
  // The force's rate of fall over the last third of the unloading's wall time.
  const double since = now - samples_.front().first;
  std::size_t k = 0;
  while (k + 1 < samples_.size() && now - samples_[k + 1].first > since / 3.0) ++k;
  const double dt = now - samples_[k].first, df = samples_[k].second - last.punch_force;
  // On F ~ u^m (u the travel left) the travel left is m F / |dF/du|: m = 1.25, between a flat
  // punch's 1 and Hertz's 1.5 (Oliver and Pharr's unloading exponents).
  const double left = dt > 1.0 && df > 0 ? 1.25 * std::max(last.punch_force, 0.0) * dt / df : -1.0;
  return {0.5 + 0.5 * f, left};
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
