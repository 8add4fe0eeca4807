#include "engine/protocol/aggregate_builder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "engine/config/system_from_config.hpp"
#include "engine/core/checked.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/random.hpp"
#include "engine/io/hdf5_file.hpp"
#include "engine/io/particle_table.hpp"
#include "engine/packing/lattice.hpp"
#include "engine/packing/random_packing.hpp"
#include "engine/system/system.hpp"

namespace aggfit {
namespace {

void centre(Aggregate& a) {
  Vec3 c;
  for (const Vec3& x : a.position) c += x;
  c *= 1.0 / static_cast<double>(a.size());
  for (Vec3& x : a.position) x -= c;
}

Aggregate crystalline(const Config& c, Lattice lattice) {
  const auto count = static_cast<std::size_t>(c.integer("aggregate.particle_count"));
  const double vacancy = c.number("aggregate.vacancy_fraction");
  // Sites for `count` particles after the vacancies, nearest to the centre first.
  const auto sites_needed = checked_count(
      std::round(static_cast<double>(count) / (1.0 - vacancy)), 1e8,
      c.origin() + ": aggregate.particle_count, aggregate.vacancy_fraction", "lattice sites", "");
  check_memory(static_cast<double>(count), c.origin() + ": aggregate.particle_count");
  LatticeOptions o;
  o.lattice = lattice;
  o.diameter = c.number("aggregate.particle_diameter");
  o.gap = c.number("aggregate.lattice_gap");
  const double pitch = o.diameter + o.gap;
  o.ball_radius = pitch * (0.5 * std::cbrt(static_cast<double>(sites_needed) / 0.74) + 2.0);
  std::vector<Vec3> sites = lattice_ball(o);
  // Nearest sites by distance from the lattice origin (a site), ties in lattice_ball's order.
  std::vector<std::size_t> order(sites.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return norm2(sites[a]) < norm2(sites[b]); });
  order.resize(std::min(order.size(), sites_needed));
  std::sort(order.begin(), order.end());  // back to spatial order
  std::vector<std::uint8_t> keep(order.size(), 1);
  Random rng(static_cast<std::uint64_t>(c.integer("aggregate.seed")));
  std::size_t removed = 0;
  while (order.size() - removed > count) {  // vacancies: random sites, seeded
    const auto k = static_cast<std::size_t>(rng.uniform() * static_cast<double>(order.size()));
    if (k < order.size() && keep[k]) {
      keep[k] = 0;
      ++removed;
    }
  }
  Aggregate a;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (!keep[k]) continue;
    a.position.push_back(sites[order[k]]);
    a.radius.push_back(0.5 * o.diameter);
  }
  a.structure = lattice == Lattice::kFcc ? "fcc" : "hcp";
  a.seed = static_cast<std::uint64_t>(c.integer("aggregate.seed"));
  centre(a);
  return a;
}

// Runs `s` in chunks until its kinetic energy falls below `floor` (after `min_steps`).
std::uint64_t settle(System& s, double floor, std::uint64_t min_steps, std::uint64_t max_steps,
                     const std::string& what, double e_ref, const BuildProgress& progress) {
  const std::uint64_t start = s.step_count();
  while (true) {
    s.run(1000);
    const std::uint64_t done = s.step_count() - start;
    const double ke = s.kinetic_energy();
    if (progress) {
      // Kinetic energy falls from ~e_ref to the floor: report the fraction of that on a log scale.
      const double f =
          std::clamp(std::log(e_ref / std::max(ke, 1e-300)) / std::log(e_ref / floor), 0.0, 1.0);
      progress(what, f);
    }
    if (done >= min_steps && ke < floor) return done;
    if (done >= max_steps)
      throw SimulationDiverged(
          "aggregation did not settle within aggregate.max_steps = " + std::to_string(max_steps) +
          " steps (kinetic energy " + std::to_string(ke / e_ref) + " of the drift energy)");
  }
}

