// The simulated system and its time loop. One integrator (velocity Verlet, MODEL.md §6)
// advances particles and walls; updaters change state before the forces are computed (wall
// motion); computes read state (neighbor list, contact forces, energies). The order of work in
// one step is in ARCHITECTURE.md.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/bonds/bond_table.hpp"
#include "engine/bonds/solid_bond.hpp"
#include "engine/contact/contact_batch.hpp"
#include "engine/contact/hertz_mindlin.hpp"
#include "engine/contact/material.hpp"
#include "engine/contact/van_der_waals.hpp"
#include "engine/integrate/velocity_verlet.hpp"
#include "engine/interactions/cohesion.hpp"
#include "engine/interactions/contact_slot.hpp"
#include "engine/neighbor/neighbor_list.hpp"
#include "engine/particles/particles.hpp"
#include "engine/walls/plane_wall.hpp"

namespace aggfit {

// Interaction coefficients shared by all particle–particle and particle–wall contacts
// (MODEL.md §1: e, mu_s, mu_r are the same for both); the defaults are the law's.
struct InteractionOptions {
  double restitution = HertzMindlin::Params{}.restitution;            // (0, 1]
  double friction = HertzMindlin::Params{}.friction;                  // mu_s >= 0
  double rolling_friction = HertzMindlin::Params{}.rolling_friction;  // mu_r >= 0
};

struct SystemOptions {
  double time_step = 0.0;          // s; 0 selects rayleigh_fraction x Rayleigh time
  double rayleigh_fraction = 0.2;  // (0, 1]
  Vec3 gravity;                    // m/s^2
  // Centripetal body force m a towards `pull_centre` (aggregation, MODEL.md §8); 0 = off.
  double pull_acceleration = 0.0;  // m/s^2, >= 0
  Vec3 pull_centre;                // m
  double global_damping = 0.0;     // 1/s, >= 0; opt-in drag -c m v and -c I w, reported
  double local_damping = 0.0;  // alpha in [0, 1); opt-in local damping (MODEL.md §6a), reported
  double skin = 40e-9;         // m, > 0, neighbor-list skin
  int threads = 1;             // >= 1; results do not depend on it
  bool sort_particles = true;  // re-sort storage spatially at each neighbor rebuild
                               // (locality); results do not depend on it either
  double bond_fraction = 0.2;  // (0, 1]: time step <= bond_fraction x bond limit
  InteractionOptions interaction;
  SolidBond::Params bond;  // MODEL.md §3
  VanDerWaals vdw;         // MODEL.md §4, the cohesion law between particles (bonded or not)
  // J: particle–wall vdW, the same law otherwise; 0 = off, < 0 = vdw.hamaker (the default, so
  // a calibration of A_H moves both).
  double wall_hamaker = -1.0;
  double resolved_wall_hamaker() const { return wall_hamaker < 0.0 ? vdw.hamaker : wall_hamaker; }

