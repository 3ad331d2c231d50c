// GrainLearning's file formats (github.com/GrainLearning/grainLearning, read at commit
// fcbf493c1543ce941e1150c0007ca3a85f10b03c): its parameter tables (`smcTable{k}.txt`,
// `{sim}_Iter{k}_Samples.txt`: a `!` header `!OMP_NUM_THREADS description key <names>`, a text
// column), its per-run text layout (`{sim}_Iter{k}_Sample{j}_sim.txt` + `_param.txt`, `#`
// headers), and plain NumPy `.npy` arrays (format 1.0–3.0, little-endian numeric dtypes). A
// pickled `.npy` (dtype `|O`: GrainLearning's per-run dictionaries, `posterior.npy`) or `.pkl`
// needs Python to read: calibration/grainlearning_convert.py turns it into these plain files.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

namespace granwave::calibration {

// A GrainLearning parameter table. Numeric columns by name; `description` (text, e.g.
// Iter0_Sample07 or linear_Iter0_Sample07) kept per row. Throws std::runtime_error naming the
// file and row for a missing `!` header, a ragged row or a non-numeric value in another column.
struct GrainLearningTable {
  std::vector<std::string> names;        // every column, as in the header
  std::vector<std::string> descriptions; // the `description` column ("" if there is none)
  Eigen::MatrixXd values;                // rows × columns (NaN in the text column)
  Eigen::Index column(const std::string& name) const; // -1 if absent
};
GrainLearningTable read_grainlearning_table(const std::filesystem::path& file);
bool is_grainlearning_table(const std::filesystem::path& file); // first non-blank char is '!'

// The sample number in a description ("..._Sample007" → 7), or -1 when there is none.
long sample_number(const std::string& description);

// GrainLearning's zero padding of sample numbers: floor(log10 N) + 1 digits.
int sample_digits(std::size_t samples);

// A plain .npy array: its shape and values in C (row-major) order as doubles. Throws
// std::runtime_error naming the file for a pickled array (with the converter to use), a
// big-endian or non-numeric dtype, or a truncated file.
struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<double> values;
};
NpyArray read_npy(const std::filesystem::path& file);
// Writes a little-endian float64 C-order array (format 1.0), atomically.
void write_npy(const std::filesystem::path& file, const std::vector<std::size_t>& shape,
               const std::vector<double>& values);

// GrainLearning's parameter table (its tools.write_to_table: `!OMP_NUM_THREADS description key
// names`, rows ` 1 {sim}_Iter{k}_Sample{j} j values…`), values = SI / factor with 17
// significant digits (exact round trip; GrainLearning writes 11), atomically.
void write_grainlearning_table(const std::filesystem::path& file, const std::string& sim_name,
                               std::size_t iteration, const std::vector<std::string>& names,
                               const std::vector<double>& factors, const Eigen::MatrixXd& samples);

// Writes one iteration of an ensemble in GrainLearning's text layout under dir:
//   {sim}_Iter{k}_Samples.txt   (its write_to_table: `!OMP_NUM_THREADS description key names`,
//                                 values with 17 significant digits so the round trip is exact)
//   {sim}_Iter{k}_Sample{j}_sim.txt   `# control obs…`, one row per data point
//   {sim}_Iter{k}_Sample{j}_param.txt `# names`, one row
// and {sim}_Iter{k}_sim.npy: the observables as one float64 array (runs × observables × points,
// GrainLearning's sim_data layout; NaN for a failed run). Parameters are divided by their
// factors (table unit = SI / factor); observables are written in the units `scales` divides out
// (SI / scale, e.g. MPa). Failed runs (empty observables) get no _sim/_param file.
struct GrainLearningEnsemble {
  std::string sim_name;
  std::size_t iteration = 0;
  std::vector<std::string> parameter_names;
  std::vector<double> parameter_factors; // θ_SI = table value × factor
  Eigen::MatrixXd parameters;            // N × d, SI
  std::string control_name;
  Eigen::VectorXd control; // T, as in the data file
  std::vector<std::string> observable_names;
  std::vector<double> observable_scales;    // SI = file value × scale
  std::vector<Eigen::MatrixXd> observables; // N of T × K, SI (empty: failed)
};
void write_grainlearning_ensemble(const std::filesystem::path& dir, const GrainLearningEnsemble& e);

} // namespace granwave::calibration
