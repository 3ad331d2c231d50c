// Contact list storage helpers.
#include "contacts.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace granwave {

void ContactList::clear() {
  resize(0);
}

void ContactList::resize(std::size_t n) {
  i.resize(n, 0);
  j.resize(n, 0);
  shift.resize(n, ImageShift::Zero());
  shear_force.resize(n);
  rolling_moment.resize(n);
  twisting_moment.resize(n, 0.0);
  normal.resize(n);
  overlap.resize(n, 0.0);
  normal_force.resize(n, 0.0);
}

void ContactList::push_back_key(std::int32_t ii, std::int32_t jj, const IVec3& s) {
  const ImageShift stored = narrow_shift(s);
  resize(size() + 1);
  i.back() = ii;
  j.back() = jj;
  shift.back() = stored;
}

ImageShift narrow_shift(const IVec3& shift) {
  constexpr int limit = std::numeric_limits<std::int16_t>::max();
  for (int a = 0; a < 3; ++a)
    if (shift[a] > limit || shift[a] < -limit)
      throw std::out_of_range("value " + std::to_string(shift[a]) + " (component " +
                              std::to_string(a) + "): an image shift beyond the +-" +
                              std::to_string(limit) + " a contact stores");
  return shift.cast<std::int16_t>();
}

bool canonical_pair(std::int32_t i, std::int32_t j, const IVec3& shift) {
  if (i != j) return i < j;
  for (int a = 0; a < 3; ++a)
    if (shift[a] != 0) return shift[a] > 0;
  return false;
}

void ContactList::flip(std::size_t c) {
  std::swap(i[c], j[c]);
  shift[c] = narrow_shift(-IVec3(shift[c].cast<int>()));
  shear_force.set(c, -shear_force[c]);
  rolling_moment.set(c, -rolling_moment[c]);
  normal.set(c, -normal[c]);
}

void ContactList::copy_state(std::size_t to, const ContactList& source, std::size_t from) {
  shear_force.set(to, source.shear_force[from]);
  rolling_moment.set(to, source.rolling_moment[from]);
  twisting_moment[to] = source.twisting_moment[from];
  normal.set(to, source.normal[from]);
  overlap[to] = source.overlap[from];
  normal_force[to] = source.normal_force[from];
}

} // namespace granwave