Aggregate random_aggregate(const Config& c, const BuildProgress& progress) {
  const auto count = static_cast<std::size_t>(c.integer("aggregate.particle_count"));
  const double x = c.number("aggregate.particle_diameter");
  const double spread = c.number("aggregate.diameter_spread");
  const auto seed = static_cast<std::uint64_t>(c.integer("aggregate.seed"));
  check_memory(static_cast<double>(count), c.origin() + ": aggregate.particle_count");
  // 1. A random cloud in a cube at the given solid fraction (random sequential addition).
  PackingOptions po;
  po.count = count;
  po.diameter_min = x * (1.0 - spread);
  po.diameter_max = x * (1.0 + spread);
  const double mean_volume = std::numbers::pi / 6.0 * x * x * x * (1.0 + spread * spread);
  const double side =
      std::cbrt(static_cast<double>(count) * mean_volume / c.number("aggregate.cloud_fraction")) +
      po.diameter_max;
  po.box_min = {-0.5 * side, -0.5 * side, -0.5 * side};
  po.box_max = {0.5 * side, 0.5 * side, 0.5 * side};
  po.seed = seed;
  std::vector<PackedSphere> cloud;
  try {
    cloud = random_packing(po);
  } catch (const std::runtime_error& e) {
    throw ConfigError(c.origin() + ": aggregate.cloud_fraction: " + e.what());
  }
  // 2. Centripetal aggregation: pull to the centre through viscous drag (terminal speed
  //    drift_speed), with the aggregation friction and attraction (paper §2.3).
  SystemOptions o = system_options(c);
  o.interaction.friction = c.number("aggregate.friction");
  o.vdw.hamaker = c.number("aggregate.hamaker");
  o.wall_hamaker = 0.0;
  o.gravity = {};
  o.global_damping = c.number("aggregate.damping");
  o.local_damping = 0.0;  // the aggregation has its own drag; damping.local is the test's
  o.pull_acceleration = c.number("aggregate.drift_speed") * o.global_damping;
  o.pull_centre = {};
  const double density = c.number("material.density");
  auto make = [&](const SystemOptions& opts, const std::vector<Vec3>& at) {
    auto s = std::make_unique<System>(opts, materials(c));
    for (std::size_t k = 0; k < cloud.size(); ++k)
      s->particles().add(static_cast<ParticleId>(k), at[k], cloud[k].radius, density);
    s->initialize();
    return s;
  };
  std::vector<Vec3> at;
  for (const PackedSphere& ps : cloud) at.push_back(ps.position);
  auto s = make(o, at);
  const double m = density * mean_volume;
  const double v = c.number("aggregate.drift_speed");
  const double e_ref = 0.5 * static_cast<double>(count) * m * v * v;
  const auto max_steps = static_cast<std::uint64_t>(c.integer("aggregate.max_steps"));
  // The drift crosses the cloud in ~ side / (2 v); settled at aggregate.settle_energy (1e-4:
  // mean speed 1e-2 v); the relaxation below then quenches what is left.
  const auto crossing = static_cast<std::uint64_t>(
      std::min(0.5 * side / v / s->time_step(), static_cast<double>(max_steps)));
  std::uint64_t steps = settle(*s, c.number("aggregate.settle_energy") * e_ref, crossing, max_steps,
                               "aggregating", e_ref, progress);
  // 3. Relaxation without pull and attraction: compressed contacts open to zero force, so the
  //    bonds made from this state start stress-free (MODEL.md §3). The drag is near critical for
  //    a contact (c dt = 0.1): released particles stop within a fraction of a nanometre
  //    instead of flying nanometres apart.
  for (std::size_t k = 0; k < cloud.size(); ++k)
    at[k] = s->particles().position[s->particles().index_of(static_cast<ParticleId>(k))];
  SystemOptions relax = o;
  relax.pull_acceleration = 0.0;
  relax.vdw.hamaker = 0.0;
  relax.global_damping = 0.1 / s->time_step();
  s = make(relax, at);
  steps += settle(*s, 1e-9 * e_ref, 2000, max_steps, "relaxing", e_ref, progress);

  Aggregate a;
  const Particles& p = s->particles();
  for (std::size_t k : p.id_order()) {
    a.position.push_back(p.position[k]);
    a.radius.push_back(p.radius[k]);
  }
  a.structure = "random";
  a.seed = seed;
  a.steps = steps;
  centre(a);
  return a;
}

}  // namespace

