// Runs the stages of a scene in order, each with its stop criterion (SCIENCE §4). Outputs go
// through the observer, so the core stays free of file formats.
#pragma once

#include "build_state.hpp"
#include "stress.hpp"

#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>

namespace granwave {

// Where a row sits on a strain path: branch 0 outside strain_path stages.
struct PathPoint {
  double axial_strain = 0.0; // e_a = 1 − h_zz/h0 [-], h0 at the start of the strain_path stage
  int branch = 0;            // load/unload segment, from 1 [-]
};

// Where a stage stood when a run was stopped between two blocks of steps (SIGINT/SIGTERM).
// With the State saved at that moment (the Verlet reference positions and the step counter are
// part of it), run_protocol continues the stage as if it had never stopped: bit-identical.
struct StageProgress {
  std::int64_t steps = 0; // steps the stage had taken
  std::int64_t pass = 0;  // compress: servo pass (pre_stress targets in order, then target_stress)
  std::int64_t pass_start = 0; // compress: stage steps at the start of that pass
  bool converged = true;       // compress: every earlier pass met its criterion
};

// Thrown by run_protocol when observer.stop_requested returned true. `resumable`: the stage can
// be continued from `progress` and the State as it is now (run, relax, compress without a
// target_porosity); otherwise (friction tuning, strain paths) the stage restarts from the state
// at its start, which the last on_stage_done saved.
struct Interrupted : std::runtime_error {
  Interrupted(std::size_t stage, bool resumable, StageProgress progress)
      : std::runtime_error("interrupted in stage " + std::to_string(stage)), stage_index(stage),
        resumable(resumable), progress(progress) {}
  std::size_t stage_index;
  bool resumable;
  StageProgress progress;
};

struct ProtocolObserver {
  // A row of the time series (every output.every steps, at the end of each stage and, in a
  // strain_path stage, only after every relaxed increment).
  std::function<void(const std::string& stage, const State&, const Measures&, const PathPoint&)>
      on_row;
  // A checkpoint stage, or the end of a stage (name "stage_<k>") for resuming.
  std::function<void(const std::string& name, const State&)> on_checkpoint;
  // Called after stage k finished (k counts from 0).
  std::function<void(std::size_t stage_index, const State&)> on_stage_done;
  // Asked between blocks of steps (every ≤ 100 steps); true stops the run with Interrupted.
  std::function<bool()> stop_requested;
};

struct StageResult {
  std::string stage;
  std::int64_t steps = 0;
  bool converged = false;   // the stop criterion was met (not max_steps)
  double cpu_seconds = 0.0; // CPU time of the stage, all threads [s]
  Measures final;
};

// Runs stages[first_stage..] on the simulation. Progress lines go to `log` about every 2 s.
// Throws StabilityError when the guard stops the run.
// `progress` continues stage first_stage from an interruption (resumable Interrupted above).
std::vector<StageResult> run_protocol(const Scene& scene, Simulation& sim, std::size_t first_stage,
                                      const ProtocolObserver& observer, std::ostream& log,
                                      const StageProgress& progress = {});

// tan μ of the tangential part of a law; NaN when the law has no tangential part.
double friction_coefficient(const ContactLawVariant& law);
// Sets tan μ of the tangential part (no effect on a law without one).
void set_friction_coefficient(ContactLawVariant& law, double coefficient);

} // namespace granwave
