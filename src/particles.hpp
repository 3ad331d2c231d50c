// Particle state as a structure of arrays: one contiguous array per field (SCIENCE §3).
#pragma once

#include "vec.hpp"

#include <cstdint>
#include <vector>

namespace granwave {

// How a particle moves: integrated from its forces, or held on a prescribed velocity.
enum class Motion : std::uint8_t {
  free = 0,      // Newton's equations
  kinematic = 1, // velocity and angular velocity prescribed (held when both are zero)
};

struct Particles {
  std::vector<Vec3> position;         // x [m], Cartesian, not necessarily wrapped into the cell
  std::vector<Vec3> velocity;         // v [m/s], fluctuation about the affine field L x
  std::vector<Vec3> angular_velocity; // ω [rad/s]
  std::vector<Vec3> force;            // F [N], contact force sum of the last force evaluation
  std::vector<Vec3> torque;           // τ [N·m]
  std::vector<double> radius;         // R [m]
  std::vector<double> mass;           // m [kg]
  std::vector<double> inertia;        // I [kg·m²], solid sphere (2/5) m R²
  std::vector<Motion> motion;         // free or kinematic
  // Stable id: the particle's row in the scene's packing, whatever its place in these arrays
  // (a spatial order permutes them, neighbor_list.hpp). Outputs carry it [-].
  std::vector<std::int32_t> id;

  std::size_t size() const { return radius.size(); }

  // Appends a free solid sphere of density rho [kg/m³] at rest.
  void add_sphere(const Vec3& x, double r, double rho);
  // New entries get their index as id.
  void resize(std::size_t n);
  // Reorders every array: entry k becomes the old entry new_to_old[k] (a permutation).
  void permute(const std::vector<std::int32_t>& new_to_old);
};

} // namespace granwave
