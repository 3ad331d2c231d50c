// Contact-law property suite (STYLE.md "Tests"), run through the pair kernel (compute_forces)
// on a two-sphere state for every composition in ContactLawVariant: Newton's third law and
// angular momentum balance, zero force without overlap, objectivity under a rigid rotation,
// F_n = dU/dδ, the Coulomb and rolling caps, history reset on separation, the stiffnesses
// k_n = 1.5F/δ = 2E*a and k_t = 8G*a, and the first history increments of every part.
#include "src/integrator.hpp"
#include "src/physics.hpp"
#include "tests/contact_part_references.hpp"
#include "verification/references.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <omp.h>
#include <string>
#include <type_traits>
#include <variant>

namespace granwave {
namespace {

namespace ref = verification;
using test::make_law;
using test::test_part_values;

// Glass-like spheres of different radii (R* ≠ R/2 exercises the mixing rule), of the material
// and with the part parameters of tests/contact_part_references.hpp.
constexpr double radius_i = 1.0e-3;                                          // R_i [m]
constexpr double radius_j = 0.7e-3;                                          // R_j [m]
const double density = test::test_material.density;                          // ρ [kg/m³]
const double friction_angle = test_part_values.at("friction_angle");         // μ [rad]
const double rolling_stiffness = test_part_values.at("rolling_stiffness");   // k_m [N·m/rad]
const double rolling_friction = test_part_values.at("rolling_friction");     // η_m [-]
const double twisting_stiffness = test_part_values.at("twisting_stiffness"); // k_tw [N·m/rad]
constexpr double time_step = 1.0e-7; // Δt [s]; ω_n Δt ≈ 0.06 for this pair
const double r_star = ref::effective_radius(radius_i, radius_j);
const double base_overlap = 1.0e-3 * r_star; // δ₀ [m]
// The contact normal: a generic unit vector (exactly unit: 0.48² + 0.6² + 0.64² = 1).
const Vec3 normal0 = Vec3(0.48, -0.6, 0.64);

// Two spheres overlapping by δ along normal0 (gap when δ < 0), i at the box centre.
State make_pair(double overlap) {
  State s;
  const double box = 20.0 * radius_i;
  s.cell.h = box * Mat3::Identity();
  const Vec3 centre = Vec3::Constant(0.5 * box);
  s.particles.add_sphere(centre, radius_i, density);
  s.particles.add_sphere(centre + (radius_i + radius_j - overlap) * normal0, radius_j, density);
  s.neighbors.skin = 0.1 * radius_i;
  return s;
}

// Generic velocities and spins: tangential slip, normal approach, rolling and twisting.
void set_motion(State& s) {
  s.particles.velocity[0] = Vec3(0.01, -0.02, 0.005);
  s.particles.velocity[1] = Vec3(-0.015, 0.01, 0.02);
  s.particles.angular_velocity[0] = Vec3(3.0, -2.0, 5.0);
  s.particles.angular_velocity[1] = Vec3(-4.0, 1.0, 2.0);
}

template <class Law> Physics physics_of(const Law& law) {
  Physics ph;
  ph.law = law;
  ph.time_step = time_step;
  return ph;
}

double max_abs(const Vec3& v) {
  return v.cwiseAbs().maxCoeff();
}

template <class Law> class ContactLawProperties : public ::testing::Test {
protected:
  // One pair needs no threads, and OpenMP barriers on an oversubscribed machine (ctest -j)
  // would make these 1-ms tests take seconds; thread independence is tested elsewhere.
  ContactLawProperties() { omp_set_num_threads(1); }

  Law law = make_law<Law>();
  Physics physics = physics_of(law);

  // A touching pair after 20 steps of generic motion: the history is non-trivial.
  State evolved_pair() const {
    State s = make_pair(base_overlap);
    set_motion(s);
    prepare(s, physics);
    for (int k = 0; k < 20; ++k)
      advance(s, physics);
    EXPECT_EQ(s.contacts.size(), 1u);
    EXPECT_GT(s.contacts.overlap[0], 0.0);
    return s;
  }
};

template <class V> struct TypesOf;
template <class... Ls> struct TypesOf<std::variant<Ls...>> {
  using type = ::testing::Types<Ls...>;
};
using AllLaws = TypesOf<ContactLawVariant>::type;

struct LawName {
  template <class Law> static std::string GetName(int) { return test::law_name<Law>(); }
};

TYPED_TEST_SUITE(ContactLawProperties, AllLaws, LawName);

TYPED_TEST(ContactLawProperties, NewtonThirdLawAndAngularMomentumBalance) {
  const State s = this->evolved_pair();
  const Particles& p = s.particles;
  // The gather adds ±f_c of one contact: equal and opposite exactly.
  for (int a = 0; a < 3; ++a)
    EXPECT_EQ(p.force[0][a], -p.force[1][a]);
  // Σ (x × F + τ) = 0 about the origin: τ_i + τ_j = −(R_i + R_j − δ) n × F_s cancels d × F.
  const Vec3 total =
      p.position[0].cross(p.force[0]) + p.position[1].cross(p.force[1]) + p.torque[0] + p.torque[1];
  // Rounding of the x × F terms (|x| ≈ 10|d|): a few ulp of |x||F|.
  const double scale = p.position[1].norm() * p.force[1].norm();
  EXPECT_LE(total.norm(), 1e-14 * scale) << total.transpose();
  EXPECT_GT(p.force[1].norm(), 0.0);
}

TYPED_TEST(ContactLawProperties, ZeroForceWithoutOverlap) {
  State s = make_pair(-1.0e-3 * r_star); // a gap inside the skin: the pair is listed
  set_motion(s);
  prepare(s, this->physics);
  ASSERT_EQ(s.contacts.size(), 1u);
  // Stale history must not produce a force either.
  s.contacts.shear_force.set(0, Vec3(1.0, 2.0, 3.0));
  s.contacts.rolling_moment.set(0, Vec3(1e-3, 0.0, 0.0));
  s.contacts.twisting_moment[0] = 1e-3;
  s.contacts.normal.set(0, normal0);
  compute_forces(s, this->physics);
  const ContactList& c = s.contacts;
  EXPECT_LT(c.overlap[0], 0.0);
  for (const Vec3& v : {c.force(0), contact_torque_i(s, 0), contact_torque_j(s, 0),
                        c.shear_force[0], c.rolling_moment[0], c.normal[0], s.particles.force[0],
                        s.particles.force[1], s.particles.torque[0], s.particles.torque[1]})
    EXPECT_EQ(v, Vec3::Zero());
  EXPECT_EQ(c.twisting_moment[0], 0.0);
  EXPECT_EQ(c.normal_force[0], 0.0);
  EXPECT_EQ(contact_elastic(s, this->physics.law).potential_energy[0], 0.0);
}

TYPED_TEST(ContactLawProperties, ObjectiveUnderRigidRotation) {
  State a = this->evolved_pair();
  const Mat3 q = Eigen::AngleAxisd(0.7, Vec3(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  const Vec3 centre = a.particles.position[0];
  State b = a;
  for (std::size_t k = 0; k < 2; ++k) {
    b.particles.position[k] = centre + q * (a.particles.position[k] - centre);
    b.particles.velocity[k] = q * a.particles.velocity[k];
    b.particles.angular_velocity[k] = q * a.particles.angular_velocity[k];
  }
  b.contacts.shear_force.set(0, q * a.contacts.shear_force[0]);
  b.contacts.rolling_moment.set(0, q * a.contacts.rolling_moment[0]);
  b.contacts.normal.set(0, q * a.contacts.normal[0]);
  // One more step of history in both frames.
  compute_forces(a, this->physics);
  compute_forces(b, this->physics);
  const ContactList& ca = a.contacts;
  const ContactList& cb = b.contacts;
  // Rounding of box-scale coordinates (|x| ≈ 1.7e-2 m) enters δ ≈ 4e-7 m amplified by
  // |x|/δ ≈ 4e4: ~1e-11 relative; 1e-9 leaves a margin of 100 and still catches any
  // frame-dependent term (which would be O(1)).
  const double tolerance = 1e-9;
  const double force_scale = ca.force(0).norm();
  const double torque_scale =
      std::max(contact_torque_i(a, 0).norm(), contact_torque_j(a, 0).norm()) +
      ca.rolling_moment[0].norm() + std::abs(ca.twisting_moment[0]) +
      std::numeric_limits<double>::min();
  EXPECT_LE((cb.force(0) - q * ca.force(0)).norm(), tolerance * force_scale);
  EXPECT_LE((cb.shear_force[0] - q * ca.shear_force[0]).norm(), tolerance * force_scale);
  EXPECT_LE((contact_torque_i(b, 0) - q * contact_torque_i(a, 0)).norm(), tolerance * torque_scale);
  EXPECT_LE((contact_torque_j(b, 0) - q * contact_torque_j(a, 0)).norm(), tolerance * torque_scale);
  EXPECT_LE((cb.rolling_moment[0] - q * ca.rolling_moment[0]).norm(), tolerance * torque_scale);
  EXPECT_LE(std::abs(cb.twisting_moment[0] - ca.twisting_moment[0]), tolerance * torque_scale);
  EXPECT_NEAR(cb.normal_force[0], ca.normal_force[0], tolerance * ca.normal_force[0]);
  EXPECT_NEAR(contact_elastic(b, this->physics.law).potential_energy[0],
              contact_elastic(a, this->physics.law).potential_energy[0],
              tolerance * contact_elastic(a, this->physics.law).potential_energy[0]);
}

TYPED_TEST(ContactLawProperties, NormalForceIsEnergyDerivative) {
  // U(δ) and F_n(δ) of a pair at rest with no history (prepare: zero-length increment).
  struct Sample {
    double overlap, energy, force;
  };
  auto sample = [&](double overlap) {
    State s = make_pair(overlap);
    prepare(s, this->physics);
    return Sample{s.contacts.overlap[0], contact_elastic(s, this->physics.law).potential_energy[0],
                  s.contacts.normal_force[0]};
  };
  for (const double overlap : {1e-4 * r_star, base_overlap, 1e-2 * r_star}) {
    const double h = 1e-2 * overlap;
    const Sample centre = sample(overlap);
    auto secant = [&](double step) {
      const Sample plus = sample(overlap + step);
      const Sample minus = sample(overlap - step);
      return (plus.energy - minus.energy) / (plus.overlap - minus.overlap);
    };
    // Richardson on central differences: error (h/δ)⁴·U⁽⁵⁾δ⁴/(30U') ≈ 2e-10 for Hertz
    // (exact for the quadratic linear-spring U); the realised overlaps carry the rounding of
    // box-scale positions, measured ≲ 3e-11. Measured total 1.9e-10 (Hertz), 2.5e-11 (linear).
    const double derivative = (4.0 * secant(h) - secant(2.0 * h)) / 3.0;
    EXPECT_NEAR(derivative / centre.force, 1.0, 1e-9) << "overlap " << overlap;
  }
}

TYPED_TEST(ContactLawProperties, CoulombAndRollingCaps) {
  State s = make_pair(base_overlap);
  prepare(s, this->physics);
  // A slip of 100 m/s and a relative rolling spin of 2e6 rad/s over Δt: k_t Δu ≈ 10 N and
  // k_m Δθ ≈ 2e-3 N·m, far beyond tan μ F_n ≈ 0.2 N and η F_n (R_i+R_j)/2 ≈ 6e-5 N·m.
  const Vec3 tangent = normal0.cross(Vec3::UnitX()).normalized();
  const Vec3 roll_axis = normal0.cross(tangent);
  s.particles.velocity[1] = 100.0 * tangent;
  s.particles.angular_velocity[0] = -1.0e6 * roll_axis;
  s.particles.angular_velocity[1] = 1.0e6 * roll_axis;
  const ContactList& c = s.contacts;
  for (int k = 0; k < 3; ++k) {
    compute_forces(s, this->physics);
    const double fs = c.shear_force[0].norm();
    const double shear_limit = std::tan(friction_angle) * c.normal_force[0];
    const double moment_limit = rolling_friction * c.normal_force[0] * 0.5 * (radius_i + radius_j);
    if constexpr (TypeParam::has_tangential) {
      // At the cap the stored force is rescaled to the limit: equal to rounding.
      EXPECT_LE(fs, shear_limit * (1.0 + 1e-12));
      EXPECT_GE(fs, shear_limit * (1.0 - 1e-12));
      EXPECT_NEAR(c.shear_force[0].dot(c.normal[0]), 0.0, 1e-15 * fs); // in the tangent plane
    } else {
      EXPECT_EQ(fs, 0.0);
    }
    if constexpr (TypeParam::has_rolling) {
      const double m = c.rolling_moment[0].norm();
      EXPECT_LE(m, moment_limit * (1.0 + 1e-12));
      EXPECT_GE(m, moment_limit * (1.0 - 1e-12));
    } else {
      EXPECT_EQ(c.rolling_moment[0], Vec3::Zero());
    }
  }
}

TYPED_TEST(ContactLawProperties, StoredEnergyIsThatOfTheCappedSprings) {
  // The elastic energy of a contact is U_n(δ) + ½|F_s|²/k_t + ½|M_r|²/k_m + ½M_t²/k_tw with the
  // stored (capped) force and moments: what a cap removes has been dissipated. Checked both
  // below the caps (generic motion) and at both caps (huge slip and rolling).
  for (const bool at_caps : {false, true}) {
    State s = make_pair(base_overlap);
    set_motion(s);
    if (at_caps) {
      const Vec3 tangent = normal0.cross(Vec3::UnitX()).normalized();
      const Vec3 roll_axis = normal0.cross(tangent);
      s.particles.velocity[1] = 100.0 * tangent;
      s.particles.angular_velocity[0] = -1.0e6 * roll_axis;
      s.particles.angular_velocity[1] = 1.0e6 * roll_axis;
    }
    prepare(s, this->physics);
    compute_forces(s, this->physics);
    // The reference evaluates the same increment from the history before it.
    const State before = s;
    compute_forces(s, this->physics);
    const test::ContactReference r = test::reference_contact(before, 0, this->law, time_step);
    const double u = r.energy;
    // Same closed forms in another order: a few ulp.
    EXPECT_NEAR(contact_elastic(s, this->physics.law).potential_energy[0] / u, 1.0, 1e-12)
        << (at_caps ? "at the caps" : "below");
  }
}

TYPED_TEST(ContactLawProperties, HistoryResetWhenThePairSeparates) {
  State s = make_pair(base_overlap);
  set_motion(s);
  prepare(s, this->physics);
  for (int k = 0; k < 5; ++k)
    compute_forces(s, this->physics); // positions held: history grows
  const ContactList& c = s.contacts;
  if constexpr (TypeParam::has_tangential) {
    EXPECT_GT(c.shear_force[0].norm(), 0.0);
  }
  if constexpr (TypeParam::has_rolling) {
    EXPECT_GT(c.rolling_moment[0].norm(), 0.0);
  }
  if constexpr (TypeParam::has_twisting) {
    EXPECT_NE(c.twisting_moment[0], 0.0);
  }

  const Vec3 touching = s.particles.position[1];
  s.particles.position[1] = touching + 2.0 * base_overlap * normal0; // apart by δ₀
  compute_forces(s, this->physics);
  EXPECT_EQ(c.shear_force[0], Vec3::Zero());
  EXPECT_EQ(c.rolling_moment[0], Vec3::Zero());
  EXPECT_EQ(c.twisting_moment[0], 0.0);
  EXPECT_EQ(c.normal[0], Vec3::Zero());

  // Back in contact: the first increment is that of a fresh contact, bit for bit.
  s.particles.position[1] = touching;
  compute_forces(s, this->physics);
  State fresh = make_pair(base_overlap);
  set_motion(fresh);
  prepare(fresh, this->physics);
  compute_forces(fresh, this->physics);
  const ContactList& f = fresh.contacts;
  EXPECT_EQ(c.force(0), f.force(0));
  EXPECT_EQ(c.shear_force[0], f.shear_force[0]);
  EXPECT_EQ(c.rolling_moment[0], f.rolling_moment[0]);
  EXPECT_EQ(c.twisting_moment[0], f.twisting_moment[0]);
  EXPECT_EQ(contact_torque_i(s, 0), contact_torque_i(fresh, 0));
  EXPECT_EQ(contact_torque_j(s, 0), contact_torque_j(fresh, 0));
}

TYPED_TEST(ContactLawProperties, StiffnessesAndEnergyMatchTheFormulas) {
  for (const double overlap : {1e-4 * r_star, base_overlap, 1e-2 * r_star}) {
    State s = make_pair(overlap);
    prepare(s, this->physics);
    const ContactList& c = s.contacts;
    const double f = c.normal_force[0];
    const double kn = contact_elastic(s, this->physics.law).normal_stiffness[0];
    const double kt = contact_elastic(s, this->physics.law).tangential_stiffness[0];
    // The part's reference formula (tests/contact_part_references.hpp; Hertz and Mindlin from
    // the verification references) in a different order: a few ulp, hence 1e-12.
    const test::ContactReference r = test::reference_contact(s, 0, this->law, 0.0);
    EXPECT_NEAR(kn / r.normal_stiffness, 1.0, 1e-12);
    EXPECT_NEAR(f / r.normal_force, 1.0, 1e-12);
    EXPECT_NEAR(contact_elastic(s, this->physics.law).potential_energy[0] / r.energy, 1.0, 1e-12);
    if constexpr (TypeParam::has_tangential) {
      EXPECT_NEAR(kt / r.tangential_stiffness, 1.0, 1e-12);
    } else {
      EXPECT_EQ(kt, 0.0);
    }
    // Force along +n on j (repulsive).
    EXPECT_NEAR((c.force(0) - f * normal0).norm(), 0.0, 1e-12 * f);
  }
}

// The contact list stores no k_n, k_t or U: contact_elastic recomputes them with
// ContactLaw::at_rest from the history the step left. They must be the step's own numbers, bit
// for bit, below the caps and at them (where the step rescaled the history), with damping on.
TYPED_TEST(ContactLawProperties, AtRestGivesTheStepsStiffnessesAndEnergyExactly) {
  for (const double slip : {1e-12, 1e-3}) { // [m]: k_t Δu ≪ tan μ F_n, then ≫ (and rolling)
    ContactGeometry g{};
    g.normal = {0.6, 0.0, 0.8};
    g.overlap = base_overlap;
    g.radius_i = radius_i;
    g.radius_j = radius_j;
    g.contact_radius = std::sqrt(radius_i * radius_j / (radius_i + radius_j) * base_overlap);
    g.tangential_displacement = {0.8 * slip, 0.3 * slip, -0.6 * slip};
    g.rolling_increment = {0.3 * slip, 1e3 * slip, -0.2 * slip};
    g.twisting_increment = 1e2 * slip;
    g.normal_velocity = 0.05;  // [m/s], approaching
    g.effective_mass = 1.0e-5; // [kg]
    const ContactHistory h{{1e-3, 2e-3, -0.75e-3}, {1e-7, -2e-7, 0.0}, 3e-8};
    const ContactResponse step = this->law.respond(g, h);
    ContactGeometry rest = g;
    rest.tangential_displacement = {0.0, 0.0, 0.0};
    rest.rolling_increment = {0.0, 0.0, 0.0};
    rest.twisting_increment = 0.0;
    const ContactResponse again = this->law.at_rest(rest, step.history);
    EXPECT_EQ(again.normal_stiffness, step.normal_stiffness) << slip;
    EXPECT_EQ(again.tangential_stiffness, step.tangential_stiffness) << slip;
    EXPECT_EQ(again.potential_energy, step.potential_energy) << slip;
    EXPECT_GT(step.potential_energy, 0.0);
  }
}

TYPED_TEST(ContactLawProperties, HistoryCorotatesWithARigidRotation) {
  State s = make_pair(base_overlap);
  set_motion(s);
  prepare(s, this->physics);
  for (int k = 0; k < 5; ++k)
    compute_forces(s, this->physics); // builds a stored history
  const ContactList& c = s.contacts;
  const Vec3 shear0 = c.shear_force[0];
  const Vec3 rolling0 = c.rolling_moment[0];
  const double twisting0 = c.twisting_moment[0];
  // The pair turns rigidly by 1e-3 rad per step about a generic axis (positions set exactly,
  // v = Ω × (x − c), ω = Ω): no relative motion at the contact, so the stored force and
  // moments must turn with the contact frame and keep their size.
  const double angle = 1e-3;
  const Vec3 axis = Vec3(0.3, -0.5, 0.8).normalized();
  const Vec3 omega = angle / time_step * axis;
  const Mat3 step = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  const Vec3 centre = 0.5 * (s.particles.position[0] + s.particles.position[1]);
  Mat3 total = Mat3::Identity();
  const int steps = 1000; // 1 rad in all
  for (int k = 0; k < steps; ++k) {
    for (std::size_t p = 0; p < 2; ++p) {
      s.particles.position[p] = centre + step * (s.particles.position[p] - centre);
      s.particles.velocity[p] = omega.cross(s.particles.position[p] - centre);
      s.particles.angular_velocity[p] = omega;
    }
    total = step * total;
    compute_forces(s, this->physics);
  }
  // The kernel turns the history by the first-order rotation (n_old × n + ½Δt(ω_i+ω_j)·n n)
  // and projects it back onto the tangent plane: O(θ²) per step, θ = 1e-3, so ≈ 1000·θ²/2 =
  // 5e-4 after 1 rad; measured 4.7e-4 (shear), 4.8e-4 (rolling). 2e-3 catches a wrong sign or a
  // missing spin term (errors of order 1).
  const double tolerance = 2e-3;
  EXPECT_LE((c.shear_force[0] - total * shear0).norm(), tolerance * shear0.norm());
  EXPECT_LE((c.rolling_moment[0] - total * rolling0).norm(), tolerance * rolling0.norm());
  EXPECT_EQ(c.twisting_moment[0], twisting0); // no relative spin: no increment at all
  if constexpr (TypeParam::has_tangential) {
    EXPECT_GT(shear0.norm(), 0.0);
  }
}

TYPED_TEST(ContactLawProperties, FirstIncrementsFollowTheKinematics) {
  State s = make_pair(base_overlap);
  set_motion(s);
  prepare(s, this->physics);
  compute_forces(s, this->physics); // one increment from zero history
  const Particles& p = s.particles;
  const ContactList& c = s.contacts;
  const Vec3 n = c.normal[0];
  const double d = c.overlap[0];
  const double lever_i = radius_i - 0.5 * d; // contact point at R − δ/2 from each centre
  const double lever_j = radius_j - 0.5 * d;
  const Vec3 spin = p.angular_velocity[1] - p.angular_velocity[0];
  // Relative velocity of j's contact point: v_j − v_i − (ℓ_i ω_i + ℓ_j ω_j) × n.
  Vec3 slip = p.velocity[1] - p.velocity[0] -
              (lever_i * p.angular_velocity[0] + lever_j * p.angular_velocity[1]).cross(n);
  slip -= slip.dot(n) * n;
  const double kt = contact_elastic(s, this->physics.law).tangential_stiffness[0];
  const Vec3 shear = -kt * time_step * slip;
  const Vec3 rolling = TypeParam::has_rolling
                           ? Vec3(-rolling_stiffness * time_step * (spin - spin.dot(n) * n))
                           : Vec3::Zero();
  const double twisting =
      TypeParam::has_twisting ? -twisting_stiffness * time_step * spin.dot(n) : 0.0;
  // Same arithmetic in another order: a few ulp of each quantity.
  const double tolerance = 1e-12;
  EXPECT_LE((c.shear_force[0] - shear).norm(), tolerance * std::max(shear.norm(), 1e-300));
  EXPECT_LE((c.rolling_moment[0] - rolling).norm(), tolerance * std::max(rolling.norm(), 1e-300));
  EXPECT_NEAR(c.twisting_moment[0], twisting, tolerance * std::abs(twisting));
  // Torques: tangential force at the contact point, moments ±(M_r + M_t n).
  const Vec3 moment = rolling + twisting * n;
  const Vec3 expected_i = -lever_i * n.cross(c.shear_force[0]) - moment;
  const Vec3 expected_j = -lever_j * n.cross(c.shear_force[0]) + moment;
  const double scale = radius_i * c.shear_force[0].norm() + moment.norm() + 1e-300;
  EXPECT_LE((contact_torque_i(s, 0) - expected_i).norm(), tolerance * scale);
  EXPECT_LE((contact_torque_j(s, 0) - expected_j).norm(), tolerance * scale);
  if constexpr (TypeParam::has_tangential) {
    EXPECT_GT(c.shear_force[0].norm(), 0.0);
  }
  EXPECT_LT(max_abs(c.shear_force[0]), std::tan(friction_angle) * c.normal_force[0]); // no slip
}

// The two shear kinematics of src/physics.hpp on hand-derived motions of a pair along n = z
// (i below, j above, R_i ≠ R_j, overlap δ): one increment of a linear tangential spring from
// zero history gives F_s = −k_t Δt u̇_s, with u̇_s the tangential relative velocity.
//   contact_point:   u̇_s = v_j − v_i − (ℓ_i ω_i + ℓ_j ω_j) × n, ℓ = R − δ/2;
//   ratcheting_free: u̇_s = α (v_j − v_i) − (R_i ω_i + R_j ω_j) × n, α = (R_i + R_j)/(R_i + R_j −
//   δ).
TEST(ShearKinematics, HandDerivedTangentialVelocities) {
  omp_set_num_threads(1);
  using Law = ContactLaw<LinearNormal, LinearTangential, NoRolling, NoTwisting>;
  const double kt = 8.0e5;              // k_t [N/m], no Coulomb cap
  const double delta = 1.0e-3 * r_star; // δ [m]
  const double spin = 50.0;             // ω [rad/s] about y
  const double distance = radius_i + radius_j - delta;
  const auto pair = [&] {
    State s;
    const double box = 20.0 * radius_i;
    s.cell.h = box * Mat3::Identity();
    const Vec3 centre = Vec3::Constant(0.5 * box);
    s.particles.add_sphere(centre, radius_i, density);
    s.particles.add_sphere(centre + distance * Vec3::UnitZ(), radius_j, density);
    s.neighbors.skin = 0.1 * radius_i;
    return s;
  };
  // The tangential force on j after one increment: x component (every motion below slips in x).
  const auto shear_x = [&](ShearKinematics kinematics, const Vec3& vj, const Vec3& wi,
                           const Vec3& wj) {
    Physics ph;
    ph.law = Law{{1.0e6}, {kt, std::numeric_limits<double>::infinity(), std::nullopt}, {}, {}};
    ph.time_step = time_step;
    ph.shear_kinematics = kinematics;
    State s = pair();
    s.particles.velocity[1] = vj;
    s.particles.angular_velocity[0] = wi;
    s.particles.angular_velocity[1] = wj;
    prepare(s, ph);
    compute_forces(s, ph);
    EXPECT_EQ(s.contacts.size(), 1u);
    EXPECT_NEAR(s.contacts.shear_force[0].y(), 0.0, 1e-25);
    return s.contacts.shear_force[0].x();
  };
  const double lever_j = radius_j - 0.5 * delta;
  const double alpha = (radius_i + radius_j) / distance;
  const double unit = -kt * time_step; // F_s per unit tangential velocity [N·s/m]
  // Relative error of a handful of operations on values of one sign: a few ulp; the two
  // kinematics differ by δ/(2R) = 2e-4 or more, so 1e-12 cannot confuse them.
  const double tolerance = 1e-12;
  const auto expect = [&](double got, double want) {
    EXPECT_NEAR(got, want, tolerance * std::abs(want)) << got << " vs " << want;
  };
  const Vec3 zero = Vec3::Zero();
  const Vec3 wy = spin * Vec3::UnitY();
  // (a) j spins about y in place: ω × n = ω ŷ × ẑ = ω x̂, u̇_s = −ℓ_j ω x̂ or −R_j ω x̂.
  expect(shear_x(ShearKinematics::contact_point, zero, zero, wy), unit * (-lever_j * spin));
  expect(shear_x(ShearKinematics::ratcheting_free, zero, zero, wy), unit * (-radius_j * spin));
  // (b) j slides along x at speed u without spin: u, or α u.
  const double u = 1.0e-3; // [m/s]
  expect(shear_x(ShearKinematics::contact_point, u * Vec3::UnitX(), zero, zero), unit * u);
  expect(shear_x(ShearKinematics::ratcheting_free, u * Vec3::UnitX(), zero, zero),
         unit * alpha * u);
  // (c) j rolls on the resting i without sliding at the contact point: v_j = ℓ_j ω x̂. No slip
  // at the contact point; the constant branches see α ℓ_j − R_j = δ (R_j − R_i)/(2 |d|) per
  // unit ω, nonzero because the radii differ.
  const Vec3 rolling_velocity = lever_j * spin * Vec3::UnitX();
  EXPECT_NEAR(shear_x(ShearKinematics::contact_point, rolling_velocity, zero, wy), 0.0,
              tolerance * std::abs(unit * radius_j * spin));
  // The result (~5e-5 of R_j ω) is a difference of two terms of size R_j ω: its round-off is
  // bounded by a few ulp of those terms, so the tolerance is absolute at that scale.
  const double rolling_slip = spin * delta * (radius_j - radius_i) / (2.0 * distance);
  EXPECT_NEAR(shear_x(ShearKinematics::ratcheting_free, rolling_velocity, zero, wy),
              unit * rolling_slip, tolerance * std::abs(unit * radius_j * spin));
  EXPECT_GT(std::abs(rolling_slip), 1e3 * tolerance * radius_j * spin); // far above that bound
  // (d) the pair rotates rigidly about y (ω_i = ω_j = ω, v_j − v_i = ω × d = ω |d| x̂): no
  // slip under either (objectivity); the terms cancel to round-off of ω R.
  const Vec3 rigid_velocity = spin * distance * Vec3::UnitX();
  for (const ShearKinematics k : {ShearKinematics::contact_point, ShearKinematics::ratcheting_free})
    EXPECT_NEAR(shear_x(k, rigid_velocity, wy, wy), 0.0,
                tolerance * std::abs(unit * radius_i * spin));
}

} // namespace
} // namespace granwave
