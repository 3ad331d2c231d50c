// validate_state: the checks listed in checkpoint_validation.hpp, first violation thrown.
#include "checkpoint_validation.hpp"

#include "input_error.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace granwave {
namespace {

std::string exact(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

class Checker {
public:
  Checker(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& dataset, std::size_t index, const std::string& value,
                         const std::string& rule) const {
    throw InputError(source_ + ": dataset '" + dataset + "' index " + std::to_string(index) +
                     ": value " + value + ": " + rule);
  }
  [[noreturn]] void fail_count(const std::string& dataset, std::size_t count,
                               const std::string& rule) const {
    throw InputError(source_ + ": dataset '" + dataset + "': length " + std::to_string(count) +
                     ": " + rule);
  }

  void length(const std::string& dataset, std::size_t actual, std::size_t expected,
              const char* what) const {
    if (actual != expected)
      fail_count(dataset, actual, "expected " + std::to_string(expected) + " (" + what + ")");
  }
  void finite(const std::string& dataset, std::size_t index, double v, const char* unit) const {
    if (!std::isfinite(v)) fail(dataset, index, exact(v) + " " + unit, "not finite");
  }
  void finite(const std::string& dataset, std::size_t index, const Vec3& v,
              const char* unit) const {
    if (!v.allFinite())
      fail(dataset, index,
           "(" + exact(v[0]) + ", " + exact(v[1]) + ", " + exact(v[2]) + ") " + unit, "not finite");
  }
  template <class Vectors>
  void finite_all(const std::string& dataset, const Vectors& values, const char* unit) const {
    for (std::size_t k = 0; k < values.size(); ++k)
      finite(dataset, k, values[k], unit);
  }
  template <class Values>
  void positive(const std::string& dataset, const Values& values, const char* unit) const {
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!(std::isfinite(values[k]) && values[k] > 0.0))
        fail(dataset, k, exact(values[k]) + " " + unit, "must be finite and > 0");
  }

private:
  const std::string& source_;
};

} // namespace

