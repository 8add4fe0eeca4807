// Tangential physics against rigid-body mechanics (MODEL.md §2):
// - oblique impact in gross sliding: tangential impulse = mu_s x normal impulse, and the spin
//   gained equals that impulse times the lever arm over I;
// - a sphere launched sliding on a wall reaches rolling at 5/7 of its initial speed;
// - with rolling friction it then decelerates at dv/dt = -mu_r F_n R'^2 / (I + m R'^2).
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/close.hpp"
#include "tests/support/scenarios.hpp"

namespace aggfit::testing {
namespace {

TEST(ObliqueImpact, GrossSlidingTangentialImpulseIsMuTimesNormal) {
  // e = 1: the normal force never pulls, so mu |F_n| integrates to exactly mu x the normal
  // impulse. v_t / v_n = 10 >> 7/2 mu (1 + e) keeps the contact sliding throughout.
  // Tolerance 0.5 %: time discretization of the force onset, ~1e-3 measured.
  const double mu = 0.3, vn = 0.5, vt = 5.0, r = 200e-9;
  SystemOptions o = options_with(1.0, mu, 0.0);
  o.rayleigh_fraction = 0.02;
  auto s = make_system(o);
  PlaneWall w;
  w.material = 1;
  s->add_wall(w);
  s->particles().add(0, {0, 0, r + 1e-9}, r, silica().density, 0, {vt, 0, -vn});
  s->initialize();
  const double m = s->particles().mass[0], inertia = s->particles().inertia[0];
  for (int k = 0; k < 4000; ++k) s->step();
  const Particles& p = s->particles();
  ASSERT_GT(p.position[0].z, r) << "still in contact";
  const double j_n = m * (p.velocity[0].z + vn);
  const double j_t = m * (vt - p.velocity[0].x);
  EXPECT_TRUE(IsClose(p.velocity[0].z, vn, 1e-3)) << "elastic normal rebound";
  EXPECT_TRUE(IsClose(j_t, mu * j_n, 0.005));
  EXPECT_TRUE(IsClose(p.velocity[0].y, 0.0, 0.0, 1e-12)) << "no sideways impulse";
  // Friction -x at the bottom point (lever -R z) gives torque +y: the forward-rolling sense.
  EXPECT_TRUE(IsClose(p.omega[0].y, j_t * r / inertia, 0.005));
}

struct RollingRun {
  std::vector<double> t, v;
};

// A 1 mm silica sphere under gravity launched sliding on a glass wall at v0.
RollingRun slide_then_roll(double mu_r, double duration) {
  const double r = 1e-3, v0 = 0.1, g = 9.81;
  SystemOptions o = options_with(0.5, 0.4, mu_r);
  o.gravity = {0, 0, -g};
  auto s = make_system(o);
  PlaneWall w;
  w.material = 1;
  s->add_wall(w);
  // Start at the static Hertz overlap so the normal contact barely rings.
  const double m = silica().density * 4.0 / 3.0 * M_PI * r * r * r;
  const double e_star = effective_youngs_modulus(silica(), glass());
  const double delta = std::pow(3.0 * m * g / (4.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
  s->particles().add(0, {0, 0, r - delta}, r, silica().density, 0, {v0, 0, 0});
  s->initialize();
  RollingRun run;
  while (s->time() < duration) {
    s->step();
    if (s->step_count() % 50 == 0) {
      run.t.push_back(s->time());
      run.v.push_back(s->particles().velocity[0].x);
    }
  }
  return run;
}

double mean_over(const RollingRun& run, double t0, double t1) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    if (run.t[k] >= t0 && run.t[k] <= t1) {
      sum += run.v[k];
      ++n;
    }
  }
  return sum / n;
}

TEST(SlipToRoll, ReachesFiveSeventhsOfInitialSpeed) {
  // Sliding lasts t = 2 v0 / (7 mu g) = 7.3 ms. Averaged over 2 ms well after it, the speed is
  // 5/7 v0 (R' = R - delta/2 differs from R by 1e-6). Tolerance 0.5 %: the residual ringing of
  // the stick spring averages out to far less.
  const RollingRun run = slide_then_roll(0.0, 0.012);
  EXPECT_TRUE(IsClose(mean_over(run, 0.010, 0.012), 0.1 * 5.0 / 7.0, 0.005));
}

TEST(SlipToRoll, RollingFrictionDeceleratesAtTheTorqueRate) {
  // While rolling, m dv/dt = f and I dw/dt = -f R' - mu_r F_n R' with v = w R' give
  // dv/dt = -mu_r g R'^2 / (2/5 R^2 + R'^2) = -mu_r g / 1.4. Slope by least squares over
  // 10 ms of rolling. Tolerance 1 %: stick-spring ringing around the mean.
  const double mu_r = 0.01;
  const RollingRun run = slide_then_roll(mu_r, 0.022);
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    if (run.t[k] < 0.012) continue;
    st += run.t[k];
    sv += run.v[k];
    stt += run.t[k] * run.t[k];
    stv += run.t[k] * run.v[k];
    ++n;
  }
  const double slope = (n * stv - st * sv) / (n * stt - st * st);
  EXPECT_TRUE(IsClose(slope, -mu_r * 9.81 / 1.4, 0.01));
}

}  // namespace
}  // namespace aggfit::testing
