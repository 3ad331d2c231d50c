// Rigid planar walls (src/walls.hpp): the rigid-partner law of physics_of, the sphere–wall
// force against Hertz with R* = R, the history reset, the energy and the checkpoint refusal.
#include "src/build_state.hpp"
#include "src/checkpoint.hpp"
#include "src/forces.hpp"
#include "src/integrator.hpp"
#include "verification/references.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <stdexcept>

namespace granwave {
namespace {

namespace ref = verification;
constexpr double inf = std::numeric_limits<double>::infinity();

Scene glass_scene() {
  Scene s;
  s.material = Material{2500.0, 70.0e9, 0.2};
  s.normal = HertzNormal{};
  s.tangential = MindlinTangential{.friction_angle = 0.5};
  return s;
}

// A rigid partner: 1/E* = (1 − ν²)/E and 1/G* = (2 − ν)/G (verification_formulas §0 table).
TEST(Walls, PhysicsOfGivesTheRigidPartnerLaw) {
  const Scene scene = glass_scene();
  const Physics ph = physics_of(scene);
  using Law = ContactLaw<HertzNormal, MindlinTangential, NoRolling, NoTwisting>;
  const Law& wall = std::get<Law>(ph.wall_law);
  const Law& pair = std::get<Law>(ph.law);
  const double e = scene.material.young_modulus, nu = scene.material.poisson_ratio;
  const double g = ref::shear_modulus(e, nu);
  EXPECT_NEAR(wall.normal.effective_modulus / ref::effective_young_modulus(e, nu, inf, 0.0), 1.0,
              1e-15);
  EXPECT_NEAR(wall.tangential.effective_shear_modulus /
                  ref::effective_shear_modulus(g, nu, inf, 0.0),
              1.0, 1e-15);
  EXPECT_NEAR(pair.normal.effective_modulus / ref::effective_young_modulus(e, nu, e, nu), 1.0,
              1e-15);
  EXPECT_EQ(wall.tangential.friction_coefficient, pair.tangential.friction_coefficient);
}

// A sphere pressed into a wall by δ: F_n = (4/3)E*√R δ^{3/2} along the wall normal, U its
// Hertz energy, no torque; apart, the contact is reset and exerts nothing.
TEST(Walls, HertzForceWithTheSphereRadius) {
  const Scene scene = glass_scene();
  const Physics ph = physics_of(scene);
  const double radius = 1e-3, overlap = 1e-6;
  State s;
  s.cell.h = 0.1 * Mat3::Identity();
  const Vec3 normal = Vec3(0.6, 0.0, 0.8); // unit
  const Vec3 point = Vec3::Constant(0.05);
  s.particles.add_sphere(point + (radius - overlap) * normal, radius, 2500.0);
  s.neighbors.skin = 1e-4;
  s.walls.push_back(Wall{point, normal, Vec3::Zero()});
  prepare(s, ph);
  const double e_star = ref::effective_young_modulus(70.0e9, 0.2, inf, 0.0);
  const double f = ref::hertz_normal_force(e_star, radius, overlap);
  // Closed forms in another order, rounding of box-scale positions in δ (~1e-16 × 0.05/1e-6
  // ≈ 5e-12 relative, × 3/2 in F): 1e-10.
  EXPECT_NEAR((s.particles.force[0] - f * normal).norm(), 0.0, 1e-10 * f);
  EXPECT_NEAR(s.particles.torque[0].norm(), 0.0, 1e-10 * f * radius);
  EXPECT_NEAR(energy(s, ph).potential / ref::hertz_potential_energy(e_star, radius, overlap), 1.0,
              1e-9);
  s.particles.position[0] += 2.0 * overlap * normal;
  compute_forces(s, ph);
  EXPECT_EQ(s.particles.force[0], Vec3::Zero());
  EXPECT_EQ(s.wall_contacts.shear_force[0], Vec3::Zero());
  EXPECT_EQ(energy(s, ph).potential, 0.0);
}

// A moving wall: it is translated by its velocity, and a sphere sliding on it feels friction
// along the relative velocity.
TEST(Walls, MovingWallDragsTheSphere) {
  const Scene scene = glass_scene();
  Physics ph = physics_of(scene);
  const double radius = 1e-3;
  State s;
  s.cell.h = 0.1 * Mat3::Identity();
  s.particles.add_sphere(Vec3(0.05, 0.05, 0.05 + radius - 1e-6), radius, 2500.0);
  s.neighbors.skin = 1e-4;
  s.walls.push_back(Wall{Vec3::Constant(0.05), Vec3::UnitZ(), Vec3(1e-3, 0.0, 0.0)});
  ph.time_step = 1e-8;
  prepare(s, ph);
  for (int k = 0; k < 10; ++k)
    advance(s, ph);
  EXPECT_NEAR(s.walls[0].point.x(), 0.05 + 10 * 1e-8 * 1e-3, 1e-15);
  EXPECT_GT(s.particles.force[0].x(), 0.0); // dragged along +x
  // Friction +x at the contact point −R ẑ: torque (−R ẑ) × (F x̂) = −RF ŷ.
  EXPECT_LT(s.particles.torque[0].y(), 0.0);
}

TEST(Walls, CheckpointRefusesAStateWithWalls) {
  State s;
  s.walls.push_back(Wall{});
  EXPECT_THROW(write_checkpoint("/tmp/never_written.h5", s, CheckpointMeta{}),
               std::invalid_argument);
}

} // namespace
} // namespace granwave
