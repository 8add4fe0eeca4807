// The Hertz–Mindlin law in isolation: potential, action = reaction, torque balance, and every
// branch (in/out of contact is the engine's; stick, slip and rolling-limit are the law's).
#include "engine/contact/hertz_mindlin.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "engine/contact/contact_batch.hpp"
#include "engine/contact/contact_math.hpp"
#include "engine/contact/kinematics.hpp"
#include "engine/core/random.hpp"
#include "tests/support/close.hpp"
#include "tests/support/scenarios.hpp"

namespace aggfit::testing {
namespace {

HertzMindlin silica_law(double e, double mu, double mu_r) {
  HertzMindlin::Params p;
  p.e_star = effective_youngs_modulus(silica(), silica());
  p.g_star = effective_shear_modulus(silica(), silica());
  p.restitution = e;
  p.friction = mu;
  p.rolling_friction = mu_r;
  return HertzMindlin(p);
}

TEST(HertzNormal, ForceIsMinusEnergyDerivative) {
  // Central differences with h = 1e-4 delta have truncation error ~h^2 U''' ~ 1e-9 relative.
  const HertzNormal n{3.7e10};
  for (double delta : {1e-12, 1e-10, 3e-9}) {
    const double h = 1e-4 * delta, r = 1e-7;
    const double dudd = (n.energy(r, delta + h) - n.energy(r, delta - h)) / (2 * h);
    EXPECT_TRUE(IsClose(n.force(r, delta), dudd, 1e-7)) << "delta = " << delta;
    const double dfdd = (n.force(r, delta + h) - n.force(r, delta - h)) / (2 * h);
    EXPECT_TRUE(IsClose(n.stiffness(r, delta), dfdd, 1e-7)) << "S_n = dF/d delta";
  }
}

TEST(Damping, RatioFromRestitution) {
  EXPECT_TRUE(IsClose(damping_ratio_from_restitution(1.0), 0.0, 0.0, 1e-15));
  const double l = std::log(0.5);
  EXPECT_TRUE(
      IsClose(damping_ratio_from_restitution(0.5), l / std::sqrt(l * l + M_PI * M_PI), 1e-15));
  EXPECT_LT(damping_ratio_from_restitution(0.85), 0.0);
}

// Random overlapping pair with random velocities and spins.
struct RandomPair {
  Particles p;
  PairKinematics k;
};

RandomPair random_pair(Random& rng, double dt) {
  RandomPair rp;
  const double ri = rng.uniform(150e-9, 250e-9), rj = rng.uniform(150e-9, 250e-9);
  const Vec3 xi{rng.uniform(-1e-6, 1e-6), rng.uniform(-1e-6, 1e-6), rng.uniform(-1e-6, 1e-6)};
  Vec3 dir{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  dir *= 1.0 / norm(dir);
  const double d = (ri + rj) * (1.0 - rng.uniform(1e-4, 1e-2));
  auto rv = [&](double s) {
    return Vec3{rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)};
  };
  rp.p.add(0, xi, ri, 2200, 0, rv(1.0), rv(1e7));
  rp.p.add(1, xi + d * dir, rj, 2200, 0, rv(1.0), rv(1e7));
  rp.k = particle_pair_kinematics(rp.p, 0, 1, dir, d, dt);
  return rp;
}

// Total angular momentum change about the origin: x_i x F_i + T_i + x_j x F_j + T_j.
Vec3 angular_imbalance(const RandomPair& rp, const PairLoad& l) {
  const Vec3& xi = rp.p.position[0];
  const Vec3& xj = rp.p.position[1];
  return cross(xi, l.force_i) + l.torque_i + cross(xj, -l.force_i) + l.torque_j;
}

TEST(HertzMindlinLaw, TorqueBalanceInStickAndSlip) {
  // Without rolling friction the pair exchanges forces at one contact point (R_i' + R_j' = d),
  // so the total angular momentum change is zero up to round-off (tolerance 1e-12 of the
  // largest term). Force on j is -force_i by construction (action = reaction).
  Random rng(11);
  int stick = 0, slip = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double mu = trial % 2 ? 0.01 : 10.0;  // low mu slips at once, high mu sticks
    const HertzMindlin law = silica_law(0.85, mu, 0.0);
    RandomPair rp = random_pair(rng, 1e-11);
    Vec3 history{};
    PairLoad l = law.evaluate(rp.k, history);
    // Second step with a stored history, the usual case.
    l = law.evaluate(rp.k, history);
    const Vec3 imbalance = angular_imbalance(rp, l);
    const double scale = norm(cross(rp.p.position[1], l.force_i)) + norm(l.torque_i) +
                         norm(cross(rp.p.position[0], l.force_i));
    EXPECT_TRUE(IsClose(norm(imbalance), 0.0, 0.0, 1e-12 * scale)) << "trial " << trial;
    const Vec3 f_n = dot(l.force_i, rp.k.n) * rp.k.n;
    const double f_t = norm(l.force_i - f_n);
    (f_t >= mu * norm(f_n) * (1 - 1e-12) ? slip : stick)++;
    EXPECT_LE(f_t, mu * norm(f_n) * (1 + 1e-12)) << "Coulomb limit";
  }
  EXPECT_GT(stick, 50);
  EXPECT_GT(slip, 50);
}

TEST(HertzMindlinLaw, SlidingResetsHistoryConsistently) {
  // After a slip step, S_t h + c_t v_t must reproduce the capped force (MODEL.md §2).
  const HertzMindlin law = silica_law(0.5, 0.1, 0.0);
  Random rng(5);
  RandomPair rp = random_pair(rng, 1e-11);
  Vec3 history{1e-9, 1e-9, 1e-9};
  const PairLoad l = law.evaluate(rp.k, history);
  const Vec3 f_n = dot(l.force_i, rp.k.n) * rp.k.n;
  const Vec3 f_t = l.force_i - f_n;
  const double v_n = dot(rp.k.v_rel, rp.k.n);
  const Vec3 v_t = rp.k.v_rel - v_n * rp.k.n;
  const double s_t = law.tangential().stiffness(rp.k.r_eff, rp.k.overlap);
  const double c_t = 2 * std::sqrt(5.0 / 6.0) * std::fabs(damping_ratio_from_restitution(0.5)) *
                     std::sqrt(s_t * rp.k.m_eff);
  EXPECT_TRUE(IsClose(norm(s_t * history + c_t * v_t - f_t), 0.0, 0.0, 1e-9 * norm(f_t)));
  EXPECT_TRUE(IsClose(dot(history, rp.k.n), 0.0, 0.0, 1e-9 * norm(history)))
      << "history stays in the tangent plane";
}

TEST(HertzMindlinLaw, HistoryIsTurnedIntoTheTangentPlaneAtItsLength) {
  const HertzMindlin law = silica_law(1.0, 1e6, 0.0);
  Random rng(8);
  RandomPair rp = random_pair(rng, 1e-30);  // dt ~ 0: no increment, only the projection
  Vec3 history = rp.k.n * 1e-9 + Vec3{2e-9, -1e-9, 0.5e-9};
  history -= dot(history, rp.k.n) * rp.k.n;
  const double len = norm(history);
  history += 0.3 * len * rp.k.n;  // tilt it out of the plane, as a rotated pair would
  law.evaluate(rp.k, history);
  EXPECT_TRUE(IsClose(norm(history), std::sqrt(1.09) * len, 1e-12));
  EXPECT_TRUE(IsClose(dot(history, rp.k.n), 0.0, 0.0, 1e-12 * len));
}

TEST(RollingTorque, OpposesEachSpinWithMuRTimesHertzForceTimesArm) {
  const HertzMindlin law = silica_law(1.0, 0.0, 0.05);  // mu_s = 0: only rolling torques
  Random rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    RandomPair rp = random_pair(rng, 1e-15);  // tiny dt: the no-reversal limit is inactive
    Vec3 history{};
    const PairLoad l = law.evaluate(rp.k, history);
    const double fe = law.normal().force(rp.k.r_eff, rp.k.overlap);
    EXPECT_TRUE(IsClose(norm(l.torque_i), 0.05 * fe * rp.k.arm_i, 1e-12));
    EXPECT_TRUE(IsClose(norm(l.torque_j), 0.05 * fe * rp.k.arm_j, 1e-12));
    EXPECT_LT(dot(l.torque_i, rp.k.omega_i), 0.0);
    EXPECT_LT(dot(l.torque_j, rp.k.omega_j), 0.0);
    // Parallel to -omega: no component across it.
    EXPECT_TRUE(IsClose(norm(cross(l.torque_i, rp.k.omega_i)), 0.0, 0.0,
                        1e-12 * norm(l.torque_i) * norm(rp.k.omega_i)));
  }
}

