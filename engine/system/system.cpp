#include "engine/system/system.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "engine/contact/kinematics.hpp"
#include "engine/core/errors.hpp"

namespace aggfit {
namespace {

std::uint64_t pair_key(ParticleId a, ParticleId b) {
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

}  // namespace

System::System(const SystemOptions& options, std::vector<Material> materials)
    : options_(options), materials_(std::move(materials)) {
  assert(!materials_.empty());
  const std::size_t m = materials_.size();
  laws_.resize(m * m);
  for (std::size_t a = 0; a < m; ++a) {
    for (std::size_t b = 0; b < m; ++b) {
      HertzMindlin::Params p;
      p.e_star = effective_youngs_modulus(materials_[a], materials_[b]);
      p.g_star = effective_shear_modulus(materials_[a], materials_[b]);
      p.restitution = options_.interaction.restitution;
      p.friction = options_.interaction.friction;
      p.rolling_friction = options_.interaction.rolling_friction;
      laws_[a * m + b] = HertzMindlin(p);
    }
  }
}

std::size_t System::add_wall(const PlaneWall& wall) {
  walls_.push_back(wall);
  const double len = norm(walls_.back().normal);
  assert(len > 0.0);
  walls_.back().normal *= 1.0 / len;
  initialized_ = false;
  return walls_.size() - 1;
}

double System::rayleigh_time() const {
  double t = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Material& mat = materials_[particles_.material[i]];
    const double tr = std::numbers::pi * particles_.radius[i] *
                      std::sqrt(mat.density / mat.shear_modulus()) /
                      (0.1631 * mat.poisson_ratio + 0.8766);
    t = std::min(t, tr);
  }
  return t;
}

void System::initialize() {
  if (options_.time_step > 0.0) {
    dt_ = options_.time_step;
    dt_source_ = "user";
  } else {
    dt_ = options_.rayleigh_fraction * rayleigh_time();
    dt_source_ = "rayleigh";
  }
  id_order_ = particles_.id_order();
  const std::size_t n = particles_.size();
  wall_history_.assign(n * walls_.size(), Vec3{});
  wall_active_.assign(n * walls_.size(), 0);
  wall_force_.assign(n * walls_.size(), Vec3{});
  pair_history_.clear();
  pair_active_.clear();
  rebuild_neighbors();
  compute_forces();
  initialized_ = true;
}

void System::rebuild_neighbors() {
  // Carry contact history across the rebuild, keyed by particle IDs.
  std::unordered_map<std::uint64_t, Vec3> carried;
  for (std::size_t q = 0; q < pair_active_.size(); ++q) {
    if (!pair_active_[q]) continue;
    carried.emplace(
        pair_key(particles_.id[neighbors_.first(q)], particles_.id[neighbors_.second(q)]),
        pair_history_[q]);
  }
  NeighborList::Options o;
  o.skin = options_.skin;
  o.threads = options_.threads;
  neighbors_.build(particles_, o);
  const std::size_t pairs = neighbors_.pair_count();
  pair_load_.assign(pairs, PairLoad{});
  pair_history_.assign(pairs, Vec3{});
  pair_active_.assign(pairs, 0);
  if (carried.empty()) return;
  for (std::size_t q = 0; q < pairs; ++q) {
    auto it = carried.find(
        pair_key(particles_.id[neighbors_.first(q)], particles_.id[neighbors_.second(q)]));
    if (it == carried.end()) continue;
    pair_history_[q] = it->second;
    pair_active_[q] = 1;
  }
}

void System::compute_forces() {
  Particles& p = particles_;
  const std::size_t pairs = neighbors_.pair_count();
  const double dt = dt_;
  const std::size_t nmat = materials_.size();
  double max_ratio = 0.0;

  // Pass 1: every pair into its own slot.
#pragma omp parallel for schedule(static) reduction(max : max_ratio) num_threads(options_.threads)
  for (std::size_t q = 0; q < pairs; ++q) {
    const std::uint32_t i = neighbors_.first(q), j = neighbors_.second(q);
    const Vec3 dx = p.position[j] - p.position[i];
    const double reach = p.radius[i] + p.radius[j];
    const double d2 = norm2(dx);
    if (!(d2 < reach * reach)) {
      pair_active_[q] = 0;
      pair_history_[q] = Vec3{};
      continue;
    }
    const double d = std::sqrt(d2);
    const PairKinematics k = particle_pair_kinematics(p, i, j, dx * (1.0 / d), d, dt);
    pair_load_[q] = laws_[p.material[i] * nmat + p.material[j]].evaluate(k, pair_history_[q]);
    pair_active_[q] = 1;
    max_ratio = std::max(max_ratio, k.overlap / k.r_eff);
  }

  // Pass 2: per particle, in a fixed order (gravity, pairs by partner ID, walls by index).
  const std::size_t nw = walls_.size();
  const Vec3 g = options_.gravity;
  const double damping = options_.global_damping;
#pragma omp parallel for schedule(static) reduction(max : max_ratio) num_threads(options_.threads)
  for (std::size_t a = 0; a < p.size(); ++a) {
    Vec3 f = p.mass[a] * g;
    Vec3 t;
    for (const std::uint32_t* e = neighbors_.incidence_begin(a); e != neighbors_.incidence_end(a);
         ++e) {
      const std::size_t q = *e >> 1;
      if (!pair_active_[q]) continue;
      const PairLoad& l = pair_load_[q];
      if (*e & 1u) {
        f -= l.force_i;
        t += l.torque_j;
      } else {
        f += l.force_i;
        t += l.torque_i;
      }
    }
    for (std::size_t w = 0; w < nw; ++w) {
      const PlaneWall& wall = walls_[w];
      const double d = wall.distance(p.position[a]);
      const std::size_t slot = a * nw + w;
      if (!(d < p.radius[a])) {
        if (wall_active_[slot]) {
          wall_active_[slot] = 0;
          wall_history_[slot] = Vec3{};
        }
        continue;
      }
      const PairKinematics k = wall_pair_kinematics(p, a, wall, d, dt);
      const PairLoad l =
          laws_[p.material[a] * nmat + wall.material].evaluate(k, wall_history_[slot]);
      wall_active_[slot] = 1;
      wall_force_[slot] = -l.force_i;
      f += l.force_i;
      t += l.torque_i;
      max_ratio = std::max(max_ratio, k.overlap / k.r_eff);
    }
    if (damping > 0.0) f -= (damping * p.mass[a]) * p.velocity[a];
    p.force[a] = f;
    p.torque[a] = t;
  }
  max_overlap_ratio_ = max_ratio;

  // Wall totals in particle-ID order, over touching particles only.
  for (PlaneWall& w : walls_) w.force = Vec3{};
  if (nw > 0) {
    for (std::size_t a : id_order_) {
      for (std::size_t w = 0; w < nw; ++w)
        if (wall_active_[a * nw + w]) walls_[w].force += wall_force_[a * nw + w];
    }
  }
}

void System::check_finite() const {
  const Particles& p = particles_;
  bool bad = false;
#pragma omp parallel for reduction(|| : bad) num_threads(options_.threads)
  for (std::size_t a = 0; a < p.size(); ++a) {
    const Vec3& x = p.position[a];
    const Vec3& v = p.velocity[a];
    bad = bad || !std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z);
  }
  if (bad) {
    throw SimulationDiverged("non-finite particle state at step " + std::to_string(steps_) +
                             " (t = " + std::to_string(time_) + " s): time step too large?");
  }
  if (max_overlap_ratio_ > 1.0) {
    throw SimulationDiverged("contact overlap exceeded the effective radius at step " +
                             std::to_string(steps_) + ": particles pass through each other " +
                             "(time step or wall speed too large)");
  }
}

