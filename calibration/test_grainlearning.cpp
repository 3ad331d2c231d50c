// GrainLearning interoperability: its tables and arrays read natively, its layout written and
// read back, the offline input checks, the converter of its pickles, and the chained offline
// calibration against GrainLearning's own posterior of its linear test ensemble
// (calibration/testdata/grainlearning/, BSD-3, commit fcbf493 of GrainLearning).
#include "app/child_process.hpp"
#include "calibration/calibration_case.hpp"
#include "calibration/grainlearning_format.hpp"
#include "calibration/offline_calibration.hpp"
#include "calibration/sha256.hpp"
#include "src/input_error.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

namespace granwave::calibration {
namespace {
namespace fs = std::filesystem;

const fs::path linear_dir = "calibration/testdata/grainlearning/linear";

fs::path scratch(const std::string& name) {
  const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  const fs::path dir = base / ("granwave_grainlearning_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(GrainLearning, TablesWithTheirTextColumn) {
  const GrainLearningTable t = read_grainlearning_table(linear_dir / "iter0" / "smcTable0.txt");
  ASSERT_EQ(t.names, (std::vector<std::string>{"OMP_NUM_THREADS", "description", "key", "a", "b"}));
  ASSERT_EQ(t.values.rows(), 20);
  EXPECT_EQ(t.descriptions[7], "Iter0_Sample07");
  EXPECT_EQ(t.values(7, t.column("key")), 7.0);
  // Row 1 is Halton point 2 of bases 2, 3 on the box [0.001, 1] × [0.001, 10] as printed
  // by GrainLearning (%.10e): 2.5000000000e-01, 6.6666666667e+00.
  EXPECT_EQ(t.values(1, t.column("a")), 0.25);
  EXPECT_EQ(t.values(1, t.column("b")), 6.6666666667);
  const GrainLearningTable oedo =
      read_grainlearning_table("calibration/testdata/grainlearning/oedo/smcTable0.txt");
  ASSERT_EQ(oedo.values.rows(), 100);
  EXPECT_EQ(oedo.descriptions[42], "Iter0_Sample042");
  EXPECT_EQ(sample_number(oedo.descriptions[42]), 42);
  EXPECT_EQ(oedo.values(0, oedo.column("k_r")), 8000.0); // 8e-6 N·m/rad in units of 1e-9
  EXPECT_EQ(sample_number("linear_Iter3_Sample19"), 19);
  EXPECT_EQ(sample_number("run_7"), -1);
  EXPECT_EQ(sample_digits(20), 2);
  EXPECT_EQ(sample_digits(100), 3);
  EXPECT_EQ(sample_digits(9), 1);
}

TEST(GrainLearning, PlainNpyNativePickledRefused) {
  // The converted ensemble of iteration 0 against GrainLearning's model f = a u + b at u = 0…99
  // with each run's own a, b (linear_Iter0_params.txt): the model is evaluated in doubles by
  // numpy, so the two agree to a few ulp of f ≤ 110.
  const NpyArray a = read_npy(linear_dir / "iter0" / "linear_Iter0_sim.npy");
  ASSERT_EQ(a.shape, (std::vector<std::size_t>{20, 1, 100}));
  const TextTable own = read_text_table(linear_dir / "iter0" / "linear_Iter0_params.txt");
  for (Eigen::Index i = 0; i < 20; ++i)
    for (std::size_t t = 0; t < 100; ++t)
      EXPECT_NEAR(a.values[static_cast<std::size_t>(i) * 100 + t],
                  own.values(i, 0) * static_cast<double>(t) + own.values(i, 1), 1e-12);
  try {
    read_npy(linear_dir / "iter0" / "linear_Iter0_Sample00.npy");
    FAIL() << "pickled .npy accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("grainlearning_convert.py"), std::string::npos)
        << e.what();
  }
  const fs::path dir = scratch("npy");
  const std::vector<double> v{1.5, -2.0, 3.25e-300, 4.0, 5.0, 6.0};
  write_npy(dir / "x.npy", {2, 3}, v);
  const NpyArray back = read_npy(dir / "x.npy");
  EXPECT_EQ(back.shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(back.values, v);
}

// The converter on GrainLearning's own pickles: the per-run dictionary and posterior.npy give
// back the committed plain files (which it made), and a gmm pickle gives a mixture whose weights
// sum to 1 with positive-definite covariances. Skipped without python3-numpy.
TEST(GrainLearning, ConverterOnItsPickles) {
  if (app::run_child({"/usr/bin/python3", "-c", "import numpy"}) != 0)
    GTEST_SKIP() << "no python3-numpy";
  const fs::path dir = scratch("convert");
  // The converter by argument vector (no shell), its output kept out of the test log.
  const auto convert = [](const std::vector<std::string>& args) {
    std::vector<std::string> argv{"/usr/bin/python3", "calibration/grainlearning_convert.py"};
    argv.insert(argv.end(), args.begin(), args.end());
    return app::run_child(argv);
  };
  ASSERT_EQ(convert({"runs", (dir / "one.npy").string(), "f", (dir / "one_params.txt").string(),
                     "a,b", (linear_dir / "iter0" / "linear_Iter0_Sample00.npy").string()}),
            0);
  const NpyArray one = read_npy(dir / "one.npy");
  const NpyArray all = read_npy(linear_dir / "iter0" / "linear_Iter0_sim.npy");
  ASSERT_EQ(one.shape, (std::vector<std::size_t>{1, 1, 100}));
  for (std::size_t t = 0; t < 100; ++t)
    EXPECT_EQ(one.values[t], all.values[t]);
  ASSERT_EQ(convert({"posterior", (linear_dir / "iter0" / "posterior.npy").string(),
                     (dir / "posterior.txt").string()}),
            0);
  std::ifstream a(dir / "posterior.txt"), b(linear_dir / "iter0" / "posterior0_reference.txt");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  ASSERT_EQ(convert({"gmm", "calibration/testdata/grainlearning/oedo/gmm_iter0.pkl",
                     (dir / "gmm.txt").string(), "E,mu,k_r,mu_r"}),
            0);
  const ScaledMixture m = read_mixture_text(dir / "gmm.txt");
  EXPECT_EQ(m.mixture.means.size(), 10u);
  EXPECT_NEAR(m.mixture.weights.sum(), 1.0, 1e-15);
  EXPECT_EQ(m.scale(2), 9840.0); // max_params of k_r in its table's units
  // Its density at the first 5 rows of the oedometric table (k_r in nN·m/rad, so the case's SI
  // values are divided by 1e-9 first) against numpy on the pickle's own arrays (u = θ / max).
  const std::string numpy_density =
      "import numpy as np, pickle, sys\n"
      "class S:\n  def __init__(s, *a, **k): pass\n  def __setstate__(s, d): s.__dict__.update(d)\n"
      "class U(pickle.Unpickler):\n  def find_class(s, m, n): return type(n, (S,), {}) if "
      "m.startswith('sklearn') else super().find_class(m, n)\n"
      "mx, g = U(open('calibration/testdata/grainlearning/oedo/gmm_iter0.pkl', 'rb')).load()\n"
      "t = np.genfromtxt('calibration/testdata/grainlearning/oedo/smcTable0.txt', "
      "comments='!')[:5, -4:] / mx\n"
      "for u in t:\n"
      "  terms = [np.log(w) - 0.5 * (np.linalg.solve(c, u - m) @ (u - m) + np.log(np.linalg.det(2 "
      "* np.pi * c)))"
      " for w, m, c in zip(g.weights_, g.means_, g.covariances_)]\n"
      "  print(repr(np.logaddexp.reduce(terms)))\n";
  std::ofstream(dir / "density.py") << numpy_density;
  ASSERT_EQ(
      app::run_child({"/usr/bin/python3", (dir / "density.py").string()}, {dir / "density.txt"}),
      0);
  const std::vector<Parameter> oedo{{"young_modulus", 1e11, 2e11, "Pa", "E", 1.0},
                                    {"friction_angle", 0.3, 0.5, "rad", "mu", 1.0},
                                    {"rolling_stiffness", 0.0, 1e-5, "N·m/rad", "k_r", 1e-9},
                                    {"rolling_friction", 0.1, 0.5, "1", "mu_r", 1.0}};
  const ParameterTable table =
      read_parameter_table(oedo, "calibration/testdata/grainlearning/oedo/smcTable0.txt");
  EXPECT_EQ(table.samples(0, 2), 8000.0 * 1e-9);
  const Eigen::VectorXd log_q = mixture_log_density(m, oedo, table.samples.topRows(5));
  std::ifstream expected(dir / "density.txt");
  for (Eigen::Index i = 0; i < 5; ++i) {
    double reference = 0.0;
    expected >> reference;
    // Both are sums of the same Gaussian terms; θ × 1e-9 / 1e-9 may move u by 1 ulp: 1e-9 absolute.
    EXPECT_NEAR(log_q(i), reference, 1e-9) << "row " << i;
  }
  // Bad input: one line, exit 2, nothing written.
  EXPECT_NE(
      convert({"posterior", (linear_dir / "linear_obs.dat").string(), (dir / "no.txt").string()}),
      0);
  EXPECT_FALSE(fs::exists(dir / "no.txt"));
}

// A 3-run ensemble with two parameters (one in nN·m/rad) and two observables (one in MPa),
// written in GrainLearning's layout and read back through the offline reader: its table, its
// per-run _sim.txt + _param.txt files and its ensemble .npy all give the same values.
TEST(GrainLearning, WrittenLayoutReadsBack) {
  const fs::path dir = scratch("round_trip");
  std::ofstream(dir / "data.txt")
      << "# e_a p n\n0.0 5.0 0.40\n0.001 6.0 0.39\n0.002 7.5 0.38\n0.003 8.25 0.37\n";
  DataSpec data;
  data.file = dir / "data.txt";
  data.observables = {"p", "n"};
  data.units = {"MPa", "1"};
  data.covariance_factors = {1.0, 0.01};
  const Observations record = load_observations(data);
  std::vector<Parameter> parameters{{"young_modulus", 1e11, 2e11, "Pa", "E", 1.0},
                                    {"rolling_stiffness", 0.0, 1e-5, "N·m/rad", "k_r", 1e-9}};
  GrainLearningEnsemble e;
  e.sim_name = "oedo";
  e.parameter_names = {"E", "k_r"};
  e.parameter_factors = {1.0, 1e-9};
  e.parameters.resize(3, 2);
  e.parameters << 1.37e11, 2.46e-6, 1.1e11, 1.0 / 3.0 * 1e-5, 1.9999e11, 7.77e-6;
  e.control_name = "e_a";
  e.control = record.control;
  e.observable_names = {"p", "n"};
  e.observable_scales = {1e6, 1.0};
  for (int i = 0; i < 3; ++i) {
    Eigen::MatrixXd y = record.values;
    y.col(0) *= 1.0 + 0.01 * i;
    y.col(1).array() += 0.001 * i;
    e.observables.push_back(y);
  }
  write_grainlearning_ensemble(dir / "iter0", e);
  for (const std::string pattern :
       {"oedo_Iter0_Sample{sample}_sim.txt", "{description}_sim.txt", "oedo_Iter0_sim.npy"}) {
    OfflineIteration spec;
    spec.parameter_table = dir / "iter0" / "oedo_Iter0_Samples.txt";
    spec.observables = (dir / "iter0" / pattern).string();
    const OfflineRuns r = load_offline_iteration(parameters, data, spec, 0, "error");
    ASSERT_EQ(r.runs.size(), 3u) << pattern;
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(r.runs[static_cast<std::size_t>(i)].ok)
          << r.runs[static_cast<std::size_t>(i)].reason;
      EXPECT_EQ(r.samples(i, 0), e.parameters(i, 0)); // factor 1: 17 digits read back exactly
      // SI → ÷ 1e-9 → 17 digits → × 1e-9: two roundings, ≤ 2 ulp.
      EXPECT_NEAR(r.samples(i, 1) / e.parameters(i, 1) - 1.0, 0.0, 4.5e-16);
      const Eigen::MatrixXd& y = r.runs[static_cast<std::size_t>(i)].observables;
      EXPECT_LE(((y - e.observables[static_cast<std::size_t>(i)]).array().abs() /
                 e.observables[static_cast<std::size_t>(i)].array().abs())
                    .maxCoeff(),
                4.5e-16)
          << pattern;
    }
  }
}

// The offline checks: control column, box, row ↔ run (by description and by the runs' own
// parameters), each one line naming the file; zero_weight instead of the box error.
TEST(GrainLearning, OfflineInputsChecked) {
  const fs::path dir = scratch("checks");
  std::ofstream(dir / "data.txt") << "# x y\n0 1.0\n1 2.0\n2 3.0\n";
  DataSpec data;
  data.file = dir / "data.txt";
  data.control = "x";
  data.observables = {"y"};
  data.units = {"1"};
  data.covariance_factors = {1.0};
  const std::vector<Parameter> parameters{{"a", 0.0, 1.0}};
  std::ofstream(dir / "table.txt") << "# a\n0.5\n1.5\n";
  std::ofstream(dir / "run_0.txt") << "# x y\n0 1.0\n1 2.1\n2 3.0\n";
  std::ofstream(dir / "run_1.txt") << "# x y\n0 1.0\n2 2.0\n4 3.0\n"; // control doubled
  OfflineIteration spec;
  spec.parameter_table = dir / "table.txt";
  spec.observables = (dir / "run_{index}.txt").string();
  const auto message = [&](const std::string& outside) {
    try {
      load_offline_iteration(parameters, data, spec, 0, outside);
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("error").find("table.txt: row 1: a = 1.5 1 outside the box [0, 1]"),
            std::string::npos)
      << message("error");
  // With zero weight for run 1 (outside), run 1's bad control column is never read.
  const OfflineRuns r = load_offline_iteration(parameters, data, spec, 0, "zero_weight");
  EXPECT_TRUE(r.runs[0].ok);
  EXPECT_FALSE(r.runs[1].ok);
  EXPECT_NE(r.runs[1].reason.find("outside the box"), std::string::npos);
  std::ofstream(dir / "table.txt") << "# a\n0.5\n0.7\n";
  EXPECT_NE(message("error").find("run_1.txt: row 2: x = 2, the data has 1"), std::string::npos)
      << message("error");
  std::ofstream(dir / "run_1.txt") << "# x y\n0 1.0\n1 2.0\n2 3.0\n";
  EXPECT_EQ(message("error"), "no error");
  std::ofstream(dir / "own.txt") << "# a\n0.5\n0.70001\n"; // run 1 was made at another a
  spec.run_parameters = dir / "own.txt";
  EXPECT_NE(message("error").find("own.txt: a = 0.70001 differs from row 1"), std::string::npos)
      << message("error");
  spec.run_parameters.clear();
  std::ofstream(dir / "gl.txt")
      << "!OMP_NUM_THREADS description key a\n 1 Iter0_Sample0 0 0.5\n 1 Iter0_Sample2 1 0.7\n";
  spec.parameter_table = dir / "gl.txt";
  EXPECT_NE(message("error").find("gl.txt: row 1 is described as 'Iter0_Sample2' (sample 2)"),
            std::string::npos)
      << message("error");
}

struct Reference {
  double sigma = 0.0;
  Eigen::VectorXd weights;
};
Reference read_reference(std::size_t k) {
  std::ifstream in(linear_dir / ("iter" + std::to_string(k)) /
                   ("posterior" + std::to_string(k) + "_reference.txt"));
  Reference r;
  std::string word, line;
  in >> word >> r.sigma;
  std::getline(in, line);
  std::getline(in, line); // "# weight"
  std::vector<double> w;
  for (double v; in >> v;)
    w.push_back(v);
  r.weights = Eigen::Map<Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  return r;
}

// Done-when of the interoperability: four iterations of GrainLearning's linear ensemble, read
// from its files by one case, with its σ fixed per iteration: the posterior weights, mean and CoV
// equal GrainLearning's (its posterior.npy; mean and CoV from its weights and its table, as its
// compute_estimated_params does). Both compute exp(−e/2σ) normalised: agreement to round-off.
TEST(GrainLearning, ChainWithItsSigmaMatchesItsPosterior) {
  const CalibrationCase c = load_calibration_case("cases/grainlearning/linear_chain.yaml");
  const Observations data = load_observations(c.data);
  const fs::path out = scratch("chain");
  const OfflineChainResult r = run_offline_chain(c, data, out);
  ASSERT_EQ(r.iterations.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const IterationResult& it = r.iterations[k];
    const Reference ref = read_reference(k);
    EXPECT_EQ(it.sigma, ref.sigma);
    ASSERT_EQ(it.weights.size(), ref.weights.size());
    EXPECT_LE((it.weights - ref.weights).cwiseAbs().maxCoeff(), 1e-13) << "iteration " << k;
    const GrainLearningTable t = read_grainlearning_table(c.model.iterations[k].parameter_table);
    for (Eigen::Index j = 0; j < 2; ++j) {
      const Eigen::VectorXd theta = t.values.col(t.column(j == 0 ? "a" : "b"));
      const double mean = ref.weights.dot(theta);
      const double cov =
          std::sqrt(ref.weights.dot((theta.array() - mean).square().matrix())) / mean;
      std::printf("iteration %zu, %s: mean %.6g (GrainLearning %.6g), CoV %.6g (GrainLearning "
                  "%.6g), ESS/N %.4f\n",
                  k, j == 0 ? "a" : "b", it.mean(j), mean, it.cov(j), cov, it.ess_fraction);
      EXPECT_NEAR(it.mean(j) / mean - 1.0, 0.0, 1e-3);
      EXPECT_NEAR(it.cov(j) / cov - 1.0, 0.0, 1e-3);
      EXPECT_NEAR(it.mean(j) / mean - 1.0, 0.0, 1e-12); // what is measured: round-off only
    }
    char name[32];
    std::snprintf(name, sizeof name, "iter_%03zu", k);
    EXPECT_TRUE(fs::exists(out / name / "samples.csv"));
    EXPECT_TRUE(fs::exists(out / name / "next_proposal.txt"));
    const GrainLearningTable next = read_grainlearning_table(
        out / name / "next_samples" / ("linear_Iter" + std::to_string(k + 1) + "_Samples.txt"));
    EXPECT_EQ(next.values.rows(), 20);
  }
  EXPECT_EQ(r.inputs.size(), 4u * 3u); // per iteration: table, run parameters, ensemble array
}

// The same chain with granwave's own σ search (target ESS/N 0.3, σ capped by the previous one):
// σ never increases, each uncapped iteration meets the target, and the numbers are printed for
// the comparison with GrainLearning's (calibration/README.md).
TEST(GrainLearning, ChainWithOwnSigmaSearch) {
  const CalibrationCase c = load_calibration_case("cases/grainlearning/linear_chain_search.yaml");
  const OfflineChainResult r =
      run_offline_chain(c, load_observations(c.data), scratch("chain_search"));
  ASSERT_EQ(r.iterations.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const IterationResult& it = r.iterations[k];
    if (k > 0) {
      EXPECT_LE(it.sigma, r.iterations[k - 1].sigma);
    }
    const bool capped = k > 0 && it.sigma == r.iterations[k - 1].sigma;
    if (!capped) {
      EXPECT_NEAR(it.ess_fraction, 0.3, 1e-9);
    }
    std::printf("own search, iteration %zu: sigma %.6g (GrainLearning %.6g), ESS/N %.4f%s, a %.6g "
                "(CoV %.4g), b %.6g (CoV %.4g)\n",
                k, it.sigma, read_reference(k).sigma, it.ess_fraction, capped ? " (capped)" : "",
                it.mean(0), it.cov(0), it.mean(1), it.cov(1));
  }
}

// Two chained iterations on constructed runs: iteration 1's residuals are twice iteration 0's,
// so its uncapped σ would be 4 × σ_0 (e ∝ residual²): the cap holds it at σ_0. Iteration 1 also
// gives its proposal density q as a table column: its weights are exp(−e/2σ)/q normalised
// (correction guard 0: always kept), checked against that formula computed here.
TEST(GrainLearning, ChainCarriesTheSigmaCapAndTheProposalColumn) {
  const fs::path dir = scratch("cap");
  std::ofstream(dir / "data.txt") << "# x y\n0 1.0\n1 2.0\n2 4.0\n";
  const double offsets[4] = {0.01, 0.03, 0.05, 0.08}; // relative residual of run i
  const double q[4] = {0.5, 1.0, 2.0, 4.0};
  for (int k = 0; k < 2; ++k) {
    std::ofstream table(dir / ("t" + std::to_string(k) + ".txt"));
    table << "# a q\n";
    for (int i = 0; i < 4; ++i)
      table << 0.1 + 0.2 * i << ' ' << q[i] << '\n';
    for (int i = 0; i < 4; ++i) {
      std::ofstream run(dir / ("r" + std::to_string(k) + "_" + std::to_string(i) + ".txt"));
      const double f = 1.0 + (k + 1) * offsets[i];
      run << "# x y\n0 " << 1.0 * f << "\n1 " << 2.0 * f << "\n2 " << 4.0 * f << '\n';
    }
  }
  std::ofstream(dir / "case.yaml")
      << "name: cap\ndata: {file: " << (dir / "data.txt").string()
      << ", control: x, observables: [y], units: {y: \"1\"}, covariance_factors: {y: 1}}\n"
         "parameters:\n  - {name: a, lower: 0, upper: 1}\n"
         "filter: {samples: 4, target_ess: 0.5, correction_guard: 0.0001}\n"
         "model:\n  type: offline\n  iterations:\n"
         "    - {parameter_table: "
      << (dir / "t0.txt").string() << ", observables: \"" << (dir / "r0_{index}.txt").string()
      << "\"}\n"
         "    - {parameter_table: "
      << (dir / "t1.txt").string() << ", observables: \"" << (dir / "r1_{index}.txt").string()
      << "\", proposal: {column: q}}\n";
  const CalibrationCase c = load_calibration_case(dir / "case.yaml");
  const OfflineChainResult r = run_offline_chain(c, load_observations(c.data), dir / "out");
  ASSERT_EQ(r.iterations.size(), 2u);
  EXPECT_NEAR(r.iterations[0].ess_fraction, 0.5, 1e-9);
  EXPECT_EQ(r.iterations[1].sigma, r.iterations[0].sigma); // capped
  EXPECT_TRUE(r.iterations[1].correction_used);
  const double sigma = r.iterations[1].sigma;
  Eigen::VectorXd w(4);
  for (int i = 0; i < 4; ++i) {
    const double rel = 2.0 * offsets[i]; // (ŷ − y)/y at every point
    w(i) = std::exp(-3.0 * rel * rel / (2.0 * sigma)) / q[i];
  }
  w /= w.sum();
  EXPECT_LE((r.iterations[1].weights - w).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.proposals[1], "column");
}

TEST(GrainLearning, ChainCaseErrors) {
  const fs::path dir = scratch("case_errors");
  const std::string head =
      "parameters:\n  - {name: a, lower: 0, upper: 1}\nmodel:\n  type: offline\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {head + "  iterations: [{parameter_table: t, observables: o, proposal: previous}]\n",
       "key 'model.iterations[0].proposal': iteration 0 has no previous iteration"},
      {head + "  iterations: [{parameter_table: t, observables: o, sigma: -1}]\n",
       "key 'model.iterations[0].sigma': must be > 0"},
      {head + "  iterations: [{parameter_table: t, observables: o, proposal: {density: q}}]\n",
       "key 'model.iterations[0].proposal.density': unknown key"},
      {head + "  parameter_table: t\n  observables: o\n  iterations: [{parameter_table: t, "
              "observables: o}]\n",
       "key 'model.iterations': give either"},
      {head + "  parameter_table: t\n  observables: o\n  outside_box: drop\n",
       "key 'model.outside_box': unknown value 'drop'"},
      {"data: {relative_to: max}\n" + head + "  parameter_table: t\n  observables: o\n",
       "key 'data.relative_to': unknown value 'max'"},
      {"filter: {initial_design: random}\n" + head + "  parameter_table: t\n  observables: o\n",
       "key 'filter.initial_design': unknown value 'random' (valid: halton, sobol, "
       "latin_hypercube)"}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path file = dir / ("c" + std::to_string(i) + ".yaml");
    std::ofstream(file) << cases[i].first;
    try {
      load_calibration_case(file);
      ADD_FAILURE() << "no error for " << cases[i].first;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string() + ": " + cases[i].second),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(Sha256, KnownVectors) {
  // FIPS 180-4 examples: "abc" and the 448-bit message (two blocks after padding).
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

} // namespace
} // namespace granwave::calibration
