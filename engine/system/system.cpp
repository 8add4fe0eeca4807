#include "engine/system/system.hpp"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "engine/bonds/bond_batch.hpp"
#include "engine/contact/contact_batch.hpp"
#include "engine/contact/kinematics.hpp"
#include "engine/core/errors.hpp"
#include "engine/core/format.hpp"
#include "engine/core/parallel.hpp"
#include "engine/system/system_binding.hpp"

namespace aggfit {
namespace {

// A pair's identity: its two IDs, the smaller first (pairs and bonds are oriented by rank).
std::uint64_t pair_key(ParticleId a, ParticleId b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

}  // namespace

std::string SystemOptions::validate() const {
  std::string error = binding::validate(*this, system_binding());
  if (error.empty()) error = binding::validate(interaction, interaction_binding());
  if (error.empty()) error = binding::validate(bond, bond_binding());
  if (error.empty()) error = binding::validate(vdw, vdw_binding());
  auto check = [&](const char* field, double v, bool ok, const char* rule) {
    if (error.empty() && !(ok && std::isfinite(v)))
      error = std::string(field) + " = " + shortest(v) + ": " + rule;
  };
  check("vdw.cutoff", vdw.cutoff, vdw.cutoff > vdw.min_separation, "must be > vdw.min_separation");
  check("pull_acceleration", pull_acceleration, pull_acceleration >= 0, "must be >= 0");
  check("threads", threads, threads >= 1, "must be >= 1");
  return error;
}

System::System(const SystemOptions& options, std::vector<Material> materials)
    : options_(options),
      materials_(std::move(materials)),
      integrator_(VelocityVerlet::Damping{options.global_damping, options.local_damping}) {
  if (const std::string error = options_.validate(); !error.empty())
    throw std::invalid_argument("SystemOptions." + error);
  if (materials_.empty()) throw std::invalid_argument("System: no materials");
  set_bond_law(options_.bond);
  make_laws();
  VanDerWaals wall = options_.vdw;  // the same law against walls, with its own strength
  wall.hamaker = options_.resolved_wall_hamaker();
  cohesion_ = Cohesion(options_.vdw, wall);
}

std::size_t System::add_wall(const PlaneWall& wall) {
  if (walls_.size() >= kMaxWalls) throw std::length_error("at most 64 plane walls");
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
    t = std::min(t,
                 aggfit::rayleigh_time(materials_[particles_.material[i]], particles_.radius[i]));
  }
  return t;
}

double System::bond_time() const {
  // Gershgorin bound of the bond network's highest frequency per particle, omega_a^2 =
  // 2 sum_b k_b / m_a, and with bond damping the central-difference limit of a damped
  // oscillator, dt = 2/omega (sqrt(1 + xi^2) - xi) (Belytschko), with xi_a = sum_b c_b /
  // (2 m_a omega_a): without that factor bond.damping_ratio = 1 is unstable at the bond step.
  const std::size_t n = particles_.size();
  std::vector<double> stiffness(n, 0.0), damping(n, 0.0);
  const double zeta = bond_law_.params().damping_ratio;
  for (std::size_t b = 0; b < bonds_.size(); ++b) {
    if (!bonds_.intact[b]) continue;
    const std::uint32_t i = bonds_.index_i[b], j = bonds_.index_j[b];
    const double k = bond_law_.axial_stiffness(bonds_.state[b].length0);
    stiffness[i] += k;
    stiffness[j] += k;
    if (zeta > 0.0) {
      const double m_eff =
          particles_.mass[i] * particles_.mass[j] / (particles_.mass[i] + particles_.mass[j]);
      const double c = 2.0 * zeta * std::sqrt(m_eff * k);
      damping[i] += c;
      damping[j] += c;
    }
  }
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < n; ++a) {
    if (stiffness[a] == 0.0) continue;
    const double omega = std::sqrt(2.0 * stiffness[a] / particles_.mass[a]);
    const double xi = damping[a] / (2.0 * particles_.mass[a] * omega);
    dt = std::min(dt, 2.0 / omega * (std::sqrt(1.0 + xi * xi) - xi));
  }
  return dt;
}

