// Uncertainty propagation (SCIENCE §8): the posterior of a finished calibration carried through
// a probe case. For each of the N highest-weight samples of the final iteration, the
// calibration's forward scene runs with the sample's parameters (apply_parameters) through its
// stages, checkpointing the probe states, and the probe pipeline (probes/probe_state.hpp) runs
// at those states; the results are combined with the samples' posterior weights into weighted
// means and 90 % intervals per state. Each finished stress path and probe run is marked on disk
// at once, so a resumed call skips it; a changed probe case reruns only the probes.
#pragma once

#include "probes/probe_state.hpp"

#include <cstddef>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace granwave::calibration {

struct PropagationSettings {
  std::filesystem::path calibration_dir; // written by `granwave calibrate --out`
  std::filesystem::path probe_case;      // PROBES.yaml: its checkpoints name the probe states
  std::filesystem::path out;             // empty: <calibration_dir>/propagate_<probe case name>
  long long samples = 10;                // highest-weight successful samples [-]
  bool resume = false;
  std::ostream* progress = nullptr; // the stress paths' progress lines (none: quiet)
};

// Weighted mean, 5 % and 95 % quantiles over the finite values, and the weight they carry.
struct WeightedStats {
  double mean = 0.0, q05 = 0.0, q95 = 0.0, weight = 0.0;
};
WeightedStats weighted_stats(const std::vector<double>& values, const std::vector<double>& weights);

struct PropagationReport {
  std::filesystem::path out;
  std::size_t iteration = 0;    // of the calibration
  double captured_weight = 0.0; // Σ of the selected samples' posterior weights [-]
  std::size_t fresh = 0, reprobed = 0, read_back = 0;
  std::vector<std::string> states; // probe state names
  // Per state, the weighted statistics of the summary quantities named here (static v_p, v_s,
  // each dynamic probe's v⁰), for a console summary.
  struct Line {
    std::string state, quantity, unit;
    WeightedStats stats;
  };
  std::vector<Line> lines;
};

// Throws InputError (exit 2) for bad inputs before anything is written: a missing or unfinished
// calibration, a model other than dem_oedometer, a probe state not named state_b<branch>_e<e_a>
// or not on the scene's path, too few successful samples, a resume of other samples.
PropagationReport propagate(const PropagationSettings& settings, const probes::ProbeLog& log);

} // namespace granwave::calibration
