// Verification checks that run the probes (probes/) on Hertz–Mindlin crystals against the Bloch
// dynamical matrix of lattice.hpp (verification_formulas §1c–d, §4 items 1 and 3, §6 items 5–6):
// the FFT + Lorentzian ridge of S(k, ω) along [001] and [110] (and SC [001]), its convergence
// with record length and column length, FCC elastic constants from static probes, and
// time-of-flight sound speeds in a long bar.
#pragma once

#include "src/physics.hpp"
#include "src/state.hpp"
#include "verification/check_report.hpp"
#include "verification/lattice.hpp"

namespace granwave::verification {

// Crystal orientations of a column whose propagation axis is z: FCC with z = [001] (cubic cell
// A, 4-site basis), FCC with z = [110] (orthorhombic cell A/√2 × A × A/√2 along [1−10], [001],
// [110], 2-site basis), simple cubic with z = [001].
enum class ColumnOrientation { fcc_001, fcc_110, sc_001 };

// A periodic crystal of glass spheres (E = 70 GPa, ν = 0.2, ρ = 2500 kg/m³, R = 0.5 mm) with
// Hertz–Mindlin contacts (friction angle 0.5 rad), every nearest pair closed by δ₀, `cells`
// unit cells along z and a fixed width across.
struct WaveColumn {
  State state;
  Physics physics;       // Δt = 0.2 × the core's stiffness estimate
  SphereLattice lattice; // Bloch lattice in the column frame: the contacts' k_n, k_t, ℓ, F₀
  double plane_spacing = 0.0; // s: distance between lattice planes normal to z [m]
  int planes = 0;             // along z
  double cube_edge = 0.0;     // a (SC) or A (FCC) [m]
};
WaveColumn make_wave_column(ColumnOrientation orientation, int cells, double overlap);

// ω of the acoustic Bloch branch at q ẑ polarised mostly along `axis` (column frame) [rad/s].
double acoustic_branch_frequency(const SphereLattice& lattice, double wavenumber, int axis);

CheckResult lattice_spectrum_check(const CheckOptions& options);
std::vector<CheckRow> fcc_elastic_constants_check(const CheckOptions& options);
std::vector<CheckRow> time_of_flight_check(const CheckOptions& options);

} // namespace granwave::verification