TEST(RollingTorque, NeverReversesTheSpinWithinOneStep) {
  using contact_math::V3;
  const V3<double> omega{0, 0, 10.0};
  const double inertia = 1e-20, dt = 1e-9;
  auto torque = [&](const V3<double>& w) {  // mu_r 0.5, arm 1e-7 m, F 1 N: unlimited 5e-8 N m
    const V3<double> t = contact_math::rolling_torque(w, inertia, 1e-7, 1.0, 0.5, dt);
    return Vec3{t.x, t.y, t.z};
  };
  const Vec3 t = torque(omega);
  EXPECT_TRUE(IsClose(norm(t), inertia * 10.0 / dt, 1e-15)) << "limited to I |w| / dt";
  const Vec3 after = Vec3{0, 0, 10.0} + (dt / inertia) * t;
  EXPECT_TRUE(IsClose(norm(after), 0.0, 0.0, 1e-12)) << "stops, does not reverse";
  EXPECT_EQ(norm(torque({0, 0, 0})), 0.0) << "no spin, no torque";
}

TEST(HertzMindlinLaw, WallContactTakesNoTorqueOnTheWall) {
  Particles p;
  p.add(0, {0, 0, 199e-9}, 200e-9, 2200, 0, {1, 0, -1}, {0, 1e6, 0});
  PlaneWall w;
  const PairKinematics k = wall_pair_kinematics(p, 0, w, w.distance(p.position[0]), 1e-11);
  EXPECT_TRUE(IsClose(k.overlap, 1e-9, 1e-9));
  EXPECT_TRUE(IsClose(k.arm_i, 200e-9 - 0.5e-9, 1e-12));
  const HertzMindlin law = silica_law(0.85, 0.4, 0.01);
  Vec3 h{};
  const PairLoad l = law.evaluate(k, h);
  EXPECT_GT(l.force_i.z, 0.0) << "the wall pushes the particle up";
  EXPECT_EQ(norm(l.torque_j), 0.0) << "arm_j = 0 and no rolling torque on a wall";
  // The contact point slides at v_x - w_y R' = 0.8 m/s: friction on the particle points -x.
  EXPECT_LT(l.force_i.x, 0.0);
}