  // The first field out of its range as "field = value: rule" (e.g.
  // "bond.radius = -1e-09: must be > 0"), or "" when all are valid.
  std::string validate() const;
};

// One interaction's force on particle i (a compute for analysis: elastic contact force with
// vdW, or the bond's loads), with the contact point. Walls have wall >= 0 and j unused.
struct InteractionForce {
  ParticleId id_i = 0, id_j = 0;
  int wall = -1;       // wall index for particle–wall contacts
  bool bond = false;   // an intact solid bond
  Vec3 force_i;        // N, on i (j receives -force_i)
  Vec3 contact_point;  // m
};

// Where the energy went since the start (MODEL.md §6), J. Dissipation channels are >= 0.
struct EnergyLedger {
  double wall_work = 0;         // work done by all walls on the particles
  double contact_damping = 0;   // viscous damping of Hertz–Mindlin contacts (normal + tangential)
  double friction = 0;          // sliding friction (Coulomb slip)
  double rolling_friction = 0;  // rolling torque
  double bond_damping = 0;      // viscous bond damping (bond.damping_ratio)
  double global_damping = 0;    // opt-in global drag
  double local_damping = 0;     // opt-in local (Cundall) damping, MODEL.md §6a
  double bond_breakage = 0;     // strain energy lost in broken bonds
  double dissipated() const {
    return contact_damping + friction + rolling_friction + bond_damping + global_damping +
           local_damping + bond_breakage;
  }
  // Every entry of this ledger minus `start`'s: the budget since `start` was taken.
  EnergyLedger since(const EnergyLedger& start) const {
    EnergyLedger e = *this;
    for (auto [entry, before] : {std::pair{&e.wall_work, start.wall_work},
                                 {&e.contact_damping, start.contact_damping},
                                 {&e.friction, start.friction},
                                 {&e.rolling_friction, start.rolling_friction},
                                 {&e.bond_damping, start.bond_damping},
                                 {&e.global_damping, start.global_damping},
                                 {&e.local_damping, start.local_damping},
                                 {&e.bond_breakage, start.bond_breakage}})
      *entry -= before;
    return e;
  }
};

class System {
 public:
  // materials[0] is the particles' default material; walls and particles refer to indices.
  // Throws std::invalid_argument naming the field when options.validate() finds one.
  System(const SystemOptions& options, std::vector<Material> materials);

  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  std::vector<PlaneWall>& walls() { return walls_; }
  const std::vector<PlaneWall>& walls() const { return walls_; }
  static constexpr std::size_t kMaxWalls = 64;  // near-wall sets are 64-bit masks
  // Throws std::length_error beyond kMaxWalls.
  std::size_t add_wall(const PlaneWall& wall);
  void add_motion(const WallMotion& motion) { motions_.push_back(motion); }

  // Chooses the time step, builds the neighbor list and computes the initial forces. Call
  // after particles and walls are in place; step() calls it if needed. Called again (after
  // create_bonds or set_damping) with the same particles and walls, it keeps the contacts'
  // history and the summation order.
  void initialize();
  // One velocity-Verlet step. Throws SimulationDiverged on non-finite or runaway state.
  void step();
  // Runs `steps` steps, calling `on_step` (if set) after each.
  void run(std::uint64_t steps, const std::function<void(const System&)>& on_step = {});

  double time() const { return time_; }
  std::uint64_t step_count() const { return steps_; }
  double time_step() const { return dt_; }
  // "rayleigh" (rayleigh_fraction x Rayleigh time of the smallest particle), "bond"
  // (bond_fraction x the bond limit) or "user".
  const std::string& time_step_source() const { return dt_source_; }
  // Rayleigh time step of the smallest particle, MODEL.md §6, s.
  double rayleigh_time() const;
  // Bond limit 2 / sqrt(max_p 2 sum_b k_axial,b / m_p) over intact bonds (for a dimer this is
  // MODEL.md §6's 2 / sqrt(k_axial / m*); for networks a Gershgorin bound), reduced by
  // sqrt(1 + xi^2) - xi for bond damping (docs/decisions.md 28), s; inf without bonds.
  double bond_time() const;

  // Bonds every pair within `create_gap` of touching (MODEL.md §3), loads zero. Call before
  // the run or on a relaxed system; the time step is chosen again at the next initialize().
  // Returns the number of bonds.
  std::size_t create_bonds(double create_gap);
  const BondTable& bonds() const { return bonds_; }
  BondTable& bonds() { return bonds_; }  // for tests and generators; call initialize() after
  const SolidBond& bond_law() const { return bond_law_; }
  const NeighborList& neighbors() const { return neighbors_; }
  const SystemOptions& options() const { return options_; }
  // Replaces the integrator's damping terms for the following steps (the equilibrated start
  // relaxes with other damping than the test's); their tallies so far are kept.
  void set_damping(double global, double local);
  // Replaces the contact coefficients for the following steps (contact histories are kept).
  void set_interaction(const InteractionOptions& interaction);
  // Replaces the bond law of the bonds to be created (youngs_modulus 0: the particles' E).
  // Throws std::logic_error once bonds exist: their stiffness and strength are made with them.
  void set_bond_law(const SolidBond::Params& bond);
  // Sets every particle's velocity and spin to zero.
  void stop_particles();
  // Threads for the following steps; results are bitwise independent of it.
  void set_threads(int threads) { options_.threads = threads < 1 ? 1 : threads; }

