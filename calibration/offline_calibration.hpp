// Offline calibration of a foreign ensemble (e.g. GrainLearning's around YADE): iterations 0…K,
// each a parameter table and its runs' observables, re-weighted in order with the σ cap carried
// over (the search never returns a σ above the previous iteration's), an optional σ fixed per
// iteration, the proposal density each iteration was drawn from (ESS-guarded), and per
// iteration the posterior, the next proposal's mixture and its samples, so that the foreign
// calibration can be continued. The inputs are checked: control column against the data,
// parameters inside the box, table row i against run i.
#pragma once

#include "calibration/calibration_case.hpp"
#include "calibration/gaussian_mixture.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace granwave::calibration {

// A parameter table (granwave's `#` header or GrainLearning's `!` header), the case's parameters
// picked by their columns and multiplied by their table factors. Throws granwave::InputError for
// an unreadable table, a missing column, or a description naming another sample than its row.
struct ParameterTable {
  std::vector<std::string> columns, descriptions;
  Eigen::MatrixXd values;      // every column as read (NaN in a text column)
  Eigen::MatrixXd table_units; // N × d, the parameters in the table's units
  Eigen::MatrixXd samples;     // N × d, SI
};
ParameterTable read_parameter_table(const std::vector<Parameter>& parameters,
                                    const std::filesystem::path& file);

// Iteration `iteration` of an offline case: its table and runs. Throws granwave::InputError (one
// line naming the file, row or column, and value) for a missing table or parameter column, a
// parameter outside the box (outside_box = "error"; "zero_weight" records the run as failed with
// the reason instead), a run whose own parameters differ from its table row, a run file whose
// control column differs from the data's control points, a description naming another sample,
// an ensemble array of another shape, or a non-positive proposal density.
OfflineRuns load_offline_iteration(const std::vector<Parameter>& parameters, const DataSpec& data,
                                   const OfflineIteration& spec, std::size_t iteration,
                                   const std::string& outside_box);

// A mixture in text form (grainlearning_convert.py gmm; next_proposal.txt): u = (θ_table −
// offset)/scale with θ_table = θ / table_factor, then the mixture's density in u.
struct ScaledMixture {
  std::vector<std::string> parameters;
  Eigen::VectorXd offset, scale;
  GaussianMixture mixture;
};
ScaledMixture read_mixture_text(const std::filesystem::path& file);
void write_mixture_text(const std::filesystem::path& file, const ScaledMixture& m,
                        const std::string& comment);
// log q(θ_i) for the rows of samples (SI) under m; the parameters must be named as in m.
Eigen::VectorXd mixture_log_density(const ScaledMixture& m,
                                    const std::vector<Parameter>& parameters,
                                    const Eigen::MatrixXd& samples);

struct OfflineChainResult {
  std::vector<IterationResult> iterations;
  std::vector<std::string> proposals;        // per iteration: none, previous, column, mixture
  std::vector<std::filesystem::path> inputs; // every file read
};

// Re-weights the case's model.iterations in order and writes, per iteration, the outputs of
// write_iteration_outputs plus iter_KKK/next_proposal.txt (the mixture fitted to its posterior,
// in table units) and iter_KKK/next_samples/<name>_Iter{K+1}_Samples.txt (N samples drawn from
// it with the case's seed, GrainLearning's table layout) and next_samples.csv (SI).
OfflineChainResult run_offline_chain(const CalibrationCase& c, const Observations& data,
                                     const std::filesystem::path& out);

// Every iteration's ensemble in GrainLearning's layout (write_grainlearning_ensemble) under
// out/grainlearning/iter{k}/, named after the case.
void export_grainlearning(const CalibrationCase& c, const Observations& data,
                          const std::vector<IterationResult>& iterations,
                          const std::filesystem::path& out);

} // namespace granwave::calibration
