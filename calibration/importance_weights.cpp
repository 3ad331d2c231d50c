// Likelihood, log-space weights, ESS and the σ search (SCIENCE §8).
#include "calibration/importance_weights.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace granwave::calibration {

Eigen::VectorXd normalised_factors(const Eigen::VectorXd& factors) {
  double log_sum = 0.0;
  for (Eigen::Index k = 0; k < factors.size(); ++k) {
    if (!std::isfinite(factors(k)) || factors(k) <= 0.0)
      throw std::invalid_argument("covariance factors must be finite and > 0");
    log_sum += std::log(factors(k));
  }
  const double geometric_mean = std::exp(log_sum / static_cast<double>(factors.size()));
  return factors / geometric_mean;
}

double weighted_misfit(const Eigen::MatrixXd& simulated, const Eigen::MatrixXd& data,
                       const Eigen::VectorXd& factors) {
  return weighted_misfit(simulated, data, factors, data);
}

double weighted_misfit(const Eigen::MatrixXd& simulated, const Eigen::MatrixXd& data,
                       const Eigen::VectorXd& factors, const Eigen::MatrixXd& scale) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (simulated.rows() != data.rows() || simulated.cols() != data.cols() ||
      factors.size() != data.cols() || scale.rows() != data.rows() || scale.cols() != data.cols())
    return nan;
  double e = 0.0;
  for (Eigen::Index t = 0; t < data.rows(); ++t)
    for (Eigen::Index k = 0; k < data.cols(); ++k) {
      if (!std::isfinite(simulated(t, k))) return nan;
      const double s = scale(t, k);
      if (s == 0.0) continue;
      const double r = simulated(t, k) - data(t, k);
      e += r * r / (factors(k) * s * s);
    }
  return e;
}

Eigen::VectorXd normalise_log_weights(const Eigen::VectorXd& log_weights) {
  double top = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < log_weights.size(); ++i)
    if (std::isfinite(log_weights(i)) && log_weights(i) > top) top = log_weights(i);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(log_weights.size());
  if (!std::isfinite(top)) return w;
  double sum = 0.0; // fixed order: i = 0, 1, ...
  for (Eigen::Index i = 0; i < log_weights.size(); ++i)
    if (std::isfinite(log_weights(i))) {
      w(i) = std::exp(log_weights(i) - top);
      sum += w(i);
    }
  return w / sum;
}

double effective_sample_fraction(const Eigen::VectorXd& weights) {
  const double s2 = weights.squaredNorm();
  if (s2 == 0.0 || weights.size() == 0) return 0.0;
  return 1.0 / s2 / static_cast<double>(weights.size());
}

Eigen::VectorXd log_weights(const Eigen::VectorXd& misfits, double sigma,
                            const Eigen::VectorXd& log_correction) {
  Eigen::VectorXd l(misfits.size());
  for (Eigen::Index i = 0; i < misfits.size(); ++i)
    l(i) = std::isnan(misfits(i)) ? -std::numeric_limits<double>::infinity()
                                  : -misfits(i) / (2.0 * sigma) + log_correction(i);
  return l;
}

SigmaSearch search_sigma(const Eigen::VectorXd& misfits, double target, double sigma_max,
                         const Eigen::VectorXd& log_correction) {
  if (!(target > 0.0 && target < 1.0)) throw std::invalid_argument("target ESS must be in (0, 1)");
  auto ess = [&](double sigma) {
    return effective_sample_fraction(
        normalise_log_weights(log_weights(misfits, sigma, log_correction)));
  };
  double e_max = 0.0;
  for (Eigen::Index i = 0; i < misfits.size(); ++i)
    if (std::isfinite(misfits(i)) && misfits(i) > e_max) e_max = misfits(i);
  double hi = std::isfinite(sigma_max) ? sigma_max : std::max(1e6 * e_max, 1e-300);
  SigmaSearch result;
  if (ess(hi) <= target) {
    result.sigma = hi;
    result.ess_fraction = ess(hi);
    result.capped = std::isfinite(sigma_max);
    return result;
  }
  double log_lo = std::log(1e-300);
  double log_hi = std::log(hi);
  while (log_hi - log_lo > 1e-13) {
    const double mid = 0.5 * (log_lo + log_hi);
    // Near log(1e-300) ≈ −690 adjacent doubles are 1.1e-13 apart: when the target is reached
    // only as σ → 0 (target ≤ 1/N), the interval cannot shrink below 1e-13.
    if (mid <= log_lo || mid >= log_hi) break;
    if (ess(std::exp(mid)) < target)
      log_lo = mid;
    else
      log_hi = mid;
  }
  result.sigma = std::exp(0.5 * (log_lo + log_hi));
  result.ess_fraction = ess(result.sigma);
  return result;
}

double weighted_quantile(const Eigen::VectorXd& values, const Eigen::VectorXd& weights, double p) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(values.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return values(a) < values(b); });
  double cumulative = 0.0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    cumulative += weights(order[i]);
    if (i + 1 < order.size() && values(order[i + 1]) == values(order[i])) continue; // a tie
    if (cumulative >= p && cumulative > 0.0) return values(order[i]);
  }
  // Round-off: the weights sum to 1 − ε < p; the largest value with weight.
  for (std::size_t i = order.size(); i-- > 0;)
    if (weights(order[i]) > 0.0) return values(order[i]);
  return std::numeric_limits<double>::quiet_NaN();
}

} // namespace granwave::calibration
