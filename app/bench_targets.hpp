// The speed issue's targets, from the runs `granwave bench` timed (bench_timing.hpp).
#pragma once

#include "app/bench_timing.hpp"

#include <string>
#include <vector>

namespace granwave::app {

// The targets as a JSON object: each one's value, target and whether it is met.
std::string targets_json(const std::vector<BenchRun>& runs, const RelaxationTiming& relaxation);

} // namespace granwave::app
