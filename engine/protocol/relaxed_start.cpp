#include "engine/protocol/relaxed_start.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <future>
#include <limits>
#include <list>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "engine/config/config.hpp"
#include "engine/config/schema.hpp"
#include "engine/config/system_from_config.hpp"
#include "engine/protocol/aggregate_builder.hpp"

namespace aggfit {
namespace {

// The relaxation itself. Rolling friction (EDEM's constant directional torque) acts on spinning
// particles only: at rest it holds nothing, so a state it holds while creeping is no
// equilibrium of the test's model, and the bonds would inherit its torques the moment the
// particles stop. The relaxation runs without it and ends where the contact forces alone
// balance every torque.
RelaxedStart relax(const Config& c, const Aggregate& aggregate,
                   const RelaxationProgress& progress) {
  const SystemOptions options = system_options(c);
  RelaxedStart r{System(options, materials(c))};
  System& s = r.system;
  const double density = c.number("material.density");
  // Place the aggregate: centred on the load axis (x = y = 0), resting on the substrate z = 0.
  Vec3 centroid;
  double bottom = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < aggregate.size(); ++k) {
    centroid += aggregate.position[k];
    bottom = std::min(bottom, aggregate.position[k].z - aggregate.radius[k]);
  }
  centroid *= 1.0 / static_cast<double>(aggregate.size());
  const Vec3 shift{-centroid.x, -centroid.y, -bottom};
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < aggregate.size(); ++k) {
    const Vec3 x = aggregate.position[k] + shift;
    top = std::max(top, x.z + aggregate.radius[k]);
    s.particles().add(static_cast<ParticleId>(k), x, aggregate.radius[k], density,
                      kParticleMaterial);
  }
  PlaneWall substrate, punch;
  substrate.name = "substrate";
  substrate.material = kSubstrateMaterial;
  punch.name = "punch";
  punch.material = kPunchMaterial;
  punch.normal = {0, 0, -1};
  // Out of reach while the aggregate relaxes; prepare_indentation() places it.
  punch.point = {0, 0,
                 top + c.number("indentation.start_gap") + options.vdw.cutoff + 2.0 * options.skin};
  r.substrate = s.add_wall(substrate);
  r.punch = s.add_wall(punch);

  const InteractionOptions test = s.options().interaction;
  InteractionOptions relaxed = test;
  relaxed.rolling_friction = 0.0;
  s.set_interaction(relaxed);
  s.initialize();
  s.set_damping(0.0, c.number("indentation.equilibrate.local_damping"));
  const double tolerance = c.number("indentation.equilibrate.kinetic_tolerance");
  const auto min_steps = static_cast<std::uint64_t>(c.integer("indentation.equilibrate.min_steps"));
  const auto max_steps = static_cast<std::uint64_t>(c.integer("indentation.equilibrate.max_steps"));
  // The energy scale: the cohesive energy of the aggregate (its vdW wells) plus the strain its
  // contacts take from them; without cohesion nothing pulls, and a floor of round-off size.
  double e_ref = std::fabs(s.vdw_energy()) + s.contact_energy();
  const std::uint64_t start = s.step_count();
  constexpr std::uint64_t kChunk = 200;
  // Local damping settles what forces drive; modes that cost nothing (an unbonded aggregate
  // rolling on the substrate, a rattler nothing pulls) it cannot stop, so every
  // `quench_interval` steps (2000: every tenth chunk) the system starts from rest (a quench).
  // A slow mode that a force drives (the whole aggregate tipping on the substrate under its
  // vdW torque) is stopped by each quench before it gets anywhere: quench_interval 0 lets
  // local damping finish it (docs/quasi-static.md, "A start that does not converge").
  const auto quench =
      static_cast<std::uint64_t>(c.integer("indentation.equilibrate.quench_interval"));
  for (std::uint64_t chunk = 0;; ++chunk) {
    if (quench > 0 && (chunk * kChunk) % quench < kChunk) s.stop_particles();
    s.run(kChunk);
    r.steps = s.step_count() - start;
    e_ref = std::max(e_ref, std::fabs(s.vdw_energy()) + s.contact_energy());
    const double ke = s.kinetic_energy();
    r.kinetic_ratio = e_ref > 0.0 ? ke / e_ref : 0.0;
    if (progress) progress(r.steps);
    if (r.steps >= min_steps && !(r.kinetic_ratio > tolerance)) break;
    if (r.steps >= max_steps) {  // reported (converged = false), not fatal: see the docs
      r.converged = false;
      break;
    }
  }
  s.stop_particles();
  s.set_interaction(test);
  return r;
}

