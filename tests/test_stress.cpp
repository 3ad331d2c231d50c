// Tests of src/stress: the Love–Weber stress and the measures derived from it on a hand-built
// configuration (values computed by hand in the comments), and the identity "skew part of the
// Love–Weber stress = torque density" on one frictional contact evaluated by the kernel.
#include "src/integrator.hpp"
#include "src/stress.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <numbers>

namespace granwave {
namespace {

// A 1 mm cube (V = 1e-9 m³) with three spheres of radius 0.1 mm and three listed contacts whose
// forces and branch vectors are set by hand; the third one is apart and must not count.
State hand_built() {
  State s;
  s.cell.h = 1.0e-3 * Mat3::Identity();
  // Coordinates that differ by exact multiples: the branches below come out exactly.
  for (const Vec3& x :
       {Vec3(2.0e-4, 5.0e-4, 1.0e-4), Vec3(2.0e-4, 5.0e-4, 2.0e-4), Vec3(4.0e-4, 5.0e-4, 2.0e-4)})
    s.particles.add_sphere(x, 1.0e-4, 2500.0);
  s.contacts.push_back_key(0, 1, IVec3::Zero()); // d = (0, 0, 1e-4) m
  s.contacts.push_back_key(1, 2, IVec3::Zero()); // d = (2e-4, 0, 0) m
  s.contacts.push_back_key(0, 2, IVec3::Zero());
  ContactList& c = s.contacts;
  // f = F_n n + F_s [N] on j
  c.overlap[0] = 1.0e-6;
  c.normal.set(0, Vec3(0.0, 0.0, 1.0));
  c.normal_force[0] = 2.0; // f = (0, 0, 2)
  c.overlap[1] = 3.0e-6;
  c.normal.set(1, Vec3(1.0, 0.0, 0.0));
  c.normal_force[1] = 1.0;
  c.shear_force.set(1, Vec3(0.0, 0.0, 0.5)); // f = (1, 0, 0.5)
  c.overlap[2] = -1.0e-6;                    // apart: excluded although it holds a force
  c.normal.set(2, Vec3(1.0, 0.0, 0.0));
  c.normal_force[2] = 7.0;
  c.shear_force.set(2, Vec3(0.0, 7.0, 7.0));
  return s;
}

TEST(Stress, LoveWeberOnAHandBuiltConfiguration) {
  const State s = hand_built();
  const Mat3 sigma = love_weber_stress(s);
  // σ_ab = (1/V) Σ f_a d_b: contact 0 gives σ_zz = 2 · 1e-4 / 1e-9 = 2e5 Pa; contact 1 gives
  // σ_xx = 1 · 2e-4 / 1e-9 = 2e5 Pa and σ_zx = 0.5 · 2e-4 / 1e-9 = 1e5 Pa (f_z d_x).
  Mat3 expected = Mat3::Zero();
  expected(0, 0) = 2.0e5;
  expected(2, 2) = 2.0e5;
  expected(2, 0) = 1.0e5;
  // Each entry is one or two products and a division: within a few ulp of 2e5.
  EXPECT_LE((sigma - expected).cwiseAbs().maxCoeff(), 1e-15 * 2.0e5) << sigma;

  const Measures m = measure(s);
  // p = tr σ / 3 = 4e5/3 Pa; s = σ − p I has diagonal (2e5/3, −4e5/3, 2e5/3) and s_zx = 1e5, so
  // s:s = 2 (2e5/3)² + (4e5/3)² + (1e5)² = 24e10/9 + 1e10 = 11e10/3 and q = √(3/2 s:s) = √5.5e10.
  EXPECT_NEAR(m.mean_stress, 4.0e5 / 3.0, 1e-10);
  EXPECT_NEAR(m.deviatoric_stress, std::sqrt(5.5e10), 1e-9);
  // q_s = σ_zz − (σ_xx + σ_yy)/2 = 1e5 Pa; K0 = (σ_xx + σ_yy)/(2σ_zz) = 0.5.
  EXPECT_NEAR(m.signed_deviatoric_stress, 1.0e5, 1e-10);
  EXPECT_NEAR(m.lateral_to_axial, 0.5, 1e-15);
  // Two touching contacts among three spheres: Z = 2·2/3; the mean overlap (1 + 3)/2 µm.
  EXPECT_EQ(m.contacts, 2);
  EXPECT_NEAR(m.coordination, 4.0 / 3.0, 1e-15);
  EXPECT_NEAR(m.mean_overlap, 2.0e-6, 1e-21);
  // n = 1 − 3 · (4/3)π(1e-4)³ / 1e-9 = 1 − 4π·1e-3.
  EXPECT_NEAR(m.porosity, 1.0 - 4.0 * std::numbers::pi * 1.0e-3, 1e-15);
  // Fabric ⟨n ⊗ n⟩ over the two touching contacts: ½ (e_z e_z + e_x e_x).
  EXPECT_NEAR(m.fabric(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(m.fabric(2, 2), 0.5, 1e-15);
  EXPECT_NEAR(m.fabric(1, 1), 0.0, 1e-15);
}

TEST(Stress, SkewPartEqualsTheTorqueDensityOnAFrictionalContact) {
  // Two spheres pressed together and sheared and rolled against each other: the tangential
  // force F_s at the contact point gives d × f = |d| F_s × n, and the contact torques on i and j
  // sum to −(ℓ_i + ℓ_j) n × F_s with ℓ_i + ℓ_j = |d|, while the rolling and twisting moments
  // cancel between i and j: ε:σ = (1/V) Σ τ (SCIENCE §3), for a non-symmetric σ.
  State s;
  s.cell.h = 2.0e-2 * Mat3::Identity();
  const Vec3 centre = Vec3::Constant(1.0e-2);
  const Vec3 n = Vec3(2.0, -1.0, 2.0) / 3.0;
  s.particles.add_sphere(centre, 1.0e-3, 2500.0);
  s.particles.add_sphere(centre + (1.7e-3 - 1.0e-6) * n, 0.7e-3, 2500.0);
  s.particles.velocity[1] = Vec3(0.3, 0.2, -0.1);
  s.particles.angular_velocity[0] = Vec3(50.0, -20.0, 10.0);
  s.neighbors.skin = 1.0e-4;
  Physics ph;
  ph.law = compose_contact_law(LinearNormal{1.0e6}, LinearTangential{8.0e5},
                               ElasticPlasticRolling{1.0e-3, 0.4}, ElasticTwisting{1.0e-3},
                               Material{2500.0, 70.0e9, 0.2});
  ph.time_step = 1.0e-6;
  prepare(s, ph);
  for (int k = 0; k < 5; ++k)
    compute_forces(s, ph); // positions held: the history grows
  const Vec3 skew = skew_axial(love_weber_stress(s));
  const Vec3 torque = torque_density(s);
  ASSERT_GT(s.contacts.shear_force[0].norm(), 1e-3 * s.contacts.normal_force[0]);
  ASSERT_GT(skew.norm(), 0.0);
  // The same products in another order: a few ulp of |d||F|/V.
  const double scale = contact_branch(s, 0).norm() * s.contacts.force(0).norm() / s.cell.volume();
  EXPECT_LE((skew - torque).norm(), 1e-13 * scale)
      << skew.transpose() << " vs " << torque.transpose();
}

} // namespace
} // namespace granwave
