// Static probe on a simple cubic lattice of linear springs, where the affine moduli have a
// closed form: C11 = k_n/a (the pre-force terms of the shortened bond and of the volume change
// cancel) and C44 = σ_xz/(2ε_xz) = k_t/2a − f0/a² (f0 = k_n δ0 the pre-force): the contact sums
// of verification/affine_moduli.md for the symmetric strain ε_xz = ε_zx = −ξ — the Born term
// k_t/2a, the tilt of the z bond's pre-force −f0/2a² and f ⊗ Δd of the x bond −f0/2a². The
// probe's simple shear adds the rigid rotation W, which the particles follow (spins Ω(W)) and
// which only turns the isotropic pre-stress (Wσ − σW = 0 here). A centre-symmetric lattice does
// not relax under axial strain, so the relaxed M equals the affine one. Plus plateau detection
// on synthetic curves.
#include "probes/static_probe.hpp"
#include "src/contact_law.hpp"
#include "src/integrator.hpp"
#include "src/stress.hpp"
#include "src/timestep.hpp"
#include "verification/collision_checks.hpp"
#include "verification/emt_checks.hpp"
#include "verification/references.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>

namespace granwave::probes {
namespace {

struct Lattice {
  State state;
  Physics physics;
  double a, kn, kt, f0;
};

// n³ simple cubic lattice, spacing a, radii a/2 + δ0/2 (every nearest pair overlaps by δ0).
Lattice simple_cubic(int n, double kt_over_kn) {
  Lattice l;
  l.a = 1e-4;
  l.kn = 1e5;
  l.kt = kt_over_kn * l.kn;
  const double overlap = 1e-4 * l.a; // above every probe extension ξ a (contacts stay closed)
  l.f0 = l.kn * overlap;
  l.state.cell.h = (n * l.a) * Mat3::Identity();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        l.state.particles.add_sphere(l.a * Vec3(i + 0.5, j + 0.5, k + 0.5), 0.5 * (l.a + overlap),
                                     2500.0);
  l.state.neighbors.skin = 0.05 * l.a;
  l.physics.law = compose_contact_law(
      LinearNormal{l.kn}, LinearTangential{l.kt, std::numeric_limits<double>::infinity()},
      NoRolling{}, NoTwisting{});
  prepare(l.state, l.physics);
  l.physics.time_step = 0.2 * stiffness_time_step(l.state, l.physics.law);
  prepare(l.state, l.physics);
  return l;
}

TEST(StaticProbe, AffineModuliOfSimpleCubicSprings) {
  Lattice l = simple_cubic(3, 0.6);
  RelaxSettings settings;
  settings.max_steps = 0; // affine part only here
  const Mat3 sigma0 = love_weber_stress(l.state);
  EXPECT_NEAR(sigma0(2, 2), l.f0 / (l.a * l.a),
              1e-9 * l.f0 / (l.a * l.a)); // δ0 = 2R − a: ε a/δ0 ≈ 1e-12
  const double xi = 1e-6;
  for (StrainMode mode : {StrainMode::axial_zz, StrainMode::shear_xz, StrainMode::shear_yz}) {
    const auto plus = static_probe(l.state, l.physics, mode, xi, settings, sigma0);
    const auto minus = static_probe(l.state, l.physics, mode, -xi, settings, sigma0);
    const int a = mode == StrainMode::axial_zz ? 2 : (mode == StrainMode::shear_xz ? 0 : 1);
    const double factor = mode == StrainMode::axial_zz ? 1.0 : 0.5;
    EXPECT_NEAR(plus.strain, xi, 1e-15);
    // Central difference: O(ξ²) terms cancel; round-off of positions ~ε|x|/(ξ a) ≈ 1e-9.
    const double modulus = factor *
                           (plus.affine_stress_change(a, 2) - minus.affine_stress_change(a, 2)) /
                           (plus.strain - minus.strain);
    const double expected =
        mode == StrainMode::axial_zz ? l.kn / l.a : 0.5 * l.kt / l.a - l.f0 / (l.a * l.a);
    EXPECT_NEAR(modulus / expected, 1.0, 1e-7) << to_string(mode);
    // One-sided moduli differ only at O(ξ).
    EXPECT_NEAR(plus.affine_modulus / expected, 1.0, 1e-5) << to_string(mode);
  }
}

// The affine moduli of the probe are those the verification rows check (affine_moduli.md:
// symmetric strain, spins zero, forces evaluated once) plus the turn of the pre-stress by the
// simple shear's rotation: G_xz = C_xzxz − (σ_zz − σ_xx)/2, G_yz = C_yzyz − (σ_zz − σ_yy)/2,
// M_z = C_zzzz. A jittered polydisperse Hertz–Mindlin FCC crystal (anisotropic pre-stress),
// against the core's symmetric-strain response of verification/emt_checks.
TEST(StaticProbe, AffineModuliAreTheVerificationOnesPlusThePreStressTurn) {
  namespace ref = verification;
  ref::PackingSpec spec;
  spec.cells = 3;
  State state = ref::make_fcc_packing(spec);
  Physics physics;
  const double e = 70.0e9, nu = 0.2;
  physics.law = compose_contact_law(
      HertzNormal{ref::effective_young_modulus(e, nu, e, nu)},
      MindlinTangential{ref::effective_shear_modulus(ref::shear_modulus(e, nu), nu,
                                                     ref::shear_modulus(e, nu), nu),
                        std::tan(0.36)},
      NoRolling{}, NoTwisting{});
  prepare(state, physics);
  physics.time_step = 0.2 * stiffness_time_step(state, physics.law);
  prepare(state, physics);
  const Mat3 sigma0 = love_weber_stress(state);
  // ξ: overlaps change by ≲ 1e-5 of themselves (δ/R ≈ 3e-3), far inside the linear range.
  const double xi = 1e-8;
  const ref::ModuliMatrix c = ref::affine_moduli_from_core(state, physics, xi);
  RelaxSettings settings;
  settings.max_steps = 0;
  struct Row {
    StrainMode mode;
    int a;
    int column;
    double turn;
  };
  for (const Row& r : {Row{StrainMode::axial_zz, 2, 2, 0.0},
                       Row{StrainMode::shear_xz, 0, 4, -0.5 * (sigma0(2, 2) - sigma0(0, 0))},
                       Row{StrainMode::shear_yz, 1, 3, -0.5 * (sigma0(2, 2) - sigma0(1, 1))}}) {
    const auto plus = static_probe(state, physics, r.mode, xi, settings, sigma0);
    const auto minus = static_probe(state, physics, r.mode, -xi, settings, sigma0);
    const double factor = r.mode == StrainMode::axial_zz ? 1.0 : 0.5;
    const double probe = factor *
                         (plus.affine_stress_change(r.a, 2) - minus.affine_stress_change(r.a, 2)) /
                         (plus.strain - minus.strain);
    // Row 3a + 2 (σ_az) of the response to the symmetric unit strain (ε̂_az = ε̂_za = ½ for
    // shear): C_azaz for shear, C_zzzz for the axial mode.
    const double expected = c(3 * r.a + 2, r.column) + r.turn;
    std::printf("%s: probe %.6e Pa, verification %.6e Pa + turn %.3e Pa\n",
                to_string(r.mode).c_str(), probe, c(3 * r.a + 2, r.column), r.turn);
    // Both are central differences of the same kernel at the same ξ: they differ by the
    // rounding of positions, ~ε|x|/(ξ ℓ) ≈ 1e-7 relative (measured ≤ 5e-7). The turn is only
    // ≈ 3e-6 of G in this nearly isotropic crystal; the check is on the spins: held spins
    // would add the rotation's tangential load, ~ +100 % (the SC test above).
    EXPECT_NEAR(probe / expected, 1.0, 1e-5) << to_string(r.mode);
  }
}

TEST(StaticProbe, RelaxedAxialModulusOfALatticeEqualsAffine) {
  Lattice l = simple_cubic(3, 0.6);
  RelaxSettings settings;
  settings.unbalanced_force = 1e-9;
  settings.max_steps = 20000;
  const DegradationCurve d =
      degradation_curve(l.state, l.physics, StrainMode::axial_zz, {1e-7, 1e-6, 1e-5}, settings);
  ASSERT_EQ(d.modulus.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(d.affine_modulus[i] / (l.kn / l.a), 1.0, 1e-6)
        << i << " relaxed " << d.modulus[i] << " steps " << d.modulus_plus[i];
    EXPECT_NEAR(d.modulus[i] / d.affine_modulus[i], 1.0, 1e-5);
  }
  EXPECT_TRUE(d.plateau.found);
  EXPECT_NEAR(d.velocity, std::sqrt(d.plateau.modulus / d.bulk_density), 1e-9 * d.velocity);
  EXPECT_LT(d.noise_floor, 1e-9 * l.f0 / (l.a * l.a));
}

// Every sphere of the periodic simple cubic lattice turned by the same angle θ about y: by
// translation symmetry each net force vanishes (they are equal and sum to zero), while the four
// bonds normal to y each carry f_t = k_t·2ℓθ and add 4ℓf_t of torque per sphere. A criterion on
// forces alone stops at once; relax has to undo the turn first.
TEST(StaticProbe, RelaxWaitsForTheTorques) {
  Lattice l = simple_cubic(3, 0.6);
  State& s = l.state;
  const double lever = 0.5 * l.a;                         // ℓ = |d|/2 for equal spheres
  const double theta = 0.5 * l.f0 / (l.kt * 2.0 * lever); // f_t = f0/2
  const int steps = 10;
  std::fill(s.particles.motion.begin(), s.particles.motion.end(), Motion::kinematic);
  std::fill(s.particles.angular_velocity.begin(), s.particles.angular_velocity.end(),
            Vec3(0.0, theta / (steps * l.physics.time_step), 0.0));
  for (int k = 0; k < steps; ++k)
    advance(s, l.physics);
  std::fill(s.particles.motion.begin(), s.particles.motion.end(), Motion::free);
  std::fill(s.particles.angular_velocity.begin(), s.particles.angular_velocity.end(), Vec3::Zero());
  prepare(s, l.physics);

  RelaxSettings settings;
  settings.unbalanced_force = 1e-9;
  settings.max_steps = 0; // the ratios of the turned lattice, no step
  const RelaxOutcome start = relax(s, l.physics, settings);
  // Forces: the rounding of the overlaps from the positions, ε|x|/δ0 ≈ 7e-12 (measured 3e-12):
  // below 1e-10, ten times under the tolerance, so a force criterion alone would stop here.
  EXPECT_LT(start.unbalanced_force_ratio, 1e-10);
  // Torques: 4ℓf_t per sphere over ⟨|f_c|⟩R, ⟨|f_c|⟩ = (2√(f0² + f_t²) + f0)/3 (the x and z
  // bonds turned, the y bond not), R = (a + δ0)/2. The turn is integrated in 10 steps of the
  // stored tangential force: rounding only, 1e-9.
  const double ft = 0.5 * l.f0;
  const double mean_force = (2.0 * std::hypot(l.f0, ft) + l.f0) / 3.0;
  const double radius = s.particles.radius[0];
  EXPECT_NEAR(start.unbalanced_torque_ratio / (4.0 * lever * ft / (mean_force * radius)), 1.0,
              1e-9);
  EXPECT_FALSE(start.converged);

  settings.max_steps = 20000;
  const RelaxOutcome out = relax(s, l.physics, settings);
  ASSERT_TRUE(out.converged);
  EXPECT_GT(out.steps, 0);
  EXPECT_LT(out.unbalanced_torque_ratio, 1e-9);
  // The turn is undone: the tangential forces, f_t ∝ torque, are back to ≲ the tolerance × f0.
  double shear = 0.0;
  for (std::size_t k = 0; k < s.contacts.size(); ++k)
    shear = std::max(shear, s.contacts.shear_force[k].norm());
  EXPECT_LT(shear, 1e-8 * l.f0);
}

// The same turned lattice relaxed with step_fraction 0.5: the lattice's Δt is 0.2 × 2/ω_max, so
// the relaxation steps at 2.5× it and takes fewer steps to the same criterion, with the turn
// undone as well; the physics' Δt is the caller's afterwards.
TEST(StaticProbe, LargerRelaxationStepUndoesTheTurnInFewerSteps) {
  const auto turned = [] {
    Lattice l = simple_cubic(3, 0.6);
    const double theta = 0.5 * l.f0 / (l.kt * l.a);
    std::fill(l.state.particles.motion.begin(), l.state.particles.motion.end(), Motion::kinematic);
    std::fill(l.state.particles.angular_velocity.begin(), l.state.particles.angular_velocity.end(),
              Vec3(0.0, theta / (10 * l.physics.time_step), 0.0));
    for (int k = 0; k < 10; ++k)
      advance(l.state, l.physics);
    std::fill(l.state.particles.motion.begin(), l.state.particles.motion.end(), Motion::free);
    std::fill(l.state.particles.angular_velocity.begin(), l.state.particles.angular_velocity.end(),
              Vec3::Zero());
    prepare(l.state, l.physics);
    return l;
  };
  RelaxSettings settings;
  settings.unbalanced_force = 1e-9;
  settings.max_steps = 20000;
  Lattice scene = turned();
  const RelaxOutcome at_scene_step = relax(scene.state, scene.physics, settings);
  Lattice larger = turned();
  const double scene_step = larger.physics.time_step;
  settings.step_fraction = 0.5;
  const RelaxOutcome at_larger_step = relax(larger.state, larger.physics, settings);
  EXPECT_EQ(larger.physics.time_step, scene_step);
  ASSERT_TRUE(at_scene_step.converged);
  ASSERT_TRUE(at_larger_step.converged);
  EXPECT_LT(at_larger_step.unbalanced_torque_ratio, 1e-9);
  EXPECT_LT(at_larger_step.steps, at_scene_step.steps);
  double shear = 0.0;
  for (std::size_t k = 0; k < larger.state.contacts.size(); ++k)
    shear = std::max(shear, larger.state.contacts.shear_force[k].norm());
  EXPECT_LT(shear, 1e-8 * larger.f0);
}

TEST(StaticProbe, LogSpacing) {
  const auto xi = log_spaced(1e-8, 1e-4, 4);
  ASSERT_EQ(xi.size(), 17u);
  EXPECT_DOUBLE_EQ(xi.front(), 1e-8);
  EXPECT_NEAR(xi.back(), 1e-4, 1e-18);
  EXPECT_NEAR(xi[4], 1e-7, 1e-20);
}

TEST(Plateau, FirstFlatRunAfterNoise) {
  // Noisy at small ξ, flat between 1e-7 and 1e-6, degrading above.
  const std::vector<double> xi = {1e-8, 3e-8, 1e-7, 2e-7, 5e-7, 1e-6, 3e-6, 1e-5};
  const std::vector<double> m = {1.3, 0.7, 1.001, 0.998, 1.002, 0.996, 0.95, 0.8};
  const Plateau p = detect_plateau(xi, m, {0.01, 3});
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.first, 2u);
  EXPECT_EQ(p.last, 5u);
  EXPECT_DOUBLE_EQ(p.from, 1e-7);
  EXPECT_DOUBLE_EQ(p.to, 1e-6);
  EXPECT_NEAR(p.modulus, (1.001 + 0.998 + 1.002 + 0.996) / 4, 1e-15);
  EXPECT_FALSE(detect_plateau(xi, {1, 2, 3, 4, 5, 6, 7, 8}).found);
}

} // namespace
} // namespace granwave::probes
