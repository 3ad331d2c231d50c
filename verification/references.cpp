// Analytical references (verification_formulas §0, §1a, §3, §5): closed forms only, no DEM.
#include "verification/references.hpp"

#include <cmath>
#include <numbers>

namespace granwave::verification {
namespace {

// 1/(1/a + 1/b) with an infinite partner (rigid wall) giving a, as the limit does.
double harmonic_pair(double a, double b) {
  if (std::isinf(a)) return b;
  if (std::isinf(b)) return a;
  return a * b / (a + b);
}

} // namespace

double shear_modulus(double young_modulus, double poisson_ratio) {
  return young_modulus / (2.0 * (1.0 + poisson_ratio));
}

double sphere_mass(double radius, double density) {
  return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

double effective_radius(double radius_i, double radius_j) {
  return harmonic_pair(radius_i, radius_j);
}

double effective_mass(double mass_i, double mass_j) {
  return harmonic_pair(mass_i, mass_j);
}

double effective_young_modulus(double young_i, double poisson_i, double young_j, double poisson_j) {
  return 1.0 / ((1.0 - poisson_i * poisson_i) / young_i + (1.0 - poisson_j * poisson_j) / young_j);
}

double effective_shear_modulus(double shear_i, double poisson_i, double shear_j, double poisson_j) {
  return 1.0 / ((2.0 - poisson_i) / shear_i + (2.0 - poisson_j) / shear_j);
}

double hertz_normal_stiffness(double effective_modulus, double effective_radius, double overlap) {
  return 2.0 * effective_modulus * std::sqrt(effective_radius * overlap);
}

double mindlin_tangential_stiffness(double effective_shear_modulus, double effective_radius,
                                    double overlap) {
  return 8.0 * effective_shear_modulus * std::sqrt(effective_radius * overlap);
}

double hertz_normal_force(double effective_modulus, double effective_radius, double overlap) {
  return 4.0 / 3.0 * effective_modulus * std::sqrt(effective_radius) * std::pow(overlap, 1.5);
}

double hertz_potential_energy(double effective_modulus, double effective_radius, double overlap) {
  return 8.0 / 15.0 * effective_modulus * std::sqrt(effective_radius) * std::pow(overlap, 2.5);
}

double hertz_time_integral() {
  // (2/5) B(2/5, 1/2), B(a, b) = Γ(a)Γ(b)/Γ(a+b): substitute y = x^{5/2} in the integral.
  return 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
}

double hertz_time_coefficient() {
  return 2.0 * std::pow(15.0 / 16.0, 0.4) * hertz_time_integral();
}

HertzImpact hertz_impact(double effective_mass, double effective_radius, double effective_modulus,
                         double approach_speed) {
  HertzImpact h;
  // Energy balance ½m*v₀² = (8/15)E*√R* δ_max^{5/2}.
  h.max_overlap = std::pow(15.0 * effective_mass * approach_speed * approach_speed /
                               (16.0 * effective_modulus * std::sqrt(effective_radius)),
                           0.4);
  h.max_force = hertz_normal_force(effective_modulus, effective_radius, h.max_overlap);
  h.contact_time = hertz_contact_time_from_overlap(h.max_overlap, approach_speed);
  return h;
}

double hertz_contact_time(double effective_mass, double effective_radius, double effective_modulus,
                          double approach_speed) {
  return hertz_time_coefficient() *
         std::pow(effective_mass * effective_mass /
                      (effective_radius * effective_modulus * effective_modulus * approach_speed),
                  0.2);
}

double hertz_contact_time_from_overlap(double max_overlap, double approach_speed) {
  return 2.0 * hertz_time_integral() * max_overlap / approach_speed;
}

GrossSlidingImpact sphere_wall_gross_sliding(double normal_speed, double slip_speed,
                                             double friction_coefficient, double restitution) {
  GrossSlidingImpact g;
  const double impulse_per_mass = friction_coefficient * (1.0 + restitution) * normal_speed;
  // Δu_c = Δv_t + RΔω = (1 + 5/2) J_t/m: sliding lasts while the slip has not been used up.
  g.gross_sliding = std::abs(slip_speed) >= 3.5 * impulse_per_mass;
  g.tangential_velocity_change = impulse_per_mass;
  g.spin_change_times_radius = 2.5 * impulse_per_mass;
  return g;
}

GrossSlidingImpact two_sphere_gross_sliding(double normal_speed, double slip_speed,
                                            double friction_coefficient, double restitution) {
  GrossSlidingImpact g;
  // J_n = m(1+e)V_n; each sphere: Δv_t = J_t/m, RΔω = (5/2)J_t/m; Δu_rel = 2·(1 + 5/2) J_t/m.
  const double impulse_per_mass = friction_coefficient * (1.0 + restitution) * normal_speed;
  g.gross_sliding = std::abs(slip_speed) >= 7.0 * impulse_per_mass;
  g.tangential_velocity_change = impulse_per_mass;
  g.spin_change_times_radius = 2.5 * impulse_per_mass;
  return g;
}

double sphere_wall_tangential_restitution(double normal_speed, double tangential_speed,
                                          double friction_coefficient, double restitution) {
  return 1.0 -
         friction_coefficient * (1.0 + restitution) * normal_speed / std::abs(tangential_speed);
}

double sphere_wall_slip_reversal(double normal_speed, double slip_speed,
                                 double friction_coefficient, double restitution) {
  const double chi =
      3.5 * friction_coefficient * (1.0 + restitution) * normal_speed / std::abs(slip_speed);
  return chi - 1.0;
}

double rayleigh_time_step(double radius, double density, double shear_modulus,
                          double poisson_ratio) {
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) /
         (0.1631 * poisson_ratio + 0.876605);
}

double p_wave_time_step(double radius, double density, double young_modulus) {
  return radius * std::sqrt(density / young_modulus);
}

double chain_max_frequency(double stiffness, double mass) {
  return 2.0 * std::sqrt(stiffness / mass);
}

double chain_critical_time_step(double stiffness, double mass) {
  return 2.0 / chain_max_frequency(stiffness, mass);
}

double verlet_observed_frequency(double omega, double time_step) {
  return 2.0 / time_step * std::asin(0.5 * omega * time_step);
}

} // namespace granwave::verification
