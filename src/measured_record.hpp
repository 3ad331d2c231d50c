// The measured record of an oedometric test (obsdata.dat format: rows `e_a p q n`, p and q in
// MPa, `#` comments), read once and converted to SI. Used by the scene loader for a
// strain_path stage's strain points and its compare_file.
#pragma once

#include <filesystem>
#include <vector>

namespace granwave {

// One row of a measured record, converted to SI.
struct MeasuredPoint {
  double axial_strain;      // e_a [-]
  double mean_stress;       // p [Pa]
  double deviatoric_stress; // q = σ_a − σ_r [Pa]
  double porosity;          // n [-]
};

// Reads whitespace-separated rows `e_a p q n` (p, q in MPa), `#` comments. Throws InputError
// `<file>:<line>: ...` quoting the offending row or value on a row with other than 4 columns,
// text in a number field, a non-finite value or |e_a| > 0.5.
std::vector<MeasuredPoint> read_measured_record(const std::filesystem::path& file);

} // namespace granwave
