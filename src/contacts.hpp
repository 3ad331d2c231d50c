// Candidate contact pairs (Verlet list) with their history and last evaluated normal force, as a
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
inline bool canonical_pair(std::int32_t i, std::int32_t j, const ImageShift& shift) {
  return canonical_pair(i, j, IVec3(shift.cast<int>()));
}

// The shift as stored; throws std::out_of_range for a component beyond ±32767.
ImageShift narrow_shift(const IVec3& shift);

struct ContactList {
  // key
  std::vector<std::int32_t> i;
  std::vector<std::int32_t> j;
  std::vector<ImageShift> shift; // the image of j: d = x_j + h·shift − x_i
  // history: survives neighbour-list rebuilds, reset when the pair separates
  Vec3Array shear_force;               // F_s [N], on j from i, in the contact plane
  Vec3Array rolling_moment;            // M_r [N·m], on j from i, in the contact plane
  std::vector<double> twisting_moment; // M_t [N·m], on j about the normal n
  Vec3Array normal;                    // n of the last evaluation (i → j), 0 if apart
  // last evaluation; in an advance_steps segment, the segment's last (the evaluations before it
  // leave these two as they were: the state between them is mid-step and nothing reads them)
  std::vector<double> overlap;      // δ [m], ≤ 0 when apart
  std::vector<double> normal_force; // F_n [N], repulsive > 0; tension only if bonded
  // Everything else a contact's last evaluation gave is derived from these fields (and the
  // positions and the law): the force and torques here, the branch vector in state.hpp, k_n, k_t
  // and U in forces.hpp. Storing only these keeps a contact at 116 bytes, which is what the step
  // streams through memory.

  std::size_t size() const { return i.size(); }
  bool touching(std::size_t c) const {
    return normal.x[c] != 0.0 || normal.y[c] != 0.0 || normal.z[c] != 0.0;
  }
  // F [N], the total contact force on j from i (−F on i): F_n n + F_s, the step's own operations
  // (0 for a pair apart, whose fields are all 0), so these are the bits the step summed.
  Vec3 force(std::size_t c) const {
    const Vec3 n = normal[c];
    return normal_force[c] * n + shear_force[c];
  }
  // The contact torque on one end [N·m]: side +1 for j, −1 for i, radius the end's R [m], lever
  // ℓ = R − δ/2: side (M_r + M_t n) − ℓ n × F_s. WithMoments false leaves out the moments (a law
  // without rolling and twisting, whose moments are 0).
  template <bool WithMoments = true>
  Vec3 torque_on(std::size_t c, double side, double radius) const {
    const Vec3 n = normal[c];
    const double lever = radius - 0.5 * overlap[c];
    const Vec3 arm = n.cross(shear_force[c]);
    if constexpr (!WithMoments) return -lever * arm;
    const Vec3 moment = rolling_moment[c] + twisting_moment[c] * n;
    return side * moment - lever * arm;
  }
  void clear();
  void push_back_key(std::int32_t ii, std::int32_t jj, const IVec3& s);
  // Copies every per-contact field except the key from entry `from` of `source` to entry `to`.
  void copy_state(std::size_t to, const ContactList& source, std::size_t from);
  // The same contact seen from its other side: key (j, i, −shift), the vectors on j from i
  // negated; M_t is unchanged ((−M_t n)·(−n)).
  void flip(std::size_t c);
  void resize(std::size_t n);
};

} // namespace granwave
