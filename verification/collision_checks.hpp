// Verification checks that run the core on two-body collisions and small packings and compare
// with the analytical references of references.hpp (verification_formulas §3, §5, §6 items 2, 4,
// 8).
#pragma once

#include "src/state.hpp"
#include "verification/check_report.hpp"
#include "verification/references.hpp"

#include <cstdint>
#include <limits>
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

// A general two-sphere impact: sphere 0 at the box centre, sphere 1 on +x, touching after
// 0.37 Δt; sphere 1 is held (kinematic, zero velocity: a wall when its radius is large) when
// `held`. Hertz normal with E* (rigid partner when held), Mindlin tangential with G* and the
// friction angle when friction_angle is finite, no damping. Δt = t_c/steps_per_contact with t_c
// the Hertz contact time for the normal approach speed (v_0 − v_1)·x̂ > 0.
struct ImpactSetup {
  double radius_0 = 1e-3, radius_1 = 1e-3; // [m]
  Material material{70.0e9, 0.3, 2500.0};
  double friction_angle = std::numeric_limits<double>::quiet_NaN(); // μ [rad]; NaN: frictionless
  bool held = false;                                                // sphere 1 kinematic
  Vec3 velocity_0 = Vec3::Zero(), velocity_1 = Vec3::Zero();        // [m/s]
  Vec3 spin_0 = Vec3::Zero(), spin_1 = Vec3::Zero();                // [rad/s]
  double steps_per_contact = 100.0;
};
struct ImpactOutcome {
  Vec3 velocity_0, velocity_1, spin_0, spin_1; // after separation [m/s, rad/s]
  double max_overlap = 0.0;                    // δ_max, parabola through the peak samples [m]
  double max_force = 0.0;                      // F_max [N]
  double contact_time = 0.0;                   // t_c, interpolated sign changes [s]
  HertzImpact reference;         // analytic δ_max, F_max, t_c for the normal approach
  double sliding_fraction = 0.0; // touching steps at the Coulomb cap [-]
  double time_step = 0.0;        // [s]
  double wall_s = 0.0;           // [s]
};
// Throws std::runtime_error when the pair does not start apart and separate again.
ImpactOutcome run_two_sphere_impact(const ImpactSetup& setup);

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
CheckResult hertz_collision_check(const CheckOptions& options);
std::vector<CheckRow> oblique_gross_sliding_check(const CheckOptions& options);
CheckResult energy_conservation_check(const CheckOptions& options);
std::vector<CheckRow> stability_guard_check(const CheckOptions& options);

} // namespace granwave::verification
