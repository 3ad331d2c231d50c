// What `granwave run` writes besides the state: the time-series row, the resume marker
// (resume/stage.txt) and the plots.
#pragma once

#include "src/protocol.hpp"
#include "src/results_writer.hpp"
#include "src/scene.hpp"
#include "src/stress.hpp"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace granwave::app {

std::vector<Column> timeseries_columns();
std::vector<double> timeseries_row(const State& s, std::size_t stage, const Measures& m,
                                   const PathPoint& at);

// The stage to resume from. resume/stage.txt is one line: the stage number k (0..stages: stage k
// starts afresh from resume/state.h5) or, after SIGINT/SIGTERM inside a stage,
// "k steps S pass P pass_start Q converged C" (StageProgress). Anything else is a damaged marker,
// not stage 0: InputError naming the file and the value.
struct ResumeMarker {
  std::size_t stage = 0;
  bool mid_stage = false;
  StageProgress progress;
};
ResumeMarker read_resume_marker(const std::filesystem::path& file, std::size_t stages);

// The stage's keyword in the case file (compress, relax, run, checkpoint, strain_path).
const char* stage_keyword(const Stage& stage);

// The measured record to overlay on the strain-path plot: the last strain_path stage's ("-": a
// strain path without one; empty: no strain path).
std::filesystem::path compare_file(const Scene& scene);

// timeseries.png and, on a strain path, strain_path.png (Debian's python3 with matplotlib; a
// missing one only warns).
void plot(const std::filesystem::path& out, const Scene& scene);

} // namespace granwave::app
