// libFuzzer target of validate_state on decoded checkpoint arrays (no HDF5: the bytes build a
// State directly). The input first sizes a valid state (a cubic cell, spheres on a grid, a
// contact list with its CSR gather index, as a run writes it), then each following 12-byte record
// damages one field: which array, which entry, and the value (a double or an int). The fuzzer
// checks that validate_state never crashes, hangs or reads out of bounds, whatever it is given;
// it may accept or throw InputError.
#include "src/checkpoint_validation.hpp"
#include "src/input_error.hpp"

#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace {

using namespace granwave;

struct Bytes {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t at = 0;
  template <class T> T take() {
    T v{};
    if (at + sizeof(T) <= size) std::memcpy(&v, data + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  bool more() const { return at < size; }
};

State base_state(std::size_t n, std::size_t m) {
  State s;
  const double side = 4.0 * static_cast<double>(n);
  s.cell.h = side * Mat3::Identity();
  Particles& p = s.particles;
  for (std::size_t k = 0; k < n; ++k) {
    p.spheres.push_back({{2.0 * static_cast<double>(k) + 1.0, 1.0, 1.0},
                         1.0,
                         Vec3::Zero(),
                         Vec3::Zero(),
                         Vec3::Zero(),
                         Vec3::Zero()});
    p.mass.push_back(1.0);
    p.inertia.push_back(0.4);
    p.motion.push_back(Motion::free);
    p.id.push_back(static_cast<std::int32_t>(k));
  }
  ContactList& c = s.contacts;
  std::vector<std::vector<std::int32_t>> lists(n);
  for (std::size_t k = 0; k < m && n > 1; ++k) {
    const auto i = static_cast<std::int32_t>(k % (n - 1));
    c.i.push_back(i);
    c.j.push_back(i + 1);
    c.shift.push_back(ImageShift::Zero());
    for (Vec3Array* a : {&c.shear_force, &c.rolling_moment, &c.normal})
      a->push_back(Vec3::Zero());
    for (std::vector<double>* a : {&c.twisting_moment, &c.overlap, &c.normal_force})
      a->push_back(0.0);
    lists[static_cast<std::size_t>(i)].push_back(static_cast<std::int32_t>(2 * k));
    lists[static_cast<std::size_t>(i) + 1].push_back(static_cast<std::int32_t>(2 * k + 1));
  }
  NeighborList& nl = s.neighbors;
  nl.skin = 0.1;
  nl.max_radius = 1.0;
  nl.reference_position = p.position.to_vector();
  nl.reference_h = s.cell.h;
  nl.offset.push_back(0);
  for (const auto& l : lists) {
    nl.contact_of.insert(nl.contact_of.end(), l.begin(), l.end());
    nl.offset.push_back(static_cast<std::int32_t>(nl.contact_of.size()));
  }
  return s;
}

template <class Values, class T> void damage_entry(Values& v, std::uint32_t index, T value) {
  if (!v.empty()) v[index % v.size()] = value;
}

template <class Vectors> void damage_vec(Vectors& v, std::uint32_t index, double value) {
  if (!v.empty()) v[index % v.size()][index % 3] = value;
}

void damage_array(Vec3Array& a, std::uint32_t index, double value) {
  if (!a.empty())
    a.set(index % a.size(), Vec3(value, a[index % a.size()][1], a[index % a.size()][2]));
}

void damage(State& s, std::uint8_t field, std::uint32_t index, std::uint64_t raw) {
  double d;
  std::memcpy(&d, &raw, sizeof d);
  const auto i32 = static_cast<std::int32_t>(raw);
  Particles& p = s.particles;
  ContactList& c = s.contacts;
  NeighborList& nl = s.neighbors;
  switch (field % 26) {
  case 0:
    damage_vec(p.position, index, d);
    break;
  case 1:
    damage_vec(p.velocity, index, d);
    break;
  case 2:
    damage_vec(p.angular_velocity, index, d);
    break;
  case 3:
    damage_vec(p.force, index, d);
    break;
  case 4:
    damage_entry(p.radius, index, d);
    break;
  case 5:
    damage_entry(p.mass, index, d);
    break;
  case 6:
    damage_entry(p.inertia, index, d);
    break;
  case 7:
    s.cell.h.data()[index % 9] = d;
    break;
  case 8:
    s.cell.velocity_gradient.data()[index % 9] = d;
    break;
  case 9:
    damage_entry(c.i, index, i32);
    break;
  case 10:
    damage_entry(c.j, index, i32);
    break;
  case 11:
    if (!c.shift.empty())
      c.shift[index % c.shift.size()][index % 3] = static_cast<std::int16_t>(i32);
    break;
  case 12:
    damage_entry(nl.offset, index, i32);
    break;
  case 13:
    damage_entry(nl.contact_of, index, i32);
    break;
  case 14:
    nl.skin = d;
    break;
  case 15:
    nl.max_radius = d;
    break;
  case 16:
    damage_vec(nl.reference_position, index, d);
    break;
  case 17:
    nl.reference_h.data()[index % 9] = d;
    break;
  case 18:
    damage_array(c.shear_force, index, d);
    break;
  case 19:
    damage_entry(c.overlap, index, d);
    break;
  case 20:
    damage_entry(c.normal_force, index, d);
    break;
  case 21:
    s.time = d;
    break;
  case 22:
    s.step = static_cast<std::int64_t>(raw);
    break;
  // Lengths: drop or add an entry of one array.
  case 23:
    if (index % 2 == 0 && !nl.offset.empty())
      nl.offset.pop_back();
    else
      nl.offset.push_back(i32);
    break;
  case 24:
    if (index % 2 == 0 && !nl.contact_of.empty())
      nl.contact_of.pop_back();
    else
      nl.contact_of.push_back(i32);
    break;
  case 25:
    if (index % 2 == 0 && !c.j.empty())
      c.j.pop_back();
    else
      p.mass.push_back(d);
    break;
  }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes bytes{data, size};
  const std::size_t n = bytes.take<std::uint8_t>() % 17; // 0..16 particles (0: rejected)
  const std::size_t m = bytes.take<std::uint8_t>() % 33; // 0..32 contacts
  State s = base_state(n, m);
  while (bytes.more()) {
    const auto field = bytes.take<std::uint8_t>();
    const auto index = bytes.take<std::uint32_t>();
    const auto raw = bytes.take<std::uint64_t>();
    damage(s, field, index, raw);
  }
  try {
    validate_state(s, "fuzz");
  } catch (const InputError&) {
  }
  return 0;
}