void System::make_laws() {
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

void System::replace_options(const SystemOptions& o) {
  if (const std::string error = o.validate(); !error.empty())
    throw std::invalid_argument("SystemOptions." + error);
  options_ = o;
}

void System::set_interaction(const InteractionOptions& interaction) {
  SystemOptions o = options_;
  o.interaction = interaction;
  replace_options(o);
  make_laws();
}

void System::set_damping(double global, double local) {
  SystemOptions o = options_;
  o.global_damping = global;
  o.local_damping = local;
  replace_options(o);
  integrator_.set_damping({global, local});
}

void System::set_bond_law(const SolidBond::Params& bond) {
  if (bonds_.size() != 0) throw std::logic_error("System::set_bond_law: bonds exist");
  SystemOptions o = options_;
  o.bond = bond;
  // bond.youngs_modulus = 0: the particles' E (bond_binding()).
  if (o.bond.youngs_modulus == 0.0) o.bond.youngs_modulus = materials_[0].youngs_modulus;
  replace_options(o);
  bond_law_ = SolidBond(options_.bond);
}

void System::stop_particles() {
  for (std::size_t a = 0; a < particles_.size(); ++a) {
    particles_.velocity[a] = Vec3{};
    particles_.omega[a] = Vec3{};
  }
}

std::size_t System::create_bonds(double create_gap) {
  double r_max = 0.0;
  for (double r : particles_.radius) r_max = std::max(r_max, r);
  if (create_gap > 4.0 * r_max && r_max > 0.0)
    throw ConfigError("bond.create_gap: " + shortest(create_gap) +
                      " m is more than twice the largest particle diameter: every particle would "
                      "bond to all within reach (MODEL.md §8: about 0.08 diameters)");
  const std::size_t made = bonds_.create(particles_, create_gap, steps_);
  initialized_ = false;
  return made;
}

void System::initialize() {
  const std::size_t n = particles_.size();
  // Initialized before with the same particles and walls (bonds made on a relaxed aggregate, or
  // new damping): the contact states carry over, and the ranks stay (a rank change could turn a
  // pair round, and its history with it).
  const bool carry =
      ever_initialized_ && wall_contact_.size() == n * walls_.size() && losses_.size() == n;
  if (!carry) {
    // Ranks (the summation order) in spatial order, ties by ID: neighbors get nearby ranks.
    // The cell is the particle diameter, not the interaction range: ranks, and so every bit
    // of the results, do not depend on the neighbor skin (a speed setting).
    const std::vector<std::size_t> order = spatial_order(2.0 * particles_.max_radius());
    for (std::size_t k = 0; k < order.size(); ++k)
      particles_.rank[order[k]] = static_cast<std::uint32_t>(k);
  }
  bonds_.sort_by_rank(particles_);  // also remaps: bond_time() reads storage indices
  if (options_.time_step > 0.0) {
    dt_ = options_.time_step;
    dt_source_ = "user";
  } else {
    dt_ = options_.rayleigh_fraction * rayleigh_time();
    dt_source_ = "rayleigh";
    const double bond_dt = options_.bond_fraction * bond_time();
    if (bond_dt < dt_) {
      dt_ = bond_dt;
      dt_source_ = "bond";
    }
  }
  id_order_ = particles_.id_order();
  rank_order_ = particles_.rank_order();
  losses_.resize(n);  // tallies survive re-initialization (walls or bonds added later)
  integrator_.resize(n);
  if (!carry) {
    wall_contact_.assign(n * walls_.size());
    wall_force_.assign(n * walls_.size(), Vec3{});
    pair_contact_.assign(0);
  }
  // A pair range beyond two diameters lists nearly every pair of a dense aggregate (a
  // cut-off of 1 m on 4000 particles: 8e6 pairs and growing); the physics needs 0.03.
  double r_max = 0.0;
  for (double r : particles_.radius) r_max = std::max(r_max, r);
  if (r_max > 0.0 && cohesion_.pair_range() + options_.skin > 4.0 * r_max)
    throw ConfigError("vdw.cutoff, neighbor.skin: a pair range of " +
                      shortest(cohesion_.pair_range() + options_.skin) +
                      " m is more than twice the largest particle diameter (" +
                      shortest(2.0 * r_max) + " m): the neighbor list would hold every pair");
  rebuild_neighbors();
  // The initial forces belong to no step: nothing is dissipated by evaluating them.
  const std::vector<Losses> before = losses_;
  compute_forces();
  losses_ = before;
  initialized_ = ever_initialized_ = true;
}

void System::rebuild_neighbors() {
  // Carry contact history across the rebuild, keyed by particle IDs.
  std::unordered_map<std::uint64_t, std::pair<Vec3, ContactMemory>> carried;
  for (std::size_t q = 0; q < pair_contact_.size(); ++q) {
    if (!pair_contact_.active[q]) continue;
    carried.emplace(
        pair_key(particles_.id[neighbors_.first(q)], particles_.id[neighbors_.second(q)]),
        std::pair{pair_contact_.history[q], pair_contact_.memory[q]});
  }
  if (options_.sort_particles) sort_spatially();
  // Wall candidates: within R + skin now, so a contact cannot begin before the next rebuild
  // (particles and walls each move less than skin/2 in between).
  const std::size_t nw = walls_.size();
  near_walls_.assign(particles_.size(), 0);
  wall_reference_.clear();
  for (const PlaneWall& w : walls_) wall_reference_.push_back(w.point);
  const double wall_reach = options_.skin + cohesion_.wall_range();
  for (std::size_t a = 0; a < particles_.size(); ++a) {
    for (std::size_t w = 0; w < nw; ++w) {
      if (walls_[w].distance(particles_.position[a]) < particles_.radius[a] + wall_reach)
        near_walls_[a] |= std::uint64_t{1} << w;
    }
  }
  bonds_.remap(particles_);
  intact_list_valid_ = false;
  partition_valid_ = false;
  NeighborList::Options o;
  o.skin = options_.skin;
  o.extra_gap = cohesion_.pair_range();  // cohesive pairs are listed too
  o.threads = options_.threads;
  neighbors_.build(particles_, o);
  const std::size_t pairs = neighbors_.pair_count();
  pair_load_.assign(pairs, PairLoad{});
  pair_contact_.assign(pairs);
  pair_loaded_.assign(pairs, 0);
  if (carried.empty()) return;
  for (std::size_t q = 0; q < pairs; ++q) {
    auto it = carried.find(
        pair_key(particles_.id[neighbors_.first(q)], particles_.id[neighbors_.second(q)]));
    if (it == carried.end()) continue;
    pair_contact_.history[q] = it->second.first;
    pair_contact_.memory[q] = it->second.second;
    pair_contact_.active[q] = 1;
  }
}

std::vector<std::size_t> System::spatial_order(double cell) const {
  // By cell of a grid `cell` wide (z, then y, then x), ties by ID.
  const Particles& p = particles_;
  const std::size_t n = p.size();
  std::vector<std::size_t> order(n);
  for (std::size_t a = 0; a < n; ++a) order[a] = a;
  if (n < 2) return order;
  Vec3 lo = p.position[0];
  for (const Vec3& x : p.position)
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
  std::vector<std::uint64_t> key(n);
  for (std::size_t a = 0; a < n; ++a) {
    const Vec3 r = (p.position[a] - lo) * (1.0 / cell);
    auto c = [](double v) {
      return static_cast<std::uint64_t>(std::clamp(v, 0.0, 1048575.0));  // 20 bits per axis
    };
    key[a] = (c(r.z) << 40) | (c(r.y) << 20) | c(r.x);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t u, std::size_t v) {
    return key[u] != key[v] ? key[u] < key[v] : p.id[u] < p.id[v];
  });
  return order;
}

