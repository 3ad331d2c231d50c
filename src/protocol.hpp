// Runs the stages of a scene in order, each with its stop criterion (SCIENCE §4). Outputs go
// through the observer, so the core stays free of file formats.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

#include "build_state.hpp"
#include "stress.hpp"

namespace granwave {

struct ProtocolObserver {
  // A row of the time series (every output.every steps and at the end of each stage).
  std::function<void(const std::string& stage, const State&, const Measures&)> on_row;
  // A checkpoint stage, or the end of a stage (name "stage_<k>") for resuming.
  std::function<void(const std::string& name, const State&)> on_checkpoint;
  // Called after stage k finished (k counts from 0).
  std::function<void(std::size_t stage_index, const State&)> on_stage_done;
};

struct StageResult {
  std::string stage;
  std::int64_t steps = 0;
  bool converged = false;  // the stop criterion was met (not max_steps)
  Measures final;
};

// Runs stages[first_stage..] on the simulation. Progress lines go to `log` about every 2 s.
// Throws StabilityError when the guard stops the run.
std::vector<StageResult> run_protocol(const Scene& scene, Simulation& sim, std::size_t first_stage,
                                      const ProtocolObserver& observer, std::ostream& log);

std::string stage_name(const Stage& stage);

}  // namespace granwave