void System::step() {
  if (!initialized_) initialize();
  Particles& p = particles_;
  const double dt = dt_;
  const double half = 0.5 * dt;

  // Integrator, first half: kick with the forces of the last step, then drift.
#pragma omp parallel for schedule(static) num_threads(options_.threads)
  for (std::size_t a = 0; a < p.size(); ++a) {
    p.velocity[a] += (half / p.mass[a]) * p.force[a];
    p.omega[a] += (half / p.inertia[a]) * p.torque[a];
    p.position[a] += dt * p.velocity[a];
  }
  // Updaters: prescribed wall motion for this step; walls drift with the particles.
  for (WallMotion& m : motions_) walls_[m.wall()].velocity = m.next_velocity(dt);
  for (PlaneWall& w : walls_) w.point += dt * w.velocity;

  if (neighbors_.needs_rebuild(p)) {
    check_finite();  // a rebuild on non-finite positions would be meaningless
    rebuild_neighbors();
  }
  compute_forces();

  // Integrator, second half kick.
#pragma omp parallel for schedule(static) num_threads(options_.threads)
  for (std::size_t a = 0; a < p.size(); ++a) {
    p.velocity[a] += (half / p.mass[a]) * p.force[a];
    p.omega[a] += (half / p.inertia[a]) * p.torque[a];
  }
  time_ += dt;
  ++steps_;
  if (max_overlap_ratio_ > 1.0) check_finite();
}

