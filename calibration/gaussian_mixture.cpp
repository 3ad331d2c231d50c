// Weighted EM for a Gaussian mixture; bounded sampling (SCIENCE §8).
#include "calibration/gaussian_mixture.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace granwave::calibration {
namespace {

double log_gaussian(const Eigen::VectorXd& x, const Eigen::VectorXd& mean,
                    const Eigen::LLT<Eigen::MatrixXd>& llt) {
  const Eigen::VectorXd z = llt.matrixL().solve(x - mean);
  const Eigen::MatrixXd& l = llt.matrixLLT();
  double log_det = 0.0;
  for (Eigen::Index i = 0; i < l.rows(); ++i)
    log_det += 2.0 * std::log(l(i, i));
  return -0.5 * (z.squaredNorm() + log_det +
                 static_cast<double>(x.size()) * std::log(2.0 * std::numbers::pi));
}

double log_sum_exp(const Eigen::VectorXd& v) {
  const double top = v.maxCoeff();
  if (!std::isfinite(top)) return top;
  return top + std::log((v.array() - top).exp().sum());
}

// Draws a standard normal with Box–Muller from the engine's uniform bits (std::normal_distribution
// is implementation-defined; this keeps the stream reproducible across standard libraries).
double standard_normal(std::mt19937_64& engine) {
  constexpr double scale = 1.0 / 9007199254740992.0;                     // 2⁻⁵³
  const double u1 = (static_cast<double>(engine() >> 11) + 1.0) * scale; // (0, 1]
  const double u2 = static_cast<double>(engine() >> 11) * scale;         // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double uniform01(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * (1.0 / 9007199254740992.0);
}

} // namespace

GaussianMixture fit_gaussian_mixture(const Eigen::MatrixXd& points, const Eigen::VectorXd& weights,
                                     const EmSettings& settings) {
  const Eigen::Index n = points.rows();
  const Eigen::Index d = points.cols();
  if (weights.size() != n) throw std::invalid_argument("fit_gaussian_mixture: weights size");
  const double total = weights.sum();
  if (!(total > 0.0)) throw std::invalid_argument("fit_gaussian_mixture: no positive weight");
  const Eigen::VectorXd w = weights / total;
  const Eigen::MatrixXd reg = settings.regularisation * Eigen::MatrixXd::Identity(d, d);

  // Weighted ensemble mean and covariance.
  Eigen::VectorXd mean0 = Eigen::VectorXd::Zero(d);
  for (Eigen::Index i = 0; i < n; ++i)
    mean0 += w(i) * points.row(i).transpose();
  Eigen::MatrixXd cov0 = Eigen::MatrixXd::Zero(d, d);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::VectorXd r = points.row(i).transpose() - mean0;
    cov0 += w(i) * r * r.transpose();
  }
  cov0 += reg;

  // Deterministic weighted farthest-point initialisation.
  std::vector<Eigen::Index> chosen;
  Eigen::VectorXd score = w;
  std::size_t k_max = settings.components;
  for (std::size_t c = 0; c < k_max; ++c) {
    Eigen::Index best = -1;
    double best_score = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (score(i) > best_score) {
        best_score = score(i);
        best = i;
      }
    if (best < 0) break; // no distinct positive-weight point left
    chosen.push_back(best);
    for (Eigen::Index i = 0; i < n; ++i) {
      double d2 = std::numeric_limits<double>::infinity();
      for (const Eigen::Index j : chosen)
        d2 = std::min(d2, (points.row(i) - points.row(j)).squaredNorm());
      score(i) = w(i) * d2;
    }
  }
  GaussianMixture g;
  std::size_t k = chosen.size();
  g.weights = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(k), 1.0 / static_cast<double>(k));
  for (const Eigen::Index j : chosen) {
    g.means.push_back(points.row(j).transpose());
    g.covariances.push_back(cov0 / static_cast<double>(k * k) + reg);
  }

  Eigen::MatrixXd resp(n, static_cast<Eigen::Index>(k));
  double previous = -std::numeric_limits<double>::infinity();
  for (std::size_t it = 0; it < settings.max_iterations; ++it) {
    // E step.
    std::vector<Eigen::LLT<Eigen::MatrixXd>> llts;
    for (const auto& c : g.covariances)
      llts.emplace_back(c);
    double log_likelihood = 0.0;
    Eigen::VectorXd row(static_cast<Eigen::Index>(k));
    for (Eigen::Index i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < k; ++c)
        row(static_cast<Eigen::Index>(c)) =
            std::log(g.weights(static_cast<Eigen::Index>(c))) +
            log_gaussian(points.row(i).transpose(), g.means[c], llts[c]);
      const double lse = log_sum_exp(row);
      resp.row(i) = (row.array() - lse).exp().matrix().transpose();
      if (w(i) > 0.0) log_likelihood += w(i) * lse;
    }
    // M step.
    std::vector<std::size_t> keep;
    for (std::size_t c = 0; c < k; ++c) {
      const auto ci = static_cast<Eigen::Index>(c);
      const double nc = (w.array() * resp.col(ci).array()).sum();
      if (nc < 1e-10) continue;
      keep.push_back(c);
      Eigen::VectorXd mu = Eigen::VectorXd::Zero(d);
      for (Eigen::Index i = 0; i < n; ++i)
        mu += w(i) * resp(i, ci) * points.row(i).transpose();
      mu /= nc;
      Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d, d);
      for (Eigen::Index i = 0; i < n; ++i) {
        const Eigen::VectorXd r = points.row(i).transpose() - mu;
        cov += w(i) * resp(i, ci) * r * r.transpose();
      }
      g.weights(ci) = nc;
      g.means[c] = mu;
      g.covariances[c] = cov / nc + reg;
    }
    if (keep.size() < g.means.size()) {
      GaussianMixture kept;
      kept.weights.resize(static_cast<Eigen::Index>(keep.size()));
      for (std::size_t j = 0; j < keep.size(); ++j) {
        kept.weights(static_cast<Eigen::Index>(j)) = g.weights(static_cast<Eigen::Index>(keep[j]));
        kept.means.push_back(g.means[keep[j]]);
        kept.covariances.push_back(g.covariances[keep[j]]);
      }
      g = kept;
      resp.resize(n, static_cast<Eigen::Index>(keep.size()));
    }
    g.weights /= g.weights.sum();
    if (std::abs(log_likelihood - previous) < settings.tolerance) break;
    previous = log_likelihood;
    k = g.means.size(); // dropped components stay dropped
  }
  return g;
}

