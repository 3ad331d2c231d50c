// The full dynamical state of one DEM run: everything a checkpoint must hold for a
// bit-identical restart.
#pragma once

#include "contacts.hpp"
#include "neighbor_list.hpp"
#include "parallel.hpp"
#include "particles.hpp"
#include "periodic_cell.hpp"
#include "walls.hpp"

#include <cstdint>
#include <vector>

namespace granwave {

struct State {
  Particles particles;
  ContactList contacts; // Verlet pairs with history; a subset touches
  PeriodicCell cell;
  NeighborList neighbors;
  std::vector<Wall> walls;    // rigid planes moved by their velocity (not in checkpoints)
  WallContacts wall_contacts; // one entry per (wall, particle), walls.hpp
  double time = 0.0;          // t [s]
  std::int64_t step = 0;      // steps taken since the scene started
  double boundary_work = 0.0; // W [J], work done on the particles by the cell and by
                              // kinematic particles (stability guard's energy balance)
  // Team size of each step, and the team's split of the update (not part of the dynamics:
  // results do not depend on them).
  ThreadTuner thread_tuner;
  UpdateBalance update_balance;
};

// The branch vector d = x_j + h·shift − x_i [m] of contact c, as the last force evaluation had it
// (the same operations): the positions and cell it used are the current ones, since a step
// evaluates forces after it moves the particles (read it before moving them by hand).
inline Vec3 contact_branch(const State& s, std::size_t c) {
  const ContactList& k = s.contacts;
  return s.particles.position[k.j[c]] + times(s.cell.h, k.shift[c].cast<double>()) -
         s.particles.position[k.i[c]];
}

// The contact torques τ_i and τ_j [N·m] of contact c on its two spheres (ContactList::torque_on).
inline Vec3 contact_torque_i(const State& s, std::size_t c) {
  return s.contacts.torque_on(c, -1.0, s.particles.radius[s.contacts.i[c]]);
}
inline Vec3 contact_torque_j(const State& s, std::size_t c) {
  return s.contacts.torque_on(c, 1.0, s.particles.radius[s.contacts.j[c]]);
}

} // namespace granwave
