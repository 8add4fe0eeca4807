// A 60-particle indentation and a measured file read through the installed aggfit libraries:
// consumer MEASURED_FILE prints the simulated F_max and the file's point count.
#include <cstdio>
#include <exception>

#include "calibrate/experiment/readers.hpp"
#include "calibrate/schema.hpp"
#include "engine/config/config.hpp"
#include "engine/protocol/aggregate_builder.hpp"
#include "engine/protocol/indentation.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer MEASURED_FILE\n");
    return 2;
  }
  try {
    aggfit::Config c = aggfit::Config::from_yaml(
        "aggregate: {structure: fcc, particle_count: 60}\n"
        "indentation: {speed: 0.5 m/s, max_displacement: 20 nm}\n",
        "consumer", aggfit::aggfit_schema());
    c.apply_override("bond.strength_factor=10");
    const aggfit::Aggregate a = aggfit::build_aggregate(c);
    const aggfit::IndentationResult r = aggfit::run_indentation(c, a);
    const aggfit::MeasuredCurve m =
        aggfit::read_measured_curve(argv[1], aggfit::ImportFormat::kAuto);
    std::printf("simulated: %zu particles, F_max %.4g N at h_max %.3g nm\n", a.size(), r.max_force,
                r.max_displacement * 1e9);
    std::printf("measured: %s, %zu points (%s)\n", m.name.c_str(), m.data.size(), m.format.c_str());
    return r.max_force > 0 && m.data.size() > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
