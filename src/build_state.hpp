// From a validated Scene to a runnable State + Physics: packing, contact law, time step.
#pragma once

#include "physics.hpp"
#include "scene.hpp"
#include "state.hpp"

#include <iosfwd>

namespace granwave {

struct TimeStepReport {
  double p_wave = 0.0;    // min R √(ρ/E) [s]
  double stiffness = 0.0; // 2/ω_max from the contacts present (infinity when none) [s]
  double used = 0.0;      // Δt [s]
  std::string basis;      // which estimate Δt is a fraction of
  double fraction = 0.0;  // Δt / estimate [-]
};

struct Simulation {
  State state;
  Physics physics;
  TimeStepReport time_step;
};

// Physics of a scene (contact law, damping, scheme); Δt is set by choose_time_step.
Physics physics_of(const Scene& scene);

// Builds particles (generated or imported), the neighbour list and first forces, and the time
// step; prints the time-step estimates and the fraction used to `log`.
// Throws InputError (e.g. a fixed Δt above the critical value).
Simulation build_simulation(const Scene& scene, std::ostream& log);

// A Simulation continuing from `state` (e.g. read from a checkpoint by the I/O layer): physics
// of the scene, cell velocity gradient zeroed, the scene's spatial order (applied now if the
// state is not yet in it), forces prepared, time step chosen.
Simulation simulation_from_state(const Scene& scene, State state, std::ostream& log);

// Puts the particles of `state` in the spatial order now and renews it at every neighbour-list
// build (NeighborList::spatial_order); a relabelling: ids, forces and contacts' history are
// carried. Not for states with walls (their contacts are indexed by particle).
void use_spatial_order(State& state, const Physics& physics);

// Evaluates the estimates on the current state and sets physics.time_step.
TimeStepReport choose_time_step(const Scene& scene, const State& state, Physics& physics);

} // namespace granwave
