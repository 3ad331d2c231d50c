// Unit tests of the analytical references against the regression values of
// verification_formulas.md (§0 effective quantities, §3 Hertz impact table, §5 time steps,
// §1a/b chain, §2 EMT contact stiffness test vector). Those values were computed by the
// formulas' authors with independent programs ([NUM] hertz.cpp, emt.cpp, ray.cpp, cij.cpp)
// and are quoted to 7 significant digits, so 1e-6 relative covers their rounding (≤ 5e-7).
#include "verification/references.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>

namespace granwave::verification {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double table_tolerance = 1e-6; // 7-digit table values

void expect_relative(double value, double reference, double tolerance) {
  EXPECT_LE(std::abs(value / reference - 1.0), tolerance) << value << " vs " << reference;
}

struct Body {
  double young, poisson, density, radius;
};

// Two identical spheres (Chung–Ooi test 1) or a sphere on a rigid wall (test 2).
HertzImpact impact(const Body& b, double approach_speed, bool wall) {
  const double m = sphere_mass(b.radius, b.density);
  const double e_star =
      effective_young_modulus(b.young, b.poisson, wall ? inf : b.young, b.poisson);
  const double r_star = effective_radius(b.radius, wall ? inf : b.radius);
  const double m_star = effective_mass(m, wall ? inf : m);
  return hertz_impact(m_star, r_star, e_star, approach_speed);
}

TEST(References, HertzTimeConstants) {
  // formulas §3: ∫₀¹(1−x^{5/2})^{−1/2}dx = 1.471638, 2× = 2.943275, power-law form 2.868266.
  expect_relative(hertz_time_integral(), 1.471638, table_tolerance);
  expect_relative(2.0 * hertz_time_integral(), 2.943275, table_tolerance);
  expect_relative(hertz_time_coefficient(), 2.868266, table_tolerance);
}

TEST(References, ChungOoiTest1TwoIdenticalSpheres) {
  // R = 10 mm, v = ±10 m/s (v₀ = 20 m/s).
  const HertzImpact glass = impact({48e9, 0.20, 2800, 0.010}, 20.0, false);
  expect_relative(glass.max_overlap, 2.741127e-4, table_tolerance);
  expect_relative(glass.max_force, 10.69689e3, table_tolerance);
  expect_relative(glass.contact_time, 40.33946e-6, table_tolerance);
  const HertzImpact limestone = impact({20e9, 0.25, 2500, 0.010}, 20.0, false);
  expect_relative(limestone.max_overlap, 3.683040e-4, table_tolerance);
  expect_relative(limestone.max_force, 7.108241e3, table_tolerance);
  expect_relative(limestone.contact_time, 54.20100e-6, table_tolerance);
}

TEST(References, ChungOoiTest2SphereOnWall) {
  // R = 0.10 m, v = 0.2 m/s on a rigid plane: R* = R, m* = m, E* = E/(1−ν²).
  const HertzImpact al = impact({70e9, 0.30, 2699, 0.10}, 0.2, true);
  expect_relative(al.max_overlap, 4.971718e-5, table_tolerance);
  expect_relative(al.max_force, 11.36986e3, table_tolerance);
  expect_relative(al.contact_time, 731.6566e-6, table_tolerance);
  const HertzImpact mg = impact({40e9, 0.35, 1800, 0.10}, 0.2, true);
  expect_relative(mg.max_overlap, 5.212329e-5, table_tolerance);
  expect_relative(mg.max_force, 7.232681e3, table_tolerance);
  expect_relative(mg.contact_time, 767.0659e-6, table_tolerance);
}

TEST(References, ContactTimeFormsAgree) {
  // t_c = 2.868266 (m*²/(R*E*²v₀))^{1/5} and 2.943275 δ_max/v₀ are the same expression:
  // equal to rounding of pow (a few ulp).
  const double m = 0.0058643, r = 0.005, e = 25e9, v = 20.0;
  const HertzImpact h = hertz_impact(m, r, e, v);
  EXPECT_NEAR(hertz_contact_time(m, r, e, v) / h.contact_time, 1.0, 1e-14);
  // F_max = (4/3)E*√R* δ^{3/2} and ½m*v₀² = (8/15)E*√R* δ_max^{5/2} (energy balance).
  EXPECT_NEAR(hertz_potential_energy(e, r, h.max_overlap) / (0.5 * m * v * v), 1.0, 1e-14);
  EXPECT_NEAR(hertz_normal_force(e, r, h.max_overlap) / h.max_force, 1.0, 1e-14);
}

TEST(References, EffectiveQuantities) {
  const double e = 48e9, nu = 0.2;
  const double g = shear_modulus(e, nu);
  EXPECT_DOUBLE_EQ(g, 20e9);
  // §0 table: identical spheres E* = E/(2(1−ν²)), G* = G/(2(2−ν)); wall E/(1−ν²), G/(2−ν).
  EXPECT_NEAR(effective_young_modulus(e, nu, e, nu) / (e / (2.0 * (1.0 - nu * nu))), 1.0, 1e-15);
  EXPECT_NEAR(effective_young_modulus(e, nu, inf, nu) / (e / (1.0 - nu * nu)), 1.0, 1e-15);
  EXPECT_NEAR(effective_shear_modulus(g, nu, g, nu) / (g / (2.0 * (2.0 - nu))), 1.0, 1e-15);
  EXPECT_NEAR(effective_shear_modulus(g, nu, inf, nu) / (g / (2.0 - nu)), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(effective_radius(0.01, 0.01), 0.005);
  EXPECT_DOUBLE_EQ(effective_radius(0.01, inf), 0.01);
  EXPECT_DOUBLE_EQ(effective_mass(2.0, inf), 2.0);
  // Identical spheres: k_t/k_n = 4G*/E* = 2(1−ν)/(2−ν) = 0.889 (ν 0.2), 0.824 (ν 0.3) [§0].
  for (const double poisson : {0.2, 0.3}) {
    const double es = effective_young_modulus(e, poisson, e, poisson);
    const double gs = effective_shear_modulus(shear_modulus(e, poisson), poisson,
                                              shear_modulus(e, poisson), poisson);
    const double ratio =
        mindlin_tangential_stiffness(gs, 0.005, 1e-6) / hertz_normal_stiffness(es, 0.005, 1e-6);
    EXPECT_NEAR(ratio, 2.0 * (1.0 - poisson) / (2.0 - poisson), 1e-15);
  }
  EXPECT_NEAR(2.0 * 0.8 / 1.8, 0.889, 5e-4);
  EXPECT_NEAR(2.0 * 0.7 / 1.7, 0.824, 5e-4);
}

TEST(References, EmtContactStiffnessTestVector) {
  // §2 test vector: G_s 29 GPa, ν 0.2, R 0.1 mm, δ = 4.509184e-8 m →
  // K_n = 1.088609e5 N/m, K_t = 9.676526e4 N/m.
  const double g = 29e9, nu = 0.2, radius = 1e-4, overlap = 4.509184e-8;
  const double e = 2.0 * g * (1.0 + nu);
  const double r_star = effective_radius(radius, radius);
  const double kn = hertz_normal_stiffness(effective_young_modulus(e, nu, e, nu), r_star, overlap);
  const double kt =
      mindlin_tangential_stiffness(effective_shear_modulus(g, nu, g, nu), r_star, overlap);
  expect_relative(kn, 1.088609e5, table_tolerance);
  expect_relative(kt, 9.676526e4, table_tolerance);
  // k_n = 1.5 F/δ (§0, three forms agree to machine precision).
  const double es = effective_young_modulus(e, nu, e, nu);
  EXPECT_NEAR(1.5 * hertz_normal_force(es, r_star, overlap) / overlap / kn, 1.0, 1e-14);
}

TEST(References, GrossSlidingSphereWall) {
  // V_n = 1, μ = 0.4, e = 1: threshold |u_c| ≥ (7/2)μ(1+e)V_n = 2.8.
  const GrossSlidingImpact g = sphere_wall_gross_sliding(1.0, 4.0, 0.4, 1.0);
  EXPECT_TRUE(g.gross_sliding);
  EXPECT_NEAR(g.tangential_velocity_change, 0.8, 1e-15); // μ(1+e)V_n
  EXPECT_NEAR(g.spin_change_times_radius, 2.0, 1e-15);   // (5/2)μ(1+e)V_n
  EXPECT_FALSE(sphere_wall_gross_sliding(1.0, 2.7, 0.4, 1.0).gross_sliding);
  EXPECT_TRUE(sphere_wall_gross_sliding(1.0, 2.81, 0.4, 1.0).gross_sliding);
  EXPECT_NEAR(sphere_wall_tangential_restitution(1.0, 4.0, 0.4, 1.0), 0.8, 1e-15);
  // β = χ − 1, χ = 2.8/4; equals −u_c'/u_c with u_c' = u_c − (7/2)μ(1+e)V_n.
  EXPECT_NEAR(sphere_wall_slip_reversal(1.0, 4.0, 0.4, 1.0), -(4.0 - 2.8) / 4.0, 1e-15);
  // At the threshold the slip just stops: β = 0.
  EXPECT_NEAR(sphere_wall_slip_reversal(1.0, 2.8, 0.4, 1.0), 0.0, 1e-15);
}

TEST(References, GrossSlidingTwoSpheres) {
  // Threshold |u_rel| ≥ 7μ(1+e)V_n = 5.6 for V_n = 1, μ = 0.4, e = 1.
  EXPECT_TRUE(two_sphere_gross_sliding(1.0, 5.61, 0.4, 1.0).gross_sliding);
  EXPECT_FALSE(two_sphere_gross_sliding(1.0, 5.5, 0.4, 1.0).gross_sliding);
  const GrossSlidingImpact g = two_sphere_gross_sliding(1.0, 8.0, 0.4, 1.0);
  EXPECT_NEAR(g.tangential_velocity_change, 0.8, 1e-15);
  EXPECT_NEAR(g.spin_change_times_radius, 2.0, 1e-15);
  // Consistency: Δu_rel = 2(Δv_t + RΔω) = 7 J_t/m reaches the slip exactly at the threshold.
  EXPECT_NEAR(2.0 * (g.tangential_velocity_change + g.spin_change_times_radius), 5.6, 1e-14);
}

TEST(References, TimeSteps) {
  // §5, glass E 48 GPa, ν 0.2, ρ 2800, R = 1 cm: T_R = 1.2928e-5 s, Δt_p = 2.415e-6 s. Quoted
  // to 5 and 4 digits: tolerances 1e-4 and 5e-4 are their rounding.
  const double g = shear_modulus(48e9, 0.2);
  expect_relative(rayleigh_time_step(0.01, 2800, g, 0.2), 1.2928e-5, 1e-4);
  expect_relative(p_wave_time_step(0.01, 2800, 48e9), 2.415e-6, 5e-4);
  // The denominator is YADE's 0.1631ν + 0.876605 (π form, not π/2).
  EXPECT_NEAR(rayleigh_time_step(1.0, 1.0, 1.0, 0.0), std::acos(-1.0) / 0.876605, 1e-15);
}

TEST(References, ChainFrequencies) {
  // §1b regression (k_n = 1, k_t = 0.8, m = 1) at qa = π: longitudinal 2.000000 and
  // transverse 1.788854 are 2√(k/m).
  EXPECT_NEAR(chain_max_frequency(1.0, 1.0), 2.0, 1e-15);
  expect_relative(chain_max_frequency(0.8, 1.0), 1.788854, table_tolerance);
  // 1D chain Δt_cr = 2/ω_max = √(m/k) (§5).
  EXPECT_NEAR(chain_critical_time_step(4.0, 9.0), 1.5, 1e-15);
  // §1a: ω̃ = (2/Δt) arcsin(ωΔt/2): relative error ≈ (ωΔt)²/24 for small ωΔt, and the
  // inversion ω = (2/Δt) sin(ω̃Δt/2) is exact.
  const double w = 3.0, dt = 0.01;
  const double observed = verlet_observed_frequency(w, dt);
  EXPECT_NEAR(observed / w - 1.0, (w * dt) * (w * dt) / 24.0, 1e-8);
  EXPECT_NEAR(2.0 / dt * std::sin(0.5 * observed * dt), w, 1e-13);
}

} // namespace
} // namespace granwave::verification
