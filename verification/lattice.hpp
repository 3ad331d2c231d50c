// Lattice dynamics of identical spheres with normal, tangential, rolling and twisting springs
// and rotations, as pure functions (verification_formulas §1a–c, §5): 1D chain spectra, the 6×6
// Bloch dynamical matrix of any Bravais lattice, long-wavelength speeds and elastic constants,
// and ω_max for the critical time step 2/ω_max.
#pragma once

#include "src/vec.hpp"

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace granwave::verification {

// ---- 1D monatomic chain (§1a) -------------------------------------------------------------

// ω(q) = 2√(k/m)|sin(qa/2)| [rad/s].
double monatomic_chain_frequency(double stiffness, double mass, double spacing, double wavenumber);
// Exact spectra of finite chains of N masses, ascending [rad/s]:
// periodic ring, q_j = 2πj/(Na), j = 0…N−1;
std::vector<double> ring_frequencies(int count, double stiffness, double mass);
// fixed–fixed (N+1 springs), ω_j = 2√(k/m) sin(jπ/(2(N+1))), j = 1…N;
std::vector<double> fixed_fixed_frequencies(int count, double stiffness, double mass);
// free–free (N−1 springs), ω_j = 2√(k/m) sin(jπ/(2N)), j = 0…N−1.
std::vector<double> free_free_frequencies(int count, double stiffness, double mass);

// ---- contact springs of a lattice (§0, §1c) ------------------------------------------------

// Stiffnesses of every bond of a lattice of identical spheres. The contact point sits at the
// lever arm ℓ from each centre (ℓ = R for the textbook formulas; the core uses R − δ/2).
// A compressive pre-force F₀ at bond length r adds the geometric stiffness −(F₀/r)(I − nn) on
// the centre displacements (§0): zero for the textbook formulas.
struct LatticeSprings {
  double normal_stiffness = 0.0;     // k_n [N/m]
  double tangential_stiffness = 0.0; // k_t [N/m]
  double rolling_stiffness = 0.0;    // k_r [N·m/rad], M = −k_r (I − nn)(θ_j − θ_i)
  double twisting_stiffness = 0.0;   // k_tw [N·m/rad], M = −k_tw n n·(θ_j − θ_i)
  double lever_arm = 0.0;            // ℓ [m]
  double normal_force = 0.0;         // F₀ [N], compressive (repulsive) pre-force
};

// A Bravais lattice of identical spheres: one branch vector d from each ±d neighbour pair.
struct SphereLattice {
  std::vector<Vec3> half_neighbors; // d [m], the set N/2 of §1c
  double mass = 0.0;                // m [kg]
  double inertia = 0.0;             // I [kg·m²]
  LatticeSprings springs;
};

// Chain along x with spacing a (neighbour a x̂); simple cubic with edge a (±a x̂, ŷ, ẑ); FCC with
// conventional cube edge A (12 neighbours (A/2)(±1, ±1, 0) and permutations, distance A/√2);
// BCC with cube edge a (below).
SphereLattice sphere_chain(double spacing, double mass, double inertia, const LatticeSprings& s);
SphereLattice simple_cubic_lattice(double spacing, double mass, double inertia,
                                   const LatticeSprings& s);
SphereLattice fcc_lattice(double cube_edge, double mass, double inertia, const LatticeSprings& s);
// BCC with cube edge a: 8 neighbours (a/2)(±1, ±1, ±1) at distance a√3/2.
SphereLattice bcc_lattice(double cube_edge, double mass, double inertia, const LatticeSprings& s);

// ---- Bloch dynamical matrix (§1c) -----------------------------------------------------------

using BlochMatrix = Eigen::Matrix<std::complex<double>, 6, 6>;
using BlochVector = Eigen::Matrix<std::complex<double>, 6, 1>;

// D(q) of ω² M X = D X for X = (U, Θ) e^{i(q·x − ωt)}, assembled from the contact energy
// ½k_n(n·Δ)² + ½k_t|(I−nn)Δ|² + ½k_r|(I−nn)(θ_j−θ_i)|² + ½k_tw(n·(θ_j−θ_i))²
// − ½(F₀/r)|(I−nn)(u_j−u_i)|², Δ = u_j − u_i + ℓ n×(θ_i + θ_j), summed over all neighbours
// [N/m, N, N·m]. Equals the half-set closed forms D_UU, D_UΘ, D_ΘΘ of §1c for F₀ = 0.
BlochMatrix dynamical_matrix(const SphereLattice& lattice, const Vec3& wavevector);

struct BlochModes {
  Eigen::Matrix<double, 6, 1> frequency; // ω, ascending [rad/s] (negative ω² reported as −√|ω²|)
  BlochMatrix amplitude;                 // columns X = (U, Θ) = M^{-1/2} y, y unit eigenvectors
};
// Eigen-solve of the Hermitian M^{-1/2} D M^{-1/2} (Eigen SelfAdjointEigenSolver).
BlochModes bloch_modes(const SphereLattice& lattice, const Vec3& wavevector);

// Wavevectors allowed by a periodic supercell of n×n×n cubic cells of edge a (q·(n a ê) ∈ 2πℤ),
// q = 2π/(n a)(i, j, k) with i, j, k = 0 … period·n − 1: period 1 for SC, 2 for FCC (whose
// reciprocal lattice repeats every 4π/A).
std::vector<Vec3> supercell_wavevectors(int cells, double cube_edge, int period);

// Largest ω over the given wavevectors [rad/s] (rotations included), and where it occurs.
struct MaxFrequency {
  double frequency = 0.0; // ω_max [rad/s]
  Vec3 wavevector = Vec3::Zero();
  int branch = 0;
};
MaxFrequency max_frequency(const SphereLattice& lattice, const std::vector<Vec3>& wavevectors);

// ---- 1D sphere chain closed forms (§1b) -----------------------------------------------------

// Transverse–rotational pair (v, φ_z) at wavenumber q, spacing a, lever R, I = βmR²:
// ω²_± = ½(D₁₁+D₂₂) ± √(¼(D₁₁−D₂₂)² + |D₁₂|²). Returns {ω_−, ω_+} [rad/s].
struct BranchPair {
  double lower = 0.0, upper = 0.0;
};
BranchPair chain_transverse_rotational(double tangential_stiffness, double rolling_stiffness,
                                       double mass, double inertia, double lever_arm,
                                       double spacing, double wavenumber);

// ---- long-wavelength limits and elastic constants (§1c) -------------------------------------

// The three acoustic phase speeds ω/q along `direction` at |q| = 1e-4 × 2π/|d|min (O(q²)
// dispersion: relative error ≲ 1e-8), ascending [m/s].
Eigen::Vector3d long_wavelength_speeds(const SphereLattice& lattice, const Vec3& direction);

struct CubicElasticConstants {
  double c11 = 0.0, c12 = 0.0, c44 = 0.0; // [Pa]
};
// FCC (rotations relaxed): C₁₁ = 2(k_n+k_t)/A, C₁₂ = (k_n−k_t)/A, C₄₄ = (k_n+k_t)/A.
CubicElasticConstants fcc_elastic_constants(double normal_stiffness, double tangential_stiffness,
                                            double cube_edge);
// BCC (rotations relaxed): C₁₁ = (2k_n+4k_t)/(3a), C₁₂ = 2(k_n−k_t)/(3a), C₄₄ = (2k_n+k_t)/(3a):
// C_ijkl = (1/V) Σ_{N/2} |d|² [(k_n−k_t) n_i n_j n_k n_l + k_t ¼(δ_ik n_j n_l + δ_il n_j n_k +
// δ_jk n_i n_l + δ_jl n_i n_k)] (the tangential spring sees (I − nn)εd: a cubic fabric turns
// no spin under symmetric ε) with V = a³/2, |d|² = 3a²/4 and n = (±1, ±1, ±1)/√3. The same sum
// gives the FCC and SC forms here; k_t = 0 gives the Cauchy relation C₁₁ = C₁₂ = C₄₄ = 2k_n/(3a).
CubicElasticConstants bcc_elastic_constants(double normal_stiffness, double tangential_stiffness,
                                            double cube_edge);
// SC: C₁₁ = k_n/a, C₁₂ = 0, C₄₄ = k_t/(2a).
CubicElasticConstants sc_elastic_constants(double normal_stiffness, double tangential_stiffness,
                                           double spacing);
// C₁₁, C₁₂, C₄₄ = ρ c² from the long-wavelength speeds of any cubic lattice: [100] L → C₁₁,
// [100] T → C₄₄, [110] L → (C₁₁+C₁₂+2C₄₄)/2. density ρ = mass per volume [kg/m³].
CubicElasticConstants elastic_constants_from_speeds(const SphereLattice& lattice, double density);

// FCC [100] long-wavelength speeds: c_L = 2R√((k_n+k_t)/m), c_T = (A/2)√((k_n+k_t)/m) [m/s].
struct WaveSpeeds {
  double longitudinal = 0.0, transverse = 0.0;
};
WaveSpeeds fcc_speeds_100(double normal_stiffness, double tangential_stiffness, double mass,
                          double cube_edge);
// SC [100]: c_L = a√(k_n/m), c_T = a√(k_t/(2m)) [m/s].
WaveSpeeds sc_speeds_100(double normal_stiffness, double tangential_stiffness, double mass,
                         double spacing);

// ---- time step (§5) -------------------------------------------------------------------------

// Velocity Verlet / leapfrog: a mode of true ω is observed at ω̃ = (2/Δt) arcsin(ωΔt/2); the
// inverse ω = (2/Δt) sin(ω̃Δt/2) [rad/s].
double verlet_true_frequency(double observed_frequency, double time_step);

} // namespace granwave::verification