void System::sort_spatially() {
  // Storage in spatial order, so neighbors sit close in memory and each thread's block of
  // particles is a compact region. Every result is summed in rank order, so this changes speed,
  // never values.
  Particles& p = particles_;
  const std::size_t n = p.size();
  if (n < 2) return;
  const std::vector<std::size_t> order = spatial_order(2.0 * p.max_radius() + options_.skin);
  p.permute(order);
  {
    std::vector<Losses> out(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = losses_[order[k]];
    losses_.swap(out);
  }
  integrator_.permute(order);
  const std::size_t nw = walls_.size();
  if (nw > 0) {
    auto permute_slots = [&](auto& slots) {
      std::remove_reference_t<decltype(slots)> out(slots.size());
      for (std::size_t k = 0; k < n; ++k)
        for (std::size_t w = 0; w < nw; ++w) out[k * nw + w] = slots[order[k] * nw + w];
      slots.swap(out);
    };
    permute_slots(wall_contact_.history);
    permute_slots(wall_contact_.memory);
    permute_slots(wall_contact_.active);
    permute_slots(wall_force_);
  }
  id_order_ = p.id_order();
  rank_order_ = p.rank_order();
}

void System::check_finite() const {
  const Particles& p = particles_;
  const bool bad = parallel_any(p.size(), options_.threads, [&](std::size_t a) {
    const Vec3& x = p.position[a];
    const Vec3& v = p.velocity[a];
    return !std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z);
  });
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
  const int threads = options_.threads;

  // Integrator, first half: kick with the forces of the last step, then drift.
  integrator_.first_half(p, dt, threads);
  // Updaters: prescribed wall motion for this step; walls drift with the particles.
  for (WallMotion& m : motions_) walls_[m.wall()].velocity = m.next_velocity(dt);
  for (PlaneWall& w : walls_) w.point += dt * w.velocity;

  bool walls_moved = false;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    walls_moved = walls_moved || !(norm2(walls_[w].point - wall_reference_[w]) <=
                                   0.25 * options_.skin * options_.skin);
  if (walls_moved || neighbors_.needs_rebuild(p)) {
    check_finite();  // a rebuild on non-finite positions would be meaningless
    rebuild_neighbors();
  }
  wall_force_before_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_force_before_[w] = walls_[w].force;
  compute_forces();
  // Work done by each wall on the particles over the step: minus the mean force it received
  // (trapezoid, like the two half kicks) times its displacement.
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    PlaneWall& wall = walls_[w];
    wall.work -= 0.5 * dot(wall_force_before_[w] + wall.force, wall.velocity) * dt;
  }

  // Integrator, second half kick (it books its damping terms' share of the budget).
  integrator_.second_half(p, dt, threads);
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

