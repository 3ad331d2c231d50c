// Time-step estimates (SCIENCE §2, verification_formulas §5). Velocity Verlet / leapfrog on the
// linearised contact dynamics is stable for Δt < Δt_cr = 2/ω_max, ω_max the largest
// eigenfrequency of M⁻¹K including rotational degrees of freedom.
#pragma once

#include "contact_law.hpp"
#include "state.hpp"

#include <Eigen/Dense>

namespace granwave {

// YADE's PWaveTimeStep: min_i R_i √(ρ_i/E), with ρ_i from each particle's mass and radius [s].
double p_wave_time_step(const Particles& particles, double young_modulus);

// Lower bound of 2/ω_max from Gershgorin's theorem on M^{-1/2} K M^{-1/2} [s] (cheap, safe):
// each contact's 12×12 block's absolute row sums, in closed form, added per particle (at least
// the matrix's own absolute row sums); infinity when no contact carries stiffness.
double gershgorin_time_step(const State& state, const ContactLawVariant& law);

// 2/ω_max with ω_max² estimated as θ + ‖Ky − θy‖ after Lanczos on M^{-1/2} K M^{-1/2} (θ the
// largest Ritz value, a lower bound of ω_max², y its Ritz vector; the residual term keeps an
// unconverged iteration on the safe side) [s]; stops at a residual of 1e-10 θ or after
// `iterations` Lanczos steps.
// K is the tangent stiffness of the touching contacts: k_n, k_t as last evaluated, rolling and
// twisting stiffnesses of the law, lever arms R − δ/2; the geometric (pre-stress) term is left
// out (O(δ/R), verification_formulas §0). Kinematic particles are held.
double stiffness_time_step(const State& state, const ContactLawVariant& law, int iterations = 200);

// The time step of a relaxation (relax_step_fraction, src/scene.hpp): `fraction` × 2/ω_max of
// `state` where that exceeds `scene_step`, else `scene_step` [s]; `scene_step` too in a scene
// with walls, whose contacts the estimate leaves out. The estimate is Lanczos
// stopped after 30 iterations: its θ + residual lies above the converged ω_max², so the step
// errs small, and it costs a few steps where the converged one costs ~40 (1,000-sphere
// glass-bead RV). Rounded down to a multiple of scene_step/32, so that the last bits of the
// estimate, which differ between builds (FMA contraction), do not reach the trajectory.
double relaxation_time_step(const State& state, const ContactLawVariant& law, double scene_step,
                            double fraction);

// The matrix of stiffness_time_step, dense, on the 6N coordinates (√m u, √I θ) of each particle
// in turn: for checks on small systems (6N × 6N doubles).
Eigen::MatrixXd mass_weighted_stiffness(const State& state, const ContactLawVariant& law);

// Stiffness-based critical value used by the guard: the Gershgorin bound when it already
// exceeds `time_step`, else the power-iteration value.
double critical_time_step(const State& state, const ContactLawVariant& law, double time_step);

} // namespace granwave
