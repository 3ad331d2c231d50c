// Iterated sequential importance sampling (SCIENCE §8; Cheng et al. 2019, GrainLearning): a
// forward model θ → observables over a named, bounded parameter vector, Halton start, relative-
// error Gaussian likelihood, σ by an ESS search, Gaussian-mixture proposal for the next
// iteration. Knows nothing about DEM: the model is any function.
#pragma once

#include "calibration/gaussian_mixture.hpp"
#include "calibration/initial_design.hpp"

#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace granwave::calibration {

struct Parameter {
  std::string name;   // e.g. young_modulus
  double lower = 0.0; // box prior, lower bound
  double upper = 1.0; // box prior, upper bound
  std::string unit = "1";
  // Offline tables: the column holding this parameter (default: its name) and its unit there,
  // θ [unit] = table value × table_factor (e.g. 1e-9 for a rolling stiffness in nN·m/rad).
  std::string column = ""; // "": the name
  double table_factor = 1.0;
};

// The measured record: T control points (rows) × K observables (columns), in SI units.
struct Observations {
  std::string control_name = "step";
  Eigen::VectorXd control;            // e.g. axial strain at each data point
  std::vector<std::string> names;     // e.g. p, q, n
  std::vector<std::string> units;     // e.g. Pa, Pa, 1
  Eigen::MatrixXd values;             // y_tk
  Eigen::VectorXd covariance_factors; // W_k as given (normalised to geometric mean 1 inside)
  // The scale s_tk of the relative error, same shape as values; empty: s = y (each point's own
  // value). GrainLearning's scale_cov_with_max: s_tk = max_t |y_tk| (relative_to: maximum).
  Eigen::MatrixXd scale;
};

// θ (in physical units, inside the box) → T × K observables at the data's control points.
// May throw (the run is recorded as failed with the message) or return NaN (recorded as failed).
// Must be deterministic and safe to call from several threads at once.
using ForwardModel = std::function<Eigen::MatrixXd(const Eigen::VectorXd& theta)>;

struct SisSettings {
  std::size_t samples = 100; // N per iteration
  double target_ess = 0.25;  // (1/Σw²)/N aimed at by the σ search
  double fixed_sigma = 0.0;  // > 0: use this σ every iteration instead of the search
  double sigma_min = 1e-3;   // stop when σ falls below
  std::size_t max_iterations = 10;
  std::size_t max_runs = 1000;      // budget of forward runs over all iterations
  std::size_t max_components = 10;  // GMM components ≤ min(this, N/10)
  double em_regularisation = 1e-6;  // covariance diagonal in unit-cube coordinates²
  double proposal_inflation = 1.0;  // GMM covariances × this before sampling (> 1: heavier
                                    // tails, so that the corrected weights stay unbiased)
  bool proposal_correction = false; // weights × prior/q (importance correction)
  double correction_guard = 0.5;    // keep the correction only if ESS ≥ guard × target
  double mean_tolerance = 1e-2;     // converged: max_j |Δ mean_j / mean_j| below ...
  double cov_tolerance = 1e-2;      // ... and max_j |Δ CoV_j| below
  std::uint64_t seed = 1;
  std::uint64_t halton_skip = 1;
  InitialDesign initial_design = InitialDesign::halton; // iteration 0 (initial_design.hpp)
  int threads = 0; // OpenMP threads for the samples (0: the default)
  // Several processes (MPI ranks) sharing the output folder: rank r runs the missing samples
  // j with j mod ranks = r, then all read back each other's run files after `barrier` (which
  // must block until every rank has called it; MPI_Barrier). Only rank 0 writes the outputs.
  int rank = 0;
  int ranks = 1;
  std::function<void()> barrier;
  // Simulated kill (tests): stop after this many new forward runs in this call.
  std::size_t max_new_runs = std::numeric_limits<std::size_t>::max();
};

struct RunRecord {
  Eigen::VectorXd parameters;
  bool ok = false;
  std::string reason;          // why it failed ("" if ok)
  Eigen::MatrixXd observables; // T × K (empty if failed before returning)
};