  // Computes (read only), each summed in particle-ID order.
  double kinetic_energy() const;  // translational + rotational, J
  Vec3 mass_centre() const;       // m (the origin when there are no particles)
  double contact_energy() const;  // strain energy in Hertz–Mindlin contacts, J
  double gravity_energy() const;  // -m g . x summed, J
  double bond_energy() const;     // strain energy of intact bonds, J
  double broken_bond_energy() const { return broken_bond_energy_; }  // released so far, J
  // van der Waals potential of every pair within the cut-off and of particles near walls, J.
  double vdw_energy() const;
  // Strain energy of contacts, bonds and vdW together, J.
  double potential_energy() const { return contact_energy() + bond_energy() + vdw_energy(); }
  // Work by walls and dissipation by channel since the system was built; summed in particle-ID
  // order from per-particle tallies, so bitwise independent of threads and storage order.
  EnergyLedger energy_ledger() const;
  // Every acting interaction (contacts without damping, vdW, intact bonds, wall contacts), in
  // particle-ID order.
  std::vector<InteractionForce> interaction_forces() const;
  std::size_t contact_count() const;  // overlapping particle pairs
  std::size_t wall_contact_count() const;
  double max_overlap_ratio() const { return max_overlap_ratio_; }  // max delta / R* last step
  // Mean contacts per particle, each pair counted for both: 2 contacts / N.
  double coordination_number() const;

  // The contact law of a material pair.
  const HertzMindlin& law(std::uint16_t a, std::uint16_t b) const {
    return laws_[a * materials_.size() + b];
  }

 private:
  // The force pass (force_pass.cpp): every listed pair through its slots (Hertz–Mindlin contact,
  // cohesion), every intact bond through the bond slot, every near wall through the contact
  // and cohesion slots, in the fixed summation order of ARCHITECTURE.md.
  void compute_forces();
  // What a listed pair exerts this step: nothing, a contact (for the batched kernel), a full
  // load (a contact just ended: its released history, and cohesion) or a force alone
  // (cohesion).
  enum class PairKind : std::uint8_t { kNone, kContact, kLoad, kForce };
  // Listed pair q: overlapping pairs fill `lane` for the batched contact kernel; separated ones
  // are evaluated into `load` (kLoad; kForce: only load.force_i).
  PairKind classify_pair(std::size_t q, ContactLane& lane, PairLoad& load);
  // Evaluates the listed pairs of `ranges` (ranges r = 0 .. count(), pairs begin(r) .. end(r))
  // and gives each pair that exerts a load to emit(q, load), or emit_force(q, force) when it is
  // a force alone, in that order.
  template <class Ranges, class Emit, class EmitForce>
  void pair_pass(const Ranges& ranges, Emit&& emit, EmitForce&& emit_force, double& max_ratio);
  // Evaluates bonds list[0 .. count) (intact, 1 <= count <= 4) into results[0 .. count) and
  // gives each one's result to emit(b, result).
  template <class Emit>
  void bond_batch(const std::uint32_t* list, int count, BondResult* results, Emit&& emit);
  void refresh_intact_list();
  // Several threads: the blocks and boundary particles of the current list and rank order, and
  // each block's intact bonds (see block_of_).
  void refresh_partition();
  ContactBatchContext contact_context();
  void break_bond(std::size_t b, const BondResult& r);
  // Adds particle a's wall contacts and wall cohesion (recording each wall's share).
  void add_wall_loads(std::size_t a, Vec3& force, Vec3& torque, double& max_ratio);
  void rebuild_neighbors();
  void sort_spatially();
  // Storage indices in spatial order: by cell of a grid of the given width (z, y, x), ties by
  // ID.
  std::vector<std::size_t> spatial_order(double cell) const;
  void check_finite() const;
  void make_laws();  // laws_ from materials_ and options_.interaction
  // Validates `o` (throwing std::invalid_argument naming the field) and makes it the options.
  void replace_options(const SystemOptions& o);
  // Gravity plus the centripetal pull on particle a: the first term of its force sum.
  Vec3 body_force(std::size_t a) const;

