// Particle arrays: construction helpers.
#include "particles.hpp"

#include <numbers>

namespace granwave {

void Particles::add_sphere(const Vec3& x, double r, double rho) {
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  position.push_back(x);
  velocity.push_back(Vec3::Zero());
  angular_velocity.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  motion.push_back(Motion::free);
}

void Particles::resize(std::size_t n) {
  position.resize(n, Vec3::Zero());
  velocity.resize(n, Vec3::Zero());
  angular_velocity.resize(n, Vec3::Zero());
  force.resize(n, Vec3::Zero());
  torque.resize(n, Vec3::Zero());
  radius.resize(n, 0.0);
  mass.resize(n, 0.0);
  inertia.resize(n, 0.0);
  motion.resize(n, Motion::free);
}

} // namespace granwave
