// Restart from an HDF5 checkpoint continues bit-identically.
#include "src/checkpoint.hpp"
#include "src/integrator.hpp"

#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>
#include <random>

namespace granwave {
namespace {

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

template <class T, T SphereRecord::*Member>
bool same_bits(const SphereField<T, Member>& a, const SphereField<T, Member>& b) {
  return same_bits(a.to_vector(), b.to_vector());
}

bool same_bits(const Vec3Array& a, const Vec3Array& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

TEST(Restart, ContinuesBitIdentically) {
  State s;
  const double box = 6.0e-4;
  s.cell.h = box * Mat3::Identity();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 150; ++k)
    s.particles.add_sphere(box * Vec3(u(rng), u(rng), u(rng)), 30e-6 + 10e-6 * u(rng), 2500.0);
  for (auto& v : s.particles.velocity)
    v = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
  s.neighbors.skin = 4e-6;
  const double e = 70e9, nu = 0.2, g = e / (2 * (1 + nu));
  Physics ph;
  ph.law = compose_contact_law(HertzNormal{e / (2 * (1 - nu * nu))},
                               MindlinTangential{g / (2 * (2 - nu)), 0.4},
                               ElasticPlasticRolling{5e-6, 0.4}, ElasticTwisting{5e-6});
  ph.damping = 0.2;
  ph.time_step = 2e-9;
  s.cell.velocity_gradient = -1e3 * Mat3::Identity(); // compress so contacts form and persist
  prepare(s, ph);
  for (int k = 0; k < 300; ++k)
    advance(s, ph);

  const auto file = std::filesystem::temp_directory_path() / "granwave_restart_test.h5";
  write_checkpoint(file, s, {"restart_test", "", "", "test", ""});
  State r = read_checkpoint(file);
  std::filesystem::remove(file);
  for (int k = 0; k < 300; ++k) {
    advance(s, ph);
    advance(r, ph);
  }
  ASSERT_GT(s.contacts.size(), 0u);
  EXPECT_TRUE(same_bits(s.particles.position, r.particles.position));
  EXPECT_TRUE(same_bits(s.particles.velocity, r.particles.velocity));
  EXPECT_TRUE(same_bits(s.particles.angular_velocity, r.particles.angular_velocity));
  EXPECT_TRUE(same_bits(s.contacts.shear_force, r.contacts.shear_force));
  EXPECT_TRUE(same_bits(s.contacts.rolling_moment, r.contacts.rolling_moment));
  EXPECT_EQ(s.cell.h, r.cell.h);
  EXPECT_EQ(s.neighbors.builds, r.neighbors.builds);
}

} // namespace
} // namespace granwave
