// Verification checks of Hertzian effective medium theory (verification_formulas §2): the
// pressure–contact identity, the affine moduli of a packing against its contact sums (derivation
// in affine_moduli.md), and relaxed DEM moduli of random isotropic packings against EMT.
#pragma once

#include "src/build_state.hpp"
#include "src/physics.hpp"
#include "src/state.hpp"
#include "verification/check_report.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace granwave::verification {

// Moduli as the response −Δσ_ij/η to the six symmetric unit strains ε̂ (xx, yy, zz, yz, xz,
// xy; off-diagonal ones with ε̂_ab = ε̂_ba = ½): row 3i + j, column the strain [Pa].
using ModuliMatrix = Eigen::Matrix<double, 9, 6>;

// The six symmetric unit strains in the column order of ModuliMatrix.
Mat3 unit_strain(int mode);

// Isotropic projections of a moduli matrix: K = C_iijj/9, G = (C_ijij − C_iijj/3)/10 [Pa].
struct IsotropicModuli {
  double bulk = 0.0, shear = 0.0;
};
IsotropicModuli isotropic_projection(const ModuliMatrix& c);

// The core's response: a copy of the state is strained by ±η ε̂ through the cell (positions and
// h mapped by I ± η ε̂, L = ±η ε̂/Δt, zero velocities and spins, Coulomb cap lifted), forces
// evaluated once with compute_forces, and −(σ₊ − σ₋)/(2η) from the Love–Weber stress.
ModuliMatrix affine_moduli_from_core(const State& state, const Physics& physics, double strain);

// The same moduli summed over the touching contacts (affine_moduli.md): Born term with the
// contacts' k_n, k_t, and, when with_prestress, the geometric term of F_n, the rotation of the
// stored F_s, F ⊗ Δd and −σ tr ε.
ModuliMatrix affine_moduli_from_contacts(const State& state, const ContactLawVariant& law,
                                         bool with_prestress);

// Largest strain η for which every touching contact changes its overlap by at most
// `relative_change` of itself and no open Verlet pair closes (|Δd| ≤ η ℓ per unit strain),
// bounded below by `floor` (rounding of positions).
double linear_strain_amplitude(const State& state, double relative_change, double floor);

// A random isotropic monodisperse Hertz–Mindlin packing, the scene of
// cases/verification/emt_packing.yaml (glass, R = 0.5 mm, friction angle 0.5 rad) with `count`
// spheres and `seed`: generated loose (src/packing.hpp), servo-compressed isotropically to
// `pressure` by the compress stage of src/protocol.hpp, relaxed. Throws InputError naming the
// case file when it is not a monodisperse scene with a compress stage.
struct EmtPacking {
  Simulation simulation;
  granwave::Material material; // of the scene
  double radius = 0.0;         // R [m]
  double pressure = 0.0;       // target [Pa]
  double solid_fraction = 0.0; // φ_s [-]
  double coordination = 0.0;   // Z = 2 N_c / N [-]
  double wall_s = 0.0;
};
EmtPacking make_emt_packing(std::int64_t count, double pressure, std::uint64_t seed);

std::vector<CheckRow> emt_pressure_identity_check(const CheckOptions& options);
CheckResult emt_packing_check(const CheckOptions& options);

} // namespace granwave::verification
