// Tests of src/timestep against closed forms (SCIENCE §2, verification_formulas §5): the
// P-wave estimate min R √(ρ/E), and the stiffness-based critical step 2/ω_max of a spring pair
// (ω² = k (1/m_i + 1/m_j)), of a sphere on a held one (ω² = k/m), and Gershgorin's bound.
#include "src/integrator.hpp"
#include "src/timestep.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <numbers>

namespace granwave {
namespace {

constexpr double stiffness = 2.0e5; // k_n [N/m]

double sphere_mass(double r, double rho) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r * rho;
}

// Two spheres (radii r_i, r_j, densities ρ_i, ρ_j) overlapping by 1e-3 r_i along a generic
// direction, joined by a linear normal spring (no tangential part: rotations carry no
// stiffness, so the pair's only non-zero mode is the normal one).
State spring_pair(double ri, double rhoi, double rj, double rhoj) {
  State s;
  s.cell.h = 1.0e-2 * Mat3::Identity(); // a few cell-list bins (a 1 m cell took seconds)
  const Vec3 n = Vec3(1.0, 2.0, 2.0) / 3.0;
  s.particles.add_sphere(Vec3::Constant(5.0e-3), ri, rhoi);
  s.particles.add_sphere(Vec3::Constant(5.0e-3) + (ri + rj - 1.0e-3 * ri) * n, rj, rhoj);
  s.neighbors.skin = 0.1 * ri;
  return s;
}

Physics linear_physics() {
  Physics ph;
  ph.law = compose_contact_law(LinearNormal{stiffness}, NoTangential{}, NoRolling{}, NoTwisting{});
  return ph;
}

TEST(TimeStep, PWaveEstimateIsTheSmallestRadiusTimesSqrtDensityOverModulus) {
  Particles p;
  p.add_sphere(Vec3::Zero(), 2.0e-5, 2500.0);
  p.add_sphere(Vec3::Ones(), 3.0e-5, 1000.0); // R√ρ: 2e-5·50 = 1e-3 against 3e-5·31.6 = 9.5e-4
  const double young = 1.0e10;
  // min(2e-5 √(2500/1e10), 3e-5 √(1000/1e10)) = min(1.0e-8, 9.487e-9) s; ρ is recovered from
  // m and R (a few ulp).
  EXPECT_NEAR(p_wave_time_step(p, young), 3.0e-5 * std::sqrt(1000.0 / young), 1e-14 * 1e-8);
  EXPECT_EQ(p_wave_time_step(Particles{}, young), std::numeric_limits<double>::infinity());
}

TEST(TimeStep, StiffnessEstimateOfASpringPairIsTwoOverOmega) {
  for (const double rhoj : {2500.0, 7800.0}) { // equal and unequal masses
    State s = spring_pair(1.0e-3, 2500.0, 0.7e-3, rhoj);
    const Physics ph = linear_physics();
    prepare(s, ph);
    ASSERT_EQ(s.contacts.size(), 1u);
    const double mi = sphere_mass(1.0e-3, 2500.0), mj = sphere_mass(0.7e-3, rhoj);
    const double exact = 2.0 / std::sqrt(stiffness * (1.0 / mi + 1.0 / mj));
    // Lanczos stops when its Ritz residual is < 1e-10 of the Ritz value; the matrix has a single
    // non-zero eigenvalue, so the first step reaches it up to rounding: 1e-12 is a margin.
    EXPECT_NEAR(stiffness_time_step(s, ph.law) / exact, 1.0, 1e-12);
    // Gershgorin: ω² ≤ max_i (k/m_i + k/√(m_i m_j)) along the normal (the row sums of the
    // mass-scaled stiffness: n_a n_b summed over b is at most the sum of |n_a n_b|, here with
    // n = (1, 2, 2)/3, the largest row |n_a| Σ_b |n_b| = (2/3)(5/3) = 10/9).
    const double row = 10.0 / 9.0 * (stiffness / std::min(mi, mj) + stiffness / std::sqrt(mi * mj));
    EXPECT_NEAR(gershgorin_time_step(s, ph.law) / (2.0 / std::sqrt(row)), 1.0, 1e-12);
    EXPECT_LE(gershgorin_time_step(s, ph.law), stiffness_time_step(s, ph.law) * (1.0 + 1e-12));
  }
}

TEST(TimeStep, HeldParticleLeavesTheFreeOneOnItsSpring) {
  State s = spring_pair(1.0e-3, 2500.0, 1.0e-3, 2500.0);
  s.particles.motion[0] = Motion::kinematic;
  const Physics ph = linear_physics();
  prepare(s, ph);
  // ω² = k/m for the free sphere on a held one.
  const double exact = 2.0 / std::sqrt(stiffness / sphere_mass(1.0e-3, 2500.0));
  EXPECT_NEAR(stiffness_time_step(s, ph.law) / exact, 1.0, 1e-12);
}

TEST(TimeStep, NoTouchingContactMeansNoStiffnessLimit) {
  State s = spring_pair(1.0e-3, 2500.0, 1.0e-3, 2500.0);
  s.particles.position[1] += 2.0e-6 * Vec3(1.0, 2.0, 2.0) / 3.0; // apart by 1 µm, still listed
  const Physics ph = linear_physics();
  prepare(s, ph);
  EXPECT_EQ(stiffness_time_step(s, ph.law), std::numeric_limits<double>::infinity());
  EXPECT_EQ(gershgorin_time_step(s, ph.law), std::numeric_limits<double>::infinity());
}

// The full law (Hertz, Mindlin, rolling, twisting): the dense M^{-1/2} K M^{-1/2} of a few
// touching spheres, column by column from the contacts' generalised forces, is the reference.
Physics full_physics() {
  Physics ph;
  ph.law = compose_contact_law(HertzNormal{1.0e9}, MindlinTangential{4.0e8, 0.4},
                               ElasticPlasticRolling{2.0e-3, 0.3}, ElasticTwisting{1.0e-3});
  return ph;
}

double largest_row_sum(const Eigen::MatrixXd& d) {
  return d.cwiseAbs().rowwise().sum().maxCoeff();
}

double largest_eigenvalue(const Eigen::MatrixXd& d) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(d, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

// One contact: its block is the whole matrix, so the closed-form Gershgorin bound is the dense
// matrix's largest absolute row sum (rounding: 1e-12), free or with one sphere held (its rows
// and columns out of both); Lanczos
// gives 2/√λ_max of the dense matrix (residual 1e-10 θ: 1e-9).
TEST(TimeStep, GershgorinOfOneFullContactIsItsMatrixRowSum) {
  for (const bool held : {false, true}) {
    State s = spring_pair(1.0e-3, 2500.0, 0.7e-3, 7800.0);
    if (held) s.particles.motion[0] = Motion::kinematic;
    const Physics ph = full_physics();
    prepare(s, ph);
    ASSERT_EQ(s.contacts.size(), 1u);
    const Eigen::MatrixXd d = mass_weighted_stiffness(s, ph.law);
    EXPECT_LT((d - d.transpose()).cwiseAbs().maxCoeff(), 1e-12 * d.cwiseAbs().maxCoeff());
    EXPECT_NEAR(gershgorin_time_step(s, ph.law) / (2.0 / std::sqrt(largest_row_sum(d))), 1.0, 1e-12)
        << held;
    EXPECT_NEAR(stiffness_time_step(s, ph.law) / (2.0 / std::sqrt(largest_eigenvalue(d))), 1.0,
                1e-9)
        << held;
  }
}

// Eight spheres on the corners of a cube, twelve contacts: the per-contact sums bound the dense
// row sums (triangle inequality), which bound λ_max; and they stay within 2× of them here.
TEST(TimeStep, GershgorinOfAClusterBoundsItsMatrix) {
  State s;
  s.cell.h = 1.0e-2 * Mat3::Identity();
  const double r = 1.0e-3, spacing = 2.0 * r * (1.0 - 1.0e-3);
  for (int k = 0; k < 8; ++k)
    s.particles.add_sphere(Vec3::Constant(2.0e-3) + spacing * Vec3(k & 1, (k >> 1) & 1, k >> 2),
                           r * (1.0 + 1.0e-4 * k), 2500.0);
  s.neighbors.skin = 0.1 * r;
  const Physics ph = full_physics();
  prepare(s, ph);
  ASSERT_EQ(s.contacts.size(), 12u);
  const Eigen::MatrixXd d = mass_weighted_stiffness(s, ph.law);
  const double bound = gershgorin_time_step(s, ph.law);
  const double rows = 2.0 / std::sqrt(largest_row_sum(d));
  EXPECT_LE(bound, rows * (1.0 + 1e-12));
  EXPECT_GE(bound, 0.5 * rows);
  EXPECT_LE(rows, 2.0 / std::sqrt(largest_eigenvalue(d)) * (1.0 + 1e-12));
  EXPECT_NEAR(stiffness_time_step(s, ph.law) / (2.0 / std::sqrt(largest_eigenvalue(d))), 1.0, 1e-9);
}

} // namespace
} // namespace granwave
