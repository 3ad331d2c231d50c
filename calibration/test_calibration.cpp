// Unit tests of the iterated SIS calibration: Halton points, ESS and σ search on constructed
// weights, EM on a known mixture, the filter against a closed-form linear-Gaussian posterior,
// resume after a simulated kill, 1 vs 2 threads, offline vs online, the case loader.
#include "calibration/calibration_case.hpp"
#include "calibration/gaussian_mixture.hpp"
#include "calibration/halton.hpp"
#include "calibration/importance_weights.hpp"
#include "calibration/initial_design.hpp"
#include "calibration/sis.hpp"
#include "src/input_error.hpp"

#include <atomic>
#include <barrier>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <random>
#include <sstream>
#include <thread>

namespace granwave::calibration {
namespace {
namespace fs = std::filesystem;

// A scratch folder on tmpfs when there is one (the run files are synced one by one).
fs::path scratch(const std::string& name) {
  const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  const fs::path dir = base / ("granwave_calibration_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Halton, RadicalInverseAndPrimes) {
  EXPECT_DOUBLE_EQ(radical_inverse(1, 2), 0.5);
  EXPECT_DOUBLE_EQ(radical_inverse(3, 2), 0.75);
  EXPECT_DOUBLE_EQ(radical_inverse(6, 2), 0.375);     // 110₂ → 0.011₂
  EXPECT_DOUBLE_EQ(radical_inverse(5, 3), 7.0 / 9.0); // 12₃ → 0.21₃
  const Eigen::VectorXi p = first_primes(5);
  EXPECT_EQ(p(4), 11);
  const Eigen::MatrixXd h = halton_points(3, 2); // skip = 1: indices 1, 2, 3
  EXPECT_DOUBLE_EQ(h(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(h(0, 1), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(h(2, 1), 1.0 / 9.0);
}

TEST(InitialDesign, DiscrepancyClosedFormExact) {
  // One point at the centre in d = 1: CD² = 13/12 − 2 + 1 = 1/12 (z = 0, |x − x| = 0).
  EXPECT_NEAR(centred_l2_discrepancy_squared(Eigen::MatrixXd::Constant(1, 1, 0.5)), 1.0 / 12.0,
              1e-15);
  // Two points {0, 1} in d = 1: single terms 1 + ¼ − ⅛ = 9/8 each; pair terms 1 + ½ for i = j
  // and 1 + ½ − ½ = 1 otherwise: CD² = 13/12 − 9/4 + (3 + 2)/4 = 1/12.
  Eigen::MatrixXd two(2, 1);
  two << 0.0, 1.0;
  EXPECT_NEAR(centred_l2_discrepancy_squared(two), 1.0 / 12.0, 1e-15);
  // Against scipy.stats.qmc.discrepancy(x, method="CD") (which returns CD²) for these 3 points in
  // 2-d: 0.03934305555555517 (computed once with scipy 1.10, Debian 12).
  Eigen::MatrixXd three(3, 2);
  three << 0.1, 0.2, 0.5, 0.9, 0.75, 0.4;
  EXPECT_NEAR(centred_l2_discrepancy_squared(three), 0.03934305555555517, 1e-14);
}

// Each design, N = 50 and 100 points in 4 dimensions: its centred L2 discrepancy CD is at most
// half the mean CD of 100 sets of N i.i.d. uniform points (for i.i.d. points E[CD²] ∝ 1/N, for
// these designs CD ≈ N^-1 log^d N: measured ratios 0.23–0.37, printed).
TEST(InitialDesign, HalfTheDiscrepancyOfRandomPoints) {
  for (const std::size_t n : {50u, 100u}) {
    std::mt19937_64 engine(12345);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    double iid = 0.0;
    for (int s = 0; s < 100; ++s) {
      Eigen::MatrixXd x(static_cast<Eigen::Index>(n), 4);
      for (Eigen::Index i = 0; i < x.size(); ++i)
        x.data()[i] = uniform(engine);
      iid += std::sqrt(centred_l2_discrepancy_squared(x)) / 100.0;
    }
    for (const auto& name : initial_design_names()) {
      const Eigen::MatrixXd x = initial_design_points(initial_design_from_name(name), n, 4, 7, 1);
      ASSERT_EQ(x.rows(), static_cast<Eigen::Index>(n));
      EXPECT_TRUE((x.array() >= 0.0).all() && (x.array() < 1.0).all()) << name;
      const double ratio = std::sqrt(centred_l2_discrepancy_squared(x)) / iid;
      std::printf("N = %zu, %s: CD / mean CD(i.i.d.) = %.3f\n", n, name.c_str(), ratio);
      EXPECT_LE(ratio, 0.5) << name << " N = " << n;
    }
  }
}

TEST(InitialDesign, DeterministicFromTheSeedAndLatin) {
  for (const auto design : {InitialDesign::sobol, InitialDesign::latin_hypercube}) {
    const Eigen::MatrixXd a = initial_design_points(design, 40, 3, 5, 1);
    EXPECT_TRUE(a == initial_design_points(design, 40, 3, 5, 1));
    EXPECT_FALSE(a == initial_design_points(design, 40, 3, 6, 1));
  }
  // Latin: every column has exactly one point in each of the N strata [i/N, (i+1)/N).
  const Eigen::MatrixXd l = latin_hypercube_points(37, 4, 9);
  for (Eigen::Index k = 0; k < 4; ++k) {
    std::vector<int> count(37, 0);
    for (Eigen::Index i = 0; i < 37; ++i)
      ++count[static_cast<std::size_t>(std::floor(l(i, k) * 37.0))];
    for (const int c : count)
      EXPECT_EQ(c, 1);
  }
  // Sobol', N = 2^5: in every coordinate each of the 32 intervals [i/32, (i+1)/32) holds one
  // point (a (t, m, s)-net stays one under a digital shift).
  const Eigen::MatrixXd s = sobol_points(32, 4, 3);
  for (Eigen::Index k = 0; k < 4; ++k) {
    std::vector<int> count(32, 0);
    for (Eigen::Index i = 0; i < 32; ++i)
      ++count[static_cast<std::size_t>(std::floor(s(i, k) * 32.0))];
    for (const int c : count)
      EXPECT_EQ(c, 1);
  }
  EXPECT_THROW(initial_design_from_name("random"), std::invalid_argument);
}

TEST(ImportanceWeights, EssExactOnConstructedWeights) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(10);
  w.head(4).setConstant(0.25);
  EXPECT_DOUBLE_EQ(effective_sample_fraction(w), 0.4);
  // log-sum-exp: huge offsets do not overflow; −∞ gets weight 0.
  Eigen::VectorXd l(3);
  l << 1000.0, 1000.0 + std::log(3.0), -std::numeric_limits<double>::infinity();
  const Eigen::VectorXd n = normalise_log_weights(l);
  // 1000 + ln 3 is stored to ulp(1000) ≈ 1.1e-13, which bounds the agreement.
  EXPECT_NEAR(n(0), 0.25, 2e-13);
  EXPECT_NEAR(n(1), 0.75, 2e-13);
  EXPECT_EQ(n(2), 0.0);
  const Eigen::VectorXd f = normalised_factors(Eigen::Vector3d(1.0, 1.0, 0.01));
  EXPECT_NEAR(f.prod(), 1.0, 1e-14);
  EXPECT_NEAR(f(0) / f(2), 100.0, 1e-12);
}

TEST(ImportanceWeights, SigmaSearchExact) {
  // Two samples with misfits 0 and e: r = exp(−e/2σ), ESS/N = (1+r)²/(2(1+r²)). For the target
  // 0.75: r² − 4r + 1 = 0, r = 2 − √3, so σ = −e / (2 ln(2 − √3)).
  const double e = 3.7;
  const Eigen::VectorXd misfits = Eigen::Vector2d(0.0, e);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2);
  const SigmaSearch s = search_sigma(misfits, 0.75, std::numeric_limits<double>::infinity(), zero);
  const double exact = -e / (2.0 * std::log(2.0 - std::sqrt(3.0)));
  EXPECT_NEAR(s.sigma / exact - 1.0, 0.0, 1e-12);
  EXPECT_NEAR(s.ess_fraction, 0.75, 1e-12);
  EXPECT_FALSE(s.capped);
  // σ never increases: a cap below the solution is returned as is.
  const SigmaSearch capped = search_sigma(misfits, 0.75, 0.5 * exact, zero);
  EXPECT_EQ(capped.sigma, 0.5 * exact);
  EXPECT_TRUE(capped.capped);
  EXPECT_LT(capped.ess_fraction, 0.75);
  // A failed run (NaN) has zero weight and does not change σ for the others' target.
  const Eigen::VectorXd with_nan = Eigen::Vector3d(0.0, e, std::nan(""));
  const SigmaSearch s3 = search_sigma(with_nan, 0.5, std::numeric_limits<double>::infinity(),
                                      Eigen::VectorXd::Zero(3));
  // With N = 3 and one zero weight, ESS/N = 0.5 ⇔ 2-sample ESS/2 = 0.75: the same σ.
  EXPECT_NEAR(s3.sigma / exact - 1.0, 0.0, 1e-12);
}

TEST(ImportanceWeights, SigmaSearchEndsWhenTargetNeedsSigmaToZero) {
  // N = 4, target 1/4: ESS/N > 1/4 for every σ > 0 (distinct misfits), reached only as σ → 0.
  // The search must end (bisection down to the resolution of log σ near 1e-300) and give the
  // best sample all the weight.
  const Eigen::VectorXd misfits = Eigen::Vector4d(0.3, 0.1, 0.7, 0.2);
  const SigmaSearch s = search_sigma(misfits, 0.25, std::numeric_limits<double>::infinity(),
                                     Eigen::VectorXd::Zero(4));
  EXPECT_LT(s.sigma, 1e-290);
  const Eigen::VectorXd w =
      normalise_log_weights(log_weights(misfits, s.sigma, Eigen::VectorXd::Zero(4)));
  EXPECT_EQ(w(1), 1.0);
  EXPECT_EQ(s.ess_fraction, 0.25);
}

TEST(ImportanceWeights, WeightedQuantileExact) {
  // Values 1..5 with weights 0.1, 0.2, 0.4, 0.2, 0.1: cumulative 0.1, 0.3, 0.7, 0.9, 1.0.
  const Eigen::VectorXd x = (Eigen::VectorXd(5) << 3.0, 1.0, 5.0, 2.0, 4.0).finished();
  const Eigen::VectorXd w = (Eigen::VectorXd(5) << 0.4, 0.1, 0.1, 0.2, 0.2).finished();
  EXPECT_EQ(weighted_quantile(x, w, 0.05), 1.0);
  EXPECT_EQ(weighted_quantile(x, w, 0.3), 2.0); // cumulative 0.3 at 2 exactly
  EXPECT_EQ(weighted_quantile(x, w, 0.5), 3.0);
  EXPECT_EQ(weighted_quantile(x, w, 0.95), 5.0);
  // Zero-weight values are never returned; ties are summed before the comparison.
  const Eigen::VectorXd y = (Eigen::VectorXd(4) << 0.0, 2.0, 2.0, 9.0).finished();
  const Eigen::VectorXd v = (Eigen::VectorXd(4) << 0.0, 0.3, 0.3, 0.4).finished();
  EXPECT_EQ(weighted_quantile(y, v, 0.05), 2.0);
  EXPECT_EQ(weighted_quantile(y, v, 0.6), 2.0);
  EXPECT_EQ(weighted_quantile(y, v, 0.61), 9.0);
}

TEST(GaussianMixture, EmRecoversTwoComponents) {
  GaussianMixture truth;
  truth.weights = Eigen::Vector2d(0.3, 0.7);
  truth.means = {Eigen::Vector2d(0.25, 0.3), Eigen::Vector2d(0.7, 0.65)};
  Eigen::Matrix2d c0, c1;
  c0 << 0.004, 0.001, 0.001, 0.002;
  c1 << 0.003, -0.001, -0.001, 0.005;
  truth.covariances = {c0, c1};
  std::mt19937_64 engine(42);
  const std::size_t n = 4000;
  const Eigen::MatrixXd x =
      sample_in_box(truth, n, Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, 10), engine);
  EmSettings em;
  em.components = 2;
  const GaussianMixture fit = fit_gaussian_mixture(x, Eigen::VectorXd::Ones(n), em);
  ASSERT_EQ(fit.means.size(), 2u);
  const int a = fit.means[0](0) < fit.means[1](0) ? 0 : 1; // component matching truth 0
  const int b = 1 - a;
  // Sampling errors with n = 4000: weight sd √(0.21/4000) ≈ 0.007, mean sd ≈ √(0.005/1200) ≈
  // 0.002, covariance entries relative sd ≈ √(2/1200) ≈ 4 %: tolerances are ≈ 4 sd.
  EXPECT_NEAR(fit.weights(a), 0.3, 0.03);
  EXPECT_NEAR((fit.means[a] - truth.means[0]).norm(), 0.0, 0.01);
  EXPECT_NEAR((fit.means[b] - truth.means[1]).norm(), 0.0, 0.01);
  EXPECT_NEAR((fit.covariances[a] - c0).norm() / c0.norm(), 0.0, 0.15);
  EXPECT_NEAR((fit.covariances[b] - c1).norm() / c1.norm(), 0.0, 0.15);
  // Weighted EM: weights w ∝ 1 on points of component 0's side only recover one component.
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(n); ++i)
    w(i) = x(i, 0) < 0.47 ? 1.0 : 0.0;
  const GaussianMixture one = fit_gaussian_mixture(x, w, EmSettings{1, 200, 1e-10, 1e-9});
  EXPECT_NEAR(one.means[0](0), 0.25, 0.01);
}

// y_t = a_t · θ (K = 1 observable, T = 3 points). With C_t = σ y_t² and a flat prior the
// posterior is Gaussian: precision P = Σ a_t a_tᵀ / (σ y_t²), mean P⁻¹ Σ a_t y_t / (σ y_t²).
struct LinearModel {
  Eigen::Matrix<double, 3, 2> a;
  LinearModel() { a << 1.0, 0.5, 0.3, 1.0, 1.0, 1.0; }
  Eigen::MatrixXd operator()(const Eigen::VectorXd& theta) const { return a * theta; }
};

Observations linear_data(const LinearModel& m) {
  Observations o;
  o.control = Eigen::Vector3d(0.0, 1.0, 2.0);
  o.names = {"y"};
  o.units = {"1"};
  o.values = m.a * Eigen::Vector2d(0.5, 0.4) + Eigen::Vector3d(0.01, -0.02, 0.015);
  o.covariance_factors = Eigen::VectorXd::Ones(1);
  return o;
}

TEST(Sis, LinearGaussianPosterior) {
  const LinearModel model;
  const Observations data = linear_data(model);
  const std::vector<Parameter> params{{"a", 0.0, 1.0}, {"b", 0.0, 1.0}};
  SisSettings s;
  s.samples = 1000;
  s.fixed_sigma = 1e-3; // relative error √σ ≈ 3 %: posterior sd ≈ 0.02–0.05, far from the box
  s.sigma_min = 0.0;
  s.proposal_correction = true; // weights = L / q: each iteration estimates the true posterior
  s.correction_guard = 0.0;
  // Covariances × 2 give the proposal heavier tails than the posterior: without, importance
  // sampling from an ensemble-fitted GMM under-estimates the variance (≈ −15 % at N = 1000).
  s.proposal_inflation = 2.0;
  s.max_iterations = 4;
  s.max_runs = 4000;
  s.seed = 1;
  s.mean_tolerance = 0.0;
  s.threads = 2;
  const SisResult r = run_sis(params, data, model, s, scratch("linear"));
  ASSERT_EQ(r.iterations.size(), 4u);
  const IterationResult& it = r.iterations.back();
  EXPECT_TRUE(it.correction_used);
  for (const auto& x : r.iterations)
    std::printf("iteration %zu: ESS/N = %.3f\n", x.iteration, x.ess_fraction);

  Eigen::Matrix2d precision = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  for (int t = 0; t < 3; ++t) {
    const double var = s.fixed_sigma * data.values(t, 0) * data.values(t, 0);
    precision += model.a.row(t).transpose() * model.a.row(t) / var;
    rhs += model.a.row(t).transpose() * data.values(t, 0) / var;
  }
  const Eigen::Matrix2d cov = precision.inverse();
  const Eigen::Vector2d mean = cov * rhs;
  Eigen::Vector2d var = Eigen::Vector2d::Zero();
  for (Eigen::Index i = 0; i < it.parameters.rows(); ++i)
    var += it.weights(i) * (it.parameters.row(i).transpose() - it.mean).array().square().matrix();
  // Importance-sampling error with n_eff = ESS·N effective samples: sd(mean) ≈ sd/√n_eff,
  // relative sd(variance) ≈ √(2/n_eff). Tolerances: 4 of these standard errors.
  const double n_eff = it.ess_fraction * static_cast<double>(s.samples);
  std::printf("linear-Gaussian: ESS/N = %.3f, mean (%.5f, %.5f) vs (%.5f, %.5f), sd (%.5f, %.5f) "
              "vs (%.5f, %.5f)\n",
              it.ess_fraction, it.mean(0), it.mean(1), mean(0), mean(1), std::sqrt(var(0)),
              std::sqrt(var(1)), std::sqrt(cov(0, 0)), std::sqrt(cov(1, 1)));
  EXPECT_GT(n_eff, 200.0);
  for (int j = 0; j < 2; ++j) {
    const double sd = std::sqrt(cov(j, j));
    EXPECT_NEAR(it.mean(j), mean(j), 4.0 * sd / std::sqrt(n_eff));
    EXPECT_NEAR(var(j) / cov(j, j), 1.0, 4.0 * std::sqrt(2.0 / n_eff));
  }
}

// A cheap non-linear model with failures: throws for a > 0.9, NaN for b < 0.05.
Eigen::MatrixXd awkward_model(const Eigen::VectorXd& theta, std::atomic<int>* calls) {
  if (calls) ++*calls;
  if (theta(0) > 0.9) throw std::runtime_error("diverged");
  Eigen::MatrixXd y(4, 2);
  for (int t = 0; t < 4; ++t) {
    y(t, 0) = theta(0) * theta(0) * (1.0 + t) + theta(1);
    y(t, 1) = theta(1) < 0.05 ? std::nan("") : std::exp(-theta(1) * t) + 0.1 * theta(0);
  }
  return y;
}

Observations awkward_data() {
  Observations o;
  o.control = Eigen::Vector4d(0.0, 1.0, 2.0, 3.0);
  o.names = {"u", "v"};
  o.units = {"1", "1"};
  const Eigen::Vector2d truth(0.6, 0.3);
  o.values = awkward_model(truth, nullptr);
  o.covariance_factors = Eigen::Vector2d(1.0, 0.5);
  return o;
}

SisSettings small_settings(int threads) {
  SisSettings s;
  s.samples = 40;
  s.max_iterations = 3;
  s.mean_tolerance = 0.0;
  s.proposal_correction = true;
  s.threads = threads;
  s.seed = 11;
  return s;
}

void expect_identical(const SisResult& a, const SisResult& b) {
  ASSERT_EQ(a.iterations.size(), b.iterations.size());
  for (std::size_t k = 0; k < a.iterations.size(); ++k) {
    const auto& x = a.iterations[k];
    const auto& y = b.iterations[k];
    EXPECT_EQ(x.sigma, y.sigma);
    EXPECT_EQ(x.ess_fraction, y.ess_fraction);
    EXPECT_TRUE(x.parameters == y.parameters);
    EXPECT_TRUE(x.weights == y.weights);
    EXPECT_TRUE(x.mean == y.mean);
    EXPECT_TRUE(x.cov == y.cov);
    EXPECT_EQ(x.failed, y.failed);
  }
}

const std::vector<Parameter> awkward_params{{"a", 0.0, 1.0}, {"b", 0.0, 1.0}};

TEST(Sis, FailedRunsRecordedWithZeroWeight) {
  const fs::path out = scratch("failures");
  const SisResult r = run_sis(
      awkward_params, awkward_data(),
      [](const Eigen::VectorXd& t) { return awkward_model(t, nullptr); }, small_settings(1), out);
  const IterationResult& it0 = r.iterations[0];
  EXPECT_GT(it0.failed, 0u);
  bool saw_throw = false, saw_nan = false;
  for (std::size_t i = 0; i < it0.runs.size(); ++i) {
    if (it0.runs[i].ok) continue;
    EXPECT_EQ(it0.weights(static_cast<Eigen::Index>(i)), 0.0);
    const RunRecord back = read_run(out / "runs" / "iter_000" / ([&] {
                                      char b[32];
                                      std::snprintf(b, sizeof b, "run_%05zu.txt", i);
                                      return std::string(b);
                                    })());
    EXPECT_FALSE(back.ok);
    saw_throw = saw_throw || back.reason.find("diverged") != std::string::npos;
    saw_nan = saw_nan || back.reason.find("non-finite") != std::string::npos;
  }
  EXPECT_TRUE(saw_throw);
  EXPECT_TRUE(saw_nan);
  // failures.txt beside samples.csv: one line `sample<TAB>reason` per failed sample, in order.
  std::ifstream failures(out / "iter_000" / "failures.txt");
  std::string line;
  std::getline(failures, line); // header
  std::size_t listed = 0;
  for (std::size_t i = 0; i < it0.runs.size(); ++i) {
    if (it0.runs[i].ok) continue;
    ASSERT_TRUE(std::getline(failures, line)) << "sample " << i << " missing from failures.txt";
    EXPECT_EQ(line, std::to_string(i) + "\t" + it0.runs[i].reason);
    ++listed;
  }
  EXPECT_EQ(listed, it0.failed);
  EXPECT_FALSE(std::getline(failures, line)) << "extra line: " << line;
  for (const auto& it : r.iterations)
    EXPECT_LE(it.sigma, r.iterations[0].sigma);
  EXPECT_TRUE(fs::exists(out / "iterations.h5"));
  EXPECT_TRUE(fs::exists(out / "iter_002" / "samples.csv"));
}

TEST(Sis, StopReasonNamesEveryLimitHit) {
  // 40 samples per iteration: after iteration 2 (120 runs) the next would need 160.
  const std::vector<std::pair<std::size_t, std::string>> budgets{{1000, "iterations"},
                                                                 {159, "iterations and budget"}};
  for (const auto& [max_runs, reason] : budgets) {
    SisSettings s = small_settings(1);
    s.max_runs = max_runs;
    const SisResult r = run_sis(
        awkward_params, awkward_data(),
        [](const Eigen::VectorXd& t) { return awkward_model(t, nullptr); }, s,
        scratch("stop_" + std::to_string(max_runs)));
    EXPECT_EQ(r.iterations.size(), 3u);
    EXPECT_EQ(r.stop_reason, reason);
  }
  SisSettings s = small_settings(1);
  s.max_iterations = 10;
  s.max_runs = 119; // iteration 2 would exceed it: stop after 80 runs on the budget alone
  const SisResult r = run_sis(
      awkward_params, awkward_data(),
      [](const Eigen::VectorXd& t) { return awkward_model(t, nullptr); }, s,
      scratch("stop_budget"));
  EXPECT_EQ(r.iterations.size(), 2u);
  EXPECT_EQ(r.stop_reason, "budget");
}

TEST(Sis, ResumeAfterKillIsIdentical) {
  const Observations data = awkward_data();
  std::atomic<int> calls_a{0}, calls_b{0};
  const fs::path full_out = scratch("resume_full");
  const SisResult full = run_sis(
      awkward_params, data, [&](const Eigen::VectorXd& t) { return awkward_model(t, &calls_a); },
      small_settings(2), full_out);
  const fs::path out = scratch("resume_killed");
  auto model_b = [&](const Eigen::VectorXd& t) { return awkward_model(t, &calls_b); };
  SisSettings s = small_settings(2);
  s.max_new_runs = 27; // killed in the middle of iteration 0
  EXPECT_EQ(run_sis(awkward_params, data, model_b, s, out).stop_reason, "interrupted");
  s.max_new_runs = 30; // killed again in the middle of iteration 1
  const SisResult second = run_sis(awkward_params, data, model_b, s, out);
  EXPECT_EQ(second.stop_reason, "interrupted");
  EXPECT_EQ(second.loaded_runs, 27u);
  s.max_new_runs = std::numeric_limits<std::size_t>::max();
  const SisResult resumed = run_sis(awkward_params, data, model_b, s, out);
  expect_identical(full, resumed);
  EXPECT_EQ(calls_a.load(), calls_b.load()); // no finished run repeated, none lost
  EXPECT_EQ(slurp(out / "iterations.csv"), slurp(full_out / "iterations.csv"));
  EXPECT_EQ(slurp(out / "iter_002" / "samples.csv"), slurp(full_out / "iter_002" / "samples.csv"));
}

TEST(Sis, OneAndTwoThreadsBitIdentical) {
  const Observations data = awkward_data();
  auto model = [](const Eigen::VectorXd& t) { return awkward_model(t, nullptr); };
  const SisResult one =
      run_sis(awkward_params, data, model, small_settings(1), scratch("threads1"));
  const SisResult two =
      run_sis(awkward_params, data, model, small_settings(2), scratch("threads2"));
  expect_identical(one, two);
}

// Two ranks emulated by two std::threads sharing the output folder, with std::barrier standing
// in for MPI_Barrier: the same results as one process (with real MPI ranks: test_cli.sh mpi).
TEST(Sis, TwoRanksMatchOneProcess) {
  const Observations data = awkward_data();
  auto model = [](const Eigen::VectorXd& t) { return awkward_model(t, nullptr); };
  const SisResult one = run_sis(awkward_params, data, model, small_settings(1), scratch("ranks1"));
  const fs::path out = scratch("ranks2");
  std::barrier sync(2);
  SisResult results[2];
  std::vector<std::thread> ranks;
  for (int r = 0; r < 2; ++r)
    ranks.emplace_back([&, r] {
      SisSettings s = small_settings(1);
      s.rank = r;
      s.ranks = 2;
      s.barrier = [&] { sync.arrive_and_wait(); };
      results[r] = run_sis(awkward_params, data, model, s, out);
    });
  for (auto& t : ranks)
    t.join();
  expect_identical(one, results[0]);
  expect_identical(one, results[1]);
  EXPECT_EQ(results[0].new_runs + results[1].new_runs, one.new_runs);
}

TEST(Sis, OfflineEqualsOnline) {
  const Observations data = awkward_data();
  SisSettings s = small_settings(1);
  s.max_iterations = 1;
  const SisResult online = run_sis(
      awkward_params, data, [](const Eigen::VectorXd& t) { return awkward_model(t, nullptr); }, s,
      scratch("online"));
  // Export the runs as another code would: a parameter table and one observables file per run.
  const fs::path dir = scratch("offline_input");
  const IterationResult& it = online.iterations[0];
  {
    std::ofstream table(dir / "parameters.txt");
    table << "# a b\n";
    for (Eigen::Index i = 0; i < it.parameters.rows(); ++i) {
      char line[128];
      std::snprintf(line, sizeof line, "%.17g %.17g\n", it.parameters(i, 0), it.parameters(i, 1));
      table << line;
    }
  }
  for (std::size_t i = 0; i < it.runs.size(); ++i) {
    if (!it.runs[i].ok) continue; // failed runs leave no file: offline records them as failed
    std::ofstream f(dir / ("run_" + std::to_string(i) + ".dat"));
    f << "# step u v\n";
    for (Eigen::Index t = 0; t < 4; ++t) {
      char line[128];
      std::snprintf(line, sizeof line, "%d %.17g %.17g\n", static_cast<int>(t),
                    it.runs[i].observables(t, 0), it.runs[i].observables(t, 1));
      f << line;
    }
  }
  { // the record itself: offline mode checks each run's control column against it
    std::ofstream f(dir / "data.txt");
    f << "# step u v\n";
    for (Eigen::Index t = 0; t < 4; ++t) {
      char line[128];
      std::snprintf(line, sizeof line, "%d %.17g %.17g\n", static_cast<int>(t), data.values(t, 0),
                    data.values(t, 1));
      f << line;
    }
  }
  DataSpec spec;
  spec.file = dir / "data.txt";
  spec.control = "step";
  spec.observables = {"u", "v"};
  spec.units = {"1", "1"};
  spec.covariance_factors = {1.0, 0.5};
  const OfflineRuns runs = load_offline_runs(awkward_params, spec, dir / "parameters.txt",
                                             (dir / "run_{index}.dat").string());
  const IterationResult off = run_offline(awkward_params, data, runs, s, scratch("offline"));
  EXPECT_EQ(off.sigma, it.sigma);
  EXPECT_TRUE(off.weights == it.weights);
  EXPECT_TRUE(off.mean == it.mean);
  EXPECT_EQ(off.failed, it.failed);
}

TEST(CalibrationCase, UnknownKeyFailsWithValidKeys) {
  const fs::path dir = scratch("case");
  std::ofstream(dir / "c.yaml") << "name: x\nparameters:\n  - {name: a, lower: 0, upper: 1}\n"
                                   "filter: {samples: 10, sampels: 3}\nmodel: {type: offline, "
                                   "parameter_table: p, observables: o}\n";
  try {
    load_calibration_case(dir / "c.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("c.yaml"), std::string::npos);
    EXPECT_NE(m.find("filter.sampels"), std::string::npos);
    EXPECT_NE(m.find("target_ess"), std::string::npos);
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
}

TEST(CalibrationCase, BadFilterValueNamesItsKey) {
  const fs::path dir = scratch("bad_filter");
  std::ofstream(dir / "c.yaml") << "name: x\nparameters:\n  - {name: a, lower: 0, upper: 1}\n"
                                   "filter: {samples: 10, proposal_inflation: -2}\n"
                                   "model: {type: offline, parameter_table: p, observables: o}\n";
  std::ofstream(dir / "d.yaml")
      << "name: x\nparameters:\n  - {name: a, lower: 0, upper: 1}\n"
         "filter: {samples: ten}\nmodel: {type: offline, parameter_table: p, observables: o}\n";
  for (const auto& [name, expected] :
       {std::pair{"c.yaml", "c.yaml: key 'filter.proposal_inflation': must be > 0, got '-2'"},
        std::pair{"d.yaml", "d.yaml: key 'filter.samples': expected an integer, got 'ten'"}}) {
    try {
      load_calibration_case(dir / name);
      ADD_FAILURE() << "no error for " << name;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

TEST(CalibrationCase, LinearModelAndItsShapeCheck) {
  const fs::path dir = scratch("linear_case");
  std::ofstream(dir / "d.txt") << "x y z\n0 1 2\n1 3 4\n";
  const std::string head =
      "name: x\ndata: {file: " + (dir / "d.txt").string() +
      ", control: x, observables: [y, z], covariance_factors: {y: 1, z: 1}}\n"
      "parameters:\n  - {name: a, lower: 0, upper: 1}\n  - {name: b, lower: 0, upper: 1}\n";
  std::ofstream(dir / "ok.yaml")
      << head << "model: {type: linear, matrix: [[1, 0], [0, 1], [1, 1], [2, -1]]}\n";
  const CalibrationCase c = load_calibration_case(dir / "ok.yaml");
  const Eigen::MatrixXd y =
      make_linear_model(c, load_observations(c.data))(Eigen::Vector2d(0.25, 0.5));
  // Rows t·K + k of A: (t, k) = (0, y), (0, z), (1, y), (1, z); exact in binary.
  ASSERT_EQ(y.rows(), 2);
  ASSERT_EQ(y.cols(), 2);
  EXPECT_EQ(y(0, 0), 0.25);
  EXPECT_EQ(y(0, 1), 0.5);
  EXPECT_EQ(y(1, 0), 0.75);
  EXPECT_EQ(y(1, 1), 0.0);
  std::ofstream(dir / "short.yaml")
      << head << "model: {type: linear, matrix: [[1, 0], [0, 1], [1, 1]]}\n";
  const CalibrationCase bad = load_calibration_case(dir / "short.yaml");
  try {
    make_linear_model(bad, load_observations(bad.data));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("short.yaml: key 'model.matrix': has 3 rows"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  std::ofstream(dir / "ragged.yaml") << head << "model: {type: linear, matrix: [[1, 0], [0]]}\n";
  EXPECT_THROW(load_calibration_case(dir / "ragged.yaml"), InputError);
}

TEST(CalibrationCase, ErrorsNameFileKeyAndValue) {
  const fs::path dir = scratch("case_errors");
  const std::string one = "parameters:\n  - {name: a, lower: 0, upper: 1}\n";
  const std::string offline = "model: {type: offline, parameter_table: p, observables: o}\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {one + "model: {type: linear, matrix: [[1], [2, 3]]}\n",
       "key 'model.matrix[1]': has 2 entries, expected one per parameter (1)"},
      {"parameters:\n  - {name: a, lower: 2, upper: 1}\n" + offline,
       "key 'parameters[0]': needs lower < upper, got lower '2', upper '1'"},
      {one + "  - {name: a, lower: 0, upper: 3}\n" + offline,
       "key 'parameters[1].name': duplicate parameter 'a'"},
      {"data: {units: {p: GPa}}\n" + one + offline,
       "key 'data.units.p': unknown value 'GPa' (valid: MPa, kPa, Pa, 1)"},
      {"data: {covariance_factors: {x: 1}}\n" + one + offline,
       "key 'data.covariance_factors.x': unknown key"},
      {"threads: -1\n" + one + offline, "key 'threads': must lie in [0, 4096]"},
      {one + "filter: {target_ess: .nan}\n" + offline,
       "key 'filter.target_ess': must be finite, got '.nan'"},
      {one + "filter: {samples: 10, max_runs: 5}\n" + offline,
       "key 'filter.max_runs': must be >= filter.samples"},
      {one + "model: {type: offline, parameter_table: p, observables: o, strain: s}\n",
       "key 'model.strain': unknown key of model type 'offline'"},
      {one + "model: {type: surrogate}\n", "key 'model.type': unknown value 'surrogate'"},
      {one, "key 'model': missing required key"}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    // (index first: GCC 12's -Wrestrict misfires on "c" + std::to_string(i) here, bug 105329)
    const fs::path file = dir / (std::to_string(i) + "_c.yaml");
    std::ofstream(file) << cases[i].first;
    try {
      load_calibration_case(file);
      ADD_FAILURE() << "no error for " << cases[i].first;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(file.string() + ": " + cases[i].second), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
}

TEST(CalibrationCase, LoadsMeasuredRecordInPascal) {
  DataSpec spec; // default path, relative to the repo root (tests run there)
  if (!fs::exists(spec.file))
    GTEST_SKIP() << "no measured record at " << spec.file << " (../shared absent)";
  const Observations o = load_observations(spec);
  ASSERT_EQ(o.values.rows(), 101);
  EXPECT_DOUBLE_EQ(o.values(0, 0), 5.5873e6);
  EXPECT_DOUBLE_EQ(o.values(0, 1), 1.79062e6);
  EXPECT_DOUBLE_EQ(o.values(0, 2), 0.391059);
  EXPECT_EQ(o.units[0], "Pa");
}

} // namespace
} // namespace granwave::calibration
