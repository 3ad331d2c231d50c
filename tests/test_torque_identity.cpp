// Whole-packing invariants of the force loop (SCIENCE §3): the skew part of the Love–Weber
// stress equals the torque density, a lattice-vector shift of particles changes no force, and
// the trajectory is bit-identical for 1 and 2 OpenMP threads.
#include "src/integrator.hpp"
#include "src/stress.hpp"
#include "src/timestep.hpp"
#include "verification/collision_checks.hpp"
#include "verification/references.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>
#include <vector>

namespace granwave {
namespace {

namespace ref = verification;

// A frictional FCC packing (32 spheres) with rolling and twisting springs, random velocities
// and spins, Δt = 0.1 × the stiffness-based critical value.
struct FrictionalPacking {
  State state;
  Physics physics;
};

FrictionalPacking frictional_packing() {
  ref::PackingSpec spec;
  spec.overlap = 1.0e-2; // δ ≈ 1e-5 m: lattice-shift rounding stays ≲ 2e-13 of the forces
  spec.speed = 0.5;      // [m/s]
  spec.spin = 500.0;     // Rω ≈ 0.5 m/s
  spec.seed = 77;
  FrictionalPacking f;
  f.state = ref::make_fcc_packing(spec);
  const double e = 70.0e9, nu = 0.2;
  const double g = ref::shear_modulus(e, nu);
  f.physics.law = compose_contact_law(
      HertzNormal{ref::effective_young_modulus(e, nu, e, nu)},
      MindlinTangential{ref::effective_shear_modulus(g, nu, g, nu), std::tan(0.36)},
      ElasticPlasticRolling{0.1, 0.4}, ElasticTwisting{0.1});
  prepare(f.state, f.physics);
  f.physics.time_step = 0.1 * stiffness_time_step(f.state, f.physics.law);
  prepare(f.state, f.physics);
  return f;
}

double max_contact_force(const State& s) {
  double m = 0.0;
  for (std::size_t c = 0; c < s.contacts.size(); ++c)
    m = std::max(m, s.contacts.force(c).norm());
  return m;
}

double max_contact_torque(const State& s) {
  double m = 0.0;
  for (std::size_t c = 0; c < s.contacts.size(); ++c)
    m = std::max({m, contact_torque_i(s, c).norm(), contact_torque_j(s, c).norm()});
  return m;
}

TEST(TorqueIdentity, SkewLoveWeberStressEqualsTorqueDensity) {
  FrictionalPacking f = frictional_packing();
  for (int k = 0; k < 100; ++k)
    advance(f.state, f.physics);
  const State& s = f.state;
  const Vec3 skew = skew_axial(love_weber_stress(s));
  const Vec3 torque = torque_density(s);
  // Scale: (1/V) Σ_c |f_c × d_c|, the size of the terms that cancel in the sum.
  double scale = 0.0;
  for (std::size_t c = 0; c < s.contacts.size(); ++c) {
    if (s.contacts.overlap[c] <= 0.0) continue;
    scale += s.contacts.force(c).cross(contact_branch(s, c)).norm();
  }
  scale /= s.cell.volume();
  ASSERT_GT(scale, 0.0);
  // Per contact τ_i + τ_j = −(R_i + R_j − δ) n × F_s and f × d = −|d| n × F_s agree to
  // rounding (|d| vs R_i + R_j − δ); summed over ~200 contacts: ≲ 1e-13 of the scale.
  EXPECT_LE((skew - torque).norm(), 1e-10 * scale)
      << "skew " << skew.transpose() << " torque " << torque.transpose();
  // The identity is not vacuous: the torque density is far above rounding.
  EXPECT_GT(torque.norm(), 1e-6 * scale);
}

TEST(TorqueIdentity, LatticeShiftOfAllParticlesChangesNoForce) {
  FrictionalPacking f = frictional_packing();
  for (int k = 0; k < 100; ++k)
    advance(f.state, f.physics);
  State a = f.state;
  State b = f.state;
  const Vec3 shift = b.cell.h * Vec3(1.0, 0.0, 0.0);
  for (Vec3& x : b.particles.position)
    x += shift;
  compute_forces(a, f.physics);
  compute_forces(b, f.physics);
  // x + L rounds to ulp(1e-2 m) ≈ 2e-18 m, against δ ≥ 5e-6 m: ≲ 1e-12 relative per contact
  // force (F ∝ δ^{3/2}); measured against the largest contact force and torque.
  const double force_scale = max_contact_force(a);
  const double torque_scale = max_contact_torque(a);
  for (std::size_t k = 0; k < a.particles.size(); ++k) {
    EXPECT_LE((b.particles.force[k] - a.particles.force[k]).norm(), 1e-12 * force_scale) << k;
    EXPECT_LE((b.particles.torque[k] - a.particles.torque[k]).norm(), 1e-12 * torque_scale) << k;
  }
}

TEST(TorqueIdentity, LatticeShiftOfSomeParticlesKeepsHistoryThroughRebuild) {
  FrictionalPacking f = frictional_packing();
  for (int k = 0; k < 100; ++k)
    advance(f.state, f.physics);
  State a = f.state;
  State b = f.state;
  // Every third particle jumps by a different lattice vector e, and the keys of its contacts
  // follow (d = x_j + h·shift − x_i unchanged: shift −= e where it is j, += e where it is i).
  // That state is the same configuration; the rebuild wraps the particles back and must remap
  // the keys (i, j, shift) so that every contact keeps its history.
  const IVec3 jumps[3] = {IVec3(1, 0, 0), IVec3(-1, 2, 0), IVec3(0, -1, 1)};
  std::vector<IVec3> jump(b.particles.size(), IVec3::Zero());
  for (std::size_t k = 0; k < b.particles.size(); k += 3) {
    jump[k] = jumps[(k / 3) % 3];
    b.particles.position[k] += b.cell.image_offset(jump[k]);
  }
  for (std::size_t c = 0; c < b.contacts.size(); ++c)
    b.contacts.shift[c] = narrow_shift(b.contacts.shift[c].cast<int>() + jump[b.contacts.i[c]] -
                                       jump[b.contacts.j[c]]);
  rebuild(a.neighbors, a.particles, a.cell, a.contacts);
  rebuild(b.neighbors, b.particles, b.cell, b.contacts);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  compute_forces(a, f.physics);
  compute_forces(b, f.physics);
  const double force_scale = max_contact_force(a);
  const double torque_scale = max_contact_torque(a);
  // Same rounding argument as above (positions differ by an ulp after the wrap).
  for (std::size_t k = 0; k < a.particles.size(); ++k) {
    EXPECT_LE((b.particles.position[k] - a.particles.position[k]).norm(), 1e-15) << k;
    EXPECT_LE((b.particles.force[k] - a.particles.force[k]).norm(), 1e-12 * force_scale) << k;
    EXPECT_LE((b.particles.torque[k] - a.particles.torque[k]).norm(), 1e-12 * torque_scale) << k;
  }
  for (std::size_t c = 0; c < a.contacts.size(); ++c)
    EXPECT_LE((b.contacts.shear_force[c] - a.contacts.shear_force[c]).norm(), 1e-12 * force_scale);
}

TEST(TorqueIdentity, BitIdenticalForOneAndTwoThreads) {
  const FrictionalPacking f = frictional_packing();
  const int threads = omp_get_max_threads();
  State one = f.state;
  State two = f.state;
  one.thread_tuner.adaptive = false; // every step on the requested count
  two.thread_tuner.adaptive = false;
  omp_set_num_threads(1);
  for (int k = 0; k < 200; ++k)
    advance(one, f.physics);
  omp_set_num_threads(2);
  for (int k = 0; k < 200; ++k)
    advance(two, f.physics);
  omp_set_num_threads(threads);
  // Per-contact forces go to their own slot and are gathered per particle in a fixed order:
  // no reduction depends on the thread count, so every bit must agree.
  const Particles& p = one.particles;
  const Particles& q = two.particles;
  ASSERT_EQ(p.size(), q.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_EQ(p.position[k], q.position[k]) << k;
    EXPECT_EQ(p.velocity[k], q.velocity[k]) << k;
    EXPECT_EQ(p.angular_velocity[k], q.angular_velocity[k]) << k;
    EXPECT_EQ(p.force[k], q.force[k]) << k;
    EXPECT_EQ(p.torque[k], q.torque[k]) << k;
  }
  ASSERT_EQ(one.contacts.size(), two.contacts.size());
  for (std::size_t c = 0; c < one.contacts.size(); ++c) {
    EXPECT_EQ(one.contacts.shear_force[c], two.contacts.shear_force[c]) << c;
    EXPECT_EQ(one.contacts.rolling_moment[c], two.contacts.rolling_moment[c]) << c;
    EXPECT_EQ(one.contacts.twisting_moment[c], two.contacts.twisting_moment[c]) << c;
  }
  EXPECT_EQ(one.boundary_work, two.boundary_work);
}

} // namespace
} // namespace granwave
