// Tests of src/integrator: one step of each scheme on a pair of spheres joined by a linear
// spring, against the scheme's update written out by hand (SCIENCE §2: velocity Verlet and
// leapfrog, Cundall local damping F ← F − λ sign(v)|F|), and the counters of a step.
#include "src/integrator.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <numbers>

namespace granwave {
namespace {

constexpr double radius = 1.0e-3;    // R [m]
constexpr double density = 2500.0;   // ρ [kg/m³]
constexpr double stiffness = 1.0e5;  // k_n [N/m]
constexpr double overlap = 1.0e-6;   // δ₀ [m]
constexpr double time_step = 1.0e-6; // Δt [s]; ω Δt = √(2k/m) Δt ≈ 4.4e-3
const double mass = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density; // m [kg]

// Spheres i (left) and j (right) at rest along x, overlapping by δ₀: the spring pushes j by
// +F = k δ₀ and i by −F.
State pair() {
  State s;
  s.cell.h = 1.0e-1 * Mat3::Identity();
  const Vec3 left(5.0e-2, 5.0e-2, 5.0e-2);
  s.particles.add_sphere(left, radius, density);
  s.particles.add_sphere(left + Vec3(2.0 * radius - overlap, 0.0, 0.0), radius, density);
  s.neighbors.skin = 1.0e-4;
  return s;
}

Physics physics(IntegratorScheme scheme, double damping) {
  Physics ph;
  ph.law = compose_contact_law(LinearNormal{stiffness}, NoTangential{}, NoRolling{}, NoTwisting{});
  ph.time_step = time_step;
  ph.damping = damping;
  ph.scheme = scheme;
  return ph;
}

// Each hand value is a handful of operations on the same inputs: a few ulp, taken as 1e-14 of
// the value's scale (for positions the 5 cm coordinate: 1e-14 of it is 5e-16 m, 4e-4 of the
// 1.3e-12 m step, and any scheme error is O(1) of the step).
void expect_close(double value, double expected, double scale) {
  EXPECT_NEAR(value, expected, 1e-14 * scale);
}

// The overlap after the step comes from positions rounded at their 5 cm scale: an error of a
// few ulp(|x|) in δ, i.e. k · 4 ε |x| in the force (≈ 4e-12 of it at δ = 1 µm).
double force_tolerance(double x) {
  return stiffness * 4.0 * 2.2e-16 * x;
}

// The kick and the fused update address a sphere's fields as doubles at record_doubles·k plus
// an offset (particles.hpp): the offsets must be where the record's members lie, and a
// particle's fields must be the ones its field views show.
TEST(Integrator, RecordOffsetsAreTheMembers) {
  Particles p;
  p.add_sphere(Vec3(1, 2, 3), 0.5, 1000.0);
  p.add_sphere(Vec3(4, 5, 6), 0.25, 1000.0);
  p.velocity[1] = Vec3(7, 8, 9);
  p.angular_velocity[1] = Vec3(10, 11, 12);
  p.force[1] = Vec3(13, 14, 15);
  p.torque[1] = Vec3(16, 17, 18);
  const double* s = p.sphere_doubles() + record_doubles;
  EXPECT_EQ(Vec3(s[position_at], s[position_at + 1], s[position_at + 2]), Vec3(4, 5, 6));
  EXPECT_EQ(s[radius_at], 0.25);
  EXPECT_EQ(Vec3(s[velocity_at], s[velocity_at + 1], s[velocity_at + 2]), Vec3(7, 8, 9));
  EXPECT_EQ(Vec3(s[angular_velocity_at], s[angular_velocity_at + 1], s[angular_velocity_at + 2]),
            Vec3(10, 11, 12));
  EXPECT_EQ(Vec3(s[force_at], s[force_at + 1], s[force_at + 2]), Vec3(13, 14, 15));
  EXPECT_EQ(Vec3(s[torque_at], s[torque_at + 1], s[torque_at + 2]), Vec3(16, 17, 18));
  EXPECT_EQ(record_doubles * sizeof(double), sizeof(SphereRecord));
}

TEST(Integrator, VelocityVerletStepMatchesTheHandUpdate) {
  for (const double lambda : {0.0, 0.3}) {
    State s = pair();
    const Physics ph = physics(IntegratorScheme::velocity_verlet, lambda);
    prepare(s, ph);
    const double x0 = s.particles.position[1].x();
    const double xi0 = s.particles.position[0].x();
    const double delta0 = s.contacts.overlap[0]; // the realised δ₀
    const double f0 = stiffness * delta0;
    // Half kick at v = 0: sign(0) = 0, no damping. Drift: each sphere moves Δt v_half, so the
    // overlap shrinks by 2 Δt v_half. Second half kick with the new force, damped against v > 0
    // (for j; i mirrors it): F ← F (1 − λ).
    const double v_half = 0.5 * time_step * f0 / mass;
    const double x1 = x0 + time_step * v_half;
    const double f1 = stiffness * (delta0 - 2.0 * time_step * v_half);
    const double v1 = v_half + 0.5 * time_step * (1.0 - lambda) * f1 / mass;
    const double v_tolerance = 1e-14 * v1 + 0.5 * time_step * force_tolerance(x0) / mass;
    advance(s, ph);
    const Particles& p = s.particles;
    expect_close(p.position[1].x(), x1, x0);
    expect_close(p.position[0].x(), xi0 - time_step * v_half, x0);
    EXPECT_NEAR(p.force[1].x(), f1, force_tolerance(x0));
    EXPECT_NEAR(p.velocity[1].x(), v1, v_tolerance);
    EXPECT_NEAR(p.velocity[0].x(), -v1, v_tolerance);
    EXPECT_EQ(p.velocity[1].y(), 0.0);
    EXPECT_EQ(p.angular_velocity[1], Vec3::Zero());
    EXPECT_EQ(s.step, 1);
    EXPECT_EQ(s.time, time_step);
  }
}

TEST(Integrator, LeapfrogStepMatchesTheHandUpdate) {
  for (const double lambda : {0.0, 0.3}) {
    State s = pair();
    const Physics ph = physics(IntegratorScheme::leapfrog, lambda);
    prepare(s, ph);
    const double x0 = s.particles.position[1].x();
    const double f0 = stiffness * s.contacts.overlap[0]; // at the realised δ₀
    // Whole kick at v = 0 (sign 0: undamped), drift with the new velocity, forces at the end.
    const double v1 = time_step * f0 / mass;
    const double x1 = x0 + time_step * v1;
    const double f1 = stiffness * (s.contacts.overlap[0] - 2.0 * time_step * v1);
    advance(s, ph);
    expect_close(s.particles.velocity[1].x(), v1, v1);
    expect_close(s.particles.position[1].x(), x1, x0);
    EXPECT_NEAR(s.particles.force[1].x(), f1, force_tolerance(x0));
    // The second step is damped against the motion: v2 = v1 + Δt (1 − λ) F1 / m.
    advance(s, ph);
    EXPECT_NEAR(s.particles.velocity[1].x(), v1 + time_step * (1.0 - lambda) * f1 / mass,
                1e-14 * v1 + time_step * force_tolerance(x0) / mass);
  }
}

TEST(Integrator, KinematicParticlesKeepTheirPrescribedVelocity) {
  State s = pair();
  s.particles.motion[0] = Motion::kinematic;
  s.particles.velocity[0] = Vec3(-0.01, 0.0, 0.0); // pulled away at 1 cm/s
  const Physics ph = physics(IntegratorScheme::velocity_verlet, 0.0);
  prepare(s, ph);
  const double x0 = s.particles.position[0].x();
  advance(s, ph);
  EXPECT_EQ(s.particles.velocity[0], Vec3(-0.01, 0.0, 0.0));
  expect_close(s.particles.position[0].x(), x0 - 0.01 * time_step, x0);
}

} // namespace
} // namespace granwave
