// The solid bond law under prescribed kinematics, against the closed forms of MODEL.md §3:
// axial, shear, bending and twisting stiffness (beam theory with k_n = E_b / L0), breakage at
// the strength limit, and objectivity under rigid rotation (MUSEN's pitfalls).
#include "engine/bonds/solid_bond.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "engine/bonds/bond_batch.hpp"
#include "engine/contact/kinematics.hpp"
#include "engine/core/random.hpp"
#include "tests/support/close.hpp"

namespace aggfit::testing {
namespace {

constexpr double kR = 200e-9, kGap = 2e-9, kDt = 1e-11;

// Two spheres whose motion the test prescribes; the bond law sees their kinematics.
struct DrivenPair {
  Particles p;
  BondState s;
  DrivenPair() {
    p.add(0, {0, 0, 0}, kR, 2200);
    p.add(1, {2 * kR + kGap, 0, 0}, kR, 2200);
    s = BondState::at_rest(2 * kR + kGap, {1, 0, 0});
  }
  // Advances positions by the current velocities over dt, then evaluates the bond.
  BondResult step(const SolidBond& law) {
    for (std::size_t a = 0; a < 2; ++a) p.position[a] += kDt * p.velocity[a];
    const Vec3 dx = p.position[1] - p.position[0];
    const double d = norm(dx);
    return law.evaluate(particle_pair_kinematics(p, 0, 1, dx * (1.0 / d), d, kDt), s);
  }
};

SolidBond::Params params(double n_factor = 1.0, double nsf = 0.5) {
  SolidBond::Params b;
  b.stiffness_factor = nsf;
  b.strength_factor = n_factor;
  return b;
}

TEST(SolidBond, AxialForceIsNsfKnAbTimesElongation) {
  // Total form: exact up to round-off (tolerance 1e-9; the issue asks 0.5 %).
  const SolidBond law(params(1e6));  // unbreakable
  DrivenPair dp;
  dp.p.velocity[1] = {1e-3, 0, 0};
  BondResult r;
  for (int k = 0; k < 1000; ++k) r = dp.step(law);
  const double delta = norm(dp.p.position[1] - dp.p.position[0]) - dp.s.length0;
  const double expected = law.axial_stiffness(dp.s.length0) * delta;
  EXPECT_TRUE(IsClose(r.load.force_i.x, expected, 1e-9)) << "tension pulls i towards j (+x)";
  EXPECT_TRUE(IsClose(law.axial_stiffness(dp.s.length0),
                      0.5 * 7.254e10 / dp.s.length0 * std::numbers::pi * 20e-9 * 20e-9, 1e-12))
      << "Nsf E_b A_b / L0";
}

TEST(SolidBond, BreaksInTensionAtTheStrengthWithinOneIncrement) {
  const double n_factor = 0.01;
  const SolidBond law(params(n_factor));
  DrivenPair dp;
  const double v = 1e-2;
  dp.p.velocity[1] = {v, 0, 0};
  const double increment = law.axial_stiffness(dp.s.length0) * v * kDt / law.area();  // Pa/step
  double last_sigma = 0;
  for (int k = 0; k < 100000; ++k) {
    const BondResult r = dp.step(law);
    const double sigma = law.stresses(dp.s).sigma;
    if (r.broken != BondBreakMode::kIntact) {
      EXPECT_EQ(r.broken, BondBreakMode::kTension);
      const double limit = n_factor * 0.05e9;
      EXPECT_GT(sigma, limit);
      EXPECT_LE(last_sigma, limit);
      EXPECT_LE(sigma - limit, increment * (1 + 1e-9)) << "within one step's load increment";
      EXPECT_EQ(norm(r.load.force_i), 0.0) << "a broken bond carries nothing";
      return;
    }
    last_sigma = sigma;
  }
  FAIL() << "never broke";
}

TEST(SolidBond, ShearAloneBreaksAtFtOverAbEqualsNSigmaT) {
  const double n_factor = 0.01;
  const SolidBond law(params(n_factor));
  DrivenPair dp;
  const double v = 1e-2;
  dp.p.velocity[1] = {0, v, 0};
  const double increment = law.shear_stiffness(dp.s.length0) * v * kDt / law.area();
  for (int k = 0; k < 1000000; ++k) {
    if (dp.step(law).broken == BondBreakMode::kIntact) continue;
    const double tau = law.stresses(dp.s).tau;
    EXPECT_GT(tau, n_factor * 1.1e9);
    EXPECT_LE(tau - n_factor * 1.1e9, 1.01 * increment);
    return;
  }
  FAIL() << "never broke";
}

TEST(SolidBond, QuickCriterionAgreesWithTheExactStresses) {
  // breaks() clears far-from-limit bonds without square roots; it must agree with the exact
  // stresses of Eq. 12–15 everywhere, including just below and above both limits.
  const SolidBond law(params(1.0));
  BondState s = BondState::at_rest(402e-9, {1, 0, 0});
  const double a = law.area(), rb = 20e-9, i = law.second_moment();
  for (double fn : {-1e-6, 0.0, 0.5, 0.999, 1.001}) {
    for (double mt : {0.0, 0.3, 0.6}) {
      for (double ft : {0.0, 0.5, 0.999, 1.001}) {
        s.normal_force = fn * 0.05e9 * a;
        s.bend_moment = {0, mt * 0.05e9 * i / rb, 0};
        s.shear_force = {0, 0, ft * 1.1e9 * a};
        s.twist_moment = 0;
        const BondStress st = law.stresses(s);
        const bool exact = st.sigma > 0.05e9 || st.tau > 1.1e9;
        EXPECT_EQ(law.breaks(s) != BondBreakMode::kIntact, exact) << fn << " " << mt << " " << ft;
      }
    }
  }
}

TEST(SolidBond, CompressionDoesNotBreakInTension) {
  const SolidBond law(params(0.01));
  DrivenPair dp;
  dp.p.velocity[1] = {-1e-2, 0, 0};
  for (int k = 0; k < 5000; ++k) ASSERT_EQ(dp.step(law).broken, BondBreakMode::kIntact);
  EXPECT_LT(dp.s.normal_force, 0.0) << "compression is negative";
}

TEST(SolidBond, ShearStiffnessIsNsfKtAb) {
  // Moving j sideways by delta << L0 turns the axis by delta / L0; the shear force follows
  // kt A_b delta up to O((delta/L0)^2) (tolerance 1e-5).
  const SolidBond law(params(1e6));
  DrivenPair dp;
  dp.p.velocity[1] = {0, 1e-3, 0};
  BondResult r;
  for (int k = 0; k < 400; ++k) r = dp.step(law);
  const double delta = dp.p.position[1].y;
  EXPECT_TRUE(IsClose(norm(dp.s.shear_force), law.shear_stiffness(dp.s.length0) * delta, 1e-5));
  EXPECT_TRUE(
      IsClose(law.shear_stiffness(dp.s.length0), 0.886 * law.axial_stiffness(dp.s.length0), 1e-12));
  EXPECT_GT(r.load.force_i.y, 0.0) << "drags i along with j";
}

TEST(SolidBond, BendingMomentIsNsfKnITimesRotation) {
  // Opposite spins about y: the contact points move together (v_rel = 0), pure bending.
  const SolidBond law(params(1e6));
  DrivenPair dp;
  const double w = 1e5;
  dp.p.omega[0] = {0, -0.5 * w, 0};
  dp.p.omega[1] = {0, 0.5 * w, 0};
  for (int k = 0; k < 1000; ++k) dp.step(law);
  const double theta = w * 1000 * kDt;  // 1e-3 rad
  EXPECT_TRUE(IsClose(dp.s.bend_moment.y, law.bending_stiffness(dp.s.length0) * theta, 1e-9));
  EXPECT_TRUE(IsClose(norm(dp.s.shear_force), 0.0, 0.0, 1e-30)) << "no shear in pure bending";
  EXPECT_TRUE(IsClose(law.bending_stiffness(dp.s.length0),
                      0.5 * 7.254e10 * law.second_moment() / dp.s.length0, 1e-12))
      << "beam theory: E I / L";
}

TEST(SolidBond, TwistingMomentIsNsfKtJTimesRotation) {
  const SolidBond law(params(1e6));
  DrivenPair dp;
  const double w = 1e5;
  dp.p.omega[0] = {-0.5 * w, 0, 0};
  dp.p.omega[1] = {0.5 * w, 0, 0};
  for (int k = 0; k < 1000; ++k) dp.step(law);
  const double theta = w * 1000 * kDt;
  EXPECT_TRUE(IsClose(dp.s.twist_moment, law.twisting_stiffness(dp.s.length0) * theta, 1e-9));
  EXPECT_TRUE(IsClose(law.twisting_stiffness(dp.s.length0),
                      0.886 * 0.5 * 7.254e10 * law.polar_moment() / dp.s.length0, 1e-12));
}

TEST(SolidBond, BendingAloneBreaksAtMtRbOverIEqualsNSigmaN) {
  const double n_factor = 0.002;
  const SolidBond law(params(n_factor));
  DrivenPair dp;
  const double w = 1e5;
  dp.p.omega[0] = {0, -0.5 * w, 0};
  dp.p.omega[1] = {0, 0.5 * w, 0};
  const double increment =
      law.bending_stiffness(dp.s.length0) * w * kDt * 20e-9 / law.second_moment();
  for (int k = 0; k < 1000000; ++k) {
    const BondResult r = dp.step(law);
    if (r.broken == BondBreakMode::kIntact) continue;
    EXPECT_EQ(r.broken, BondBreakMode::kTension) << "bending breaks by the normal criterion";
    EXPECT_LT(law.stresses(dp.s).tau, 1e-6 * n_factor * 1.1e9) << "no shear";
    const double sigma = norm(dp.s.bend_moment) * 20e-9 / law.second_moment();
    EXPECT_GT(sigma, n_factor * 0.05e9);
    EXPECT_LE(sigma - n_factor * 0.05e9, increment * (1 + 1e-9));
    return;
  }
  FAIL() << "never broke";
}

// Rigid-body motion of a set of particles about the origin with angular velocity W: the
// positions are rotated exactly (Rodrigues), velocities and spins set to the rigid field.
Vec3 rotate(const Vec3& v, const Vec3& axis_angle) {
  const double a = norm(axis_angle);
  if (a == 0) return v;
  const Vec3 k = axis_angle * (1.0 / a);
  return v * std::cos(a) + cross(k, v) * std::sin(a) + k * (dot(k, v) * (1 - std::cos(a)));
}

TEST(SolidBond, RigidRotationAddsNoLoadAndTurnsPreloadsWithThePair) {
  // A bonded triangle tumbling and spinning at |W| = 3e8 rad/s (0.003 rad per step) for 20000
  // steps (about 10 turns): bonds starting unloaded stay below 1e-8 of the bond force scale,
  // and pre-loaded bonds keep their magnitudes (to 1e-10: round-off of 2e4 re-projections) and
  // follow the body's rotation (direction error below 1e-4 rad; measured ~1e-6).
  const SolidBond law(params(1e6));
  const Vec3 w{1.3e8, -2.1e8, 1.7e8};
  Particles p;
  const double s = 2 * kR + kGap;
  const Vec3 x0[3] = {{0, 0, 0}, {s, 0, 0}, {0.5 * s, 0.5 * std::sqrt(3.0) * s, 0}};
  for (int a = 0; a < 3; ++a) p.add(a, x0[a], kR, 2200);
  const int pairs[3][2] = {{0, 1}, {1, 2}, {0, 2}};
  BondState unloaded[3], loaded[3];
  Vec3 ft0[3], mt0[3], mn0[3];
  const double force_scale = law.axial_stiffness(s) * 1e-9;  // load of a 1 nm stretch
  for (int b = 0; b < 3; ++b) {
    const Vec3 n = (x0[pairs[b][1]] - x0[pairs[b][0]]) * (1.0 / s);
    unloaded[b] = BondState::at_rest(s, n);
    loaded[b] = unloaded[b];
    // A tangential preload perpendicular to n, a bending moment and a twist.
    const Vec3 t = cross(n, Vec3{0, 0, 1});
    ft0[b] = t * force_scale;
    mt0[b] = cross(n, t) * (force_scale * 1e-8);
    mn0[b] = n * (force_scale * 2e-8);
    loaded[b].shear_force = ft0[b];
    loaded[b].bend_moment = mt0[b];
    loaded[b].twist_moment = norm(mn0[b]);
  }
  for (int step = 1; step <= 20000; ++step) {
    const Vec3 angle = w * (step * kDt);
    for (int a = 0; a < 3; ++a) {
      p.position[a] = rotate(x0[a], angle);
      p.velocity[a] = cross(w, p.position[a]);
      p.omega[a] = w;
    }
    for (int b = 0; b < 3; ++b) {
      const std::size_t i = pairs[b][0], j = pairs[b][1];
      const Vec3 dx = p.position[j] - p.position[i];
      const double d = norm(dx);
      const PairKinematics k = particle_pair_kinematics(p, i, j, dx * (1.0 / d), d, kDt);
      law.evaluate(k, unloaded[b]);
      law.evaluate(k, loaded[b]);
    }
  }
  const Vec3 angle = w * (20000 * kDt);
  for (int b = 0; b < 3; ++b) {
    const double gained = std::fabs(unloaded[b].normal_force) + norm(unloaded[b].shear_force) +
                          norm(unloaded[b].bend_moment) / kR +
                          std::fabs(unloaded[b].twist_moment) / kR;
    EXPECT_LT(gained, 1e-8 * force_scale) << "bond " << b;
    EXPECT_TRUE(IsClose(norm(loaded[b].shear_force), norm(ft0[b]), 1e-10));
    EXPECT_TRUE(IsClose(norm(loaded[b].bend_moment), norm(mt0[b]), 1e-10));
    EXPECT_TRUE(IsClose(loaded[b].twist_moment, norm(mn0[b]), 1e-10));
    auto angle_between = [](const Vec3& a, const Vec3& c) {
      return std::atan2(norm(cross(a, c)), dot(a, c));
    };
    EXPECT_LT(angle_between(loaded[b].shear_force, rotate(ft0[b], angle)), 1e-4);
    EXPECT_LT(angle_between(loaded[b].bend_moment, rotate(mt0[b], angle)), 1e-4);
    EXPECT_LT(angle_between(loaded[b].twist_vector(), rotate(mn0[b], angle)), 1e-4)
        << "spin sense must follow the pair";
  }
}

TEST(SolidBond, LoadsBalanceForcesAndMoments) {
  // Action = reaction and angular momentum balance about the origin for a loaded bond.
  const SolidBond law(params(1e6));
  DrivenPair dp;
  dp.p.velocity[1] = {1e-2, 3e-3, -2e-3};
  dp.p.omega[0] = {1e4, -2e4, 3e4};
  dp.p.omega[1] = {-3e4, 1e4, 2e4};
  BondResult r;
  for (int k = 0; k < 500; ++k) r = dp.step(law);
  const Vec3 total = cross(dp.p.position[0], r.load.force_i) + r.load.torque_i +
                     cross(dp.p.position[1], -r.load.force_i) + r.load.torque_j;
  const double scale = norm(r.load.torque_i) + norm(cross(dp.p.position[1], r.load.force_i));
  EXPECT_TRUE(IsClose(norm(total), 0.0, 0.0, 1e-12 * scale));
}

TEST(SolidBond, BatchedEngineLoopIsBitwiseTheScalarLaw) {
  // The engine evaluates bonds four at a time (AVX2 where available); every lane must give
  // exactly what SolidBond::evaluate gives for that bond alone, including a partial batch, a
  // damped law and a bond that breaks.
  for (double damping : {0.0, 0.3}) {
    SolidBond::Params bp = params(0.05);
    bp.damping_ratio = damping;
    const SolidBond law(bp);
    Random rng(17);
    Particles p;
    for (int a = 0; a < 8; ++a) {
      auto rv = [&](double s) {
        return Vec3{rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)};
      };
      p.add(a, Vec3{a * 401e-9, 0, 0} + rv(2e-9), kR, 2200, 0, rv(0.05), rv(1e6));
    }
    BondTable batched;
    for (int a = 0; a + 1 < 8; ++a) batched.add(p, a, a + 1, 0);  // 7 bonds: 4 + 3
    batched.finish(p);
    for (std::size_t b = 0; b < batched.size(); ++b) {  // preloads, one near its limit
      BondState& st = batched.state[b];
      st.shear_force = cross(st.normal_prev, Vec3{0, 0, 1}) * (1e-9 * (b + 1));
      st.bend_moment = cross(st.normal_prev, Vec3{0, 1, 0}) * (1e-19 * (b + 1));
      st.twist_moment = 1e-19 * b;
      st.normal_force = 0;
    }
    batched.state[5].shear_force = batched.state[5].shear_force * 200.0;  // breaks in shear
    BondTable scalar = batched;
    std::uint32_t list[7] = {0, 1, 2, 3, 4, 5, 6};
    BondResult r_batch[7];
    evaluate_bond_batch(law, p, batched, list, 4, kDt, r_batch);
    evaluate_bond_batch(law, p, batched, list + 4, 3, kDt, r_batch + 4);
    int broke = 0;
    for (std::size_t b = 0; b < 7; ++b) {
      const std::size_t i = scalar.index_i[b], j = scalar.index_j[b];
      const Vec3 dx = p.position[j] - p.position[i];
      const double d = std::sqrt(norm2(dx));
      const PairKinematics k = bond_kinematics(p, i, j, dx * (1.0 / d), d, kDt, damping > 0);
      const BondResult r = law.evaluate(k, scalar.state[b]);
      EXPECT_EQ(r.broken, r_batch[b].broken) << b;
      broke += r.broken != BondBreakMode::kIntact;
      EXPECT_EQ(0, std::memcmp(&r.load, &r_batch[b].load, sizeof(PairLoad))) << b;
      EXPECT_EQ(0, std::memcmp(&r.released_energy, &r_batch[b].released_energy, sizeof(double)));
      EXPECT_EQ(0, std::memcmp(&scalar.state[b], &batched.state[b], sizeof(BondState))) << b;
    }
    EXPECT_EQ(broke, 1) << "the comparison covers a breaking bond";
  }
}

}  // namespace
}  // namespace aggfit::testing
