#include "calibrate/bayes/posterior.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "calibrate/bayes/gaussian_process.hpp"
#include "calibrate/bayes/metropolis.hpp"

namespace aggfit {
namespace {

// Quantiles, open sides, mean, correlation and the thinned samples of p.chain.
void summarize(SurrogatePosterior& p) {
  const std::size_t d = p.chain.empty() ? 0 : p.chain.front().size();
  p.low.assign(d, 0.0), p.median.assign(d, 0.0), p.high.assign(d, 0.0);
  p.open_low.assign(d, false), p.open_high.assign(d, false);
  p.mean.assign(d, 0.0);
  for (std::size_t k = 0; k < d; ++k) {
    std::vector<double> c;
    for (const auto& smp : p.chain) c.push_back(smp[k]);
    p.low[k] = quantile(c, 0.025);
    p.median[k] = quantile(c, 0.5);
    p.high[k] = quantile(c, 0.975);
    p.open_low[k] = p.low[k] < 0.05;
    p.open_high[k] = p.high[k] > 0.95;
    p.mean[k] = std::accumulate(c.begin(), c.end(), 0.0) / static_cast<double>(c.size());
  }
  p.correlation.assign(d * d, 0.0);
  std::vector<double> var(d, 0.0);
  for (const auto& smp : p.chain)
    for (std::size_t a = 0; a < d; ++a)
      for (std::size_t b = 0; b < d; ++b)
        p.correlation[a * d + b] += (smp[a] - p.mean[a]) * (smp[b] - p.mean[b]);
  for (std::size_t a = 0; a < d; ++a) var[a] = p.correlation[a * d + a];
  for (std::size_t a = 0; a < d; ++a)
    for (std::size_t b = 0; b < d; ++b) {
      const double den = std::sqrt(var[a] * var[b]);
      p.correlation[a * d + b] = den > 0 ? p.correlation[a * d + b] / den : (a == b ? 1 : 0);
    }
  p.samples.clear();
  for (std::size_t i = 0; i < p.chain.size(); i += 20) p.samples.push_back(p.chain[i]);
}

// x folded into [0, 1] by reflection at its ends (a triangle wave of period 2).
double reflected(double x) {
  double y = std::fmod(std::fabs(x), 2.0);
  return y > 1.0 ? 2.0 - y : y;
}

}  // namespace

void widen_posterior(SurrogatePosterior& p, const std::vector<double>& covariance,
                     std::uint64_t seed) {
  if (!p.ok || p.chain.empty()) return;
  const std::size_t d = p.chain.front().size();
  if (covariance.size() != d * d) throw std::invalid_argument("widen_posterior: covariance size");
  // A square root that a semi-definite matrix has too (a jackknife over fewer seeds than
  // parameters has rank below n): V diag(sqrt(max(lambda, 0))).
  Eigen::MatrixXd c(d, d);
  for (std::size_t a = 0; a < d; ++a)
    for (std::size_t b = 0; b < d; ++b)
      c(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) =
          0.5 * (covariance[a * d + b] + covariance[b * d + a]);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c);
  const Eigen::MatrixXd root =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  StandardNormal normal(seed);
  Eigen::VectorXd z(static_cast<Eigen::Index>(d));
  for (auto& smp : p.chain) {
    for (std::size_t k = 0; k < d; ++k) z[static_cast<Eigen::Index>(k)] = normal();
    const Eigen::VectorXd step = root * z;
    for (std::size_t k = 0; k < d; ++k)
      smp[k] = reflected(smp[k] + step[static_cast<Eigen::Index>(k)]);
  }
  summarize(p);
}

SurrogatePosterior surrogate_posterior(const std::vector<std::vector<double>>& u,
                                       const std::vector<double>& f,
                                       const std::vector<double>& start, std::uint64_t seed) {
  SurrogatePosterior p;
  const std::size_t d = start.size();
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < u.size() && i < f.size(); ++i)
    if (std::isfinite(f[i]) && u[i].size() == d) order.push_back(i);
  // The GP costs n^3: the 300 best points carry what matters near the posterior's mass.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
  if (order.size() > 300) order.resize(300);
  if (order.size() < 2 * d + 2) {
    p.why = "too few evaluations for a surrogate (" + std::to_string(order.size()) + ", need " +
            std::to_string(2 * d + 2) + ")";
    return p;
  }
  const double f_min = f[order.front()];
  // The GP models g = log(f - f_min + 1): near the optimum g ~ f - f_min, far from it the
  // steep walls of a χ² are compressed, so one length scale fits both.
  std::vector<std::vector<double>> x;
  std::vector<double> g;
  for (std::size_t i : order) {
    x.push_back(u[i]);
    g.push_back(std::log(f[i] - f_min + 1.0));
  }
  try {
    const GaussianProcess gp = GaussianProcess::fit(x, g);
    auto objective = [&](const std::vector<double>& v) {
      return f_min - 1.0 + std::exp(std::min(gp.mean(v), 700.0));
    };
    const std::vector<double> loo = gp.leave_one_out_errors();
    double s = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (f[order[k]] > f_min + 10) continue;
      // Back to objective units: f = f_min - 1 + exp(g).
      const double e = std::exp(g[k]) - std::exp(g[k] - loo[k]);
      s += e * e, ++n;
    }
    p.loo_rms = n > 0 ? std::sqrt(s / static_cast<double>(n)) : 0.0;
    p.points = order.size();
    MetropolisOptions o;
    o.samples = 40000;
    o.burn_in = 10000;
    o.seed = seed;
    MetropolisResult r =
        metropolis([&](const std::vector<double>& v) { return -objective(v); }, start,
                   std::vector<double>(d, 0.0), std::vector<double>(d, 1.0), o);
    p.acceptance = r.acceptance;
    p.chain = std::move(r.samples);
    summarize(p);
    p.ok = true;
  } catch (const std::exception& e) {
    p.why = std::string("the surrogate failed: ") + e.what();
  }
  return p;
}

}  // namespace aggfit
