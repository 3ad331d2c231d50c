// Files of a probed state (SCIENCE §5, §6): the summary row and the per-state tables of
// `granwave probe` and `granwave propagate`, written with ResultsTable (CSV + HDF5, SI units in
// every column's name).
#pragma once

#include "probes/probe_state.hpp"
#include "src/results_writer.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace granwave::probes {

// One state's summary: (column, value) in a fixed order for a given probe case.
struct SummaryRow {
  std::vector<Column> columns;
  std::vector<double> values;
  void add(const std::string& name, const std::string& unit, double value);
  // The value of a column; NaN when there is none.
  double value(const std::string& name) const;
};

// Where the state sits on the path: its index in the probe case, the load branch and e_a
// (NaN when the checkpoint is not a strain-path state).
struct StateLabel {
  std::size_t index = 0;
  int branch = 0;
  double axial_strain = 0.0; // [-]
  std::string name;          // the checkpoint's stem
};

// The label of a checkpoint named state_b<branch>_e<e_a> (as `granwave run` names strain-path
// checkpoints); branch 0 and e_a NaN for any other name.
StateLabel state_label(const std::filesystem::path& checkpoint, std::size_t index);

SummaryRow summary_row(const StateProbeResult& result, const StateLabel& label);

// The physical quantities of a summary (state measures, moduli and velocities), not costs.
bool is_physical_quantity(const std::string& column);

// What the affine_modulus columns mean (the attribute of the static tables and summaries).
extern const char* const affine_modulus_meaning;

// static_<mode>, <probe>_travel, <probe>_dispersion, <probe>_spectrum, <probe>_vdos and
// summary (one row) into `dir`. `attributes` go onto every HDF5 file.
void write_state_tables(const std::filesystem::path& dir, const ProbeCase& probe_case,
                        const StateProbeResult& result, const SummaryRow& summary,
                        const std::map<std::string, std::string>& attributes);

} // namespace granwave::probes
