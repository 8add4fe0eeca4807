#include "calibrate/bayes/gaussian_process.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

namespace aggfit {

struct GaussianProcess::State {
  Eigen::MatrixXd x;  // n x d
  Eigen::VectorXd z;  // standardized data
  double y_mean = 0, y_scale = 1;
  GpHyperparameters h;
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::VectorXd alpha;  // K^-1 z
  double lml = 0;
  bool ok = false;

  double kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    double r2 = 0;
    for (Eigen::Index k = 0; k < a.size(); ++k) {
      const double t = (a[k] - b[k]) / h.length[static_cast<std::size_t>(k)];
      r2 += t * t;
    }
    return h.signal * h.signal * std::exp(-0.5 * r2);
  }

  // Factorizes K for the current hyperparameters; false if not positive definite.
  bool factorize() {
    const Eigen::Index n = x.rows();
    Eigen::MatrixXd K(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j <= i; ++j) {
        const double k = kernel(x.row(i).transpose(), x.row(j).transpose());
        K(i, j) = K(j, i) = k;
      }
    // The noise, and a jitter of 1e-10 of the signal variance for round-off.
    K.diagonal().array() += h.noise * h.noise + 1e-10 * h.signal * h.signal;
    llt.compute(K);
    if (llt.info() != Eigen::Success) return ok = false;
    alpha = llt.solve(z);
    const Eigen::MatrixXd L = llt.matrixL();
    lml = -0.5 * z.dot(alpha) - L.diagonal().array().log().sum() -
          0.5 * static_cast<double>(n) * std::log(2.0 * M_PI);
    return ok = std::isfinite(lml);
  }

  Eigen::VectorXd cross(const std::vector<double>& u) const {
    Eigen::VectorXd p =
        Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
    Eigen::VectorXd k(x.rows());
    for (Eigen::Index i = 0; i < x.rows(); ++i) k[i] = kernel(x.row(i).transpose(), p);
    return k;
  }
};

namespace {

std::unique_ptr<GaussianProcess::State> make_state(const std::vector<std::vector<double>>& x,
                                                   const std::vector<double>& y) {
  if (x.size() < 2 || x.size() != y.size())
    throw std::invalid_argument("GaussianProcess: needs two points or more, one value each");
  auto s = std::make_unique<GaussianProcess::State>();
  const std::size_t n = x.size(), d = x[0].size();
  s->x.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(d));
  for (std::size_t i = 0; i < n; ++i) {
    if (x[i].size() != d) throw std::invalid_argument("GaussianProcess: points differ in size");
    for (std::size_t k = 0; k < d; ++k)
      s->x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = x[i][k];
  }
  double m = 0;
  for (double v : y) m += v;
  m /= static_cast<double>(n);
  double v2 = 0;
  for (double v : y) v2 += (v - m) * (v - m);
  const double sd = std::sqrt(v2 / static_cast<double>(n));
  s->y_mean = m;
  s->y_scale = sd > 0 ? sd : 1.0;
  s->z.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) s->z[static_cast<Eigen::Index>(i)] = (y[i] - m) / s->y_scale;
  return s;
}

}  // namespace

GaussianProcess::GaussianProcess(std::unique_ptr<State> s) : s_(std::move(s)) {}
GaussianProcess::GaussianProcess(GaussianProcess&&) noexcept = default;
GaussianProcess& GaussianProcess::operator=(GaussianProcess&&) noexcept = default;
GaussianProcess::~GaussianProcess() = default;

GaussianProcess::GaussianProcess(const std::vector<std::vector<double>>& x,
                                 const std::vector<double>& y, const GpHyperparameters& h)
    : s_(make_state(x, y)) {
  s_->h = h;
  if (s_->h.length.size() != x[0].size())
    throw std::invalid_argument("GaussianProcess: one length scale per dimension");
  if (!s_->factorize()) throw std::runtime_error("GaussianProcess: kernel matrix not positive");
}

