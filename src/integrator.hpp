// Time integration of a State (SCIENCE §2–3): the step order is written in advance(), and fused
// across steps in advance_steps() (tests/test_fused_step.cpp holds the two to the same bits).
//   velocity Verlet: v += ½Δt a; x += Δt (v + L x); h += Δt L h; forces; v += ½Δt a
//   leapfrog:        v += Δt a;  x += Δt (v + L x); h += Δt L h; forces
// Accelerations include Cundall local damping on the fluctuation velocity when λ > 0.
// Kinematic particles keep their prescribed velocities. Contact increments use the velocity
// that moved the positions, so both schemes give the same trajectory for the same forces.
#pragma once

#include "forces.hpp"
#include "parallel.hpp"
#include "physics.hpp"
#include "state.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace granwave {

// One time step.
void advance(State& state, const Physics& physics);

// n time steps, with nothing looking in between: the same bits as n calls of advance(). Where
// it can (no kinematic particles, no walls, a neighbour list not fixed), each step's force
// evaluation also ends the step and begins the next one sphere by sphere (sphere_update.hpp),
// which streams the particle arrays through memory once a step instead of five times.
void advance_steps(State& state, const Physics& physics, std::int64_t n);
// Whether advance_steps fuses the steps of this state.
bool fused_step_applies(const State& state);

// The run stopped because it went unstable (exit code 3 at the CLI).
struct StabilityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct EnergyBudget {
  double kinetic = 0.0;   // translational + rotational, fluctuation velocities [J]
  double potential = 0.0; // elastic energy stored in contacts [J]
  double total() const { return kinetic + potential; }
};
EnergyBudget energy(const State& state, const Physics& physics);

// Stops a run that has gone unstable: non-finite state, or kinetic energy growing beyond
// `energy_growth` × (initial energy + work done on the particles), which an undriven stable
// run cannot do. Also refuses a time step above the stiffness-based critical value.
struct StabilityGuard {
  std::int64_t check_every = 100;
  double energy_growth = 1.0e3;
  // Refuse Δt above critical_time_step() at every check. Off, only the state and energy
  // criteria act (verification runs past the limit to test them).
  bool check_time_step = true;
  double reference_energy = -1.0; // set at the first check [J]
  void check(const State& state, const Physics& physics);
};

// The steps from `step` to the next multiple of `every` (1 … every); every ≤ 0: never.
std::int64_t steps_to_multiple(std::int64_t step, std::int64_t every);

// Advances n steps with the guard checked every guard.check_every steps.
void run_steps(State& state, const Physics& physics, std::int64_t n, StabilityGuard& guard);

} // namespace granwave
