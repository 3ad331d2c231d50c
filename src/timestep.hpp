// Time-step estimates (SCIENCE §2, verification_formulas §5). Velocity Verlet / leapfrog on the
// linearised contact dynamics is stable for Δt < Δt_cr = 2/ω_max, ω_max the largest
// eigenfrequency of M⁻¹K including rotational degrees of freedom.
#pragma once

#include "contact_law.hpp"
#include "state.hpp"

namespace granwave {

// YADE's PWaveTimeStep: min_i R_i √(ρ_i/E), with ρ_i from each particle's mass and radius [s].
double p_wave_time_step(const Particles& particles, double young_modulus);

// Lower bound of 2/ω_max from Gershgorin's theorem on M^{-1/2} K M^{-1/2} [s] (cheap, safe);
// infinity when no contact carries stiffness.
double gershgorin_time_step(const State& state, const ContactLawVariant& law);

// 2/ω_max with ω_max² estimated as θ + ‖Ky − θy‖ after Lanczos on M^{-1/2} K M^{-1/2} (θ the
// largest Ritz value, a lower bound of ω_max², y its Ritz vector; the residual term keeps an
// unconverged iteration on the safe side) [s]; stops at a residual of 1e-10 θ or after
// `iterations` Lanczos steps.
// K is the tangent stiffness of the touching contacts: k_n, k_t as last evaluated, rolling and
// twisting stiffnesses of the law, lever arms R − δ/2; the geometric (pre-stress) term is left
// out (O(δ/R), verification_formulas §0). Kinematic particles are held.
double stiffness_time_step(const State& state, const ContactLawVariant& law, int iterations = 200);

// Stiffness-based critical value used by the guard: the Gershgorin bound when it already
// exceeds `time_step`, else the power-iteration value.
double critical_time_step(const State& state, const ContactLawVariant& law, double time_step);

} // namespace granwave
