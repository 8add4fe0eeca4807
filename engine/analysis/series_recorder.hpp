// Records a time series of system-level quantities at a fixed step interval (an analyzer:
// it reads state and never changes it).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/core/vec3.hpp"
#include "engine/system/system.hpp"

namespace aggfit {

class Hdf5File;

class SeriesRecorder {
 public:
  explicit SeriesRecorder(std::uint64_t interval) : interval_(interval == 0 ? 1 : interval) {}

  // Records if the system's step count is a multiple of the interval (always at step 0).
  void maybe_record(const System& s);
  void record(const System& s);
  std::size_t size() const { return time_.size(); }

  // Writes the series under `group` ("/series"): time, kinetic_energy, contact_count,
  // coordination_number, max_overlap_ratio, wall_force [T, W, 3], wall_position [T, W, 3].
  void write(Hdf5File& file, const std::string& group) const;

  const std::vector<double>& time() const { return time_; }
  const std::vector<double>& kinetic_energy() const { return kinetic_; }
  const std::vector<double>& coordination_number() const { return coordination_; }
  // Largest recorded push of the particles on wall w, max over samples of -F_w . n_w (N).
  double peak_push(std::size_t wall, const Vec3& normal) const;

 private:
  std::uint64_t interval_;
  std::uint64_t last_step_ = UINT64_MAX;
  std::size_t walls_ = 0;
  std::vector<double> time_, kinetic_, coordination_, overlap_;
  std::vector<std::int64_t> step_, contacts_;
  std::vector<double> wall_force_, wall_position_;  // flattened [T][W][3]
};

}  // namespace aggfit
