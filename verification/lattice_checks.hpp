// Verification checks that run the DEM core on periodic SC and FCC crystals with linear springs
// against the Bloch dynamical matrix of lattice.hpp (verification_formulas §1c, §4 item 2, §5,
// §6 items 5 and 8): mode projection and the 2/ω_max stability limit.
#pragma once

#include "src/physics.hpp"
#include "src/state.hpp"
#include "verification/check_report.hpp"
#include "verification/lattice.hpp"

namespace granwave::verification {

enum class CrystalKind { simple_cubic, fcc };

// A periodic crystal of cells³ cubic cells of identical spheres on exact lattice sites with
// nearest-neighbour distance r = 2R − δ₀, so every nearest pair is closed by the overlap δ₀
// (zero net force by symmetry) and carries F₀ = k_n δ₀. Linear springs: LinearNormal,
// LinearTangential without Coulomb cap, elastic rolling without cap, elastic twisting.
struct CrystalSpec {
  CrystalKind kind = CrystalKind::fcc;
  int cells = 2;
  double radius = 1.0e-3;          // R [m]
  double density = 2500.0;         // ρ [kg/m³]
  double overlap = 1.0e-6;         // δ₀/R [-]
  double normal_stiffness = 1.0e5; // k_n [N/m]
  double tangential_ratio = 0.0;   // k_t/k_n [-]
  double rolling_ratio = 0.0;      // k_r/(k_n R²) [-]
  double twisting_ratio = 0.0;     // k_tw/(k_n R²) [-]
  // Zero pre-force (overlap 0): the nearest pairs become a fixed contact list whose springs
  // carry tension and never open (DESIGN.md), so a mode's stretched half-cycle keeps its spring.
  bool bonded = false;
};

struct Crystal {
  State state;
  Physics physics;
  SphereLattice lattice; // as the core sees it: lever ℓ = R − δ₀/2, pre-force F₀ = k_n δ₀
  SphereLattice ideal;   // textbook: lever R, no pre-force (the O(δ/R) reference)
  double cube_edge = 0.0; // a (SC) or A (FCC) [m]
  int cells = 0;          // cubic cells per side
  int period = 1;         // reciprocal period of supercell_wavevectors (1 SC, 2 FCC)
};
Crystal make_crystal(const CrystalSpec& spec);

// Seeds the standing wave Re(X e^{iq·x}) of Bloch mode `branch` at q as velocities (zero
// displacement) with displacement amplitude amplitude·δ₀ (amplitude·1e-6 R when bonded), runs
// `periods` periods at Δt = fraction·2/ω_max, and measures ω from the projected coordinate a_n
// (kinetic-metric projection on the seeded pattern) by the exact three-term recurrence of velocity
// Verlet on one mode, a_{n+1} + a_{n−1} = 2cos(ω̃Δt) a_n (least squares), then ω = √(2(1 − cos
// ω̃Δt))/Δt, i.e. the correction ω = (2/Δt) sin(ω̃Δt/2) of §1a.
struct ModeMeasurement {
  double frequency = 0.0; // ω from the run, Verlet-corrected [rad/s]
  double bloch = 0.0;     // ω of the Bloch matrix with ℓ, F₀ [rad/s]
  double ideal = 0.0;     // ω of the textbook Bloch matrix [rad/s]
  double residual = 0.0;  // rms recurrence residual / rms a: 0 for a single mode [-]
  double time_step = 0.0; // [s]
  std::int64_t steps = 0;
  double wall_s = 0.0;
};
ModeMeasurement measure_bloch_mode(const Crystal& crystal, const Vec3& wavevector, int branch,
                                   double fraction, double periods, double amplitude = 1e-2);
// The same on any state of a crystal (e.g. a lattice case file's column) with its Bloch lattice
// `lattice` (and `ideal` for ModeMeasurement::ideal), run at the given Δt; amplitude in units
// of F₀/k_n (δ₀ for linear springs, ⅔δ₀ for Hertz; bonded lists: of 1e-6 R).
ModeMeasurement measure_bloch_mode(const State& state, const Physics& physics,
                                   const SphereLattice& lattice, const SphereLattice& ideal,
                                   const Vec3& wavevector, int branch, double time_step,
                                   double periods, double amplitude);

std::vector<CheckRow> lattice_mode_projection_check(const CheckOptions& options);
std::vector<CheckRow> lattice_stability_check(const CheckOptions& options);

} // namespace granwave::verification
