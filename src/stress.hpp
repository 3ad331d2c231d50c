// Macroscopic measures of a State (SCIENCE §3): Love–Weber stress with periodic branch vectors,
// p', q, porosity, coordination, unbalanced force ratio. Compression positive.
#pragma once

#include "state.hpp"

namespace granwave {

// σ = (1/V) Σ_c f_c ⊗ d_c over touching contacts, f_c on j from i, d_c = x_j + h·shift − x_i [Pa].
Mat3 love_weber_stress(const State& state);

// Kinetic stress (1/V) Σ_i m_i v_i ⊗ v_i of the fluctuation velocities [Pa], reported separately.
Mat3 kinetic_stress(const State& state);

// (1/V) Σ_i τ_i as an axial vector: equals the axial vector of the skew part of the Love–Weber
// stress, ε:σ = (1/V) Σ_c f_c × d_c (the torque identity) [Pa].
Vec3 torque_density(const State& state);
Vec3 skew_axial(const Mat3& sigma); // ε_kab σ_ab

struct Measures {
  Mat3 stress = Mat3::Zero();                 // σ [Pa]
  double mean_stress = 0.0;                   // p' = tr σ/3 [Pa]
  double deviatoric_stress = 0.0;             // q = √(3/2 s:s) [Pa]
  double signed_deviatoric_stress = 0.0;      // q_s = σ_zz − (σ_xx + σ_yy)/2 [Pa]
  double porosity = 0.0;                      // n = 1 − V_solid/V [-]
  double coordination = 0.0;                  // Z = 2 N_c / N [-]
  double coordination_without_rattlers = 0.0; // Z over particles with ≥ 2 contacts [-]
  double mean_overlap = 0.0;                  // ⟨δ⟩ over touching contacts [m]
  double unbalanced_force_ratio = 0.0;        // ⟨|F_net|⟩ / ⟨|f_c|⟩ over free particles [-]
  // ⟨|τ_net|⟩ / (⟨|f_c|⟩ ⟨R⟩) over free particles: the moment of a mean contact force at the
  // contact point as the scale, so the same tolerance serves forces and torques [-]
  double unbalanced_torque_ratio = 0.0;
  double kinetic_energy = 0.0;   // [J]
  double lateral_to_axial = 0.0; // K0 = (σ_xx + σ_yy)/(2 σ_zz) [-]
  Mat3 fabric = Mat3::Zero();    // ⟨n ⊗ n⟩ over touching contacts [-]
  long contacts = 0;             // touching contacts
};

Measures measure(const State& state);

// The one relaxation criterion of the protocol's relax stages, the strain path's increments and
// the probes (SCIENCE §2): the unbalanced force and torque ratios both below `tolerance`.
// Without the torque ratio a packing or crystal whose forces balance by symmetry while its
// spins do not would count as relaxed at once.
bool is_balanced(const Measures& m, double tolerance);

} // namespace granwave