struct IterationResult {
  std::size_t iteration = 0;
  Eigen::MatrixXd parameters;     // N × d
  std::vector<RunRecord> runs;    // N
  Eigen::VectorXd misfits;        // e_i (NaN for failed runs)
  Eigen::VectorXd log_correction; // −log q(θ_i) if the correction is used, else 0
  Eigen::VectorXd weights;        // normalised
  double sigma = 0.0;
  double ess_fraction = 0.0;
  bool correction_used = false;
  std::size_t failed = 0;
  Eigen::VectorXd mean;    // weighted posterior mean
  Eigen::VectorXd cov;     // coefficient of variation sd/|mean|
  Eigen::VectorXd lower90; // weighted 5 % quantile (weighted_quantile)
  Eigen::VectorXd upper90; // weighted 95 % quantile: [lower90, upper90] holds 90 %
  Eigen::Index best = 0;   // highest-weight sample
};

struct SisResult {
  std::vector<IterationResult> iterations;
  std::string
      stop_reason; // converged | sigma | budget | iterations | iterations and budget | interrupted
  std::size_t new_runs = 0;    // forward runs made by this call
  std::size_t loaded_runs = 0; // finished runs read back from disk
};

// The inference step shared by the online filter and offline mode: misfits, σ (search, capped by
// sigma_max; or settings.fixed_sigma), weights, the guarded proposal correction (log_proposal:
// log q(θ_i), empty for none), posterior mean, CoV and best sample.
IterationResult reweight(const std::vector<Parameter>& parameters, const Observations& data,
                         const Eigen::MatrixXd& samples, std::vector<RunRecord> runs,
                         const Eigen::VectorXd& log_proposal, double sigma_max,
                         const SisSettings& settings);

// The next iteration's proposal: a Gaussian mixture fitted by weighted EM to the iteration's
// weighted ensemble in unit-cube coordinates u = (θ − lower)/(upper − lower), with K =
// min(max_components, N/10, n_eff/10) components, covariances × proposal_inflation.
GaussianMixture fit_next_proposal(const std::vector<Parameter>& parameters,
                                  const IterationResult& it, const SisSettings& settings);

// The n samples of iteration k drawn from the proposal (a fresh engine seeded by
// seed_seq{seed, k}, rejection outside the unit cube), in physical units; log_q (if given)
// receives log q(u_i) in unit-cube coordinates.
Eigen::MatrixXd draw_proposal_samples(const std::vector<Parameter>& parameters,
                                      const GaussianMixture& proposal, std::size_t n, std::size_t k,
                                      const SisSettings& settings, Eigen::VectorXd* log_q);

// Runs the filter. Every finished run goes at once to out/runs/iter_KKK/run_NNNNN.txt; a run
// file already there (resume) is read instead of running (its parameters must match bit for bit,
// else std::runtime_error). Per-iteration outputs are written as write_iteration_outputs.
SisResult run_sis(const std::vector<Parameter>& parameters, const Observations& data,
                  const ForwardModel& model, const SisSettings& settings,
                  const std::filesystem::path& out);

// run_sis after `earlier` iterations made elsewhere (e.g. an offline chain of a foreign
// ensemble): they count towards max_iterations and max_runs, the first own iteration is
// iteration earlier.size(), drawn from the mixture fitted to the last earlier iteration with σ
// capped by its σ. With no earlier iterations it is run_sis.
SisResult continue_sis(const std::vector<Parameter>& parameters, const Observations& data,
                       const ForwardModel& model, const SisSettings& settings,
                       const std::filesystem::path& out, std::vector<IterationResult> earlier);

// out/iter_KKK/{samples,observables}.{csv,h5} and out/iterations.{csv,h5} (all iterations so
// far, rewritten), through ResultsTable.
void write_iteration_outputs(const std::vector<Parameter>& parameters, const Observations& data,
                             const std::vector<IterationResult>& iterations,
                             const std::filesystem::path& out);

// One run file: text with hex floats (exact round trip), written atomically.
void write_run(const std::filesystem::path& file, const RunRecord& run);
RunRecord read_run(const std::filesystem::path& file);

} // namespace granwave::calibration