void System::run(std::uint64_t steps, const std::function<void(const System&)>& on_step) {
  for (std::uint64_t s = 0; s < steps; ++s) {
    step();
    if (on_step) on_step(*this);
  }
  check_finite();
}

double System::kinetic_energy() const {
  const Particles& p = particles_;
  double e = 0.0;
  for (std::size_t a : id_order_) {
    e += 0.5 * p.mass[a] * norm2(p.velocity[a]) + 0.5 * p.inertia[a] * norm2(p.omega[a]);
  }
  return e;
}

double System::gravity_energy() const {
  double e = 0.0;
  for (std::size_t a : id_order_)
    e -= particles_.mass[a] * dot(options_.gravity, particles_.position[a]);
  return e;
}

double System::contact_energy() const {
  const Particles& p = particles_;
  const std::size_t nmat = materials_.size();
  double e = 0.0;
  // Each pair once, from its first particle, in particle-ID then partner-ID order.
  for (std::size_t a : id_order_) {
    for (const std::uint32_t* it = neighbors_.incidence_begin(a); it != neighbors_.incidence_end(a);
         ++it) {
      const std::size_t q = *it >> 1;
      if ((*it & 1u) || !pair_active_[q]) continue;
      const std::uint32_t i = neighbors_.first(q), j = neighbors_.second(q);
      const Vec3 dx = p.position[j] - p.position[i];
      const double d = norm(dx);
      const PairKinematics k = particle_pair_kinematics(p, i, j, dx * (1.0 / d), d, dt_);
      e += laws_[p.material[i] * nmat + p.material[j]].energy(k, pair_history_[q]);
    }
  }
  const std::size_t nw = walls_.size();
  for (std::size_t a : id_order_) {
    for (std::size_t w = 0; w < nw; ++w) {
      if (!wall_active_[a * nw + w]) continue;
      const double d = walls_[w].distance(p.position[a]);
      const PairKinematics k = wall_pair_kinematics(p, a, walls_[w], d, dt_);
      e += laws_[p.material[a] * nmat + walls_[w].material].energy(k, wall_history_[a * nw + w]);
    }
  }
  return e;
}

std::size_t System::contact_count() const {
  return static_cast<std::size_t>(std::count(pair_active_.begin(), pair_active_.end(), 1));
}

std::size_t System::wall_contact_count() const {
  return static_cast<std::size_t>(std::count(wall_active_.begin(), wall_active_.end(), 1));
}

double System::coordination_number() const {
  return particles_.size() == 0
             ? 0.0
             : 2.0 * static_cast<double>(contact_count()) / static_cast<double>(particles_.size());
}

}  // namespace aggfit
