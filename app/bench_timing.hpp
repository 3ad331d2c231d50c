// Timing of the DEM step and of the protocol's stage kinds on a bench state (`granwave bench`):
// particle-steps per second, nanoseconds per particle-step and the bytes the step touches.
#pragma once

#include "src/protocol.hpp"

#include <cstdint>
#include <string>
#include <vector>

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
  int round = 0;     // which of the bench's rounds of this setting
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
BenchRun time_run(const Simulation& base, int threads, bool deforming, std::int64_t steps,
                  int round = 0);

// One stage of the protocol ("compress", "relax", "strain_path" or "run") on the bench state,
// made to run about `steps` steps (its stop criterion out of reach), on one thread.
BenchRun time_stage(const Simulation& base, const std::string& kind, std::int64_t steps);

// The relaxation after an axial strain increment of 1e-4 (about a glass-bead strain path's), to
// an unbalanced ratio of 1e-5 with λ 0.9, on one thread: at the scene's time step and with
// relax_step_fraction 0.5 (cases/README.md), from the same strained state.
struct RelaxationTiming {
  double cpu_scene_s = 0.0;  // CPU of the relaxation at the scene's Δt [s]
  double cpu_larger_s = 0.0; // the same with relax_step_fraction 0.5 [s]
  std::int64_t steps_scene = 0, steps_larger = 0;
  double p_change = 0.0, q_change = 0.0; // |Δp|/p, |Δq|/q of the two end states [-]
  bool converged = false;                // both met the criterion
};
RelaxationTiming time_relaxation(const Simulation& base);

// The round trip of one cache line between two threads of the OpenMP team, each waiting for the
// other's store [ns]: what a contact across the team's split pays when its sphere's lines move
// between the cores. On this 2-core virtual machine it came out about 100 ns in some periods
// and 330–560 ns in others, and the 2-thread speedup at 16,000 spheres moved with it (1.74–1.81
// against 1.54–1.62; docs/results.md). Spins for at most `budget_s` of wall time (on a busy
// machine a descheduled partner ends it early); NaN with fewer than two threads.
double core_to_core_round_trip_ns(double budget_s = 0.05);

} // namespace granwave::app
