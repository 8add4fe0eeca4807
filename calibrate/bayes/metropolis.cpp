#include "calibrate/bayes/metropolis.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/core/random.hpp"

namespace aggfit {
StandardNormal::StandardNormal(std::uint64_t seed) : random_(seed) {}

double StandardNormal::operator()() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0;
  while (u <= 0) u = random_.uniform();
  const double v = random_.uniform();
  const double r = std::sqrt(-2.0 * std::log(u));
  spare_ = r * std::sin(2.0 * M_PI * v);
  has_spare_ = true;
  return r * std::cos(2.0 * M_PI * v);
}

MetropolisResult metropolis(const std::function<double(const std::vector<double>&)>& log_density,
                            const std::vector<double>& start, const std::vector<double>& lower,
                            const std::vector<double>& upper, const MetropolisOptions& o) {
  const std::size_t d = start.size();
  if (d == 0 || lower.size() != d || upper.size() != d)
    throw std::invalid_argument("metropolis: start and bounds differ in size");
  std::vector<double> x = start;
  double lp = log_density(x);
  if (!std::isfinite(lp)) throw std::invalid_argument("metropolis: the start has zero density");
  StandardNormal normal(o.seed);
  // Proposal: x + L z, L the Cholesky factor of the proposal covariance.
  Eigen::MatrixXd L =
      Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d)) *
      o.initial_step;
  // The chain's running mean and covariance during the burn-in (Welford), for the adaptation.
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d));
  Eigen::MatrixXd m2 =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d));
  std::size_t seen = 0;
  const double scale = 2.38 * 2.38 / static_cast<double>(d);  // Gelman, Roberts & Gilks
  MetropolisResult out;
  std::size_t accepted = 0, proposed = 0;
  const std::size_t total = o.burn_in + o.samples * std::max<std::size_t>(1, o.thin);
  std::vector<double> y(d);
  for (std::size_t step = 0; step < total; ++step) {
    Eigen::VectorXd z(static_cast<Eigen::Index>(d));
    for (std::size_t k = 0; k < d; ++k) z[static_cast<Eigen::Index>(k)] = normal();
    const Eigen::VectorXd dz = L * z;
    bool inside = true;
    for (std::size_t k = 0; k < d; ++k) {
      y[k] = x[k] + dz[static_cast<Eigen::Index>(k)];
      inside &= y[k] >= lower[k] && y[k] <= upper[k];
    }
    const double ly = inside ? log_density(y) : -std::numeric_limits<double>::infinity();
    const bool accept = std::isfinite(ly) && std::log(std::max(normal.uniform(), 1e-300)) < ly - lp;
    if (accept) x = y, lp = ly;
    if (step >= o.burn_in) {
      ++proposed;
      accepted += accept;
      if ((step - o.burn_in) % std::max<std::size_t>(1, o.thin) == 0) out.samples.push_back(x);
      continue;
    }
    // Burn-in: learn the covariance, and from a tenth of the burn-in on propose with it.
    ++seen;
    Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(d));
    const Eigen::VectorXd delta = xv - mean;
    mean += delta / static_cast<double>(seen);
    m2 += delta * (xv - mean).transpose();
    if (seen > 10 * d && step >= o.burn_in / 10 && step % 100 == 0) {
      Eigen::MatrixXd cov = m2 / static_cast<double>(seen - 1);
      cov.diagonal().array() += 1e-12;
      Eigen::LLT<Eigen::MatrixXd> llt(scale * cov);
      if (llt.info() == Eigen::Success) L = llt.matrixL();
    }
  }
  out.acceptance = proposed > 0 ? static_cast<double>(accepted) / static_cast<double>(proposed) : 0;
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace aggfit