Aggregate build_aggregate(const Config& c, const BuildProgress& progress) {
  const std::string& structure = c.text("aggregate.structure");
  Aggregate a = structure == "fcc"   ? crystalline(c, Lattice::kFcc)
                : structure == "hcp" ? crystalline(c, Lattice::kHcp)
                                     : random_aggregate(c, progress);
  a.source = c.origin();
  return a;
}

void write_aggregate(Hdf5File& f, const std::string& group, const Aggregate& a) {
  f.create_group(group);
  std::vector<std::int64_t> ids(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) ids[k] = static_cast<std::int64_t>(k);
  f.write(group + "/id", ids);
  f.write(group + "/position", a.position, "m");
  f.write(group + "/radius", a.radius, 1, "m");
  f.write_attribute(group, "structure", a.structure);
  f.write_attribute(group, "seed", static_cast<double>(a.seed), "1");
  f.write_attribute(group, "source", a.source);
}

Aggregate load_aggregate(const std::string& path) {
  if (!std::filesystem::exists(path)) throw DataFormatError(path + ": no such file");
  Aggregate a;
  a.source = path;
  a.structure = "file";
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".h5" || ext == ".hdf5") {
    try {
      Hdf5File f(path, Hdf5File::Mode::kRead);
      // run.h5 and the study files hold an /aggregate too, but are records of a run.
      if (f.has_attribute("/", "aggfit_command")) {
        const std::string command = f.read_string_attribute("/", "aggfit_command");
        if (command != "generate")
          throw DataFormatError(path + ": the output of aggfit " + command +
                                ", not an aggregate (aggfit generate writes aggregate.h5)");
      }
      std::size_t cols = 0;
      const std::vector<double> x = f.read_doubles("/aggregate/position", &cols);
      const std::vector<double> r = f.read_doubles("/aggregate/radius");
      if (cols != 3 || x.size() != 3 * r.size())
        throw DataFormatError(path + ": /aggregate/position must be [N, 3] beside radius [N]");
      for (std::size_t k = 0; k < r.size(); ++k) {
        a.position.push_back({x[3 * k], x[3 * k + 1], x[3 * k + 2]});
        a.radius.push_back(r[k]);
      }
    } catch (const DataFormatError&) {
      throw;
    } catch (const std::exception& e) {
      throw DataFormatError(path + ": not an aggregate file (" + e.what() + ")");
    }
  } else {
    for (const TableSphere& s : read_particle_table(path)) {
      a.position.push_back(s.position);
      a.radius.push_back(s.radius);
    }
  }
  if (a.size() == 0) throw DataFormatError(path + ": the aggregate holds no particle");
  check_memory(static_cast<double>(a.size()), path);
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!(a.radius[k] > 0.0) || !std::isfinite(a.position[k].x + a.position[k].y + a.position[k].z))
      throw DataFormatError(path + ": particle " + std::to_string(k) +
                            ": radius must be > 0 and the position finite");
  // Two spheres at one place would meet with an infinite overlap at the first step.
  std::vector<std::size_t> order(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  auto key = [&](std::size_t k) {
    const Vec3& x = a.position[k];
    return std::tuple(x.x, x.y, x.z);
  };
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return key(i) < key(j) || (key(i) == key(j) && i < j);
  });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (key(order[k]) == key(order[k - 1]))
      throw DataFormatError(path + ": particles " + std::to_string(order[k - 1]) + " and " +
                            std::to_string(order[k]) + " are at the same position");
  return a;
}

}  // namespace aggfit
