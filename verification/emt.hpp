// Hertzian effective medium theory for random isotropic packings of identical spheres under
// isotropic pressure P (verification_formulas §2): Hertz–Mindlin (Mavko), Walton, Digby, Makse
// and the contact-level (affine, Voigt) forms. Convention traps of §0 are fixed by the argument
// names: `porosity` φ (Mavko, Walton, Digby) vs `solid_fraction` φ_s = 1 − φ (Makse, contacts).
#pragma once

namespace granwave::verification {

struct EmtModuli {
  double bulk = 0.0;         // K [Pa]
  double shear_rough = 0.0;  // G, no-slip tangential contacts [Pa]
  double shear_smooth = 0.0; // G, frictionless contacts: (3/5) K [Pa]
};

// Mavko: K = [Z²(1−φ)²G_s²P/(18π²(1−ν)²)]^{1/3},
// G = (5−4ν)/(5(2−ν)) [3Z²(1−φ)²G_s²P/(2π²(1−ν)²)]^{1/3} (rough).
EmtModuli hertz_mindlin_emt(double grain_shear_modulus, double poisson_ratio, double porosity,
                            double coordination, double pressure);
// Reduced shear factor f ∈ [0, 1] (Bachrach & Avseth): f = 1 rough, f = 0 smooth (the code
// convention of rockphypy, not its docstring: §0 trap 4) [Pa].
double hertz_mindlin_shear(double grain_shear_modulus, double poisson_ratio, double porosity,
                           double coordination, double pressure, double slip_factor);
// Walton (1987): A, B from G_s and the grain Lamé λ; K = (1/6)[3(1−φ)²Z²P/(π⁴B²)]^{1/3},
// G_rough = (3/5)K(5B+A)/(2B+A), G_smooth = (3/5)K.
EmtModuli walton_emt(double grain_shear_modulus, double poisson_ratio, double porosity,
                     double coordination, double pressure);
// Digby (1981), initially bonded contacts of radius a₀ = bonded_ratio·R: d/R from
// (d/R)³ + (3/2)(a₀/R)²(d/R) = 3π(1−ν)P/(2Z(1−φ)G_s); b = √(d² + a₀²), S_n = 4G_s b/(1−ν)
// (twice the pair stiffness 2E*b: §0 trap 3), S_τ = 8G_s a₀/(2−ν); K = Z(1−φ)S_n/(12πR),
// G = Z(1−φ)(S_n + 1.5S_τ)/(20πR). Returned in shear_rough; shear_smooth = (3/5)K.
EmtModuli digby_emt(double grain_shear_modulus, double poisson_ratio, double porosity,
                    double coordination, double pressure, double bonded_ratio);
// Makse et al. (2004) notation: k_n = 4G_s/(1−ν), k_t = 8G_s/(2−ν) (material constants, not
// contact stiffnesses: §0 trap 2); K = (k_n/12π)(φ_sZ)^{2/3}(6πP/k_n)^{1/3},
// G = ((k_n + 1.5k_t)/20π)(φ_sZ)^{2/3}(6πP/k_n)^{1/3}.
EmtModuli makse_emt(double grain_shear_modulus, double poisson_ratio, double solid_fraction,
                    double coordination, double pressure);
// Contact-level (affine) form with the code's own pair stiffnesses K_n, K_t [N/m]:
// K = φ_sZK_n/(6πR), G = φ_sZ(2K_n + 3K_t)/(20πR); shear_smooth uses K_t = 0.
EmtModuli contact_emt(double normal_stiffness, double tangential_stiffness, double solid_fraction,
                      double coordination, double radius);
// P = φ_s Z ⟨F_n⟩/(4πR²) inverted: ⟨F_n⟩ = 4πR²P/(φ_s Z) [N].
double emt_mean_contact_force(double pressure, double solid_fraction, double coordination,
                              double radius);
// Equal overlaps: δ/R = [6√2π(1−ν²)P/(φ_s Z E)]^{2/3}; returns δ [m].
double emt_overlap(double young_modulus, double poisson_ratio, double pressure,
                   double solid_fraction, double coordination, double radius);

} // namespace granwave::verification
