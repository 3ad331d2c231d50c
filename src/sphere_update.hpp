// The fused step (integrator.cpp, advance_steps): what the integrator does to a sphere once the
// force evaluation has completed the force and torque sums, within that evaluation (one
// pass over the spheres instead of the separate passes of advance()). Over many steps this is the
// kick that ends a step, then the next step's kick and drift, with the sums zeroed for the next
// evaluation: the same operations, in the same order for each sphere, as the separate passes of
// advance(), so the same bits.
#pragma once

#include "particles.hpp"
#include "vec.hpp"

#include <cstddef>

namespace granwave {

struct SphereUpdate {
  // Time step of the kick that ends this step: ½Δt (velocity Verlet), 0 (leapfrog: none) [s].
  double end_kick = 0.0;
  // Time step of the next step's kick (½Δt or Δt) [s]; 0: the next step is not fused (the
  // sphere keeps its sums, the positions stay where the forces were evaluated).
  double next_kick = 0.0;
  double drift = 0.0;                    // Δt of the next step's drift [s], with next_kick
  double damping = 0.0;                  // Cundall's λ [-]
  Mat3 velocity_gradient = Mat3::Zero(); // L [1/s] of the drift x += Δt (v + L x)
  bool deforming = false;                // L ≠ 0
};

// Applies `update` to spheres [begin, end). Returns their max |v|² [m²/s²] with next_kick (the
// velocities of the next step's drift, which bound how far the spheres move: advance_steps skips
// the neighbour list's check while that bound rules a build out), else 0.
double update_spheres(Particles& p, const SphereUpdate& update, std::ptrdiff_t begin,
                      std::ptrdiff_t end);

} // namespace granwave
