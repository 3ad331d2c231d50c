// The vectorised contact kernel against a plain scalar reference written here from the
// formulas (SCIENCE §1: Hertz or linear normal, Mindlin or linear tangential with the Coulomb
// cap, elastic–plastic rolling, elastic twisting; history rotated with the contact frame), on
// a dense random packing with random velocities, spins and history, for every composition of
// every test instance of the parts (tests/contact_part_references.hpp, which holds the
// reference formula of each part), under both shear kinematics (src/physics.hpp).
#include "src/integrator.hpp"
#include "src/packing.hpp"
#include "tests/contact_part_references.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <iterator>
#include <limits>
#include <random>

namespace granwave {
namespace {

class KernelReference : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    GeneratePacking g;
    g.count = 400;
    g.diameter.distribution = "uniform";
    g.diameter.min = 40e-6;
    g.diameter.max = 80e-6;
    g.solid_fraction = 0.45;
    const Packing packing = generate_loose_packing(g, 11);
    // Shrink the cell so that about half of the candidate pairs overlap (up to a few % of R).
    state_ = new State;
    state_->cell = packing.cell;
    state_->cell.h *= 0.82;
    for (std::size_t k = 0; k < packing.radius.size(); ++k)
      state_->particles.add_sphere(0.82 * packing.position[k], packing.radius[k], 2500.0);
    state_->neighbors.skin = 8e-6;
    rebuild(state_->neighbors, state_->particles, state_->cell, state_->contacts);
    std::mt19937_64 random(3);
    std::normal_distribution<double> gauss;
    const auto vec = [&](double scale) {
      return Vec3(scale * Vec3(gauss(random), gauss(random), gauss(random)));
    };
    Particles& p = state_->particles;
    for (std::size_t k = 0; k < p.size(); ++k) {
      p.velocity[k] = vec(0.05);
      p.angular_velocity[k] = vec(2e3);
    }
    state_->cell.velocity_gradient = vec(1e2) * vec(1.0).transpose();
    // History: a previous normal tilted from the present one, stored force and moments in its
    // tangent plane, of magnitudes that put some contacts beyond their caps.
    ContactList& c = state_->contacts;
    for (std::size_t k = 0; k < c.size(); ++k) {
      const Vec3 d =
          p.position[c.j[k]] + state_->cell.h * c.shift[k].cast<double>() - p.position[c.i[k]];
      const Vec3 n_old = (d.normalized() + vec(0.02)).normalized();
      const auto tangent = [&](const Vec3& v) { return Vec3(v - v.dot(n_old) * n_old); };
      c.normal.set(k, n_old);
      c.shear_force.set(k, tangent(vec(0.3)));
      c.rolling_moment.set(k, tangent(vec(3e-6)));
      c.twisting_moment[k] = 3e-6 * gauss(random);
    }
  }
  static void TearDownTestSuite() { delete state_; }
  static State* state_;
};
State* KernelReference::state_ = nullptr;