// What the relaxation reads: every model number (and the relaxation's integers) except those
// of the bonds (made after it), the test's damping, the analysis, the punch protocol and the
// aggregate recipe (the aggregate itself is part of the key), plus gravity. Numbers are
// compared by their bits. A key that holds too much only costs a relaxation; one that holds
// too little would be a wrong result, so only sections known not to be read are left out.
std::vector<double> key_numbers(const Config& c) {
  static const char* const kSkipped[] = {"bond.",      "damping.",     "breakage.",
                                         "aggregate.", "indentation.", "parallel."};
  static const char* const kKept[] = {"indentation.start_gap", "indentation.equilibrate."};
  auto starts = [](const std::string& key, const char* prefix) {
    return key.compare(0, std::strlen(prefix), prefix) == 0;
  };
  std::vector<double> key;
  for (const auto& [path, node] : model_numbers(c.schema())) {
    const bool kept = std::any_of(std::begin(kKept), std::end(kKept),
                                  [&](const char* p) { return starts(path, p); });
    const bool skipped = std::any_of(std::begin(kSkipped), std::end(kSkipped),
                                     [&](const char* p) { return starts(path, p); });
    if (kept || !skipped) key.push_back(c.number(path));
  }
  const Vec3 g = c.vector3("gravity");
  key.insert(key.end(), {g.x, g.y, g.z});
  // The relaxation's own integers (min_steps, max_steps, quench_interval): model_numbers()
  // lists number leaves only, and each of these changes where the relaxation stops.
  const SchemaNode* indentation = c.schema().child("indentation");
  const SchemaNode* equilibrate = indentation ? indentation->child("equilibrate") : nullptr;
  if (equilibrate)
    for (const SchemaNode& leaf : equilibrate->children)
      if (leaf.type == SchemaNode::Type::kLeaf && leaf.kind == ValueKind::kInteger)
        key.push_back(static_cast<double>(c.integer("indentation.equilibrate." + leaf.name)));
  return key;
}

bool same_bits(const double* a, const double* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(double)) == 0;
}

struct Entry {
  std::vector<double> numbers;
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::shared_future<std::shared_ptr<const RelaxedStart>> start;
  bool matches(const std::vector<double>& n, const Aggregate& a) const {
    return numbers.size() == n.size() && same_bits(numbers.data(), n.data(), n.size()) &&
           position.size() == a.position.size() &&
           same_bits(&position.data()->x, &a.position.data()->x, 3 * position.size()) &&
           same_bits(radius.data(), a.radius.data(), radius.size());
  }
};

// Process-wide, most recently used first. A calibration of N and Nsf visits its seeds in turn
// (adaptive seeds up to six and two fresh ones: eight), so a cache smaller than that misses on
// every visit (an LRU cycled through more keys than it holds keeps none of them). It holds
// every start up to 100,000 particles in all (about 3 kB each relaxed: 300 MB at most) and at
// least the four most recent whatever their size.
struct Cache {
  static constexpr std::size_t kMinEntries = 4;
  static constexpr std::size_t kParticleBudget = 100000;
  std::mutex mutex;
  std::list<std::shared_ptr<Entry>> entries;
  RelaxedStartCacheStats stats;
};

Cache& cache() {
  static Cache c;
  return c;
}

static_assert(sizeof(Vec3) == 3 * sizeof(double), "aggregate positions are compared as doubles");

}  // namespace

RelaxedStart relaxed_start(const Config& config, const Aggregate& aggregate,
                           const RelaxationProgress& progress) {
  const std::vector<double> numbers = key_numbers(config);
  Cache& c = cache();
  std::shared_ptr<Entry> entry;
  std::promise<std::shared_ptr<const RelaxedStart>> made;
  bool mine = false;
  {
    const std::lock_guard<std::mutex> lock(c.mutex);
    for (auto it = c.entries.begin(); it != c.entries.end(); ++it) {
      if ((*it)->matches(numbers, aggregate)) {
        entry = *it;
        c.entries.splice(c.entries.begin(), c.entries, it);
        ++c.stats.hits;
        break;
      }
    }
    if (!entry) {  // this thread relaxes; others asking for the same start wait for it
      entry = std::make_shared<Entry>();
      entry->numbers = numbers;
      entry->position = aggregate.position;
      entry->radius = aggregate.radius;
      entry->start = made.get_future().share();
      c.entries.push_front(entry);
      std::size_t particles = 0;
      for (const auto& e : c.entries) particles += e->radius.size();
      while (c.entries.size() > Cache::kMinEntries && particles > Cache::kParticleBudget) {
        particles -= c.entries.back()->radius.size();
        c.entries.pop_back();
      }
      ++c.stats.misses;
      mine = true;
    }
    c.stats.entries = c.entries.size();
  }
  if (mine) {
    try {
      made.set_value(std::make_shared<const RelaxedStart>(relax(config, aggregate, progress)));
    } catch (...) {
      made.set_exception(std::current_exception());
      const std::lock_guard<std::mutex> lock(c.mutex);
      c.entries.remove(entry);
      c.stats.entries = c.entries.size();
    }
  }
  RelaxedStart r = *entry->start.get();  // rethrows the relaxation's failure
  const SystemOptions options = system_options(config);
  r.system.set_bond_law(options.bond);
  r.system.set_threads(options.threads);
  return r;
}

RelaxedStartCacheStats relaxed_start_cache_stats() {
  Cache& c = cache();
  const std::lock_guard<std::mutex> lock(c.mutex);
  return c.stats;
}

void clear_relaxed_start_cache() {
  Cache& c = cache();
  const std::lock_guard<std::mutex> lock(c.mutex);
  c.entries.clear();
  c.stats = {};
}

}  // namespace aggfit