void validate_state(const State& state, const std::string& source, const StateLimits& limits) {
  const Checker check(source);
  const Particles& p = state.particles;
  const std::size_t n = p.position.size();
  if (n == 0) check.fail_count("/particles/position", 0, "a state needs at least one particle");
  if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    check.fail_count("/particles/position", n,
                     "more particles than 32-bit contact indices can name");
  check.length("/particles/velocity", p.velocity.size(), n, "one per particle");
  check.length("/particles/angular_velocity", p.angular_velocity.size(), n, "one per particle");
  check.length("/particles/force", p.force.size(), n, "one per particle");
  check.length("/particles/torque", p.torque.size(), n, "one per particle");
  check.length("/particles/radius", p.radius.size(), n, "one per particle");
  check.length("/particles/mass", p.mass.size(), n, "one per particle");
  check.length("/particles/inertia", p.inertia.size(), n, "one per particle");
  check.length("/particles/motion", p.motion.size(), n, "one per particle");
  check.length("/particles/id", p.id.size(), n, "one per particle");
  std::vector<bool> seen(n, false); // ids: a permutation of 0 … N − 1
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t id = p.id[k];
    if (id < 0 || static_cast<std::size_t>(id) >= n || seen[static_cast<std::size_t>(id)])
      check.fail("/particles/id", k, std::to_string(id), "ids must be distinct, 0 <= id < N");
    seen[static_cast<std::size_t>(id)] = true;
  }

  // Scalars.
  if (state.step < 0) check.fail("/step", 0, std::to_string(state.step), "must be >= 0");
  if (!(std::isfinite(state.time) && state.time >= 0.0))
    check.fail("/time", 0, exact(state.time) + " s", "must be finite and >= 0");
  check.finite("/boundary_work", 0, state.boundary_work, "J");

  // Particles.
  check.positive("/particles/radius", p.radius, "m");
  check.positive("/particles/mass", p.mass, "kg");
  check.positive("/particles/inertia", p.inertia, "kg*m^2");
  check.finite_all("/particles/position", p.position, "m");
  check.finite_all("/particles/velocity", p.velocity, "m/s");
  check.finite_all("/particles/angular_velocity", p.angular_velocity, "rad/s");
  check.finite_all("/particles/force", p.force, "N");
  check.finite_all("/particles/torque", p.torque, "N*m");
  double max_radius = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    max_radius = std::max(max_radius, p.radius[k]);
    const double speed = p.velocity[k].stableNorm(); // no overflow: 1e200 m/s is shown as such
    if (!(speed <= limits.max_speed))
      check.fail("/particles/velocity", k, "|v| = " + exact(speed) + " m/s",
                 "above the physical limit " + exact(limits.max_speed) + " m/s");
    const double spin = p.angular_velocity[k].stableNorm() * p.radius[k];
    if (!(spin <= limits.max_speed))
      check.fail("/particles/angular_velocity", k, "|w| R = " + exact(spin) + " m/s",
                 "above the physical limit " + exact(limits.max_speed) + " m/s");
  }

  // Cell: finite, invertible with positive volume, not thinner than the largest radius.
  const Mat3& h = state.cell.h;
  for (int e = 0; e < 9; ++e)
    check.finite("/cell/h", static_cast<std::size_t>(e), h.data()[e], "m");
  for (int e = 0; e < 9; ++e)
    check.finite("/cell/velocity_gradient", static_cast<std::size_t>(e),
                 state.cell.velocity_gradient.data()[e], "1/s");
  const double det = h.determinant();
  if (!(std::isfinite(det) && det > 0.0))
    check.fail("/cell/h", 0, "det h = " + exact(det) + " m^3",
               "the cell must have a positive volume");
  const Vec3 widths = state.cell.perpendicular_widths();
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(widths[a]) && widths[a] >= limits.min_width_over_max_radius * max_radius))
      check.fail("/cell/h", static_cast<std::size_t>(a),
                 "perpendicular width " + exact(widths[a]) + " m",
                 "below " + exact(limits.min_width_over_max_radius) + " x the largest radius " +
                     exact(max_radius) + " m");
  const Mat3 inverse = h.inverse();
  const auto fractional_in_bound = [&](const std::string& dataset, const auto& x) {
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double s = (inverse * x[k]).cwiseAbs().maxCoeff();
      if (!(s <= limits.max_fractional_coordinate))
        check.fail(dataset, k, exact(s) + " cell lengths from the cell",
                   "beyond the bound " + exact(limits.max_fractional_coordinate) +
                       " (precision of the wrap)");
    }
  };
  fractional_in_bound("/particles/position", p.position);

  // Neighbour list scalars and reference state.
  const NeighborList& nl = state.neighbors;
  if (!(std::isfinite(nl.skin) && nl.skin >= 0.0))
    check.fail("/neighbors/skin", 0, exact(nl.skin) + " m", "must be finite and >= 0");
  if (!(std::isfinite(nl.max_radius) && nl.max_radius >= 0.0))
    check.fail("/neighbors/max_radius", 0, exact(nl.max_radius) + " m", "must be finite and >= 0");
  if (nl.builds < 0) check.fail("/neighbors/builds", 0, std::to_string(nl.builds), "must be >= 0");
  for (int e = 0; e < 9; ++e)
    check.finite("/neighbors/reference_h", static_cast<std::size_t>(e), nl.reference_h.data()[e],
                 "m");
  if (!nl.reference_position.empty())
    check.length("/neighbors/reference_position", nl.reference_position.size(), n,
                 "one per particle, or none");
  check.finite_all("/neighbors/reference_position", nl.reference_position, "m");
  fractional_in_bound("/neighbors/reference_position", nl.reference_position);

  // Contacts: keys, shifts and every float.
  const ContactList& c = state.contacts;
  const std::size_t m = c.i.size();
  const auto contact_length = [&](const char* dataset, std::size_t size) {
    check.length(dataset, size, m, "one per contact, as /contacts/i");
  };
  contact_length("/contacts/j", c.j.size());
  contact_length("/contacts/shift", c.shift.size());
  contact_length("/contacts/shear_force", c.shear_force.size());
  contact_length("/contacts/rolling_moment", c.rolling_moment.size());
  contact_length("/contacts/twisting_moment", c.twisting_moment.size());
  contact_length("/contacts/normal", c.normal.size());
  contact_length("/contacts/overlap", c.overlap.size());
  contact_length("/contacts/normal_force", c.normal_force.size());
  if (m > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 2))
    check.fail_count("/contacts/i", m, "more contacts than the 32-bit gather index can encode");
  // In double: a huge skin over a narrow cell gives a bound beyond int (found by the fuzzer).
  Vec3 max_shift;
  for (int a = 0; a < 3; ++a)
    max_shift[a] = 2.0 * (std::ceil((2.0 * max_radius + nl.skin) / widths[a]) + 1.0) + 2.0;
  for (std::size_t k = 0; k < m; ++k) {
    const std::int32_t i = c.i[k], j = c.j[k];
    if (i < 0 || static_cast<std::size_t>(i) >= n)
      check.fail("/contacts/i", k, std::to_string(i),
                 "not a particle index 0 <= i < " + std::to_string(n));
    if (j < i || static_cast<std::size_t>(j) >= n)
      check.fail("/contacts/j", k, std::to_string(j),
                 "not a particle index i = " + std::to_string(i) + " <= j < " + std::to_string(n));
    for (int a = 0; a < 3; ++a)
      if (std::abs(static_cast<double>(c.shift[k][a])) > max_shift[a])
        check.fail("/contacts/shift", k,
                   std::to_string(c.shift[k][a]) + " (component " + std::to_string(a) + ")",
                   "beyond the images a neighbour search reaches in this cell (|shift| <= " +
                       exact(max_shift[a]) + ")");
    if (i == j && c.shift[k].isZero())
      check.fail("/contacts/shift", k, "(0, 0, 0)",
                 "a particle in contact with itself needs a non-zero image shift");
  }
  check.finite_all("/contacts/shear_force", c.shear_force, "N");
  check.finite_all("/contacts/rolling_moment", c.rolling_moment, "N*m");
  check.finite_all("/contacts/twisting_moment", c.twisting_moment, "N*m");
  check.finite_all("/contacts/normal", c.normal, "1");
  check.finite_all("/contacts/overlap", c.overlap, "m");
  check.finite_all("/contacts/normal_force", c.normal_force, "N");

  // The per-particle gather index (CSR), which the force gather dereferences unchecked.
  check.length("/neighbors/offset", nl.offset.size(), n + 1, "number of particles + 1");
  check.length("/neighbors/contact_of", nl.contact_of.size(), 2 * m, "two entries per contact");
  if (nl.offset[0] != 0)
    check.fail("/neighbors/offset", 0, std::to_string(nl.offset[0]), "must be 0");
  for (std::size_t q = 0; q < n; ++q) {
    if (nl.offset[q + 1] < nl.offset[q])
      check.fail("/neighbors/offset", q + 1, std::to_string(nl.offset[q + 1]),
                 "offsets must not decrease (previous " + std::to_string(nl.offset[q]) + ")");
    if (static_cast<std::size_t>(nl.offset[q + 1]) > 2 * m)
      check.fail("/neighbors/offset", q + 1, std::to_string(nl.offset[q + 1]),
                 "beyond the " + std::to_string(2 * m) + " entries of /neighbors/contact_of");
  }
  if (static_cast<std::size_t>(nl.offset[n]) != 2 * m)
    check.fail("/neighbors/offset", n, std::to_string(nl.offset[n]),
               "must equal the length of /neighbors/contact_of, " + std::to_string(2 * m));
  for (std::size_t q = 0; q < n; ++q)
    for (auto e = static_cast<std::size_t>(nl.offset[q]);
         e < static_cast<std::size_t>(nl.offset[q + 1]); ++e) {
      const std::int32_t entry = nl.contact_of[e];
      if (entry < 0 || static_cast<std::size_t>(entry) >= 2 * m)
        check.fail("/neighbors/contact_of", e, std::to_string(entry),
                   "not an entry 2c + side of one of the " + std::to_string(m) + " contacts");
      const auto contact = static_cast<std::size_t>(entry / 2);
      const std::int32_t listed = entry % 2 == 0 ? c.i[contact] : c.j[contact];
      if (static_cast<std::size_t>(listed) != q)
        check.fail("/neighbors/contact_of", e, std::to_string(entry),
                   "listed under particle " + std::to_string(q) + " but names particle " +
                       std::to_string(listed));
      // The one-thread force path adds in contact order: the gather must too (same bits).
      if (e > static_cast<std::size_t>(nl.offset[q]) && entry <= nl.contact_of[e - 1])
        check.fail("/neighbors/contact_of", e, std::to_string(entry),
                   "a particle's entries must ascend (previous " +
                       std::to_string(nl.contact_of[e - 1]) + ")");
    }
}

} // namespace granwave
