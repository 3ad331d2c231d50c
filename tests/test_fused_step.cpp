// advance_steps fuses each step's end and the next step's start into the force evaluation
// (sphere_update.hpp). It must give the bits of advance() called step by step: the same
// operations per sphere in the same order, whatever the segment lengths, the scheme, the cell's
// motion, the neighbour-list rebuilds and the thread count.
#include "src/integrator.hpp"
#include "src/neighbor_list.hpp"
#include "tests/compressed_packing.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>
#include <random>
#include <vector>

namespace granwave {
namespace {

using Case = CompressedPacking;

// The compressed packing, stepped until about half the listed pairs touch (made once: the
// variants start from it).
const Case& dense_packing() {
  static const Case dense = [] {
    Case out = compressed_packing(11);
    out.state.cell.velocity_gradient = -1e5 * Mat3::Identity();
    for (int k = 0; k < 800; ++k)
      advance(out.state, out.physics);
    return out;
  }();
  return dense;
}

// The dense packing, still compressed by the cell or in a fixed one, under the variant's model.
Case compressed(bool deforming, double damping, IntegratorScheme scheme) {
  Case out = dense_packing();
  out.physics.damping = damping;
  out.physics.scheme = scheme;
  if (deforming) {
    out.state.cell.velocity_gradient = -2e4 * Mat3::Identity();
    // Shears as well: the drift's L x then sums three non-zero terms in its first row, whose
    // order of addition the fused update must share with drift().
    out.state.cell.velocity_gradient(0, 1) = 5e3;
    out.state.cell.velocity_gradient(0, 2) = 1e4;
  } else
    out.state.cell.velocity_gradient.setZero();
  prepare(out.state, out.physics);
  out.state.thread_tuner.adaptive = false;
  return out;
}

void expect_same_bits(const State& a, const State& b) {
  EXPECT_EQ(a.particles.position, b.particles.position);
  EXPECT_EQ(a.particles.velocity, b.particles.velocity);
  EXPECT_EQ(a.particles.angular_velocity, b.particles.angular_velocity);
  EXPECT_EQ(a.particles.force, b.particles.force);
  EXPECT_EQ(a.particles.torque, b.particles.torque);
  EXPECT_EQ(a.particles.id, b.particles.id);
  const ContactList& x = a.contacts;
  const ContactList& y = b.contacts;
  EXPECT_EQ(x.i, y.i);
  EXPECT_EQ(x.j, y.j);
  EXPECT_EQ(x.normal, y.normal);
  EXPECT_EQ(x.shear_force, y.shear_force);
  EXPECT_EQ(x.rolling_moment, y.rolling_moment);
  EXPECT_EQ(x.twisting_moment, y.twisting_moment);
  EXPECT_EQ(x.overlap, y.overlap);
  EXPECT_EQ(x.normal_force, y.normal_force);
  EXPECT_EQ(a.cell.h, b.cell.h);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.boundary_work, b.boundary_work);
  EXPECT_EQ(a.neighbors.builds, b.neighbors.builds);
}

struct Variant {
  bool deforming;
  double damping;
  IntegratorScheme scheme;
  int threads;
};

class FusedStep : public ::testing::TestWithParam<Variant> {};

TEST_P(FusedStep, SameBitsAsStepByStep) {
  const Variant v = GetParam();
  const Case c = compressed(v.deforming, v.damping, v.scheme);
  ASSERT_TRUE(fused_step_applies(c.state));
  const int threads = omp_get_max_threads();
  omp_set_num_threads(v.threads);
  State stepped = c.state;
  State fused = c.state;
  // Segments of every length class: 1 (not fused), 2, odd ones across the cell-work samples
  // (every 16th step), and long ones across neighbour-list rebuilds.
  const std::vector<std::int64_t> segments = {1, 2, 37, 5, 120, 16, 250};
  std::int64_t total = 0;
  for (const std::int64_t n : segments) {
    advance_steps(fused, c.physics, n);
    for (std::int64_t k = 0; k < n; ++k)
      advance(stepped, c.physics);
    total += n;
  }
  omp_set_num_threads(threads);
  EXPECT_EQ(fused.step, c.state.step + total);
  // The comparison means something: contacts touch, and the list was rebuilt in the run.
  long touching = 0;
  for (std::size_t k = 0; k < fused.contacts.size(); ++k)
    touching += fused.contacts.overlap[k] > 0.0;
  EXPECT_GT(touching, 1000);
  if (v.deforming) {
    EXPECT_GT(fused.neighbors.builds, c.state.neighbors.builds);
  }
  expect_same_bits(stepped, fused);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, FusedStep,
    ::testing::Values(Variant{true, 0.2, IntegratorScheme::velocity_verlet, 1},
                      Variant{true, 0.2, IntegratorScheme::velocity_verlet, 2},
                      Variant{false, 0.0, IntegratorScheme::velocity_verlet, 1},
                      Variant{false, 0.0, IntegratorScheme::velocity_verlet, 2},
                      Variant{true, 0.0, IntegratorScheme::leapfrog, 1},
                      Variant{true, 0.2, IntegratorScheme::leapfrog, 2}));

// Fused one thread against fused two: in the team each thread updates its own spheres once it has
// added the contributions the other deferred to them, one thread all of them after its sweep; the
// bits must not see it.
TEST(FusedStep, SameBitsForOneAndTwoThreads) {
  const Case c = compressed(true, 0.2, IntegratorScheme::velocity_verlet);
  const int threads = omp_get_max_threads();
  State one = c.state;
  State two = c.state;
  omp_set_num_threads(1);
  advance_steps(one, c.physics, 300);
  omp_set_num_threads(2);
  advance_steps(two, c.physics, 300);
  omp_set_num_threads(threads);
  EXPECT_EQ(two.thread_tuner.steps_team - c.state.thread_tuner.steps_team, 300);
  expect_same_bits(one, two);
}

// The fused step checks the neighbour list only where its displacement bound cannot rule a
// build out (integrator.cpp, DisplacementBound); the builds must come at the steps a check at
// every step finds. Fast spheres in a fixed cell, where nothing else forces builds: each moves
// about a fiftieth of the skin per step (random directions), so builds come every few tens of
// steps and the bound's skips lie between them. Undamped and damped, one and two threads.
TEST(FusedStep, BuildsOfFastSpheresComeAtTheSameSteps) {
  for (const double damping : {0.0, 0.2})
    for (const int team : {1, 2}) {
      Case c = compressed(false, damping, IntegratorScheme::velocity_verlet);
      std::mt19937_64 engine(7);
      std::normal_distribution<double> normal;
      const double speed = c.state.neighbors.skin / (50.0 * c.physics.time_step); // [m/s]
      for (std::size_t k = 0; k < c.state.particles.size(); ++k)
        c.state.particles.velocity[k] =
            speed * Vec3(normal(engine), normal(engine), normal(engine)).normalized();
      const int threads = omp_get_max_threads();
      omp_set_num_threads(team);
      State stepped = c.state;
      State fused = c.state;
      for (const std::int64_t n : {150, 7, 143}) {
        advance_steps(fused, c.physics, n);
        for (std::int64_t k = 0; k < n; ++k)
          advance(stepped, c.physics);
      }
      omp_set_num_threads(threads);
      // At most every 25 steps for a sphere moving straight at that speed: at least 4 in 300.
      EXPECT_GE(fused.neighbors.builds - c.state.neighbors.builds, 4);
      expect_same_bits(stepped, fused);
    }
}

// Kinematic particles make the drift add up their work: such a state takes the step-by-step
// path (and still the same bits).
TEST(FusedStep, KinematicParticlesTakeTheStepByStepPath) {
  Case c = compressed(true, 0.2, IntegratorScheme::velocity_verlet);
  c.state.particles.motion[17] = Motion::kinematic;
  c.state.particles.velocity[17] = Vec3(1e-3, 0.0, 0.0);
  EXPECT_FALSE(fused_step_applies(c.state));
  State stepped = c.state;
  State fused = c.state;
  advance_steps(fused, c.physics, 50);
  for (int k = 0; k < 50; ++k)
    advance(stepped, c.physics);
  expect_same_bits(stepped, fused);
  EXPECT_NE(fused.boundary_work, c.state.boundary_work);
}

// A fixed (bonded) list, given in an order that is neither by i nor by j: the fused step updates
// the spheres after the sweep, so it needs no order, and gives the step-by-step bits.
TEST(FusedStep, FixedListInAnyOrder) {
  constexpr int count = 40;
  constexpr double radius = 1e-3; // R [m]
  State s;
  s.cell.h = 100.0 * radius * Mat3::Identity();
  for (int k = 0; k < count; ++k) {
    s.particles.add_sphere(Vec3((2 * k + 1) * radius, 50.0 * radius, 50.0 * radius), radius,
                           2500.0);
    // Transverse and axial velocities of a few mm/s, varying along the chain [m/s].
    s.particles.velocity[k] = 1e-3 * Vec3(std::sin(k), std::cos(3.0 * k), std::sin(7.0 * k));
  }
  // Chain links (k, k+1) listed from the far end back, every other one first.
  for (int parity = 0; parity < 2; ++parity)
    for (int k = count - 2 - parity; k >= 0; k -= 2)
      s.contacts.push_back_key(k, k + 1, IVec3::Zero());
  s.neighbors.fixed = true;
  rebuild_gather_index(s.neighbors, s.particles.size(), s.contacts);
  Physics physics;
  physics.law = ContactLaw<LinearNormal, LinearTangential, NoRolling, NoTwisting>{
      {1e6}, {5e5}, {}, {}}; // k_n, k_t [N/m]
  physics.time_step = 2e-6;  // [s]: ωΔt ≈ 0.9 for ω = √(2k_n/m), below Verlet's limit 2
  physics.damping = 0.2;
  prepare(s, physics);
  s.thread_tuner.adaptive = false;
  ASSERT_TRUE(fused_step_applies(s));
  State stepped = s;
  State fused = s;
  for (const std::int64_t n : {3, 40, 157}) {
    advance_steps(fused, physics, n);
    for (std::int64_t k = 0; k < n; ++k)
      advance(stepped, physics);
  }
  // The comparison means something: the chain moved (about 1e-7 m in 4e-4 s at mm/s) and its
  // springs carry force.
  EXPECT_GT((fused.particles.position[5] - s.particles.position[5]).norm(), 1e-5 * radius);
  EXPECT_NE(fused.contacts.normal_force[7], 0.0);
  expect_same_bits(stepped, fused);
}

} // namespace
} // namespace granwave
