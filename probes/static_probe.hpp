// Static probes (SCIENCE §5): on a copy of a State, a small strain increment of the cell
// (Δε_zz, or simple shear Δε_xz, Δε_yz), relaxation, and the moduli from the Love–Weber
// stress change: M_z = Δσ_zz/Δε_zz, G_xz = Δτ_xz/(2Δε_xz), G_yz = Δτ_yz/(2Δε_yz) with Δτ the
// symmetric part ½(Δσ_xz + Δσ_zx) (SCIENCE §5: the Love–Weber stress of a packing with
// rotations is not symmetric; its skew part ½(Δσ_xz − Δσ_zx) is reported separately); also
// the unrelaxed (affine) moduli, degradation curves over ξ and the elastic plateau.
//
// Conventions (SCIENCE §3): compression positive for strain and stress. A probe of magnitude ξ
// maps cell and positions by F = I + ∇u with ∂u_z/∂z = −ξ (axial) or ∂u_x/∂z = −2ξ (shear xz,
// γ = 2ξ; yz alike), so that ξ > 0 raises σ_zz or σ_xz. σ_ab = (1/V) Σ_c f_a d_b: σ_xz is the
// x-traction on planes normal to z, the one an S wave travelling along z feels; after
// relaxation σ is symmetric to within the torque density.
#pragma once

#include "src/physics.hpp"
#include "src/state.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace granwave::probes {

enum class StrainMode { axial_zz, shear_xz, shear_yz };
std::string to_string(StrainMode mode);

// Displacement gradient ∇u of a probe of magnitude ξ (convention above).
Mat3 probe_displacement_gradient(StrainMode mode, double magnitude);

struct RelaxSettings {
  double damping = 0.7; // Cundall λ during relaxation [-]
  // Stop when ⟨|F_net|⟩/⟨|f_c|⟩ and ⟨|τ_net|⟩/(⟨|f_c|⟩⟨R⟩) both fall below [-].
  double unbalanced_force = 1.0e-5;
  std::int64_t max_steps = 200000;
  std::int64_t check_every = 50;
  std::int64_t strain_steps = 10; // steps over which the affine increment is applied
  // Δt of the relaxation as a fraction of 2/ω_max of the state at each check, where that exceeds
  // the physics' Δt (key step_fraction; src/scene.hpp, relax_step_fraction); 0: off [-].
  double step_fraction = 0.0;
};

struct RelaxOutcome {
  double unbalanced_force_ratio = 0.0; // ⟨|F_net|⟩/⟨|f_c|⟩ over free particles [-]
  double unbalanced_torque_ratio = 0.0; // ⟨|τ_net|⟩/(⟨|f_c|⟩⟨R⟩) over free particles [-]
  std::int64_t steps = 0;
  bool converged = false;
};

// Runs `state` with damping and no cell motion until the unbalanced-force and unbalanced-torque
// ratios are both below the tolerance (checked every `check_every` steps) or max_steps. The
// torque scale ⟨|f_c|⟩⟨R⟩ is the moment of a mean contact force at the contact point: the
// torque ratio is then the same fraction of a typical contact load as the force ratio,
// independent of units and particle size, so one tolerance serves both. Without it a crystal
// or packing whose forces balance by symmetry while its spins do not would stop at once.
RelaxOutcome relax(State& state, const Physics& physics, const RelaxSettings& settings);

struct StaticProbeResult {
  StrainMode mode = StrainMode::axial_zz;
  double magnitude = 0.0;                    // ξ requested (signed) [-]
  double strain = 0.0;                       // Δε_zz or Δε_xz measured from h (signed) [-]
  Mat3 affine_stress_change = Mat3::Zero();  // Δσ before relaxation, particles held [Pa]
  Mat3 relaxed_stress_change = Mat3::Zero(); // Δσ after relaxation, minus the control [Pa]
  double affine_modulus = 0.0;  // M or G from the symmetric part of the affine Δσ [Pa]
  double relaxed_modulus = 0.0; // M or G from the symmetric part of the relaxed Δσ [Pa]
  RelaxOutcome relaxation;
};

// One probe on a copy of `base` (which should be relaxed, with forces evaluated). The affine
// step holds every particle (kinematic, zero velocity and spin) while the cell and positions
// are mapped by ∇u over `strain_steps` steps of Δt (contact histories see the increment);
// then free particles are released and relaxed. `control_stress` is σ of the zero-strain
// control (relax(base) with the same settings): the relaxed Δσ is taken from it.
StaticProbeResult static_probe(const State& base, const Physics& physics, StrainMode mode,
                               double magnitude, const RelaxSettings& settings,
                               const Mat3& control_stress);

// ξ from `from` to `to`, log-spaced with `per_decade` points per decade (ends included).
std::vector<double> log_spaced(double from, double to, int per_decade);

struct PlateauSettings {
  double tolerance = 0.01; // relative spread allowed on the plateau [-]
  int min_points = 3;
};

struct Plateau {
  bool found = false;
  std::size_t first = 0, last = 0; // indices into the curve
  double modulus = 0.0;            // mean over the plateau: M^e [Pa]
  double from = 0.0, to = 0.0;     // ξ range [-]
};

// The first (smallest-ξ) run of ≥ min_points consecutive moduli whose spread
// (max − min)/mean stays within tolerance, extended as far as it goes.
Plateau detect_plateau(const std::vector<double>& magnitude, const std::vector<double>& modulus,
                       const PlateauSettings& settings = {});

struct DegradationCurve {
  StrainMode mode = StrainMode::axial_zz;
  std::vector<double> magnitude; // ξ > 0 [-]
  std::vector<double>
      modulus; // relaxed, from ±ξ: (Δσ(+ξ) − Δσ(−ξ))/(Δε(+ξ) − Δε(−ξ)) (×½ for shear) [Pa]
  std::vector<double> affine_modulus;              // the same for the affine Δσ [Pa]
  std::vector<double> modulus_plus, modulus_minus; // one-sided [Pa]
  // The same ±ξ differences of the skew part ½(Δσ_ab − Δσ_ba) (shear; 0 for axial) [Pa]
  std::vector<double> skew_modulus, affine_skew_modulus;
  std::vector<double> degradation; // ΔM/M^e = M/M^e − 1 [-] (empty without a plateau)
  Plateau plateau;
  double noise_floor = 0.0;  // |σ_control − σ_base| component used, Pa: the zero-strain drift
  double bulk_density = 0.0; // ρ_b = Σ m / V [kg/m³]
  double velocity = 0.0;     // √(M^e/ρ_b) (v_p for axial, v_s for shear) [m/s]
};

// The full curve at one state: one control relaxation, then ±ξ for every magnitude.
DegradationCurve degradation_curve(const State& base, const Physics& physics, StrainMode mode,
                                   const std::vector<double>& magnitudes,
                                   const RelaxSettings& settings,
                                   const PlateauSettings& plateau = {});

double bulk_density(const State& state); // Σ m / V [kg/m³]

} // namespace granwave::probes
