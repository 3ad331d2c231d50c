// Stability past the limit (verification_formulas §5, §6 item 8): guarded runs of the real
// integrator above the critical step with the guard's Δt pre-check off, and the DEM stability
// threshold measured by bisection on Δt against the core's estimators and a dense eigen-solve.
#pragma once

#include "src/physics.hpp"
#include "src/state.hpp"
#include "verification/check_report.hpp"

#include <cstdint>
#include <string>

namespace granwave::verification {

// The springs of one contact by closed forms of its overlap δ [m] and R* [m], independent of
// the core's per-contact stiffnesses: Hertz–Mindlin (k_n = 2E*a, k_t = 8G*a, a = √(R*δ),
// F = (4/3)E*√R* δ^{3/2}) when effective_young_modulus > 0, else the linear constants.
struct ReferenceSprings {
  double effective_young_modulus = 0.0; // E* [Pa]; 0: linear springs below
  double effective_shear_modulus = 0.0; // G* [Pa]
  double normal_stiffness = 0.0;        // k_n [N/m] (linear)
  double tangential_stiffness = 0.0;    // k_t [N/m] (linear)
  double rolling_stiffness = 0.0;       // k_r [N·m/rad]
  double twisting_stiffness = 0.0;      // k_tw [N·m/rad]
};

// Eigenvalues of the mass-weighted stiffness M^{-1/2} K M^{-1/2} of the touching contacts of a
// state (bonded fixed lists: every listed contact), assembled densely from ReferenceSprings,
// the lever arms R − δ/2 and the translational pre-stress term −(F/r)(I − nn), and solved with
// Eigen's SelfAdjointEigenSolver (≤ a few hundred spheres).
struct DenseSpectrum {
  double max_eigenvalue = 0.0;       // ω_max² [rad²/s²]
  double min_eigenvalue = 0.0;       // smallest ω² (< 0: mechanically unstable) [rad²/s²]
  double critical_time_step() const; // 2/ω_max [s]
};
DenseSpectrum dense_spectrum(const State& state, const ReferenceSprings& springs);

// A run of the real integrator with StabilityGuard::check_time_step off (only the state and
// energy criteria act), checked every `check_every` steps. reference_energy < 0 leaves the
// guard's budget at its default (the total energy at the first check); ≥ 0 sets it [J], with
// energy_growth the guard's factor [-] (stability_past_limit: the perturbation's energy about
// a pre-stressed equilibrium and the ×10 of the instability criterion).
struct GuardedRun {
  bool stopped = false;       // the guard threw StabilityError
  std::int64_t stop_step = 0; // steps run before the stop (or all of them) [-]
  bool finite = false;        // positions, velocities, spins, forces and energy finite then
  std::string message;
  double wall_s = 0.0;
};
GuardedRun run_guarded(State state, const Physics& physics, std::int64_t steps,
                       std::int64_t check_every = 10, double reference_energy = -1.0,
                       double energy_growth = 1.0e3);
// Band row stop_step ∈ [1, steps] that also fails unless the guard stopped the run with every
// value finite; the note holds the guard's message.
CheckRow guarded_stop_row(const std::string& name, const std::string& quantity,
                          const GuardedRun& run, std::int64_t steps);

// Decorated simple cubic binary crystal: large spheres (R_L) on the sites of a cubic lattice,
// small ones (R_S = size_ratio·R_L) at the edge midpoints, each small sphere between two large
// ones with overlap δ = overlap·R_S, no other pair touching (any size_ratio ≤ 1): every sphere
// is an inversion centre, so the state is in equilibrium under pre-force. Glass, Hertz–Mindlin
// with friction angle 0.5 rad, rotations free. cells³ cubic cells (4 cells³ spheres).
struct BinaryCrystal {
  State state;
  Physics physics;
  ReferenceSprings springs;
};
BinaryCrystal decorated_cubic_crystal(double size_ratio, int cells, double overlap);

CheckResult time_step_threshold_check(const CheckOptions& options);
std::vector<CheckRow> stability_past_limit_check(const CheckOptions& options);

} // namespace granwave::verification
