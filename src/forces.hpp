// Contact forces of a State (forces.cpp): the contact law on every listed pair, and F, τ summed
// per particle in a fixed order (bit-identical for any thread count).
#pragma once

#include "physics.hpp"
#include "sphere_update.hpp"
#include "state.hpp"

#include <vector>

namespace granwave {

// Evaluates every contact of the Verlet list and sums F, τ per particle (fixed order).
// Uses particle velocities as the ones that moved positions over the last step of length
// `physics.time_step`; call prepare() after changing a State by hand. Throws
// std::invalid_argument for a fixed (bonded) contact list under a law that cannot carry
// tension.
void compute_forces(State& state, const Physics& physics);

// compute_forces, with `update` applied to every sphere once the sums are complete
// (advance_steps' fused step). sums_zeroed: every force and torque is 0 on entry, as the last
// fused update left them. Needs a state without walls (std::logic_error). Returns the spheres'
// max |v|² after the update [m²/s²] (update_spheres).
double compute_forces(State& state, const Physics& physics, const SphereUpdate& update,
                      bool sums_zeroed);

// Builds the neighbour list if needed and evaluates forces without advancing contact history
// (a zero-length increment), so that a velocity Verlet run can start.
void prepare(State& state, const Physics& physics);

// k_n, k_t and U of every contact, as its last force evaluation computed them (the contact list
// stores neither: ContactLaw::at_rest recomputes them from the stored overlap and history);
// 0 for a pair apart.
struct ContactElastic {
  std::vector<double> normal_stiffness;     // k_n [N/m], tangent dF_n/dδ
  std::vector<double> tangential_stiffness; // k_t [N/m]
  std::vector<double> potential_energy;     // U [J], the elastic energy stored in the contact
};
ContactElastic contact_elastic(const State& state, const ContactLawVariant& law);

} // namespace granwave
