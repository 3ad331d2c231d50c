// Contact list storage helpers.
#include "contacts.hpp"

namespace granwave {

void ContactList::clear() { resize(0); }

void ContactList::resize(std::size_t n) {
  i.resize(n, 0);
  j.resize(n, 0);
  shift.resize(n, IVec3::Zero());
  shear_force.resize(n, Vec3::Zero());
  rolling_moment.resize(n, Vec3::Zero());
  twisting_moment.resize(n, 0.0);
  normal.resize(n, Vec3::Zero());
  overlap.resize(n, 0.0);
  branch.resize(n, Vec3::Zero());
  force.resize(n, Vec3::Zero());
  torque_i.resize(n, Vec3::Zero());
  torque_j.resize(n, Vec3::Zero());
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

}  // namespace granwave
