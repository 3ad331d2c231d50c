// Gaussian mixture proposal of the iterated SIS filter (SCIENCE §8): fitted by weighted EM to
// the weighted ensemble, sampled with rejection outside the parameter box. Works in any
// coordinates; the filter uses the unit cube (each parameter scaled to its bounds) so that the
// regularisation is the same for every parameter.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace granwave::calibration {

struct GaussianMixture {
  Eigen::VectorXd weights;                  // π_c, Σ π_c = 1
  std::vector<Eigen::VectorXd> means;       // μ_c
  std::vector<Eigen::MatrixXd> covariances; // Σ_c (symmetric positive definite)
};

struct EmSettings {
  std::size_t components = 2; // K (the filter uses ≤ N/10)
  std::size_t max_iterations = 200;
  double tolerance = 1e-8;      // stop when the weighted log-likelihood gains less (per sample)
  double regularisation = 1e-6; // added to every covariance diagonal (in data units²)
};

// Weighted EM (Dempster et al. 1977) on the rows of `points` with sample weights `weights`
// (normalised inside; zero-weight rows are ignored). Initialisation is deterministic: the first
// mean is the highest-weight point, each next one the point maximising weight × squared
// distance to the chosen means (weighted k-means++ without randomness); covariances start at the
// weighted ensemble covariance. Components whose weight falls below 1e-10 are dropped. K is
// reduced to the number of distinct positive-weight points. Throws std::invalid_argument if no
// point has positive weight.
GaussianMixture fit_gaussian_mixture(const Eigen::MatrixXd& points, const Eigen::VectorXd& weights,
                                     const EmSettings& settings);

// log q(x) of the mixture.
double log_density(const GaussianMixture& mixture, const Eigen::VectorXd& x);

// n draws (rows) from the mixture with each coordinate in [lower, upper]; a draw outside is
// rejected and drawn again (up to 10⁶ attempts per point, then std::runtime_error). Deterministic
// for a given engine state.
Eigen::MatrixXd sample_in_box(const GaussianMixture& mixture, std::size_t n,
                              const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                              std::mt19937_64& engine);

} // namespace granwave::calibration
