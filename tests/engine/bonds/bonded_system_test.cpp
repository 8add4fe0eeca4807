// Bonds and van der Waals inside the full time loop, against closed forms: dimer oscillation,
// breakage then vdW only, a clamped chain against beam theory, vdW pull-off, energy balance
// with and without breakage, and determinism while bonds break.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "engine/core/random.hpp"
#include "engine/packing/lattice.hpp"
#include "tests/support/close.hpp"
#include "tests/support/scenarios.hpp"

namespace aggfit::testing {
namespace {

constexpr double kR = 200e-9;

std::unique_ptr<System> bonded_dimer(SystemOptions o, double gap, double v_apart) {
  auto s = make_system(o);
  s->particles().add(0, {0, 0, 0}, kR, silica().density, 0, {-0.5 * v_apart, 0, 0});
  s->particles().add(1, {2 * kR + gap, 0, 0}, kR, silica().density, 0, {0.5 * v_apart, 0, 0});
  EXPECT_EQ(s->create_bonds(gap), 1u);
  s->initialize();
  return s;
}

double separation(const System& s) {
  const Particles& p = s.particles();
  return norm(p.position[p.index_of(1)] - p.position[p.index_of(0)]);
}

TEST(BondedDimer, OscillatesWithThePeriodOfItsAxialSpring) {
  // T = 2 pi sqrt(m* / (Nsf k_n A_b)). At 0.05 Rayleigh (~270 steps per period) Verlet's period
  // error (w dt)^2 / 24 is 2e-5; tolerance 0.5 % (the amplitude 0.2 nm keeps the gap open).
  SystemOptions o = options_with(1.0, 0.0, 0.0);
  o.rayleigh_fraction = 0.05;
  o.bond.stiffness_factor = 0.5;
  auto s = bonded_dimer(o, 2e-9, 0.5);
  const double m_eff = 0.5 * s->particles().mass[0];
  const double l0 = 2 * kR + 2e-9;
  const double period = 2 * std::numbers::pi * std::sqrt(m_eff / s->bond_law().axial_stiffness(l0));
  std::vector<double> crossings;  // upward zero crossings of d - L0
  double prev = separation(*s) - l0;
  while (crossings.size() < 6 && s->time() < 20 * period) {
    const double t0 = s->time();
    s->step();
    const double cur = separation(*s) - l0;
    if (prev < 0 && cur >= 0) crossings.push_back(t0 + s->time_step() * (-prev) / (cur - prev));
    prev = cur;
  }
  ASSERT_EQ(crossings.size(), 6u);
  EXPECT_TRUE(IsClose((crossings[5] - crossings[0]) / 5, period, 0.005));
  EXPECT_EQ(s->contact_count(), 0u) << "the gap stayed open";
}

TEST(BondedDimer, BreakageReleasesTheBondsLoadAndNothingElse) {
  // MODEL.md §4–5 (decision 8): vdW acts between bonded particles too, so when the bond breaks
  // the pair's force changes by the bond's own load and nothing else: continuous up to it.
  SystemOptions o = options_with(0.85, 0.4, 0.01);
  o.vdw.hamaker = 6.5e-20;
  o.bond.strength_factor = 0.1;
  auto s = bonded_dimer(o, 2e-9, 0.1);  // ~0.4 pm a step: the bond takes a few steps
  ASSERT_EQ(s->bonds().intact_count(), 1u);
  const Particles& p = s->particles();
  // Bonded, at the creation gap, the bond unloaded: the force is the vdW attraction (+x on 0).
  const double f0 = o.vdw.force(0.5 * kR, 2e-9);
  EXPECT_TRUE(IsClose(p.force[p.index_of(0)].x, f0, 1e-12)) << "vdW acts on bonded pairs";
  double before = 0.0, bond_load = 0.0, gap_before = 0.0;
  while (s->bonds().intact_count() == 1 && s->step_count() < 100000) {
    before = p.force[p.index_of(0)].x;
    bond_load = s->bonds().state[0].normal_force;  // tension > 0 pulls 0 towards +x
    gap_before = separation(*s) - 2 * kR;
    s->step();
  }
  ASSERT_EQ(s->bonds().intact_count(), 0u);
  EXPECT_EQ(s->bonds().mode[0], BondBreakMode::kTension);
  EXPECT_GT(s->broken_bond_energy(), 0.0);
  // The step the bond broke: the force is the vdW at the new gap, and it differs from the step
  // before by the bond's load plus the vdW change over one step's motion.
  const double gap = separation(*s) - 2 * kR;
  ASSERT_LT(gap, o.vdw.cutoff);
  const double after = p.force[p.index_of(0)].x;
  EXPECT_TRUE(IsClose(after, o.vdw.force(0.5 * kR, gap), 1e-12));
  const double vdw_change = o.vdw.force(0.5 * kR, gap) - o.vdw.force(0.5 * kR, gap_before);
  EXPECT_NEAR(after, before - bond_load + vdw_change, 1e-9 * bond_load);
  EXPECT_GT(bond_load, 100.0 * std::fabs(vdw_change)) << "the bond's load is the step";
  EXPECT_EQ(s->contact_count(), 0u);
}

TEST(BondedDimer, BondAndContactActInParallelWhenOverlapping) {
  // Pressing a bonded pair together: bond compression plus Hertz repulsion (MODEL.md §5).
  SystemOptions o = options_with(1.0, 0.0, 0.0);
  auto s = make_system(o);
  s->particles().add(0, {0, 0, 0}, kR, silica().density);
  s->particles().add(1, {2 * kR - 1e-9, 0, 0}, kR, silica().density);  // 1 nm overlap
  ASSERT_EQ(s->create_bonds(4e-9), 1u);
  s->initialize();
  EXPECT_EQ(s->contact_count(), 1u);
  const HertzNormal hertz{effective_youngs_modulus(silica(), silica())};
  const double f_hertz = hertz.force(0.5 * kR, 1e-9);
  // The bond was made stress-free at this geometry, so only Hertz pushes.
  EXPECT_TRUE(IsClose(-s->particles().force[0].x, f_hertz, 1e-12));
}

TEST(BondedDimer, StiffBondsSetTheTimeStep) {
  // A bond 100x stiffer than the default (Nsf = 100, R_b = 25 nm) limits the step below the
  // Rayleigh one: dt = 0.2 x 2 / sqrt(2 k / m) = 0.2 x 2 / sqrt(k / m*) for a dimer (MODEL.md §6).
  SystemOptions o = options_with(1.0, 0.0, 0.0);
  o.bond.stiffness_factor = 100.0;
  o.bond.radius = 25e-9;
  auto s = bonded_dimer(o, 2e-9, 0.0);
  const double k = s->bond_law().axial_stiffness(2 * kR + 2e-9);
  const double m_eff = 0.5 * s->particles().mass[0];
  EXPECT_EQ(s->time_step_source(), "bond");
  EXPECT_TRUE(IsClose(s->time_step(), 0.2 * 2.0 / std::sqrt(k / m_eff), 1e-12));
  EXPECT_LT(s->time_step(), 0.2 * s->rayleigh_time());
  // Without bonds the Rayleigh step is back.
  SystemOptions plain = o;
  auto t = make_system(plain);
  t->particles() = s->particles();
  t->initialize();
  EXPECT_EQ(t->time_step_source(), "rayleigh");
}

TEST(VanDerWaalsRange, PairsBeyondTheSkinButWithinTheCutOffAreFound) {
  // With a 1 nm skin, two spheres 8 nm apart are listed only because the neighbor search
  // reaches the vdW cut-off (10 nm); they must attract with A_H R* / (6 a^2).
  SystemOptions o = options_with(1.0, 0.0, 0.0);
  o.vdw.hamaker = 6.5e-20;
  o.skin = 1e-9;
  auto s = make_system(o);
  s->particles().add(0, {0, 0, 0}, kR, silica().density);
  s->particles().add(1, {2 * kR + 8e-9, 0, 0}, kR, silica().density);
  s->initialize();
  EXPECT_TRUE(IsClose(s->particles().force[s->particles().index_of(0)].x,
                      6.5e-20 * 0.5 * kR / (6 * 64e-18), 1e-12));
  s->particles().position[s->particles().index_of(1)].x = 2 * kR + 10.5e-9;  // beyond a_cut
  s->initialize();
  EXPECT_EQ(s->particles().force[s->particles().index_of(0)].x, 0.0);
}

TEST(BondedChain, ClampedCantileverDeflectsAsBeamTheorySays) {
  // Ten spheres bonded in a row from a clamped (fixed) sphere, loaded by their weight. Each
  // joint m (at s_m = (m + 1/2) L0) turns by M_m / k_b with k_b = Nsf E_b I / L0 and shears by
  // V_m / k_s, so the tip deflects by sum_m [M_m (x_N - s_m) / k_b + V_m / k_s]. Tolerance 1 %:
  // the remaining ringing after settling and O(theta^2) geometry (theta ~ 1e-3). Against the
  // continuous Euler–Bernoulli beam (w = q L^4 / (8 E I) for a uniform load) the discrete chain
  // differs by its discreteness, O(1/N); that comparison is reported, not asserted tightly.
  const int n = 10;
  const double g = 1e4, gap = 2e-9, l0 = 2 * kR + gap;
  SystemOptions o = options_with(0.5, 0.4, 0.0);
  o.gravity = {0, 0, -g};
  o.time_step = 1e-10;     // bond-limited modes: w_max dt ~ 0.35
  o.global_damping = 2e6;  // settles the first bending mode (w1 ~ 1.5e6 rad/s)
  auto s = make_system(o);
  for (int k = 0; k <= n; ++k) s->particles().add(k, {k * l0, 0, 0}, kR, silica().density);
  s->particles().fixed[0] = 1;
  ASSERT_EQ(s->create_bonds(2 * gap), static_cast<std::size_t>(n));
  s->initialize();
  s->run(300000);  // 30 us, about 7 periods of the first mode
  const Particles& p = s->particles();
  const double tip = -p.position[p.index_of(n)].z;
  const SolidBond& law = s->bond_law();
  const double w = p.mass[1] * g, kb = law.bending_stiffness(l0), ks = law.shear_stiffness(l0);
  double expected = 0;
  for (int m = 0; m < n; ++m) {
    const double sm = (m + 0.5) * l0;
    double moment = 0;
    for (int k = m + 1; k <= n; ++k) moment += w * (k * l0 - sm);
    expected += moment * (n * l0 - sm) / kb + w * (n - m) / ks;
  }
  EXPECT_TRUE(IsClose(tip, expected, 0.01)) << "tip " << tip << " m, chain theory " << expected;
  const double ei = kb * l0, q = w / l0, length = n * l0;
  std::printf("tip deflection %.4g m; discrete chain %.4g m; Euler-Bernoulli %.4g m\n", tip,
              expected, q * std::pow(length, 4) / (8 * ei));
  EXPECT_TRUE(IsClose(tip, q * std::pow(length, 4) / (8 * ei), 0.25))
      << "continuum limit within the chain's O(1/N) discreteness";
  EXPECT_EQ(s->contact_count(), 0u);
}

TEST(VanDerWaalsPullOff, SphereLeavesAWallOnlyAbovePullOffForce) {
  // Pull-off force of a sphere on a plane: F = A_H R / (6 z^2). A body force 5 % below holds
  // it (e = 0.3 damps the approach); 5 % above it detaches past the cut-off.
  for (double factor : {0.95, 1.05}) {
    SystemOptions o = options_with(0.3, 0.4, 0.0);
    o.vdw.hamaker = 0.0;
    o.wall_hamaker = 6.5e-20;
    const double f_pull = o.wall_hamaker * kR / (6 * o.vdw.min_separation * o.vdw.min_separation);
    const double mass = silica().density * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
    o.gravity = {0, 0, factor * f_pull / mass};  // pulls away from the wall
    auto t = make_system(o);
    PlaneWall w;
    w.material = 1;
    t->add_wall(w);
    t->particles().add(0, {0, 0, kR}, kR, silica().density);
    t->initialize();
    t->run(200000);
    const double gap = t->particles().position[0].z - kR;
    if (factor < 1)
      EXPECT_LT(gap, o.vdw.min_separation) << "held at contact";
    else
      EXPECT_GT(gap, o.vdw.cutoff) << "pulled off";
  }
}

TEST(VanDerWaalsPullOff, SphereLeavesAFixedSphereOnlyAbovePullOffForce) {
  // Between spheres R* = R/2: F = A_H R* / (6 z^2).
  for (double factor : {0.95, 1.05}) {
    SystemOptions o = options_with(0.3, 0.4, 0.0);
    o.vdw.hamaker = 6.5e-20;
    const double f_pull = o.vdw.hamaker * 0.5 * kR / (6 * std::pow(o.vdw.min_separation, 2));
    const double mass = silica().density * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
    o.gravity = {0, 0, factor * f_pull / mass};
    auto t = make_system(o);
    t->particles().add(0, {0, 0, 0}, kR, silica().density);
    t->particles().add(1, {0, 0, 2 * kR}, kR, silica().density);
    t->particles().fixed[0] = 1;
    t->initialize();
    t->run(200000);
    const Particles& p = t->particles();
    const double gap = separation(*t) - 2 * kR;
    EXPECT_EQ(p.velocity[p.index_of(0)].z, 0.0) << "the fixed sphere stays";
    if (factor < 1)
      EXPECT_LT(gap, o.vdw.min_separation) << "held at contact";
    else
      EXPECT_GT(gap, o.vdw.cutoff) << "pulled off";
  }
}

// An FCC ball of ~80 spheres 1 nm apart, all nearest neighbors bonded (coordination up to 12),
// with random velocities.
std::unique_ptr<System> bonded_ball(SystemOptions o, double speed, std::uint64_t seed) {
  auto s = make_system(o);
  LatticeOptions l;
  l.gap = 1e-9;
  l.ball_radius = 1.1e-6;
  Random rng(seed);
  const auto sites = lattice_ball(l);
  for (std::size_t k = 0; k < sites.size(); ++k) {
    const Vec3 v{rng.uniform(-speed, speed), rng.uniform(-speed, speed),
                 rng.uniform(-speed, speed)};
    s->particles().add(static_cast<ParticleId>(k), sites[k], 0.5 * l.diameter, silica().density, 0,
                       v);
  }
  s->create_bonds(2e-9);
  s->initialize();
  return s;
}

double total_energy(const System& s) {
  return s.kinetic_energy() + s.bond_energy() + s.contact_energy() + s.broken_bond_energy();
}

// Velocity Verlet conserves a shadow energy; the energy read at full steps fluctuates by about
// (w dt)^2 / 8 of the stiffest mode, ~1e-3 for bonded silica at the default 0.2 Rayleigh step.
// The energy tests therefore run at 0.02 Rayleigh, where that is ~1e-5.
SystemOptions fine_step(SystemOptions o) {
  o.rayleigh_fraction = 0.02;
  return o;
}

TEST(BondedEnergy, ConservedInAnUndampedBondedCluster) {
  // No damping anywhere (e = 1, mu = 0, vdW off): kinetic + bond strain (+ Hertz) energy is
  // conserved; bound 1e-4 relative over 20000 steps (the issue's). 0.1 m/s keeps bonds intact.
  auto s = bonded_ball(fine_step(options_with(1.0, 0.0, 0.0)), 0.1, 5);
  ASSERT_GT(s->bonds().coordination_number(s->particles().size()), 7.0);
  const double e0 = total_energy(*s);
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    s->run(1000);
    worst = std::max(worst, std::fabs(total_energy(*s) - e0) / e0);
  }
  EXPECT_EQ(s->bonds().intact_count(), s->bonds().size()) << "nothing broke";
  EXPECT_LT(worst, 1e-4);
  std::printf("bonded cluster: max relative energy error %.3g\n", worst);
}

TEST(BondedEnergy, ReleasedStrainEnergyIsAccountedForWhenBondsBreak) {
  // Weak bonds break under the cluster's own vibration: kinetic + strain + released energy
  // stays within 1e-4 of the start.
  SystemOptions o = fine_step(options_with(1.0, 0.0, 0.0));
  o.bond.strength_factor = 0.01;
  auto s = bonded_ball(o, 1.0, 6);
  const std::size_t bonds0 = s->bonds().intact_count();
  const double e0 = total_energy(*s);
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    s->run(1000);
    worst = std::max(worst, std::fabs(total_energy(*s) - e0) / e0);
  }
  EXPECT_LT(s->bonds().intact_count(), bonds0) << "some bonds broke";
  EXPECT_GT(s->broken_bond_energy(), 0.0);
  EXPECT_LT(worst, 1e-4);
}