Vec3 System::mass_centre() const {
  double m = 0.0;
  Vec3 c;
  for (std::size_t a : id_order_) {
    m += particles_.mass[a];
    c += particles_.mass[a] * particles_.position[a];
  }
  return m > 0.0 ? c * (1.0 / m) : Vec3{};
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
      if ((*it & 1u) || !pair_contact_.active[q]) continue;
      const std::uint32_t i = neighbors_.first(q), j = neighbors_.second(q);
      const Vec3 dx = p.position[j] - p.position[i];
      const double d = norm(dx);
      const PairKinematics k = particle_pair_kinematics(p, i, j, dx * (1.0 / d), d, dt_);
      e += laws_[p.material[i] * nmat + p.material[j]].energy(k, pair_contact_.history[q]);
    }
  }
  const std::size_t nw = walls_.size();
  for (std::size_t a : id_order_) {
    for (std::size_t w = 0; w < nw; ++w) {
      const std::size_t slot = a * nw + w;
      if (!wall_contact_.active[slot]) continue;
      const double d = walls_[w].distance(p.position[a]);
      if (!(d < p.radius[a])) continue;  // held by cohesion alone: no Hertz energy
      const PairKinematics k = wall_pair_kinematics(p, a, walls_[w], d, dt_);
      e += laws_[p.material[a] * nmat + walls_[w].material].energy(k, wall_contact_.history[slot]);
    }
  }
  return e;
}

double System::bond_energy() const {
  double e = 0.0;
  for (std::size_t b = 0; b < bonds_.size(); ++b)
    if (bonds_.intact[b]) e += bond_law_.energy(bonds_.state[b]);
  return e;
}

double System::vdw_energy() const {
  const Particles& p = particles_;
  double e = 0.0;
  if (cohesion_.on()) {
    for (std::size_t a : id_order_) {
      for (const std::uint32_t* it = neighbors_.incidence_begin(a);
           it != neighbors_.incidence_end(a); ++it) {
        const std::size_t q = *it >> 1;
        if (*it & 1u) continue;
        const std::uint32_t i = neighbors_.first(q), j = neighbors_.second(q);
        const double reach = p.radius[i] + p.radius[j];
        e += cohesion_.pair_energy(p.radius[i] * p.radius[j] / reach,
                                   norm(p.position[j] - p.position[i]) - reach);
      }
    }
  }
  if (cohesion_.acts_on_walls()) {
    for (std::size_t a : id_order_) {
      for (const PlaneWall& w : walls_) {
        const double gap = w.distance(p.position[a]) - p.radius[a];
        if (gap < cohesion_.wall_range()) e += cohesion_.wall_energy(p.radius[a], gap);
      }
    }
  }
  return e;
}

