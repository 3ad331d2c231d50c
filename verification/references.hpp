// Analytical references for the verification checks, as pure functions (verification_formulas
// §0 effective quantities, §3 Hertz impact and rigid-body oblique impact, §5 time steps, §1a
// chain).
#pragma once

namespace granwave::verification {

// ---- effective quantities (§0) ------------------------------------------------------------
// A rigid wall is a body with infinite radius, mass and modulus (pass
// std::numeric_limits<double>::infinity()).

double shear_modulus(double young_modulus, double poisson_ratio); // G = E/(2(1+ν)) [Pa]
double sphere_mass(double radius, double density);                // m = (4/3)πR³ρ [kg]
double effective_radius(double radius_i, double radius_j);        // R* = R_iR_j/(R_i+R_j) [m]
double effective_mass(double mass_i, double mass_j);              // m* = m_im_j/(m_i+m_j) [kg]
// E* = [(1−ν_i²)/E_i + (1−ν_j²)/E_j]⁻¹ [Pa]
double effective_young_modulus(double young_i, double poisson_i, double young_j, double poisson_j);
// G* = [(2−ν_i)/G_i + (2−ν_j)/G_j]⁻¹ [Pa]
double effective_shear_modulus(double shear_i, double poisson_i, double shear_j, double poisson_j);

// Linearised Hertz normal stiffness k_n = 2E*√(R*δ) [N/m] and Mindlin no-slip tangential
// stiffness k_t = 8G*√(R*δ) [N/m] at overlap δ.
double hertz_normal_stiffness(double effective_modulus, double effective_radius, double overlap);
double mindlin_tangential_stiffness(double effective_shear_modulus, double effective_radius,
                                    double overlap);
// F_n = (4/3)E*√R* δ^{3/2} [N] and U = (8/15)E*√R* δ^{5/2} [J].
double hertz_normal_force(double effective_modulus, double effective_radius, double overlap);
double hertz_potential_energy(double effective_modulus, double effective_radius, double overlap);

// ---- Hertz impact without damping (§3) ----------------------------------------------------

// ∫₀¹ (1 − x^{5/2})^{−1/2} dx = (2/5) B(2/5, 1/2) = 1.471638…, from the Gamma function.
double hertz_time_integral();
// 2.868266… = 2 (15/16)^{2/5} ∫₀¹ (1 − x^{5/2})^{−1/2} dx, the coefficient of the power-law form.
double hertz_time_coefficient();

struct HertzImpact {
  double max_overlap = 0.0;  // δ_max = (15 m* v₀² / (16 E* √R*))^{2/5} [m]
  double max_force = 0.0;    // F_max = (4/3) E* √R* δ_max^{3/2} [N]
  double contact_time = 0.0; // t_c = 2 (δ_max/v₀) ∫₀¹(1−x^{5/2})^{−1/2}dx [s]
};
// m* δ̈ = −(4/3)E*√R* δ^{3/2}, δ̇(0) = v₀ (relative normal approach speed).
HertzImpact hertz_impact(double effective_mass, double effective_radius, double effective_modulus,
                         double approach_speed);
// t_c = 2.868266 (m*² / (R* E*² v₀))^{1/5} [s] (the LIGGGHTS "Hertz time" form).
double hertz_contact_time(double effective_mass, double effective_radius, double effective_modulus,
                          double approach_speed);
// t_c = 2.943275 δ_max / v₀ [s].
double hertz_contact_time_from_overlap(double max_overlap, double approach_speed);

// ---- rigid-body oblique impact in the gross-sliding regime (§3, Chung–Ooi tests 4–8) --------
// Solid spheres (I = (2/5)mR²), normal restitution e, friction coefficient μ (= tan of the
// friction angle). Changes are magnitudes; their direction opposes the initial slip u of the
// contact point, so Δv_t = −|Δv_t| sgn u and, in the 2D convention u = v_t + Rω, RΔω = −|RΔω| sgn
// u.

struct GrossSlidingImpact {
  bool gross_sliding = false;            // the slip never stops during the impact
  double tangential_velocity_change = 0; // |Δv_t| = μ(1+e)V_n [m/s] (each sphere)
  double spin_change_times_radius = 0;   // |RΔω| = (5/2)μ(1+e)V_n [m/s] (each sphere)
};

// Sphere on a rigid wall, normal speed V_n, initial contact-point slip speed |u_c|.
// Gross sliding iff |u_c| ≥ (7/2)μ(1+e)V_n.
GrossSlidingImpact sphere_wall_gross_sliding(double normal_speed, double slip_speed,
                                             double friction_coefficient, double restitution);
// Two identical spheres each approaching at V_n (relative 2V_n), relative slip |u_rel|.
// J_n = m(1+e)V_n, Δu_rel = 7J_t/m; gross sliding iff |u_rel| ≥ 7μ(1+e)V_n.
GrossSlidingImpact two_sphere_gross_sliding(double normal_speed, double slip_speed,
                                            double friction_coefficient, double restitution);
// Sphere–wall without initial spin: e_t = v_t'/v_t = 1 − μ(1+e)V_n/|v_t| (gross sliding).
double sphere_wall_tangential_restitution(double normal_speed, double tangential_speed,
                                          double friction_coefficient, double restitution);
// Sphere–wall: β = −u_c'/u_c = χ − 1 with χ = (7/2)μ(1+e)V_n/|u_c| (gross sliding).
double sphere_wall_slip_reversal(double normal_speed, double slip_speed,
                                 double friction_coefficient, double restitution);

// ---- time steps (§5) and chain frequencies (§1a) ------------------------------------------

// Rayleigh time step T_R = π R √(ρ/G) / (0.1631ν + 0.876605) [s] (YADE's constant).
double rayleigh_time_step(double radius, double density, double shear_modulus,
                          double poisson_ratio);
// P-wave time step Δt_p = R √(ρ/E) [s] (YADE PWaveTimeStep).
double p_wave_time_step(double radius, double density, double young_modulus);
// 1D monatomic chain (spring k, mass m): ω_max = 2√(k/m) [rad/s] at the zone boundary, and the
// velocity-Verlet stability limit 2/ω_max = √(m/k) [s].
double chain_max_frequency(double stiffness, double mass);
double chain_critical_time_step(double stiffness, double mass);
// Observed frequency of a mode of true frequency ω under velocity Verlet:
// ω̃ = (2/Δt) arcsin(ωΔt/2) [rad/s] (§1a).
double verlet_observed_frequency(double omega, double time_step);

} // namespace granwave::verification