// Glass plates 1.2 um below and above the ball's centre; the lid moves at `lid_velocity`.
// Returns the lid's wall index.
std::size_t add_floor_and_lid(System& s, const Vec3& lid_velocity) {
  PlaneWall floor, lid;
  floor.point = {0, 0, -1.2e-6};
  floor.material = 1;
  lid.point = {0, 0, 1.2e-6};
  lid.normal = {0, 0, -1};
  lid.velocity = lid_velocity;
  lid.material = 1;
  s.add_wall(floor);
  return s.add_wall(lid);
}

TEST(EnergyBudget, ClosesWithinOnePercentWhileALidCrushesABondedBall) {
  // MODEL.md §6: wall work = kinetic + strain (contacts, bonds, vdW) + every dissipation
  // channel + energy lost in broken bonds. All channels are on: contact damping (e = 0.85),
  // sliding and rolling friction, bond damping, global drag, vdW, breakage. The bound is the
  // issue's 1 % of the work; the remainder is the O(dt) timing of the dissipation sums.
  SystemOptions o = options_with(0.85, 0.4, 0.01);
  o.vdw.hamaker = 6.5e-20;
  o.bond.strength_factor = 0.05;
  o.bond.damping_ratio = 0.05;
  o.global_damping = 1e6;
  auto s = bonded_ball(o, 0.0, 9);
  const std::size_t top = add_floor_and_lid(*s, {});
  s->add_motion(WallMotion(top, {0, 0, -2.0}, 0.25e-6, true));
  s->initialize();
  const double e0 = s->kinetic_energy() + s->potential_energy();
  double worst = 0.0, work = 0.0;
  EnergyLedger e;
  for (int k = 0; k < 40; ++k) {
    s->run(500);
    e = s->energy_ledger();
    const double balance =
        e.wall_work - (s->kinetic_energy() + s->potential_energy() - e0) - e.dissipated();
    work = std::max(work, std::fabs(e.wall_work));
    worst = std::max(worst, std::fabs(balance));
  }
  EXPECT_LT(s->bonds().intact_count(), s->bonds().size()) << "bonds must break";
  EXPECT_GT(e.wall_work, 0.0);
  for (double channel : {e.contact_damping, e.friction, e.rolling_friction, e.bond_damping,
                         e.global_damping, e.bond_breakage})
    EXPECT_GT(channel, 1e-6 * e.wall_work) << "every channel takes part";
  EXPECT_LT(worst, 0.01 * work);
  std::printf("energy budget: worst imbalance %.3g of the work %.3g J\n", worst / work, work);
}

