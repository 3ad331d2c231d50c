// Verification checks that run the core on two-body collisions and small packings and compare
// with the analytical references of references.hpp (verification_formulas §3, §5, §6 items 2, 4,
// 8).
#pragma once

#include "src/state.hpp"
#include "verification/check_report.hpp"

#include <cstdint>
#include <vector>

namespace granwave::verification {

struct Material {
  double young_modulus; // E [Pa]
  double poisson_ratio; // ν [-]
  double density;       // ρ [kg/m³]
};

// Chung & Ooi (2011) test 1 materials, as in the YADE and Kratos ports (formulas §3 table).
inline constexpr Material chung_ooi_glass{48.0e9, 0.20, 2800.0};
inline constexpr Material chung_ooi_limestone{20.0e9, 0.25, 2500.0};
inline constexpr Material chung_ooi_aluminium{70.0e9, 0.30, 2699.0};

// What a binary Hertz collision measured: start/end from the linear interpolation of the overlap
// sign change, peaks from a parabola through the three samples around the largest overlap.
struct CollisionMeasurement {
  double max_overlap = 0.0;  // δ_max [m]
  double max_force = 0.0;    // F_max [N]
  double contact_time = 0.0; // t_c [s]
  double restitution = 0.0;  // e = |v'_rel| / |v_rel| [-]
  double time_step = 0.0;    // Δt [s]
  std::int64_t steps = 0;    // steps run
  double wall_s = 0.0;       // [s]
};

// Head-on impact of two identical spheres (Hertz normal only, undamped), relative approach
// speed v₀, time step Δt = t_c/steps_per_contact with t_c the analytic contact time.
CollisionMeasurement measure_hertz_collision(const Material& material, double radius,
                                             double approach_speed, double steps_per_contact);

// A periodic FCC block of cells³ conventional cells (4·cells³ spheres, nearest-neighbour
// distance 2R̄) with radii R̄(1 + ½ overlap (1 + spread·u)), u uniform in [−1, 1], so that every
// nearest pair overlaps by about overlap·R̄; positions jittered by jitter·R̄ per component;
// velocity and spin components uniform in [−speed, speed], [−spin, spin] with zero total
// momentum. Deterministic for a seed (own uniform from std::mt19937_64). Skin 0.1 R̄.
struct PackingSpec {
  int cells = 2;
  double radius = 1.0e-3;  // R̄ [m]
  double density = 2500.0; // ρ [kg/m³]
  double overlap = 3.0e-3; // mean δ/R̄ of nearest pairs [-]
  double spread = 0.5;     // relative spread of the overlaps [-]
  double jitter = 5.0e-4;  // position noise / R̄ [-]
  double speed = 0.0;      // [m/s]
  double spin = 0.0;       // [rad/s]
  std::uint64_t seed = 1;
};
State make_fcc_packing(const PackingSpec& spec);

// The checks registered in all_checks() (check_report.cpp).
std::vector<CheckRow> hertz_collision_check(const CheckOptions& options);
std::vector<CheckRow> oblique_gross_sliding_check(const CheckOptions& options);
std::vector<CheckRow> energy_conservation_check(const CheckOptions& options);
std::vector<CheckRow> stability_guard_check(const CheckOptions& options);

} // namespace granwave::verification
