// P = (1/3V) Σ_c F_c·ℓ_c (identity, rounding) and P = φ_s Z ⟨F_n⟩/(4πR²) (O(δ/R): ℓ_c = 2R − δ_c)
// on a jittered, randomly overlapped monodisperse Hertz packing (verification_formulas §2).
#include "verification/emt_checks.hpp"

#include "src/integrator.hpp"
#include "src/physics.hpp"
#include "src/stress.hpp"
#include "verification/collision_checks.hpp"
#include "verification/references.hpp"

#include <chrono>
#include <cmath>
#include <numbers>

namespace granwave::verification {

std::vector<CheckRow> emt_pressure_identity_check(const CheckOptions& options) {
  const std::string name = "emt_pressure_identity";
  const auto start = std::chrono::steady_clock::now();
  PackingSpec spec;
  spec.cells = options.quick ? 2 : 3;
  spec.spread = 0.0; // identical radii: the monodisperse form applies
  spec.jitter = 1e-3;
  spec.seed = 7;
  State s = make_fcc_packing(spec);
  Physics ph;
  ph.law = compose_contact_law(HertzNormal{effective_young_modulus(70e9, 0.2, 70e9, 0.2)},
                               NoTangential{}, NoRolling{}, NoTwisting{});
  prepare(s, ph);
  const Measures m = measure(s);
  const ContactList& c = s.contacts;
  const double volume = s.cell.volume();
  double virial = 0.0, force_sum = 0.0, max_overlap = 0.0;
  long touching = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.overlap[k] <= 0.0) continue;
    virial += c.force[k].dot(c.branch[k]); // F_c·ℓ_c, ℓ_c = d_c (frictionless: F ∥ d)
    force_sum += c.normal_force[k];
    max_overlap = std::max(max_overlap, c.overlap[k]);
    ++touching;
  }
  const double pressure = virial / (3.0 * volume);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                          .count();
  std::vector<CheckRow> rows;
  // tr σ/3 of the Love–Weber stress is the same sum in another order: rounding (≤ 1e-13 for a
  // few hundred positive terms); 1e-10 as in the issue.
  rows.push_back(compare_row(name, "love_weber_mean_stress", "Pa", m.mean_stress, pressure, 1e-10,
                             wall));
  const double radius = s.particles.radius[0];
  const double n = static_cast<double>(s.particles.size());
  const double solid_fraction = n * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3) / volume;
  const double z = 2.0 * static_cast<double>(touching) / n;
  const double emt = solid_fraction * z * (force_sum / static_cast<double>(touching)) /
                     (4.0 * std::numbers::pi * radius * radius);
  // φ_s Z⟨F⟩/(4πR²) = (2R/3V) Σ F_c, while the virial uses ℓ_c = 2R − δ_c: they differ by
  // Σ F_c δ_c / Σ F_c 2R ≤ δ_max/(2R).
  rows.push_back(compare_row(name, "phi_z_mean_force_form", "Pa", emt, pressure,
                             0.5 * max_overlap / radius, wall));
  return rows;
}

} // namespace granwave::verification