struct BondSnapshot {
  std::vector<Vec3> x;
  std::vector<std::uint8_t> intact;
  std::vector<std::uint64_t> broken_step;
  double broken_energy;
  EnergyLedger ledger;
};

BondSnapshot crush(int threads, bool sort) {
  SystemOptions o = options_with(0.85, 0.4, 0.01);
  o.vdw.hamaker = 6.5e-20;
  o.bond.strength_factor = 0.05;
  o.threads = threads;
  o.sort_particles = sort;
  auto s = bonded_ball(o, 0.0, 9);
  add_floor_and_lid(*s, {0, 0, -10.0});
  s->initialize();
  s->run(2500);
  BondSnapshot snap;
  const Particles& p = s->particles();
  snap.x.resize(p.size());
  for (std::size_t a = 0; a < p.size(); ++a) snap.x[p.id[a]] = p.position[a];
  snap.intact = s->bonds().intact;
  snap.broken_step = s->bonds().broken_step;
  snap.broken_energy = s->broken_bond_energy();
  snap.ledger = s->energy_ledger();
  EXPECT_LT(s->bonds().intact_count(), s->bonds().size()) << "bonds must break in this test";
  return snap;
}

TEST(BondedDeterminism, SameResultAtOneAndTwoThreadsWhileBondsBreak) {
  // Three threads: three blocks of ranks, so a particle can take loads from two other blocks.
  const BondSnapshot a = crush(1, true), b = crush(2, true), c = crush(2, false),
                     d = crush(3, true);
  for (const BondSnapshot* other : {&b, &c, &d}) {
    EXPECT_EQ(0, std::memcmp(a.x.data(), other->x.data(), a.x.size() * sizeof(Vec3)));
    EXPECT_EQ(a.intact, other->intact);
    EXPECT_EQ(a.broken_step, other->broken_step);
    EXPECT_EQ(0, std::memcmp(&a.broken_energy, &other->broken_energy, sizeof(double)));
    EXPECT_EQ(0, std::memcmp(&a.ledger, &other->ledger, sizeof(EnergyLedger)));
  }
}

}  // namespace
}  // namespace aggfit::testing