GaussianProcess GaussianProcess::fit(const std::vector<std::vector<double>>& x,
                                     const std::vector<double>& y, const GpFitOptions& o) {
  auto s = make_state(x, y);
  const std::size_t d = x[0].size();
  // Search in logs: d length scales, the signal, the noise.
  const std::size_t m = d + 2;
  std::vector<double> lo(m), hi(m);
  for (std::size_t k = 0; k < d; ++k)
    lo[k] = std::log(o.min_length), hi[k] = std::log(o.max_length);
  lo[d] = std::log(0.05), hi[d] = std::log(20.0);
  lo[d + 1] = std::log(o.min_noise), hi[d + 1] = std::log(o.max_noise);
  auto set = [&](const std::vector<double>& t) {
    s->h.length.assign(d, 0.0);
    for (std::size_t k = 0; k < d; ++k) s->h.length[k] = std::exp(t[k]);
    s->h.signal = std::exp(t[d]);
    s->h.noise = std::exp(t[d + 1]);
  };
  auto objective = [&](const std::vector<double>& t) {
    set(t);
    return s->factorize() ? -s->lml : 1e30;
  };
  std::vector<double> best_t;
  double best = std::numeric_limits<double>::infinity();
  // Fixed starts: length scales from short to long, the signal at the data's SD, the noise small
  // and larger.
  const double lengths[] = {0.15, 0.4, 1.0, 0.25};
  const double noises[] = {1e-2, 1e-1, 1e-3, 0.3};
  for (int k = 0; k < o.starts; ++k) {
    std::vector<double> t(m);
    for (std::size_t j = 0; j < d; ++j) t[j] = std::log(lengths[k % 4]);
    t[d] = 0.0;
    t[d + 1] = std::log(std::clamp(noises[k % 4], o.min_noise, o.max_noise));
    double f = 0;
    std::vector<double> tt = t;
    nlopt::opt local(nlopt::LN_BOBYQA, static_cast<unsigned>(m));
    local.set_lower_bounds(lo);
    local.set_upper_bounds(hi);
    local.set_xtol_rel(1e-6);
    local.set_maxeval(400);
    struct Wrap {
      decltype(objective)* f;
      std::size_t m;
    } w{&objective, m};
    local.set_min_objective(
        [](unsigned, const double* v, double*, void* data) {
          auto* c = static_cast<Wrap*>(data);
          return (*c->f)(std::vector<double>(v, v + c->m));
        },
        &w);
    try {
      local.optimize(tt, f);
    } catch (const std::exception&) {
      f = objective(tt);
    }
    if (f < best) best = f, best_t = tt;
  }
  set(best_t);
  if (!s->factorize()) throw std::runtime_error("GaussianProcess: no hyperparameters fit");
  return GaussianProcess(std::move(s));
}

double GaussianProcess::mean(const std::vector<double>& u) const {
  return s_->y_mean + s_->y_scale * s_->cross(u).dot(s_->alpha);
}

double GaussianProcess::variance(const std::vector<double>& u) const {
  const Eigen::VectorXd k = s_->cross(u);
  const Eigen::VectorXd v = s_->llt.matrixL().solve(k);
  const double var = s_->h.signal * s_->h.signal - v.squaredNorm();
  return std::max(var, 0.0) * s_->y_scale * s_->y_scale;
}

double GaussianProcess::log_marginal_likelihood() const { return s_->lml; }

std::vector<double> GaussianProcess::leave_one_out_errors() const {
  const Eigen::Index n = s_->x.rows();
  const Eigen::MatrixXd Kinv = s_->llt.solve(Eigen::MatrixXd::Identity(n, n));
  std::vector<double> e(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    e[static_cast<std::size_t>(i)] = s_->y_scale * s_->alpha[i] / Kinv(i, i);
  return e;
}

const GpHyperparameters& GaussianProcess::hyperparameters() const { return s_->h; }
std::size_t GaussianProcess::size() const { return static_cast<std::size_t>(s_->x.rows()); }

}  // namespace aggfit