TEST(HertzMindlinLaw, BatchedEngineLoopIsBitwiseTheScalarLaw) {
  // The engine evaluates overlapping pairs four at a time (AVX2 where available); every lane
  // must give exactly what HertzMindlin::evaluate gives for that contact alone (plus vdW through
  // the overlap), with and without rolling friction, for sticking and sliding contacts, fresh
  // and rotated histories and a partial batch.
  for (double mu_r : {0.0, 0.01}) {
    const HertzMindlin law = silica_law(0.85, 0.4, mu_r);
    Random rng(23);
    Particles p;
    for (int a = 0; a < 8; ++a) {
      auto rv = [&](double s) {
        return Vec3{rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)};
      };
      p.add(a, Vec3{a * 399e-9, 0, 0} + rv(0.3e-9), 200e-9 + rng.uniform(0, 1e-9), 2200, 0, rv(0.5),
            a == 3 ? Vec3{} : rv(1e6));
    }
    std::vector<Vec3> history(7), scalar_history(7);
    std::vector<ContactMemory> memory(7), scalar_memory(7);
    for (std::size_t q = 0; q < 7; ++q) {  // a stuck spring, a long one (slides), a fresh one
      history[q] = q == 2 ? Vec3{} : Vec3{0, 1e-12 * (q + 1), (q == 5 ? 1e-9 : 3e-13)};
      memory[q].tangential_force = {0, 1e-9 * q, 0};
      memory[q].spring_energy = 1e-22 * q;
      memory[q].rolling_i = {1e-18 * q, 0, 0};
    }
    scalar_history = history;
    scalar_memory = memory;
    ContactBatchContext c;
    c.particles = &p;
    c.laws = &law;
    c.history = history.data();
    c.memory = memory.data();
    c.dt = 1e-11;
    c.rolling = mu_r > 0.0;
    ContactLane lanes[7];
    for (std::uint32_t q = 0; q < 7; ++q) lanes[q] = {q, q, q + 1, q % 3 != 0};
    PairLoad batched[7];
    ContactGeometry geometry[7];
    double ratio = 0.0;
    evaluate_contact_batch(c, lanes, 4, batched, geometry, ratio);
    evaluate_contact_batch(c, lanes + 4, 3, batched + 4, geometry + 4, ratio);
    int sliding = 0;
    double largest = 0.0;
    for (std::size_t q = 0; q < 7; ++q) {
      const Vec3 dx = p.position[q + 1] - p.position[q];
      const double d = std::sqrt(norm2(dx));
      const PairKinematics k = particle_pair_kinematics(p, q, q + 1, dx * (1.0 / d), d, c.dt);
      PairLoad l = law.evaluate(k, scalar_history[q], scalar_memory[q]);
      if (lanes[q].cohesive) {  // the geometry the cohesion slot gets is the scalar one
        EXPECT_EQ(0, std::memcmp(&k.n, &geometry[q].n, sizeof(Vec3))) << q;
        EXPECT_EQ(k.r_eff, geometry[q].r_eff) << q;
        EXPECT_EQ(-k.overlap, geometry[q].gap) << q;
      }
      sliding += l.friction_loss != 0.0;
      largest = std::max(largest, k.overlap / k.r_eff);
      EXPECT_EQ(0, std::memcmp(&l, &batched[q], sizeof(PairLoad))) << q;
      EXPECT_EQ(0, std::memcmp(&scalar_history[q], &history[q], sizeof(Vec3))) << q;
      EXPECT_EQ(0, std::memcmp(&scalar_memory[q], &memory[q], sizeof(ContactMemory))) << q;
    }
    EXPECT_GT(sliding, 0) << "the comparison covers a sliding contact";
    EXPECT_LT(sliding, 7) << "and sticking ones";
    EXPECT_EQ(ratio, largest);
  }
}

}  // namespace
}  // namespace aggfit::testing
