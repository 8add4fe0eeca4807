#include "engine/analysis/series_recorder.hpp"

#include <algorithm>

#include "engine/io/hdf5_file.hpp"

namespace aggfit {

void SeriesRecorder::maybe_record(const System& s) {
  if (s.step_count() % interval_ == 0) record(s);
}

void SeriesRecorder::record(const System& s) {
  if (s.step_count() == last_step_) return;
  last_step_ = s.step_count();
  walls_ = s.walls().size();
  time_.push_back(s.time());
  step_.push_back(static_cast<std::int64_t>(s.step_count()));
  kinetic_.push_back(s.kinetic_energy());
  contacts_.push_back(static_cast<std::int64_t>(s.contact_count()));
  coordination_.push_back(s.coordination_number());
  overlap_.push_back(s.max_overlap_ratio());
  for (const PlaneWall& w : s.walls()) {
    for (int k = 0; k < 3; ++k) {
      wall_force_.push_back(w.force[k]);
      wall_position_.push_back(w.point[k]);
    }
  }
}

double SeriesRecorder::peak_push(std::size_t wall, const Vec3& normal) const {
  double peak = 0.0;
  for (std::size_t t = 0; t < time_.size(); ++t) {
    const double* f = &wall_force_[(t * walls_ + wall) * 3];
    peak = std::max(peak, -(f[0] * normal.x + f[1] * normal.y + f[2] * normal.z));
  }
  return peak;
}

void SeriesRecorder::write(Hdf5File& f, const std::string& group) const {
  f.create_group(group);
  f.write(group + "/time", time_, 1, "s");
  f.write(group + "/step", step_);
  f.write(group + "/kinetic_energy", kinetic_, 1, "J");
  f.write(group + "/contact_count", contacts_);
  f.write(group + "/coordination_number", coordination_, 1, "1");
  f.write(group + "/max_overlap_ratio", overlap_, 1, "1");
  if (walls_ > 0) {
    f.write(group + "/wall_force", wall_force_, 3 * walls_, "N");
    f.write(group + "/wall_position", wall_position_, 3 * walls_, "m");
    f.write_attribute(group + "/wall_force", "layout", "[sample, wall*3 + xyz]");
  }
}

}  // namespace aggfit
