// Gaussian-process regression on the unit box (MODEL.md §12a): the surrogate of the objective
// that the Bayesian calibration samples. A squared-exponential kernel with one length scale
// per dimension, a signal and a noise variance (the aggregate scatter and the roughness of a
// DEM objective), a constant mean; hyperparameters by maximizing the log marginal likelihood
// (type-II maximum likelihood). Plain vectors in the interface: Eigen stays in the source.
#pragma once

#include <memory>
#include <vector>

namespace aggfit {

struct GpHyperparameters {
  std::vector<double> length;  // per dimension, unit-box units
  double signal = 1;           // SD of the latent function, in units of the data's SD
  double noise = 1e-3;         // SD of the noise, in units of the data's SD
};

struct GpFitOptions {
  double min_length = 0.02, max_length = 5;
  double min_noise = 1e-4, max_noise = 1;
  int starts = 4;  // local maximizations of the marginal likelihood, from fixed points
};

class GaussianProcess {
 public:
  // Fits to n points x[i] (d coordinates each, the unit box) and values y[i]; n >= 2.
  // Deterministic: the same data give the same hyperparameters.
  static GaussianProcess fit(const std::vector<std::vector<double>>& x,
                             const std::vector<double>& y, const GpFitOptions& options = {});
  // With given hyperparameters (no optimization).
  GaussianProcess(const std::vector<std::vector<double>>& x, const std::vector<double>& y,
                  const GpHyperparameters& h);
  GaussianProcess(GaussianProcess&&) noexcept;
  GaussianProcess& operator=(GaussianProcess&&) noexcept;
  ~GaussianProcess();

  // Posterior mean and variance of the latent function (without the noise) at u.
  double mean(const std::vector<double>& u) const;
  double variance(const std::vector<double>& u) const;
  // log p(y | hyperparameters) of the standardized data.
  double log_marginal_likelihood() const;
  // Leave-one-out prediction errors in the data's units (closed form, Rasmussen & Williams
  // §5.4.2): the surrogate's own error.
  std::vector<double> leave_one_out_errors() const;
  const GpHyperparameters& hyperparameters() const;
  std::size_t size() const;

  struct State;  // the factorization (Eigen), in the source

 private:
  explicit GaussianProcess(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

}  // namespace aggfit