  SystemOptions options_;
  std::vector<Material> materials_;
  // Interaction slots: the Hertz–Mindlin law of each material pair, cohesion, solid bonds.
  std::vector<HertzMindlin> laws_;
  Cohesion cohesion_;
  SolidBond bond_law_;
  VelocityVerlet integrator_;
  Particles particles_;
  std::vector<PlaneWall> walls_;
  std::vector<WallMotion> motions_;
  NeighborList neighbors_;
  std::vector<std::size_t> id_order_;    // storage indices by ID (outputs, energy sums)
  std::vector<std::size_t> rank_order_;  // storage indices by rank (the force pass)

  // Per listed pair (indexed like the neighbor list): the contact slot's state and, with several
  // threads, the pair's load and whether it is valid this step.
  ContactStates pair_contact_;
  std::vector<PairLoad> pair_load_;
  std::vector<std::uint8_t> pair_loaded_;  // 0, kPairLoad or kPairForce (only force_i is valid)
  static constexpr std::uint8_t kPairLoad = 1, kPairForce = 2;
  // Bonds: the table (the bond slot's per-pair state).
  BondTable bonds_;
  // Several threads: each intact bond's loads for the gather pass (what the sums read of a
  // PairLoad, 80 bytes instead of 104: the slots are most of that pass's memory traffic).
  struct BondSlot {
    Vec3 force_i, torque_i, torque_j;
    double damping_loss;
  };
  std::vector<BondSlot> bond_load_;
  std::vector<std::uint8_t> bond_flag_;  // 0 none, 1 loaded, 2 breaks (see bond_broken_)
  std::vector<BondResult> bond_broken_;  // results of bonds breaking this step
  bool bond_flags_clear_ = false;        // flags hold nothing of bonds off the intact list
  // The intact bonds in summation order, kept until a bond breaks or the table is remapped
  // (rebuild_neighbors, which initialize calls), so a step scans no broken bonds.
  std::vector<std::uint32_t> intact_list_;
  bool intact_list_valid_ = false;
  // Several threads: the particles in `threads` blocks of consecutive ranks. A block's thread
  // evaluates the pairs of its rows, the bonds of its particles as i and their walls. A particle
  // whose every load its own block evaluates (interior) takes them straight into its sums in the
  // one-thread order; the others (boundary: a pair or bond of another block's row reaches them)
  // get all theirs through the slots, gathered per particle once every block is done.
  std::vector<std::uint32_t> block_of_;       // per storage index
  std::vector<std::uint8_t> boundary_;        // per storage index
  std::vector<std::uint32_t> boundary_list_;  // the boundary particles, by rank
  std::vector<std::size_t> block_begin_;      // block t: ranks block_begin_[t] .. [t + 1]
  std::vector<std::vector<std::uint32_t>> block_bonds_;  // intact, in summation order
  int partition_threads_ = 0;
  std::size_t partition_bonds_ = 0;
  bool partition_valid_ = false;    // for the list, the ranks and the bond table's indices
  bool block_bonds_valid_ = false;  // for the intact list
  double broken_bond_energy_ = 0.0;
  // Per particle (storage index, permuted with the particles): energy dissipated so far in the
  // pairs it is the first of, its bonds as i and its walls.
  struct Losses {
    double contact_damping = 0, friction = 0, rolling = 0, bond_damping = 0;
    void add_contact(const PairLoad& l) {
      contact_damping += l.damping_loss;
      friction += l.friction_loss;
      rolling += l.rolling_loss;
    }
  };
  std::vector<Losses> losses_;
  std::vector<Vec3> wall_force_before_;  // scratch: wall forces at the start of the step
  // Per particle (storage index) and wall, flat [a * walls + w]: the contact slot's state
  // (active: the wall exchanges a force with the particle) and the force the wall receives.
  ContactStates wall_contact_;
  std::vector<Vec3> wall_force_;
  std::vector<std::pair<ParticleId, std::uint32_t>> touching_;  // scratch: (ID, wall slot)
  // Walls within reach of each particle at the last rebuild (bit w), and the wall positions
  // then: a wall list with the same skin rule as the neighbor list.
  std::vector<std::uint64_t> near_walls_;
  std::vector<Vec3> wall_reference_;

  bool initialized_ = false;
  bool ever_initialized_ = false;  // contact states exist to carry over (initialize)
  double dt_ = 0.0;
  std::string dt_source_;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  double max_overlap_ratio_ = 0.0;
};

}  // namespace aggfit