double log_density(const GaussianMixture& mixture, const Eigen::VectorXd& x) {
  Eigen::VectorXd terms(mixture.weights.size());
  for (std::size_t c = 0; c < mixture.means.size(); ++c) {
    const Eigen::LLT<Eigen::MatrixXd> llt(mixture.covariances[c]);
    terms(static_cast<Eigen::Index>(c)) = std::log(mixture.weights(static_cast<Eigen::Index>(c))) +
                                          log_gaussian(x, mixture.means[c], llt);
  }
  return log_sum_exp(terms);
}

Eigen::MatrixXd sample_in_box(const GaussianMixture& mixture, std::size_t n,
                              const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                              std::mt19937_64& engine) {
  const Eigen::Index d = lower.size();
  std::vector<Eigen::MatrixXd> factors;
  for (const auto& c : mixture.covariances)
    factors.push_back(Eigen::LLT<Eigen::MatrixXd>(c).matrixL());
  Eigen::MatrixXd out(static_cast<Eigen::Index>(n), d);
  for (std::size_t r = 0; r < n; ++r) {
    bool accepted = false;
    for (int attempt = 0; attempt < 1000000 && !accepted; ++attempt) {
      const double u = uniform01(engine);
      double cumulative = 0.0;
      std::size_t c = mixture.means.size() - 1;
      for (std::size_t j = 0; j < mixture.means.size(); ++j) {
        cumulative += mixture.weights(static_cast<Eigen::Index>(j));
        if (u < cumulative) {
          c = j;
          break;
        }
      }
      Eigen::VectorXd z(d);
      for (Eigen::Index i = 0; i < d; ++i)
        z(i) = standard_normal(engine);
      const Eigen::VectorXd x = mixture.means[c] + factors[c] * z;
      if ((x.array() >= lower.array()).all() && (x.array() <= upper.array()).all()) {
        out.row(static_cast<Eigen::Index>(r)) = x.transpose();
        accepted = true;
      }
    }
    if (!accepted)
      throw std::runtime_error("sample_in_box: proposal has no mass inside the bounds");
  }
  return out;
}

} // namespace granwave::calibration
