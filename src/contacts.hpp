// Candidate contact pairs (Verlet list) with their history and last evaluated forces, as a
// structure of arrays. A pair is keyed by (i, j, image shift): the branch vector is
// d = x_j + h·shift − x_i, so small cells can meet one pair through several images.
#pragma once

#include <cstdint>
#include <vector>

#include "vec.hpp"

namespace granwave {

struct ContactList {
  // key
  std::vector<std::int32_t> i;
  std::vector<std::int32_t> j;
  std::vector<IVec3> shift;
  // history: survives neighbour-list rebuilds, reset when the pair separates
  std::vector<Vec3> shear_force;        // F_s [N], on j from i, in the contact plane
  std::vector<Vec3> rolling_moment;     // M_r [N·m], on j from i, in the contact plane
  std::vector<double> twisting_moment;  // M_t [N·m], on j about the normal n
  std::vector<Vec3> normal;             // n of the last evaluation (i → j), zero if not touching
  // last evaluation (outputs)
  std::vector<double> overlap;          // δ [m], ≤ 0 when apart
  std::vector<Vec3> branch;             // d [m], x_j + h·shift − x_i
  std::vector<Vec3> force;              // F [N], total contact force on j from i (−F on i)
  std::vector<Vec3> torque_i;           // τ_i [N·m], contact torque on i
  std::vector<Vec3> torque_j;           // τ_j [N·m], contact torque on j
  std::vector<double> normal_force;     // F_n [N], ≥ 0 (repulsive) for unbonded laws
  std::vector<double> normal_stiffness;      // k_n [N/m], tangent dF_n/dδ
  std::vector<double> tangential_stiffness;  // k_t [N/m]
  std::vector<double> potential_energy;      // U [J], stored elastic energy of the contact

  std::size_t size() const { return i.size(); }
  bool touching(std::size_t c) const { return normal[c].squaredNorm() > 0.0; }
  void clear();
  void push_back_key(std::int32_t ii, std::int32_t jj, const IVec3& s);
  void resize(std::size_t n);
};

}  // namespace granwave
