// The force pass: every listed pair, bond and near wall handed to the interaction slots it has
// (Hertz–Mindlin contact, cohesion, solid bond), their loads summed per particle in one fixed
// order (ARCHITECTURE.md, "One time step"). No law is written here: contacts are evaluated by
// contact_math (four at a time), bonds by bond_math, cohesion by its slot
// (engine/interactions/cohesion.hpp). With one thread the loads are added to both particles as
// they come; with several each block of ranks does the same for the particles all of whose
// loads it evaluates, and writes the loads that reach the others (the blocks' boundary) to
// per-pair and per-bond slots, gathered per particle afterwards. Every way delivers each
// particle's loads in the same order, so the results are bitwise the same at any thread count
// (the determinism tests compare 1, 2 and 3 threads).
#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine/bonds/bond_batch.hpp"
#include "engine/contact/kinematics.hpp"
#include "engine/system/system.hpp"

// The pass's lambdas are inlined like its member functions: they run once per pair.
#define AGGFIT_FORCE_INLINE __attribute__((always_inline))

namespace aggfit {

[[gnu::always_inline]] inline System::PairKind System::classify_pair(std::size_t q,
                                                                     ContactLane& lane,
                                                                     PairLoad& load) {
  // MODEL.md §5: Hertz–Mindlin when overlapping (bonded or not), cohesion within its slot's
  // range (bonded or not). Overlapping pairs are handed back as a lane for the batched contact
  // kernel; a separated pair is evaluated here: cohesion alone is a force (kForce: only
  // load.force_i is set; no torque, no loss, so the sums skip the zeros a full load would add,
  // which changes no bit: sums that start at +0 never hold -0), a contact that just ended also
  // releases its history (kLoad: the whole load).
  const Particles& p = particles_;
  const std::uint32_t i = neighbors_.first(q), j = neighbors_.second(q);
  const Vec3 dx = p.position[j] - p.position[i];
  const double reach = p.radius[i] + p.radius[j];
  const double d2 = norm2(dx);
  if (d2 < reach * reach) {
    lane.pair = static_cast<std::uint32_t>(q);
    lane.i = i;
    lane.j = j;
    lane.cohesive = cohesion_.on();
    pair_contact_.active[q] = 1;
    return PairKind::kContact;
  }
  double released = 0.0;
  if (pair_contact_.active[q]) {  // contact ended: its history is deleted (MODEL.md §2)
    released = pair_contact_.release(q);
    pair_contact_.active[q] = 0;
  }
  const double cohesion_reach = reach + cohesion_.pair_range();
  const bool attracts = cohesion_.on() && d2 < cohesion_reach * cohesion_reach;
  if (!attracts && released == 0.0) return PairKind::kNone;
  Vec3 force;
  if (attracts) {
    const double d = std::sqrt(d2);
    force = (cohesion_.pair_force(p.radius[i] * p.radius[j] / reach, d - reach) / d) * dx;
  }
  if (released == 0.0) {
    load.force_i = force;
    return PairKind::kForce;
  }
  load = PairLoad{};
  load.force_i = force;
  load.friction_loss = released;  // the tangential spring's energy is lost with the history
  return PairKind::kLoad;
}

ContactBatchContext System::contact_context() {
  ContactBatchContext c;
  c.particles = &particles_;
  c.laws = laws_.data();
  c.materials = materials_.size();
  c.history = pair_contact_.history.data();
  c.memory = pair_contact_.memory.data();
  c.dt = dt_;
  c.rolling = options_.interaction.rolling_friction > 0.0;
  return c;
}

template <class Ranges, class Emit, class EmitForce>
[[gnu::always_inline]] inline void System::pair_pass(const Ranges& ranges, Emit&& emit,
                                                     EmitForce&& emit_force, double& max_ratio) {
  // Overlapping pairs go to the batched kernel four at a time; loads are emitted in visiting
  // order once their batch is done (separated pairs wait in the same queue). Cohesion on a
  // touching pair is added to its contact load by the cohesion slot.
  const ContactBatchContext context = contact_context();
  constexpr int kQueue = 32;
  constexpr std::int8_t kLoadEntry = -1, kForceEntry = -2;
  std::uint32_t queued[kQueue];  // pair of each queued load
  std::int8_t lane_of[kQueue];   // its batch lane, or kLoadEntry, kForceEntry: in `separated`
  PairLoad separated[kQueue];    // kForceEntry: only force_i
  ContactLane contacts[4];
  PairLoad batch_load[4];
  ContactGeometry geometry[4];
  int queue = 0, lanes = 0;
  auto drain = [&]() AGGFIT_FORCE_INLINE {
    if (lanes > 0) {
      evaluate_contact_batch(context, contacts, lanes, batch_load, geometry, max_ratio);
      for (int l = 0; l < lanes; ++l) {
        if (!contacts[l].cohesive) continue;
        const ContactGeometry& g = geometry[l];
        batch_load[l].force_i += cohesion_.pair_force(g.r_eff, g.gap) * g.n;  // towards j
      }
    }
    for (int k = 0; k < queue; ++k) {
      if (lane_of[k] == kForceEntry)
        emit_force(queued[k], separated[k].force_i);
      else
        emit(queued[k], lane_of[k] >= 0 ? batch_load[lane_of[k]] : separated[k]);
    }
    queue = lanes = 0;
  };
  const std::size_t count = ranges.count();
  for (std::size_t r = 0; r < count; ++r) {
    const std::size_t end = ranges.end(r);
    for (std::size_t q = ranges.begin(r); q < end; ++q) {
      const PairKind kind = classify_pair(q, contacts[lanes], separated[queue]);
      if (kind == PairKind::kNone) continue;
      queued[queue] = static_cast<std::uint32_t>(q);
      lane_of[queue++] = kind == PairKind::kContact ? static_cast<std::int8_t>(lanes++)
                         : kind == PairKind::kForce ? kForceEntry
                                                    : kLoadEntry;
      if (lanes == 4 || queue == kQueue) drain();
    }
  }
  drain();
}

template <class Emit>
[[gnu::always_inline]] inline void System::bond_batch(const std::uint32_t* list, int count,
                                                      BondResult* results, Emit&& emit) {
  evaluate_bond_batch(bond_law_, particles_, bonds_, list, count, dt_, results);
  for (int l = 0; l < count; ++l) emit(list[l], results[l]);
}

void System::refresh_intact_list() {
  if (intact_list_valid_) return;
  intact_list_.clear();
  for (const std::uint32_t b : bonds_.order())
    if (bonds_.intact[b]) intact_list_.push_back(b);
  intact_list_valid_ = true;
  bond_flags_clear_ = false;
  block_bonds_valid_ = false;
}

void System::refresh_partition() {
  const std::size_t n = particles_.size();
  const auto blocks = static_cast<std::size_t>(std::max(1, options_.threads));
  if (!partition_valid_ || partition_threads_ != options_.threads ||
      partition_bonds_ != bonds_.size() || block_of_.size() != n) {
    block_begin_.assign(blocks + 1, 0);
    block_of_.assign(n, 0);
    for (std::size_t t = 0; t <= blocks; ++t) block_begin_[t] = n * t / blocks;
    for (std::size_t t = 0; t < blocks; ++t)
      for (std::size_t r = block_begin_[t]; r < block_begin_[t + 1]; ++r)
        block_of_[rank_order_[r]] = static_cast<std::uint32_t>(t);
    // A pair is evaluated by its row's block (its first particle's), a bond by its i's block.
    boundary_.assign(n, 0);
    for (std::size_t q = 0; q < neighbors_.pair_count(); ++q)
      if (block_of_[neighbors_.first(q)] != block_of_[neighbors_.second(q)])
        boundary_[neighbors_.second(q)] = 1;
    for (std::size_t b = 0; b < bonds_.size(); ++b)
      if (block_of_[bonds_.index_i[b]] != block_of_[bonds_.index_j[b]])
        boundary_[bonds_.index_j[b]] = 1;
    boundary_list_.clear();
    for (const std::size_t a : rank_order_)
      if (boundary_[a]) boundary_list_.push_back(static_cast<std::uint32_t>(a));
    partition_threads_ = options_.threads;
    partition_bonds_ = bonds_.size();
    partition_valid_ = true;
    block_bonds_valid_ = false;
  }
  if (!block_bonds_valid_) {
    block_bonds_.assign(blocks, {});
    for (const std::uint32_t b : intact_list_)
      block_bonds_[block_of_[bonds_.index_i[b]]].push_back(b);
    block_bonds_valid_ = true;
  }
}

void System::break_bond(std::size_t b, const BondResult& r) {
  // The bond's own strain energy is all a breakage releases: the pair's contact and cohesion
  // act before and after it alike (MODEL.md §4).
  const Particles& p = particles_;
  const std::uint32_t i = bonds_.index_i[b], j = bonds_.index_j[b];
  const Vec3 dx = p.position[j] - p.position[i];
  const double d = norm(dx);
  const double arm_i = p.radius[i] + 0.5 * (d - p.radius[i] - p.radius[j]);
  broken_bond_energy_ += r.released_energy;
  bonds_.mark_broken(b, r.broken, steps_, p.position[i] + (arm_i / d) * dx);
}

[[gnu::always_inline]] inline void System::add_wall_loads(std::size_t a, Vec3& f, Vec3& t,
                                                          double& max_ratio) {
  const Particles& p = particles_;
  const std::size_t nw = walls_.size();
  for (std::uint64_t near = near_walls_[a]; near != 0; near &= near - 1) {
    const std::size_t w = static_cast<std::size_t>(__builtin_ctzll(near));
    const PlaneWall& wall = walls_[w];
    const double d = wall.distance(p.position[a]);
    const std::size_t slot = a * nw + w;
    const double gap = d - p.radius[a];
    const bool cohesive = cohesion_.acts_on_walls() && gap < cohesion_.wall_range();
    if (!(gap < 0.0) && !cohesive) {
      if (wall_contact_.active[slot]) {
        losses_[a].friction += wall_contact_.release(slot);
        wall_contact_.active[slot] = 0;
      }
      continue;
    }
    Vec3 force, torque;
    if (gap < 0.0) {
      const PairKinematics k = wall_pair_kinematics(p, a, wall, d, dt_);
      const PairLoad l = law(p.material[a], wall.material)
                             .evaluate(k, wall_contact_.history[slot], wall_contact_.memory[slot]);
      force = l.force_i;
      torque = l.torque_i;
      losses_[a].add_contact(l);
      max_ratio = std::max(max_ratio, k.overlap / k.r_eff);
    } else {
      losses_[a].friction += wall_contact_.release(slot);  // contact ended; cohesion only
    }
    if (cohesive) force -= cohesion_.wall_force(p.radius[a], gap) * wall.normal;  // towards it
    wall_contact_.active[slot] = 1;  // the wall exchanges a force with this particle
    wall_force_[slot] = -force;
    f += force;
    t += torque;
  }
}

Vec3 System::body_force(std::size_t a) const {
  const Particles& p = particles_;
  Vec3 f = p.mass[a] * options_.gravity;
  if (options_.pull_acceleration > 0.0) {
    const Vec3 r = options_.pull_centre - p.position[a];
    const double len = norm(r);
    if (len > 0.0) f += (p.mass[a] * options_.pull_acceleration / len) * r;
  }
  return f;
}

void System::compute_forces() {
  // Every particle sums its loads in one fixed order: gravity, then its pairs by partner rank,
  // then its bonds by partner rank, then walls by index, then the integrator's damping terms.
  Particles& p = particles_;
  const std::size_t n = p.size();
  double max_ratio = 0.0;
  refresh_intact_list();

  if (options_.threads <= 1) {
    // One thread: each load straight into both particles, no per-pair storage. Rows visited in
    // rank order, each sorted by partner rank, deliver every particle's pairs in partner-rank
    // order: first those with smaller ranks (as second), then its own row.
    for (std::size_t a = 0; a < n; ++a) {
      p.force[a] = body_force(a);
      p.torque[a] = Vec3{};
    }
    struct Rows {  // rows in rank order
      const System& s;
      std::size_t count() const { return s.rank_order_.size(); }
      std::size_t begin(std::size_t r) const { return s.neighbors_.row_begin(s.rank_order_[r]); }
      std::size_t end(std::size_t r) const { return s.neighbors_.row_end(s.rank_order_[r]); }
    };
    pair_pass(
        Rows{*this},
        [&](std::uint32_t q, const PairLoad& l) AGGFIT_FORCE_INLINE {
          const std::uint32_t i = neighbors_.first(q), j = neighbors_.second(q);
          losses_[i].add_contact(l);
          p.force[i] += l.force_i;
          p.torque[i] += l.torque_i;
          p.force[j] -= l.force_i;
          p.torque[j] += l.torque_j;
        },
        [&](std::uint32_t q, const Vec3& f) AGGFIT_FORCE_INLINE {
          p.force[neighbors_.first(q)] += f;
          p.force[neighbors_.second(q)] -= f;
        },
        max_ratio);
    // Bonds in summation order (by the ranks of their ends), four at a time.
    bool broke = false;
    auto add_bond = [&](std::uint32_t b, const BondResult& r) AGGFIT_FORCE_INLINE {
      if (r.broken != BondBreakMode::kIntact) {
        break_bond(b, r);
        broke = true;
        return;
      }
      const std::uint32_t i = bonds_.index_i[b], j = bonds_.index_j[b];
      losses_[i].bond_damping += r.load.damping_loss;
      p.force[i] += r.load.force_i;
      p.torque[i] += r.load.torque_i;
      p.force[j] -= r.load.force_i;
      p.torque[j] += r.load.torque_j;
    };
    BondResult results[4];  // scratch, out of the loop: a BondResult is 15 doubles to clear
    for (std::size_t k = 0; k < intact_list_.size(); k += 4)
      bond_batch(intact_list_.data() + k,
                 static_cast<int>(std::min<std::size_t>(4, intact_list_.size() - k)), results,
                 add_bond);
    if (broke) intact_list_valid_ = false;
    for (std::size_t a = 0; a < n; ++a) add_wall_loads(a, p.force[a], p.torque[a], max_ratio);
  } else {
    // Several threads: each block of ranks evaluates its rows, its bonds and its walls in the
    // one-thread order, adding every load straight into its interior particles and writing the
    // loads that reach a boundary particle into their slots; then the boundary particles gather
    // theirs (refresh_partition, block_of_).
    refresh_partition();
    const std::size_t nb = bonds_.size();
    if (bond_flag_.size() != nb || !bond_flags_clear_) {
      bond_load_.resize(nb);
      bond_flag_.assign(nb, 0);  // bonds off the list stay 0: the list never visits them
      bond_broken_.resize(nb);
      bond_flags_clear_ = true;
    }
    const std::size_t blocks = block_begin_.size() - 1;
    std::size_t breaking = 0;
#pragma omp parallel num_threads(options_.threads) reduction(max : max_ratio) reduction(+ : breaking)
    {
#pragma omp for schedule(static, 1)
      for (std::size_t t = 0; t < blocks; ++t) {
        const std::size_t r0 = block_begin_[t], r1 = block_begin_[t + 1];
        for (std::size_t r = r0; r < r1; ++r) {
          const std::size_t a = rank_order_[r];
          std::fill(pair_loaded_.begin() + static_cast<std::ptrdiff_t>(neighbors_.row_begin(a)),
                    pair_loaded_.begin() + static_cast<std::ptrdiff_t>(neighbors_.row_end(a)),
                    std::uint8_t{0});
          if (boundary_[a]) continue;
          p.force[a] = body_force(a);
          p.torque[a] = Vec3{};
        }
        struct Rows {  // the block's rows in rank order
          const System& s;
          std::size_t first, last;
          std::size_t count() const { return last - first; }
          std::size_t begin(std::size_t r) const {
            return s.neighbors_.row_begin(s.rank_order_[first + r]);
          }
          std::size_t end(std::size_t r) const {
            return s.neighbors_.row_end(s.rank_order_[first + r]);
          }
        };
        pair_pass(
            Rows{*this, r0, r1},
            [&](std::uint32_t q, const PairLoad& l) AGGFIT_FORCE_INLINE {
              const std::uint32_t i = neighbors_.first(q), j = neighbors_.second(q);
              if (boundary_[i] | boundary_[j]) {
                pair_load_[q] = l;
                pair_loaded_[q] = kPairLoad;
              }
              if (!boundary_[i]) {
                losses_[i].add_contact(l);
                p.force[i] += l.force_i;
                p.torque[i] += l.torque_i;
              }
              if (!boundary_[j]) {
                p.force[j] -= l.force_i;
                p.torque[j] += l.torque_j;
              }
            },
            [&](std::uint32_t q, const Vec3& f) AGGFIT_FORCE_INLINE {
              const std::uint32_t i = neighbors_.first(q), j = neighbors_.second(q);
              if (boundary_[i] | boundary_[j]) {
                pair_load_[q].force_i = f;
                pair_loaded_[q] = kPairForce;
              }
              if (!boundary_[i]) p.force[i] += f;
              if (!boundary_[j]) p.force[j] -= f;
            },
            max_ratio);
        const std::vector<std::uint32_t>& list = block_bonds_[t];
        BondResult results[4];
        for (std::size_t k = 0; k < list.size(); k += 4)
          bond_batch(
              list.data() + k, static_cast<int>(std::min<std::size_t>(4, list.size() - k)), results,
              [&](std::uint32_t b, const BondResult& r) AGGFIT_FORCE_INLINE {
                if (r.broken != BondBreakMode::kIntact) {  // recorded below, in order
                  bond_flag_[b] = 2;
                  bond_broken_[b] = r;
                  ++breaking;
                  return;
                }
                const std::uint32_t i = bonds_.index_i[b], j = bonds_.index_j[b];
                if (boundary_[i] | boundary_[j]) {
                  const PairLoad& load = r.load;
                  bond_load_[b] = {load.force_i, load.torque_i, load.torque_j, load.damping_loss};
                  bond_flag_[b] = 1;
                }
                if (!boundary_[i]) {
                  losses_[i].bond_damping += r.load.damping_loss;
                  p.force[i] += r.load.force_i;
                  p.torque[i] += r.load.torque_i;
                }
                if (!boundary_[j]) {
                  p.force[j] -= r.load.force_i;
                  p.torque[j] += r.load.torque_j;
                }
              });
        for (std::size_t r = r0; r < r1; ++r) {
          const std::size_t a = rank_order_[r];
          if (!boundary_[a]) add_wall_loads(a, p.force[a], p.torque[a], max_ratio);
        }
      }
#pragma omp for schedule(static)
      for (std::size_t k = 0; k < boundary_list_.size(); ++k) {
        const std::size_t a = boundary_list_[k];
        Vec3 f = body_force(a);
        Vec3 t;
        for (const std::uint32_t* e = neighbors_.incidence_begin(a);
             e != neighbors_.incidence_end(a); ++e) {
          const std::size_t q = *e >> 1;
          if (!pair_loaded_[q]) continue;
          const PairLoad& l = pair_load_[q];
          if (pair_loaded_[q] == kPairForce) {  // cohesion only: no torque, no loss
            if (*e & 1u)
              f -= l.force_i;
            else
              f += l.force_i;
          } else if (*e & 1u) {
            f -= l.force_i;
            t += l.torque_j;
          } else {
            losses_[a].add_contact(l);  // booked on the first particle, as in the one-thread pass
            f += l.force_i;
            t += l.torque_i;
          }
        }
        for (const std::uint32_t* e = bonds_.incidence_begin(a); e != bonds_.incidence_end(a);
             ++e) {
          if (bond_flag_[*e] != 1) continue;
          const BondSlot& l = bond_load_[*e];
          if (bonds_.index_j[*e] == a) {
            f -= l.force_i;
            t += l.torque_j;
          } else {
            losses_[a].bond_damping += l.damping_loss;
            f += l.force_i;
            t += l.torque_i;
          }
        }
        add_wall_loads(a, f, t, max_ratio);
        p.force[a] = f;
        p.torque[a] = t;
      }
    }
    if (breaking > 0) {
      for (const std::uint32_t b : intact_list_)  // breakage recorded in summation order
        if (bond_flag_[b] == 2) break_bond(b, bond_broken_[b]);
      intact_list_valid_ = false;  // the next step drops them (and zeroes their flags)
    }
  }
  max_overlap_ratio_ = max_ratio;
  integrator_.damp(p, options_.threads);  // the last terms of every particle's sum

  // Wall totals in particle-ID order, over touching particles only: a sequential scan of the
  // contact flags collects the few touching slots, which are then summed sorted by ID.
  const std::size_t nw = walls_.size();
  for (PlaneWall& w : walls_) w.force = Vec3{};
  if (nw > 0) {
    touching_.clear();
    const std::size_t slots = wall_contact_.size();
    for (std::size_t k = 0; k < slots; ++k) {
      if (wall_contact_.active[k])
        touching_.push_back({p.id[k / nw], static_cast<std::uint32_t>(k)});
    }
    std::sort(touching_.begin(), touching_.end());
    for (const auto& [pid, slot] : touching_) walls_[slot % nw].force += wall_force_[slot];
  }
}

}  // namespace aggfit
