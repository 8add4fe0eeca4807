// The Bayesian calibration's parts against closed forms (MODEL.md §12a): a Gaussian process on
// known functions, and Metropolis on a known Gaussian.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "calibrate/bayes/gaussian_process.hpp"
#include "calibrate/bayes/metropolis.hpp"
#include "calibrate/bayes/posterior.hpp"
#include "engine/core/random.hpp"

namespace aggfit::testing {
namespace {

TEST(GaussianProcess, InterpolatesASmoothFunctionAndKnowsWhereItHasNoData) {
  // f(u) = sin(2 pi u) + 0.5 u on 12 points of [0, 0.8]: at points between the data the mean is
  // within 1e-2 of f (the function is smooth on the length scale the fit finds); the variance
  // is small there and large at u = 1, beyond the data.
  std::vector<std::vector<double>> x;
  std::vector<double> y;
  auto f = [](double u) { return std::sin(2 * M_PI * u) + 0.5 * u; };
  for (int i = 0; i < 12; ++i) {
    const double u = 0.8 * i / 11.0;
    x.push_back({u});
    y.push_back(f(u));
  }
  const GaussianProcess gp = GaussianProcess::fit(x, y);
  for (double u : {0.1, 0.33, 0.55, 0.71}) EXPECT_NEAR(gp.mean({u}), f(u), 1e-2) << u;
  EXPECT_LT(gp.variance({0.33}), 1e-4);
  EXPECT_GT(gp.variance({1.0}), 100 * gp.variance({0.33}));
  // Noise-free data: the fitted noise is at its floor's order, far below the data's SD.
  EXPECT_LT(gp.hyperparameters().noise, 1e-2);
  // Leave-one-out errors of interior points are small.
  const std::vector<double> loo = gp.leave_one_out_errors();
  EXPECT_LT(std::fabs(loo[5]), 2e-2);
}

TEST(GaussianProcess, EstimatesTheNoiseOfNoisyData) {
  // A plane in 2-D plus white noise of SD 0.1 at 80 points: the fitted noise (in the data's
  // SD units times that SD) is the noise within 30 % (80 points estimate an SD to about 8 %;
  // the latent fit takes some of it), and the mean recovers the plane within 0.05.
  Random r(5);
  std::vector<std::vector<double>> x;
  std::vector<double> y;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < 80; ++i) {
    const double a = r.uniform(), b = r.uniform();
    // Box–Muller from two uniforms.
    const double n = std::sqrt(-2 * std::log(1 - r.uniform())) * std::cos(2 * M_PI * r.uniform());
    x.push_back({a, b});
    y.push_back(a + 2 * b + 0.1 * n);
    sum += y.back(), sum2 += y.back() * y.back();
  }
  const double sd = std::sqrt(sum2 / 80 - (sum / 80) * (sum / 80));
  const GaussianProcess gp = GaussianProcess::fit(x, y);
  EXPECT_NEAR(gp.hyperparameters().noise * sd, 0.1, 0.03);
  EXPECT_NEAR(gp.mean({0.5, 0.5}), 1.5, 0.05);
  EXPECT_NEAR(gp.mean({0.2, 0.7}), 1.6, 0.05);
}

TEST(GaussianProcess, GivenHyperparametersGiveTheClosedFormPosterior) {
  // Two points, unit signal, no noise (1e-10 jitter), length 1: the posterior mean at the
  // midpoint is k*^T K^-1 y with k = exp(-1/8), K = [[1, e^-1/2], [e^-1/2, 1]] in standardized
  // units (y = -1, 1: mean 0, SD 1), so 0 by symmetry; at u = 0.25 it is computable by hand.
  const std::vector<std::vector<double>> x{{0.0}, {1.0}};
  const std::vector<double> y{-1.0, 1.0};
  const GaussianProcess gp(x, y, {{1.0}, 1.0, 0.0});
  EXPECT_NEAR(gp.mean({0.5}), 0.0, 1e-9);
  const double k0 = std::exp(-0.5 * 0.0625), k1 = std::exp(-0.5 * 0.5625), c = std::exp(-0.5);
  // K^-1 y for y = (-1, 1): (-1, 1) / (1 - c).
  const double expected = (-k0 + k1) / (1 - c);
  EXPECT_NEAR(gp.mean({0.25}), expected, 1e-8);
  const double var = 1 - (k0 * k0 + k1 * k1 - 2 * c * k0 * k1) / (1 - c * c);
  EXPECT_NEAR(gp.variance({0.25}), var, 1e-8);
  EXPECT_NEAR(gp.variance({0.0}), 0.0, 1e-8);
}

TEST(Metropolis, SamplesAKnownCorrelatedGaussian) {
  // mean (0.4, 0.6), SDs 0.05 and 0.08, correlation 0.7, far from the box's walls: the sample
  // mean within 0.01 (about 4 Monte-Carlo SEs of 40,000 correlated samples), the SDs within
  // 10 %, the correlation within 0.05; the 2.5 and 97.5 % quantiles of the first coordinate
  // within 0.01 of mean -/+ 1.96 SD. Same seed, same chain.
  const double m0 = 0.4, m1 = 0.6, s0 = 0.05, s1 = 0.08, rho = 0.7;
  auto logp = [&](const std::vector<double>& u) {
    const double a = (u[0] - m0) / s0, b = (u[1] - m1) / s1;
    return -0.5 * (a * a - 2 * rho * a * b + b * b) / (1 - rho * rho);
  };
  MetropolisOptions o;
  o.samples = 40000;
  o.burn_in = 5000;
  o.seed = 3;
  const MetropolisResult r = metropolis(logp, {0.5, 0.5}, {0, 0}, {1, 1}, o);
  ASSERT_EQ(r.samples.size(), 40000u);
  double a = 0, b = 0;
  for (const auto& s : r.samples) a += s[0], b += s[1];
  a /= 40000, b /= 40000;
  double va = 0, vb = 0, cab = 0;
  for (const auto& s : r.samples)
    va += (s[0] - a) * (s[0] - a), vb += (s[1] - b) * (s[1] - b), cab += (s[0] - a) * (s[1] - b);
  EXPECT_NEAR(a, m0, 0.01);
  EXPECT_NEAR(b, m1, 0.01);
  EXPECT_NEAR(std::sqrt(va / 40000), s0, 0.1 * s0);
  EXPECT_NEAR(std::sqrt(vb / 40000), s1, 0.1 * s1);
  EXPECT_NEAR(cab / std::sqrt(va * vb), rho, 0.05);
  std::vector<double> first;
  for (const auto& s : r.samples) first.push_back(s[0]);
  EXPECT_NEAR(quantile(first, 0.025), m0 - 1.96 * s0, 0.01);
  EXPECT_NEAR(quantile(first, 0.975), m0 + 1.96 * s0, 0.01);
  EXPECT_GT(r.acceptance, 0.1);
  EXPECT_LT(r.acceptance, 0.7);
  const MetropolisResult again = metropolis(logp, {0.5, 0.5}, {0, 0}, {1, 1}, o);
  EXPECT_EQ(again.samples.back(), r.samples.back());
}

TEST(Metropolis, RespectsTheBoxAndATruncatedDensity) {
  // A flat density on [0, 1]: uniform samples, mean 0.5 and SD 1/sqrt(12) within 3 %; none
  // outside.
  MetropolisOptions o;
  o.samples = 40000;
  const MetropolisResult r =
      metropolis([](const std::vector<double>&) { return 0.0; }, {0.5}, {0}, {1}, o);
  double m = 0, v = 0;
  for (const auto& s : r.samples) {
    ASSERT_GE(s[0], 0.0);
    ASSERT_LE(s[0], 1.0);
    m += s[0];
  }
  m /= 40000;
  for (const auto& s : r.samples) v += (s[0] - m) * (s[0] - m);
  EXPECT_NEAR(m, 0.5, 0.015);
  EXPECT_NEAR(std::sqrt(v / 40000), 1 / std::sqrt(12.0), 0.03 / std::sqrt(12.0));
  EXPECT_EQ(quantile({1, 2, 3, 4}, 0.5), 2.5);
}

// A grid of evaluations of f on the unit square.
void grid(const std::function<double(double, double)>& f, std::vector<std::vector<double>>* u,
          std::vector<double>* v) {
  for (int i = 0; i <= 7; ++i)
    for (int j = 0; j <= 7; ++j) {
      const double a = i / 7.0, b = j / 7.0;
      u->push_back({a, b});
      v->push_back(f(a, b));
    }
}

TEST(SurrogatePosterior, AQuadraticObjectiveGivesItsGaussian) {
  // f = ½ ((a - 0.45) / 0.08)^2 + ½ ((b - 0.6) / 0.05)^2 + 7 (a χ² whose minimum is 7): the
  // posterior exp(-f) is a product of Gaussians, so the 95 % intervals are centre ± 1.96 SD.
  // Tolerance 0.02 (a quarter of an SD): the surrogate of 64 points and 40,000 samples.
  std::vector<std::vector<double>> u;
  std::vector<double> f;
  grid(
      [](double a, double b) {
        return 0.5 * std::pow((a - 0.45) / 0.08, 2) + 0.5 * std::pow((b - 0.6) / 0.05, 2) + 7;
      },
      &u, &f);
  const SurrogatePosterior p = surrogate_posterior(u, f, {0.45, 0.6});
  ASSERT_TRUE(p.ok) << p.why;
  EXPECT_NEAR(p.median[0], 0.45, 0.01);
  EXPECT_NEAR(p.low[0], 0.45 - 1.96 * 0.08, 0.02);
  EXPECT_NEAR(p.high[0], 0.45 + 1.96 * 0.08, 0.02);
  EXPECT_NEAR(p.low[1], 0.6 - 1.96 * 0.05, 0.02);
  EXPECT_NEAR(p.high[1], 0.6 + 1.96 * 0.05, 0.02);
  EXPECT_NEAR(p.correlation[1], 0.0, 0.1);
  EXPECT_FALSE(p.open_low[0] || p.open_high[0] || p.open_low[1] || p.open_high[1]);
  // Its own error, leaving out one of the few points within 10 of the minimum: below the 1 at
  // which a calibration flags the surrogate as rough.
  EXPECT_LT(p.loo_rms, 1.0);
}

TEST(SurrogatePosterior, ADirectionTheObjectiveDoesNotSeeIsTheWholeBox) {
  // f depends on a only: b's interval is (nearly) the box, open on both sides, never a width of
  // zero.
  std::vector<std::vector<double>> u;
  std::vector<double> f;
  grid([](double a, double) { return 0.5 * std::pow((a - 0.3) / 0.06, 2); }, &u, &f);
  const SurrogatePosterior p = surrogate_posterior(u, f, {0.3, 0.5});
  ASSERT_TRUE(p.ok) << p.why;
  EXPECT_NEAR(p.low[0], 0.3 - 1.96 * 0.06, 0.02);
  EXPECT_LT(p.low[1], 0.05);
  EXPECT_GT(p.high[1], 0.95);
  EXPECT_TRUE(p.open_low[1] && p.open_high[1]);
}

TEST(SurrogatePosterior, WideningByACovarianceAddsItToThePosteriors) {
  // The law of total variance: a Gaussian posterior of covariance S convolved with a Gaussian
  // of covariance C is Gaussian with covariance S + C, its mean unchanged. S = diag(0.06^2,
  // 0.04^2) about (0.5, 0.5); C of SDs 0.05 and 0.03 with correlation 0.8, so the widened
  // SDs are sqrt(0.06^2 + 0.05^2) = 0.0781 and 0.05 and the correlation
  // 0.8 * 0.05 * 0.03 / (0.0781 * 0.05) = 0.307. The box's sides are 6 SDs away, so the
  // reflection there moves nothing measurable. Tolerances: 40,000 correlated chain samples
  // (the chain's SDs within 5 %, the correlation within 0.06). A C of rank one (a jackknife
  // over fewer seeds than parameters) widens only along its direction.
  std::vector<std::vector<double>> u;
  std::vector<double> f;
  grid(
      [](double a, double b) {
        return 0.5 * std::pow((a - 0.5) / 0.06, 2) + 0.5 * std::pow((b - 0.5) / 0.04, 2);
      },
      &u, &f);
  const SurrogatePosterior given = surrogate_posterior(u, f, {0.5, 0.5});
  ASSERT_TRUE(given.ok) << given.why;
  auto sd = [](const SurrogatePosterior& p, std::size_t k) {
    double m = 0, v = 0;
    for (const auto& s : p.chain) m += s[k];
    m /= static_cast<double>(p.chain.size());
    for (const auto& s : p.chain) v += (s[k] - m) * (s[k] - m);
    return std::sqrt(v / static_cast<double>(p.chain.size() - 1));
  };
  const double s0 = sd(given, 0), s1 = sd(given, 1);
  SurrogatePosterior p = given;
  const double c01 = 0.8 * 0.05 * 0.03;
  widen_posterior(p, {0.05 * 0.05, c01, c01, 0.03 * 0.03}, 7);
  ASSERT_EQ(p.chain.size(), given.chain.size());
  EXPECT_NEAR(sd(p, 0), std::hypot(s0, 0.05), 0.05 * std::hypot(s0, 0.05));
  EXPECT_NEAR(sd(p, 1), std::hypot(s1, 0.03), 0.05 * std::hypot(s1, 0.03));
  EXPECT_NEAR(p.correlation[1], c01 / (std::hypot(s0, 0.05) * std::hypot(s1, 0.03)), 0.06);
  EXPECT_NEAR(p.mean[0], given.mean[0], 0.005);
  EXPECT_NEAR(p.mean[1], given.mean[1], 0.005);
  EXPECT_NEAR(p.high[0] - p.low[0], 2 * 1.96 * std::hypot(s0, 0.05), 0.02);
  for (const auto& s : p.chain) {
    EXPECT_GE(s[0], 0.0);
    EXPECT_LE(s[0], 1.0);
  }
  // Rank one, along b only: a's samples are not moved at all.
  SurrogatePosterior q = given;
  widen_posterior(q, {0, 0, 0, 0.03 * 0.03}, 7);
  EXPECT_EQ(q.low[0], given.low[0]);
  EXPECT_EQ(q.high[0], given.high[0]);
  EXPECT_NEAR(sd(q, 1), std::hypot(s1, 0.03), 0.05 * std::hypot(s1, 0.03));
  // Near a side the reflection keeps the flat prior's box: a posterior at the lower side
  // widened by an SD of 0.2 stays inside it, and its interval is open there.
  SurrogatePosterior r = given;
  for (auto& s : r.chain) s[0] = 0.02 * s[0];
  widen_posterior(r, {0.04, 0, 0, 0}, 3);
  EXPECT_TRUE(r.open_low[0]);
  for (const auto& s : r.chain) EXPECT_GE(s[0], 0.0);
}

}  // namespace
}  // namespace aggfit::testing