TEST_F(KernelReference, AllLawsMatchTheScalarReferenceToRoundOff) {
  const auto normals = test::slot_instances<NormalPart>(NormalParts{});
  const auto tangentials = test::slot_instances<TangentialPart>(TangentialParts{});
  const auto rollings = test::slot_instances<RollingPart>(RollingParts{});
  const auto twistings = test::slot_instances<TwistingPart>(TwistingParts{});
  const auto dampings = test::slot_instances<DampingPart>(DampingParts{});
  const std::size_t laws =
      normals.size() * tangentials.size() * rollings.size() * twistings.size() * dampings.size();
  const double dt = 2e-8;
  int touching = 0, capped_shear = 0;
  double worst = 0.0;
  const ShearKinematics kinematics[] = {ShearKinematics::contact_point,
                                        ShearKinematics::ratcheting_free};
  for (const ShearKinematics kinematic : kinematics)
    for (const auto& normal : normals)
      for (const auto& tangential : tangentials)
        for (const auto& rolling : rollings)
          for (const auto& twisting : twistings)
            for (const auto& damping : dampings) {
              State s = *state_;
              Physics ph;
              ph.law = compose_contact_law(normal, tangential, rolling, twisting, damping);
              ph.time_step = dt;
              ph.shear_kinematics = kinematic;
              compute_forces(s, ph);
              const ContactElastic elastic = contact_elastic(s, ph.law);
              for (std::size_t k = 0; k < s.contacts.size(); ++k) {
                const test::ContactReference r = test::reference_contact(
                    *state_, k, normal, tangential, rolling, twisting, damping, dt, kinematic);
                const ContactList& c = s.contacts;
                // Round-off bound: both paths evaluate the same formulas in a different order
                // (pow vs products, Eigen vs scalar reductions) over ~100 operations, each with
                // relative error ≤ ε/2; 1e-12 of each quantity's own scale is far above that
                // accumulation (~1e-14) and far below any modelling difference (≥ 1e-6).
                // With damping F_n may be small or negative: the elastic k_n δ sets the scale too.
                const double f_scale =
                    std::max({std::abs(r.normal_force), r.normal_stiffness * r.overlap, 1e-30});
                const double m_scale =
                    f_scale * (s.particles.radius[c.i[k]] + s.particles.radius[c.j[k]]);
                const auto close = [&](const Vec3& a, const Vec3& b, double scale) {
                  const double err = (a - b).lpNorm<Eigen::Infinity>() / scale;
                  worst = std::max(worst, err);
                  return err <= 1e-12;
                };
                // |d| may differ in its last bit (Eigen's norm may sum the squares in another
                // order); a pair within that of touching is classified either way, so skip it.
                const double reach = s.particles.radius[c.i[k]] + s.particles.radius[c.j[k]];
                EXPECT_NEAR(c.overlap[k], r.overlap, 1e-14 * reach) << k;
                if (std::abs(r.overlap) < 1e-14 * reach) continue;
                if (r.overlap <= 0.0) {
                  EXPECT_EQ(c.force(k), Vec3::Zero());
                  EXPECT_EQ(c.shear_force[k], Vec3::Zero());
                  EXPECT_EQ(c.normal[k], Vec3::Zero());
                  EXPECT_EQ(elastic.potential_energy[k], 0.0);
                  continue;
                }
                ++touching;
                if (!std::holds_alternative<NoTangential>(tangential) &&
                    r.shear_force.norm() < (*state_).contacts.shear_force[k].norm() * 0.999)
                  ++capped_shear;
                EXPECT_TRUE(close(c.force(k), r.force, f_scale)) << k;
                EXPECT_TRUE(close(c.shear_force[k], r.shear_force, f_scale)) << k;
                EXPECT_TRUE(close(contact_torque_i(s, k), r.torque_i, m_scale)) << k;
                EXPECT_TRUE(close(contact_torque_j(s, k), r.torque_j, m_scale)) << k;
                EXPECT_TRUE(close(c.rolling_moment[k], r.rolling_moment, m_scale)) << k;
                EXPECT_TRUE(close(c.normal[k], r.normal, 1.0)) << k;
                EXPECT_NEAR(c.twisting_moment[k], r.twisting_moment, 1e-12 * m_scale) << k;
                EXPECT_NEAR(c.normal_force[k], r.normal_force, 1e-12 * f_scale) << k;
                EXPECT_NEAR(elastic.normal_stiffness[k], r.normal_stiffness,
                            1e-12 * r.normal_stiffness)
                    << k;
                EXPECT_NEAR(elastic.tangential_stiffness[k], r.tangential_stiffness,
                            1e-12 * r.tangential_stiffness + 1e-300)
                    << k;
                EXPECT_NEAR(elastic.potential_energy[k], r.energy, 1e-12 * r.energy) << k;
              }
            }
  // The packing really exercises the kernel: many touching pairs, some at the Coulomb cap.
  EXPECT_GT(touching, static_cast<int>(laws * std::size(kinematics)) * 200);
  EXPECT_GT(capped_shear, 100);
  std::printf("largest relative difference to the scalar reference: %.3g\n", worst);
}

} // namespace
} // namespace granwave
