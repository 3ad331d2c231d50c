// Importance weights of the iterated SIS filter (SCIENCE §8): Gaussian likelihood with the
// relative-error covariance C_t = σ · W · diag(y_t²) per data step, weights in log space,
// effective sample size and the log-scale search for σ.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <vector>

namespace granwave::calibration {

// Covariance factors W_k divided by their geometric mean (so Π W_k = 1). Throws
// std::invalid_argument unless every factor is finite and > 0.
Eigen::VectorXd normalised_factors(const Eigen::VectorXd& factors);

// e = Σ_t Σ_k (ŷ_tk − y_tk)² / (W_k y_tk²): the squared relative misfit of one run, so that
// log L = −e / (2σ) + const(σ). `simulated` and `data` are T × K (steps × observables); W is
// already normalised. Returns NaN if the run has a non-finite value or the wrong shape; a data
// value y_tk = 0 is skipped (its relative error is undefined).
double weighted_misfit(const Eigen::MatrixXd& simulated, const Eigen::MatrixXd& data,
                       const Eigen::VectorXd& factors);
// The same with y_tk² replaced by s_tk² in the denominator (s: T × K, e.g. max_t |y_tk|: a
// covariance constant along the record, GrainLearning's scale_cov_with_max); s_tk = 0 skipped.
double weighted_misfit(const Eigen::MatrixXd& simulated, const Eigen::MatrixXd& data,
                       const Eigen::VectorXd& factors, const Eigen::MatrixXd& scale);

// Normalised weights w_i = exp(l_i − max l) / Σ_j exp(l_j − max l) (log-sum-exp); an entry of
// −∞ or NaN gets weight 0. All entries invalid → all weights 0.
Eigen::VectorXd normalise_log_weights(const Eigen::VectorXd& log_weights);

// (1 / Σ w_i²) / N for normalised weights; 0 if all weights are 0.
double effective_sample_fraction(const Eigen::VectorXd& weights);

// Log weights −e_i / (2σ) + log_correction_i (NaN misfits → −∞).
Eigen::VectorXd log_weights(const Eigen::VectorXd& misfits, double sigma,
                            const Eigen::VectorXd& log_correction);

// The weighted p-quantile: the smallest value x_i with Σ_{x_j ≤ x_i} w_j ≥ p (no
// interpolation: the ensemble is the posterior's discrete approximation). Ties are summed.
// Weights normalised, p in [0, 1]; NaN if every weight is 0.
double weighted_quantile(const Eigen::VectorXd& values, const Eigen::VectorXd& weights, double p);

struct SigmaSearch {
  double sigma = 0.0;
  double ess_fraction = 0.0; // at the returned σ
  bool capped = false;       // σ was limited by sigma_max (it never increases)
};

// σ such that effective_sample_fraction(weights(σ)) = target, by bisection in log σ between
// 1e-300 and sigma_max (the previous iteration's σ, or +∞ for none: the upper end is then
// 1e6 · max e). ESS grows with σ (weights flatten), so when even σ = sigma_max gives less than
// the target, sigma_max is returned with capped = true. Bisection stops at a relative width of
// 1e-13 in σ, or at the resolution of log σ in doubles (a target ≤ 1/N is met only as σ → 0:
// then σ ≈ 1e-300 and the best sample takes all the weight).
SigmaSearch search_sigma(const Eigen::VectorXd& misfits, double target, double sigma_max,
                         const Eigen::VectorXd& log_correction);

} // namespace granwave::calibration
