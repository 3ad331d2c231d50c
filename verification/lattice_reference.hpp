// The Bloch reference of a lattice case file (packing.lattice of a scene, cases/README.md),
// rotations included: the crystal of lattice.hpp in the frame of the case's cell (z = the
// orientation, the axis of a probe column), with springs from the case's material and pre-overlap
// by the closed forms of verification_formulas §0 (never the core's per-contact stiffnesses), and
// the branches ω_b(k ẑ) with the polarisation of their eigenvectors.
#pragma once

#include "src/scene.hpp"
#include "verification/lattice.hpp"

#include <array>

namespace granwave::verification {

struct LatticeReference {
  SphereLattice lattice;        // neighbours in the cell frame [m]; springs of the closed forms
  Mat3 axes = Mat3::Identity(); // rows: the cell's x, y, z in crystal coordinates (unit)
  double cube_edge = 0.0;       // a [m]
  double radius = 0.0;          // R [m]
  double nearest = 0.0;         // r_nn [m]
  double overlap = 0.0;         // δ₀ = 2R − r_nn [m]
};

// From the scene alone: R (default r_nn/2), δ₀, m = (4/3)πR³ρ, I = (2/5)mR², lever ℓ = R − δ₀/2;
// Hertz: E* = E/(2(1 − ν²)), R* = R/2, a = √(R*δ₀), k_n = 2E*a, F₀ = (4/3)E*√R* δ₀^{3/2};
// Mindlin: G* = G/(2(2 − ν)), G = E/(2(1 + ν)), k_t = 8G*a; linear normal: k_n, F₀ = k_n δ₀;
// linear tangential: k_t; rolling k_r and twisting k_tw as written. Cell axes: [001]: x = [100],
// y = [010] (SC, BCC) or x = [110], y = [−110] (FCC); [110]: x = [1−10], y = [001]; [111]:
// x = [1−10], y = [11−2]. Throws std::invalid_argument when the packing is not a lattice.
LatticeReference lattice_reference(const Scene& scene);

// One Bloch branch at k ẑ: ω and how the kinetic energy m|U|² + I|Θ|² of its eigenvector splits
// between the translations along x, y, z and the rotations (fractions summing to 1).
struct ColumnMode {
  double frequency = 0.0;                                // ω [rad/s]
  Eigen::Vector3d translation = Eigen::Vector3d::Zero(); // [-]
  double rotation = 0.0;                                 // [-]
};
// The six branches at k ẑ, ascending in ω.
std::array<ColumnMode, 6> column_modes(const SphereLattice& lattice, double wavenumber);

// Below this kinetic-energy fraction a translation component counts as absent from a mode
// (numerically zero: the symmetry classes of k along [001], [110], [111] separate exactly).
inline constexpr double polarisation_threshold = 1e-8;

// ω of the acoustic branch polarised along `axis` (0, 1, 2 = x, y, z of the cell) at k ẑ
// [rad/s]: the lowest mode with a translation along `axis`. Along these axes every symmetry
// class holding a translation holds one acoustic branch, and the optical branches it couples to
// repel it upwards (anticrossing), so the acoustic branch is the lowest of its class.
double acoustic_frequency(const SphereLattice& lattice, double wavenumber, int axis);

} // namespace granwave::verification
