// Timing of the DEM step and of the protocol's stage kinds on a bench state (`granwave bench`):
// particle-steps per second, nanoseconds per particle-step and the bytes the step touches.
#pragma once

#include "src/protocol.hpp"

#include <cstdint>
#include <string>

namespace granwave::app {

struct BenchRun {
  std::string what; // "step" or the stage kind
  std::size_t n_particles;
  std::string threads; // "1", "2" (fixed) or "default" (tuned)
  int max_threads;
  std::string cell;
  std::int64_t steps;
  double wall_s;
  double particle_steps_per_s;
  double ns_per_particle_step;
  double bytes_per_particle;
  double team_share; // share of the steps run on the full team [-]
};

struct PackingFacts {
  std::size_t n_particles;
  long contacts;
  double contacts_per_particle;
  double porosity;
  double mean_stress;
};

// Memory the step touches: particle, contact and neighbour-list arrays, per particle [bytes].
double state_bytes_per_particle(const State& s);

PackingFacts facts_of(const State& s);

// `threads` 0: the default (the tuner picks 1 or the OpenMP maximum per step). `deforming`: a
// slow oedometric compression, the deformation of the stress-path stages.
BenchRun time_run(const Simulation& base, int threads, bool deforming, std::int64_t steps);

// One stage of the protocol ("compress", "relax", "strain_path" or "run") on the bench state,
// made to run about `steps` steps (its stop criterion out of reach), on one thread.
BenchRun time_stage(const Simulation& base, const std::string& kind, std::int64_t steps);

} // namespace granwave::app