std::vector<InteractionForce> System::interaction_forces() const {
  const Particles& p = particles_;
  const std::size_t nmat = materials_.size();
  std::vector<InteractionForce> out;
  for (std::size_t a : id_order_) {
    for (std::size_t q = neighbors_.row_begin(a); q < neighbors_.row_end(a); ++q) {
      const std::uint32_t i = neighbors_.first(q), j = neighbors_.second(q);
      const Vec3 dx = p.position[j] - p.position[i];
      const double d = norm(dx);
      const double reach = p.radius[i] + p.radius[j];
      InteractionForce f;
      f.id_i = p.id[i];
      f.id_j = p.id[j];
      const Vec3 n = dx * (1.0 / d);
      const double arm_i = p.radius[i] + 0.5 * (d - reach);
      f.contact_point = p.position[i] + arm_i * n;
      bool acts = false;
      if (d < reach) {
        const PairKinematics k = particle_pair_kinematics(p, i, j, n, d, dt_);
        f.force_i =
            laws_[p.material[i] * nmat + p.material[j]].elastic_force(k, pair_contact_.history[q]);
        acts = true;
      }
      if (cohesion_.on() && d - reach < cohesion_.pair_range()) {
        f.force_i += cohesion_.pair_force(p.radius[i] * p.radius[j] / reach, d - reach) * n;
        acts = true;
      }
      if (acts) out.push_back(f);
    }
    for (const std::uint32_t* e = bonds_.incidence_begin(a); e != bonds_.incidence_end(a); ++e) {
      const std::size_t b = *e;
      if (!bonds_.intact[b] || bonds_.index_i[b] != a) continue;
      const std::uint32_t i = bonds_.index_i[b], j = bonds_.index_j[b];
      const Vec3 dx = p.position[j] - p.position[i];
      const double d = norm(dx);
      InteractionForce f;
      f.id_i = p.id[i];
      f.id_j = p.id[j];
      f.bond = true;
      f.force_i = SolidBond::force_on_i(bonds_.state[b], dx * (1.0 / d));
      f.contact_point =
          p.position[i] + ((p.radius[i] + 0.5 * (d - p.radius[i] - p.radius[j])) / d) * dx;
      out.push_back(f);
    }
    const std::size_t nw = walls_.size();
    for (std::size_t w = 0; w < nw; ++w) {
      if (!wall_contact_.active[a * nw + w]) continue;
      const double d = walls_[w].distance(p.position[a]);
      if (!(d < p.radius[a])) continue;
      const PairKinematics k = wall_pair_kinematics(p, a, walls_[w], d, dt_);
      InteractionForce f;
      f.id_i = p.id[a];
      f.wall = static_cast<int>(w);
      f.force_i = law(p.material[a], walls_[w].material)
                      .elastic_force(k, wall_contact_.history[a * nw + w]);
      f.contact_point = p.position[a] + k.arm_i * k.n;  // R - delta/2, as for particle pairs
      out.push_back(f);
    }
  }
  return out;
}

EnergyLedger System::energy_ledger() const {
  EnergyLedger e;
  for (const PlaneWall& w : walls_) e.wall_work += w.work;
  for (std::size_t a : id_order_) {
    const Losses& l = losses_[a];
    e.contact_damping += l.contact_damping;
    e.friction += l.friction;
    e.rolling_friction += l.rolling;
    e.bond_damping += l.bond_damping;
  }
  e.global_damping = integrator_.global_dissipation(id_order_);
  e.local_damping = integrator_.local_dissipation(id_order_);
  e.bond_breakage = broken_bond_energy_;
  return e;
}

std::size_t System::contact_count() const { return pair_contact_.count(); }

std::size_t System::wall_contact_count() const { return wall_contact_.count(); }

double System::coordination_number() const {
  return particles_.size() == 0
             ? 0.0
             : 2.0 * static_cast<double>(contact_count()) / static_cast<double>(particles_.size());
}

}  // namespace aggfit
