// Candidate contact pairs (Verlet list) with their history and last evaluated forces, as a
// structure of arrays (vectors as three component arrays, Vec3Array). A pair is keyed by
// (i, j, image shift): the branch vector is d = x_j + h·shift − x_i, so small cells can meet
// one pair through several images.
#pragma once

#include "vec.hpp"

#include <cstdint>
#include <vector>

namespace granwave {

// The orientation a pair is stored in: i < j, or for a self-image (i == j, through a periodic
// image) the first non-zero shift component positive.
bool canonical_pair(std::int32_t i, std::int32_t j, const IVec3& shift);

struct ContactList {
  // key
  std::vector<std::int32_t> i;
  std::vector<std::int32_t> j;
  std::vector<IVec3> shift;
  // history: survives neighbour-list rebuilds, reset when the pair separates
  Vec3Array shear_force;               // F_s [N], on j from i, in the contact plane
  Vec3Array rolling_moment;            // M_r [N·m], on j from i, in the contact plane
  std::vector<double> twisting_moment; // M_t [N·m], on j about the normal n
  Vec3Array normal;                    // n of the last evaluation (i → j), 0 if apart
  // last evaluation (outputs)
  std::vector<double> overlap;              // δ [m], ≤ 0 when apart
  Vec3Array branch;                         // d [m], x_j + h·shift − x_i
  Vec3Array force;                          // F [N], total contact force on j from i (−F on i)
  Vec3Array torque_i;                       // τ_i [N·m], contact torque on i
  Vec3Array torque_j;                       // τ_j [N·m], contact torque on j
  std::vector<double> normal_force;         // F_n [N], repulsive > 0; tension only if bonded
  std::vector<double> normal_stiffness;     // k_n [N/m], tangent dF_n/dδ
  std::vector<double> tangential_stiffness; // k_t [N/m]
  std::vector<double> potential_energy;     // U [J], stored elastic energy of the contact

  std::size_t size() const { return i.size(); }
  bool touching(std::size_t c) const {
    return normal.x[c] != 0.0 || normal.y[c] != 0.0 || normal.z[c] != 0.0;
  }
  void clear();
  void push_back_key(std::int32_t ii, std::int32_t jj, const IVec3& s);
  // Copies every per-contact field except the key from entry `from` of `source` to entry `to`.
  void copy_state(std::size_t to, const ContactList& source, std::size_t from);
  // The same contact seen from its other side: key (j, i, −shift), the vectors on j from i and
  // the branch negated, τ_i and τ_j swapped; M_t is unchanged ((−M_t n)·(−n)).
  void flip(std::size_t c);
  void resize(std::size_t n);
};

} // namespace granwave
