// Love–Weber stress and the macroscopic measures of a packing.
#include "stress.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace granwave {

Mat3 love_weber_stress(const State& s) {
  Mat3 sum = Mat3::Zero();
  const ContactList& c = s.contacts;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c.overlap[k] > 0.0) sum += outer(c.force(k), contact_branch(s, k));
  return sum / s.cell.volume();
}

Mat3 kinetic_stress(const State& s) {
  Mat3 sum = Mat3::Zero();
  const Particles& p = s.particles;
  for (std::size_t k = 0; k < p.size(); ++k)
    sum += p.mass[k] * outer(p.velocity[k], p.velocity[k]);
  return sum / s.cell.volume();
}

Vec3 skew_axial(const Mat3& m) {
  return {m(1, 2) - m(2, 1), m(2, 0) - m(0, 2), m(0, 1) - m(1, 0)};
}

Vec3 torque_density(const State& s) {
  Vec3 sum = Vec3::Zero();
  for (const Vec3& t : s.particles.torque)
    sum += t;
  return sum / s.cell.volume();
}

Measures measure(const State& s) {
  Measures m;
  const Particles& p = s.particles;
  const ContactList& c = s.contacts;
  m.stress = love_weber_stress(s);
  m.mean_stress = m.stress.trace() / 3.0;
  const Mat3 dev = m.stress - m.mean_stress * Mat3::Identity();
  m.deviatoric_stress = std::sqrt(1.5 * dev.cwiseProduct(dev).sum());
  m.signed_deviatoric_stress = m.stress(2, 2) - 0.5 * (m.stress(0, 0) + m.stress(1, 1));
  m.lateral_to_axial =
      m.stress(2, 2) != 0.0 ? 0.5 * (m.stress(0, 0) + m.stress(1, 1)) / m.stress(2, 2) : 0.0;

  double solid = 0.0;
  for (double r : p.radius)
    solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  m.porosity = 1.0 - solid / s.cell.volume();

  std::vector<int> degree(p.size(), 0);
  double overlap_sum = 0.0;
  double force_sum = 0.0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.overlap[k] <= 0.0) continue;
    ++m.contacts;
    ++degree[c.i[k]];
    ++degree[c.j[k]];
    overlap_sum += c.overlap[k];
    force_sum += c.force(k).norm();
    m.fabric += outer(c.normal[k], c.normal[k]);
  }
  if (m.contacts > 0) {
    m.mean_overlap = overlap_sum / static_cast<double>(m.contacts);
    m.fabric /= static_cast<double>(m.contacts);
  }
  m.coordination =
      p.size() ? 2.0 * static_cast<double>(m.contacts) / static_cast<double>(p.size()) : 0.0;
  // Rattlers: particles with fewer than 2 contacts carry no load; drop them and their contacts
  // (one pass, as is common practice).
  long active = 0;
  long active_ends = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.overlap[k] <= 0.0) continue;
    active_ends += (degree[c.i[k]] >= 2) + (degree[c.j[k]] >= 2);
  }
  for (int d : degree)
    active += d >= 2;
  m.coordination_without_rattlers =
      active ? static_cast<double>(active_ends) / static_cast<double>(active) : 0.0;

  double net = 0.0, net_torque = 0.0, radius = 0.0;
  long free_count = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    m.kinetic_energy += 0.5 * p.mass[k] * p.velocity[k].squaredNorm() +
                        0.5 * p.inertia[k] * p.angular_velocity[k].squaredNorm();
    if (p.motion[k] == Motion::kinematic) continue;
    net += p.force[k].norm();
    net_torque += p.torque[k].norm();
    radius += p.radius[k];
    ++free_count;
  }
  const double mean_contact = m.contacts ? force_sum / static_cast<double>(m.contacts) : 0.0;
  const bool loaded = mean_contact > 0.0 && free_count > 0;
  const auto free = static_cast<double>(free_count);
  m.unbalanced_force_ratio = loaded ? (net / free) / mean_contact : 0.0;
  m.unbalanced_torque_ratio = loaded ? (net_torque / free) / (mean_contact * (radius / free)) : 0.0;
  return m;
}

bool is_balanced(const Measures& m, double tolerance) {
  return m.unbalanced_force_ratio < tolerance && m.unbalanced_torque_ratio < tolerance;
}

} // namespace granwave
