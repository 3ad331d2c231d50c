// Particle records and arrays: construction and reordering.
#include "particles.hpp"

#include <numbers>
#include <utility>

namespace granwave {

void Particles::add_sphere(const Vec3& x, double r, double rho) {
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  spheres.push_back({x, r, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
  motion.push_back(Motion::free);
  id.push_back(static_cast<std::int32_t>(id.size()));
}

void Particles::resize(std::size_t n) {
  spheres.resize(n, {Vec3::Zero(), 0.0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
  mass.resize(n, 0.0);
  inertia.resize(n, 0.0);
  motion.resize(n, Motion::free);
  const std::size_t old = id.size();
  id.resize(n);
  for (std::size_t k = old; k < n; ++k)
    id[k] = static_cast<std::int32_t>(k);
}

namespace {

template <class T> void permute_array(std::vector<T>& a, const std::vector<std::int32_t>& from) {
  std::vector<T> out(a.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    out[k] = a[static_cast<std::size_t>(from[k])];
  a = std::move(out);
}

} // namespace

void Particles::permute(const std::vector<std::int32_t>& new_to_old) {
  permute_array(spheres, new_to_old);
  permute_array(mass, new_to_old);
  permute_array(inertia, new_to_old);
  permute_array(motion, new_to_old);
  permute_array(id, new_to_old);
}

} // namespace granwave
