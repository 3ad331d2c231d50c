// Contact list storage helpers.
#include "contacts.hpp"

namespace granwave {

void ContactList::clear() {
  resize(0);
}

void ContactList::resize(std::size_t n) {
  i.resize(n, 0);
  j.resize(n, 0);
  shift.resize(n, IVec3::Zero());
  shear_force.resize(n);
  rolling_moment.resize(n);
  twisting_moment.resize(n, 0.0);
  normal.resize(n);
  overlap.resize(n, 0.0);
  branch.resize(n);
  force.resize(n);
  torque_i.resize(n);
  torque_j.resize(n);
  normal_force.resize(n, 0.0);
  normal_stiffness.resize(n, 0.0);
  tangential_stiffness.resize(n, 0.0);
  potential_energy.resize(n, 0.0);
}

void ContactList::push_back_key(std::int32_t ii, std::int32_t jj, const IVec3& s) {
  resize(size() + 1);
  i.back() = ii;
  j.back() = jj;
  shift.back() = s;
}

bool canonical_pair(std::int32_t i, std::int32_t j, const IVec3& shift) {
  if (i != j) return i < j;
  for (int a = 0; a < 3; ++a)
    if (shift[a] != 0) return shift[a] > 0;
  return false;
}

void ContactList::flip(std::size_t c) {
  std::swap(i[c], j[c]);
  shift[c] = -shift[c];
  shear_force.set(c, -shear_force[c]);
  rolling_moment.set(c, -rolling_moment[c]);
  normal.set(c, -normal[c]);
  branch.set(c, -branch[c]);
  force.set(c, -force[c]);
  const Vec3 t = torque_i[c];
  torque_i.set(c, torque_j[c]);
  torque_j.set(c, t);
}

void ContactList::copy_state(std::size_t to, const ContactList& source, std::size_t from) {
  shear_force.set(to, source.shear_force[from]);
  rolling_moment.set(to, source.rolling_moment[from]);
  twisting_moment[to] = source.twisting_moment[from];
  normal.set(to, source.normal[from]);
  overlap[to] = source.overlap[from];
  branch.set(to, source.branch[from]);
  force.set(to, source.force[from]);
  torque_i.set(to, source.torque_i[from]);
  torque_j.set(to, source.torque_j[from]);
  normal_force[to] = source.normal_force[from];
  normal_stiffness[to] = source.normal_stiffness[from];
  tangential_stiffness[to] = source.tangential_stiffness[from];
  potential_energy[to] = source.potential_energy[from];
}

} // namespace granwave
