// The calibration case file (YAML) and the plain-text tables it points to: the measured record
// and, for offline mode, a parameter table plus one observables file per run. Parsed and checked
// here into typed structs; nothing downstream reads YAML.
#pragma once

#include "calibration/sis.hpp"

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

namespace granwave::calibration {

// A whitespace- or comma-separated numeric table whose first line names the columns (a leading
// '#' is ignored). Throws std::runtime_error naming the file for a missing file, a ragged row or a
// non-numeric value.
struct TextTable {
  std::vector<std::string> names;
  Eigen::MatrixXd values;                             // rows × columns
  Eigen::Index column(const std::string& name) const; // -1 if absent
};
TextTable read_text_table(const std::filesystem::path& file);

struct DataSpec {
  std::filesystem::path file = "../shared/data/glass_beads_oedometer/obsdata.dat"; // from the cwd
  std::string control = "e_a";
  std::vector<std::string> observables{"p", "q", "n"};
  std::vector<std::string> units{"MPa", "MPa", "1"};      // as in the file; MPa, kPa → Pa at load
  std::vector<double> covariance_factors{1.0, 1.0, 0.01}; // W_k as published (p, q, n)
  // A missing file is an error (exit 2) unless the case marks the data optional (a measured
  // record kept outside the repo): then the calibration is skipped with a message (exit 0).
  bool optional = false;
  // point: relative error to each point's value (C_t = σ W diag(y_t²)); maximum: to the
  // observable's largest |y| over the record (GrainLearning's scale_cov_with_max).
  std::string relative_to = "point";
};

// One iteration of an offline ensemble: its parameter table (granwave's `#` header, or
// GrainLearning's `!` header with its text column) and its runs' observables.
struct OfflineIteration {
  std::filesystem::path parameter_table;
  // One file per run: placeholders {index} (row from 0), {sample} (row zero-padded as
  // GrainLearning does: floor(log10 N) + 1 digits), {iteration}, {description} (the table's
  // description text); text tables or plain .npy (observables × points). Without a
  // placeholder, one .npy array for all runs: runs × observables × points.
  std::string observables;
  // Optional: a table (`#` header) of each run's own parameters, row i for run i (e.g. written by
  // grainlearning_convert.py runs); checked against the parameter table (relative 1e-5, as
  // GrainLearning checks its runs). GrainLearning's _sim.txt runs are checked against their
  // _param.txt files when those exist.
  std::filesystem::path run_parameters;
  double sigma = 0.0;            // > 0: σ fixed for this iteration (no search)
  std::string proposal = "none"; // none | previous | column | mixture: the density q the
                                 // runs were drawn from (weights × 1/q, ESS-guarded)
  std::string proposal_column;   // column: the table column holding q(θ_i) (> 0)
  std::filesystem::path
      proposal_mixture; // mixture: a mixture text file (grainlearning_convert.py gmm)
};

struct ModelSpec {
  std::string type = "offline";             // offline | dem_oedometer | linear
  std::filesystem::path parameter_table;    // offline: one row per run, columns named by parameter
  std::string observables;                  // offline: file pattern, "{index}" → row index
  std::vector<OfflineIteration> iterations; // offline: iterations 0…K in order (≥ 1)
  std::string outside_box = "error"; // offline: a parameter outside its box: error | zero_weight
  // offline: none, or the forward model whose own iterations continue the chain (mixed mode):
  // dem_oedometer (needs scene) or linear (needs matrix).
  std::string continue_with = "none";
  std::filesystem::path scene; // dem_oedometer: the scene of the prepared RV
  // linear: y_tk = Σ_j A(t·K + k, j) θ_j, in the data's SI units. A forward model with a
  // closed-form posterior, to check the filter and its process, thread and resume machinery
  // without DEM.
  Eigen::MatrixXd matrix; // (T·K) × d
};

struct CalibrationCase {
  std::filesystem::path file;
  std::string name;
  std::vector<Parameter> parameters;
  DataSpec data;
  ModelSpec model;
  SisSettings filter;
};

// Throws granwave::InputError (one line: file, key, value and the valid keys) on any bad input.
CalibrationCase load_calibration_case(const std::filesystem::path& file);

// Reads the record of `spec` (columns by name) into SI units.
Observations load_observations(const DataSpec& spec);

// The forward model of a `linear` case; throws granwave::InputError naming model.matrix when its
// shape is not (T·K) × d for the data.
ForwardModel make_linear_model(const CalibrationCase& c, const Observations& data);

// Offline mode: the runs listed in a parameter table, observables read from one file per run
// (columns named as the data's observables, rows at the data's control points; SI units after
// the same unit conversion as the data). A missing or bad file is a failed run with its reason.
// Bad inputs (offline_calibration.hpp) throw granwave::InputError.
struct OfflineRuns {
  Eigen::MatrixXd samples; // N × d, SI
  std::vector<RunRecord> runs;
  Eigen::VectorXd log_proposal;              // log q(θ_i) when the table has a proposal column
  std::vector<std::filesystem::path> inputs; // every file read (for the provenance checksums)
};
OfflineRuns load_offline_runs(const std::vector<Parameter>& parameters, const DataSpec& data,
                              const std::filesystem::path& parameter_table,
                              const std::string& observables_pattern);

// The offline filter step: reweight() on the given runs (σ search uncapped, no proposal
// correction) and the same outputs as an online iteration, in out/.
IterationResult run_offline(const std::vector<Parameter>& parameters, const Observations& data,
                            const OfflineRuns& runs, const SisSettings& settings,
                            const std::filesystem::path& out);

} // namespace granwave::calibration
