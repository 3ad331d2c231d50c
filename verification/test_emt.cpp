// Unit tests of the Hertzian EMT references (emt.hpp) against the test vector of
// verification_formulas §2 ([NUM] emt.cpp, 7 digits: 1e-6 relative covers rounding) and the
// algebraic identities stated there (rounding only).
#include "verification/emt.hpp"
#include "verification/emt_checks.hpp"
#include "verification/lattice.hpp"
#include "verification/lattice_checks.hpp"
#include "verification/references.hpp"

#include <cmath>
#include <gtest/gtest.h>

namespace granwave::verification {
namespace {

constexpr double table = 1e-6;
void expect_relative(double value, double reference, double tolerance) {
  EXPECT_LE(std::abs(value / reference - 1.0), tolerance) << value << " vs " << reference;
}

// Glass G_s = 29 GPa, ν = 0.2, ρ_s = 2500, φ_s = 0.64 (porosity 0.36), Z = 6, P = 100 kPa,
// R = 0.1 mm.
constexpr double g = 29e9, nu = 0.2, rho = 2500.0, phi_s = 0.64, z = 6.0, p = 1e5, r = 1e-4;

TEST(Emt, HertzMindlinTestVector) {
  const EmtModuli m = hertz_mindlin_emt(g, nu, 1.0 - phi_s, z, p);
  expect_relative(m.bulk, 2.217696e8, table);
  expect_relative(m.shear_rough, 3.104775e8, table);
  expect_relative(m.shear_smooth, 1.330618e8, table);
  expect_relative(m.shear_rough / m.bulk, 3.0 * (5.0 - 4.0 * nu) / (5.0 * (2.0 - nu)), 1e-12);
  expect_relative(m.shear_smooth, 0.6 * m.bulk, 1e-12);
  // Wave speeds: ρ_bulk = φ_s ρ_s, v_p = √((K + 4G/3)/ρ), v_s = √(G/ρ) (5 digits in §2).
  const double density = phi_s * rho;
  expect_relative(std::sqrt((m.bulk + 4.0 * m.shear_rough / 3.0) / density), 630.35, 1e-5);
  expect_relative(std::sqrt(m.shear_rough / density), 440.51, 1e-5);
  expect_relative(std::sqrt(m.shear_smooth / density), 288.38, 2e-5);
}

TEST(Emt, WaltonMakseDigbyAgreeWithHertzMindlin) {
  const EmtModuli hm = hertz_mindlin_emt(g, nu, 1.0 - phi_s, z, p);
  const EmtModuli w = walton_emt(g, nu, 1.0 - phi_s, z, p);
  expect_relative(w.bulk, hm.bulk, 1e-12);
  expect_relative(w.shear_rough, hm.shear_rough, 1e-12);
  expect_relative(w.shear_smooth, hm.shear_smooth, 1e-12);
  const EmtModuli mk = makse_emt(g, nu, phi_s, z, p);
  expect_relative(mk.bulk, hm.bulk, 1e-12);
  expect_relative(mk.shear_rough, hm.shear_rough, 1e-12);
  expect_relative(mk.shear_smooth, hm.shear_smooth, 1e-12);
  // Digby with a₀ → 0 is Hertz–Mindlin without tangential stiffness (smooth, G = 3K/5).
  const EmtModuli d = digby_emt(g, nu, 1.0 - phi_s, z, p, 0.0);
  expect_relative(d.bulk, hm.bulk, 1e-12);
  expect_relative(d.shear_rough, hm.shear_smooth, 1e-12);
  // Bonded contacts stiffen both moduli.
  const EmtModuli bonded = digby_emt(g, nu, 1.0 - phi_s, z, p, 1e-3);
  EXPECT_GT(bonded.bulk, d.bulk);
  EXPECT_GT(bonded.shear_rough, d.shear_rough);
  // Slip factor: f = 1 rough, f = 0 smooth (rockphypy's code, §0 trap 4).
  expect_relative(hertz_mindlin_shear(g, nu, 1.0 - phi_s, z, p, 1.0), hm.shear_rough, 1e-15);
  expect_relative(hertz_mindlin_shear(g, nu, 1.0 - phi_s, z, p, 0.0), hm.shear_smooth, 1e-15);
}

TEST(Emt, ContactLevelFormAndOverlap) {
  const double e = 2.0 * g * (1.0 + nu);
  expect_relative(emt_mean_contact_force(p, phi_s, z, r), 3.272492e-3, table);
  const double overlap = emt_overlap(e, nu, p, phi_s, z, r);
  expect_relative(overlap, 4.509184e-8, table);
  const double e_star = effective_young_modulus(e, nu, e, nu);
  const double g_star = effective_shear_modulus(g, nu, g, nu);
  const double r_star = effective_radius(r, r);
  const double kn = hertz_normal_stiffness(e_star, r_star, overlap);
  const double kt = mindlin_tangential_stiffness(g_star, r_star, overlap);
  expect_relative(kn, 1.088609e5, table);
  expect_relative(kt, 9.676526e4, table);
  // The Hertz force at that overlap is the mean contact force (identity of §2).
  expect_relative(hertz_normal_force(e_star, r_star, overlap),
                  emt_mean_contact_force(p, phi_s, z, r), 1e-12);
  // Contact-level moduli with the code's own stiffnesses equal the material forms.
  const EmtModuli c = contact_emt(kn, kt, phi_s, z, r);
  const EmtModuli hm = hertz_mindlin_emt(g, nu, 1.0 - phi_s, z, p);
  expect_relative(c.bulk, hm.bulk, 1e-12);
  expect_relative(c.shear_rough, hm.shear_rough, 1e-12);
  expect_relative(c.shear_smooth, hm.shear_smooth, 1e-12);
}

// The isotropic projection returns K and G of an isotropic tensor, λδ_ijδ_kl + G(δ_ikδ_jl +
// δ_ilδ_jk), to rounding.
TEST(AffineModuli, IsotropicProjectionOfAnIsotropicTensor) {
  const double bulk = 3.1e8, shear = 1.7e8, lame = bulk - 2.0 * shear / 3.0;
  ModuliMatrix c;
  for (int mode = 0; mode < 6; ++mode) {
    const Mat3 e = unit_strain(mode);
    const Mat3 sigma = lame * e.trace() * Mat3::Identity() + 2.0 * shear * e;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        c(3 * i + j, mode) = sigma(i, j);
  }
  const IsotropicModuli iso = isotropic_projection(c);
  expect_relative(iso.bulk, bulk, 1e-14);
  expect_relative(iso.shear, shear, 1e-14);
}

// Born moduli of an FCC crystal summed over its contacts against the closed forms of
// formulas §1c (C₁₁ = 2(k_n+k_t)/A, C₁₂ = (k_n−k_t)/A, C₄₄ = (k_n+k_t)/A). Affine and relaxed
// constants coincide here: by inversion symmetry a symmetric strain puts no net torque or force
// on any sphere. The crystal's bond is 2R − δ₀ with δ₀ = 1e-6 R, the closed forms use the same
// A, so only rounding remains (1e-12).
TEST(AffineModuli, BornTermOfFccCrystalEqualsClosedForms) {
  CrystalSpec spec;
  spec.tangential_ratio = 0.8;
  const Crystal crystal = make_crystal(spec);
  const ModuliMatrix born = affine_moduli_from_contacts(crystal.state, crystal.physics.law, false);
  const double kn = spec.normal_stiffness, kt = spec.tangential_ratio * kn;
  const CubicElasticConstants c = fcc_elastic_constants(kn, kt, crystal.cube_edge);
  expect_relative(born(0, 0), c.c11, 1e-12); // σ_xx from ε_xx
  expect_relative(born(0, 1), c.c12, 1e-12); // σ_xx from ε_yy
  expect_relative(born(1, 5), c.c44, 1e-12); // σ_xy from the xy mode (ε_xy = ε_yx = ½)
  expect_relative(born(8, 2), c.c11, 1e-12); // σ_zz from ε_zz
}

} // namespace
} // namespace granwave::verification
