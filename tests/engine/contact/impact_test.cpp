// Head-on impacts against Hertz theory and the restitution law (MODEL.md §2).
//
// Hertz (Johnson, Contact Mechanics §11.4): for approach speed v,
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
//   t_c = 2 (delta_max / v) * integral_0^1 dx / sqrt(1 - x^(5/2)) = (4/5) B(2/5, 1/2) delta_max /
//   v.
// Tests use a time step of 0.02 x Rayleigh (~300 steps per contact at 1 m/s) so the discrete
// sampling error is far below the stated tolerances; contact start and end are located by
// linear interpolation of the overlap between steps.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/support/close.hpp"
#include "tests/support/scenarios.hpp"

namespace aggfit::testing {
namespace {

constexpr double kR = 200e-9;

double hertz_peak_overlap(double m_eff, double r_eff, double e_star, double v) {
  return std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
}

double hertz_duration(double delta_max, double v) {
  const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);  // B(2/5, 1/2)
  return 0.8 * beta * delta_max / v;
}

struct ImpactResult {
  double peak_overlap = 0;
  double duration = 0;
  double v_before = 0;  // normal approach speed
  double v_after = 0;   // normal separation speed
};

// Tracks the overlap of the first particle with (a) particle 1 or (b) wall 0 through one
// impact, returning peak overlap, interpolated duration and normal speeds.
ImpactResult run_impact(System& s, bool wall, double max_time) {
  s.initialize();
  // Storage may be re-sorted at neighbor rebuilds: address particles by ID.
  auto overlap = [&] {
    const Particles& p = s.particles();
    const std::size_t a = p.index_of(0);
    if (wall) return p.radius[a] - s.walls()[0].distance(p.position[a]);
    const std::size_t b = p.index_of(1);
    return p.radius[a] + p.radius[b] - norm(p.position[b] - p.position[a]);
  };
  auto normal_speed = [&] {
    const Particles& p = s.particles();
    const std::size_t a = p.index_of(0);
    if (wall) return dot(p.velocity[a], s.walls()[0].normal);  // > 0 moving away
    const std::size_t b = p.index_of(1);
    const Vec3 n = (p.position[b] - p.position[a]) * (1.0 / norm(p.position[b] - p.position[a]));
    return dot(p.velocity[b] - p.velocity[a], n);
  };
  ImpactResult r;
  r.v_before = -normal_speed();
  double prev = overlap(), t_start = -1, t_end = -1;
  while (s.time() < max_time && t_end < 0) {
    const double t_prev = s.time();
    s.step();
    const double cur = overlap();
    if (prev <= 0 && cur > 0) t_start = t_prev + s.time_step() * (-prev) / (cur - prev);
    if (prev > 0 && cur <= 0) t_end = t_prev + s.time_step() * prev / (prev - cur);
    r.peak_overlap = std::max(r.peak_overlap, cur);
    prev = cur;
  }
  EXPECT_GT(t_start, 0.0) << "contact never started";
  EXPECT_GT(t_end, 0.0) << "contact never ended";
  r.duration = t_end - t_start;
  // Step on until the contact is surely over (the normal force may pull briefly, MODEL.md §2).
  for (int k = 0; k < 10; ++k) s.step();
  r.v_after = normal_speed();
  return r;
}

std::unique_ptr<System> particle_pair(double restitution, double v, double fraction) {
  SystemOptions o = options_with(restitution, 0.4, 0.01);
  o.rayleigh_fraction = fraction;
  auto s = make_system(o);
  const double gap = 2e-9;
  s->particles().add(0, {0, 0, 0}, kR, silica().density, 0, {0.5 * v, 0, 0});
  s->particles().add(1, {2 * kR + gap, 0, 0}, kR, silica().density, 0, {-0.5 * v, 0, 0});
  return s;
}

std::unique_ptr<System> particle_on_wall(double restitution, double v, double fraction) {
  SystemOptions o = options_with(restitution, 0.4, 0.01);
  o.rayleigh_fraction = fraction;
  auto s = make_system(o);
  PlaneWall w;
  w.material = 1;
  s->add_wall(w);
  s->particles().add(0, {0, 0, kR + 2e-9}, kR, silica().density, 0, {0, 0, -v});
  return s;
}

TEST(HertzImpact, ParticleParticlePeakOverlapAndDuration) {
  // Tolerance 1 %: the bound; the discretization error here is ~1e-4.
  for (double v : {0.1, 1.0}) {
    auto s = particle_pair(1.0, v, 0.02);
    const Particles& p = s->particles();
    const double m_eff = 0.5 * p.mass[0];
    const double e_star = effective_youngs_modulus(silica(), silica());
    const ImpactResult r = run_impact(*s, false, 1e-7);
    const double dmax = hertz_peak_overlap(m_eff, 0.5 * kR, e_star, v);
    EXPECT_TRUE(IsClose(r.peak_overlap, dmax, 0.01)) << "v = " << v;
    EXPECT_TRUE(IsClose(r.duration, hertz_duration(dmax, v), 0.01)) << "v = " << v;
    EXPECT_TRUE(IsClose(r.v_after, v, 1e-3)) << "elastic: no energy lost, v = " << v;
  }
}

TEST(HertzImpact, ParticleWallPeakOverlapAndDuration) {
  for (double v : {0.1, 1.0}) {
    auto s = particle_on_wall(1.0, v, 0.02);
    const double m = s->particles().mass[0];
    const double e_star = effective_youngs_modulus(silica(), glass());
    const ImpactResult r = run_impact(*s, true, 1e-7);
    const double dmax = hertz_peak_overlap(m, kR, e_star, v);
    EXPECT_TRUE(IsClose(r.peak_overlap, dmax, 0.01)) << "v = " << v;
    EXPECT_TRUE(IsClose(r.duration, hertz_duration(dmax, v), 0.01)) << "v = " << v;
  }
}

TEST(HertzImpact, SanityOfTheReferenceFormula) {
  // Guards the test's own constant: 2 * integral_0^1 (1 - x^2.5)^-1/2 dx = 2.9432 (Johnson).
  const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  EXPECT_TRUE(IsClose(0.8 * beta, 2.9432, 1e-4));
}

class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, MatchesInputAtTwoSpeedsParticleParticle) {
  // MODEL.md §2: with unclamped damping c = 2 sqrt(5/6) |beta| sqrt(S_n m*) the restitution
  // coefficient equals e at every speed. Tolerance 0.5 % (the bound).
  const double e = GetParam();
  for (double v : {0.1, 1.0}) {
    auto s = particle_pair(e, v, 0.02);
    const ImpactResult r = run_impact(*s, false, 1e-7);
    EXPECT_TRUE(IsClose(r.v_after / r.v_before, e, 0.005)) << "e = " << e << ", v = " << v;
  }
}

TEST_P(Restitution, MatchesInputAtTwoSpeedsParticleWall) {
  const double e = GetParam();
  for (double v : {0.1, 1.0}) {
    auto s = particle_on_wall(e, v, 0.02);
    const ImpactResult r = run_impact(*s, true, 1e-7);
    EXPECT_TRUE(IsClose(r.v_after / r.v_before, e, 0.005)) << "e = " << e << ", v = " << v;
  }
}

INSTANTIATE_TEST_SUITE_P(Coefficients, Restitution, ::testing::Values(0.3, 0.5, 0.85, 0.95));

}  // namespace
}  // namespace aggfit::testing
