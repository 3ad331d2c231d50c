// The fixed (bonded) contact list: linear springs that carry tension and never open, for
// lattices at zero pre-force (DESIGN.md, verification option).
#include "src/integrator.hpp"
#include "src/neighbor_list.hpp"
#include "src/physics.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <stdexcept>

namespace granwave {
namespace {

constexpr double radius = 1.0e-3;   // R [m]
constexpr double density = 2500.0;  // ρ [kg/m³]
constexpr double stiffness = 1.0e6; // k_n [N/m]

// Two equal spheres exactly touching along x (zero pre-force), bonded by one fixed contact,
// moving apart with relative speed v0.
State bonded_pair(double relative_speed) {
  State s;
  s.cell.h = 40.0 * radius * Mat3::Identity();
  const Vec3 centre = Vec3::Constant(20.0 * radius);
  s.particles.add_sphere(centre - radius * Vec3::UnitX(), radius, density);
  s.particles.add_sphere(centre + radius * Vec3::UnitX(), radius, density);
  s.particles.velocity[0] = Vec3(-0.5 * relative_speed, 0.0, 0.0);
  s.particles.velocity[1] = Vec3(0.5 * relative_speed, 0.0, 0.0);
  s.contacts.push_back_key(0, 1, IVec3::Zero());
  s.neighbors.fixed = true;
  rebuild_gather_index(s.neighbors, s.particles.size(), s.contacts);
  return s;
}

// The pair's oscillation: ω² = 2k/m for the stretch, Δt = 0.05/ω, relative speed v0 for an
// amplitude of about 1 % of R.
struct PairMotion {
  double mass = density * 4.0 / 3.0 * M_PI * radius * radius * radius; // [kg]
  double omega = std::sqrt(2.0 * stiffness / mass);                    // [rad/s]
  double dt = 0.05 / omega;                                            // [s]
  double v0 = 1.0e-2 * radius * omega;                                 // [m/s]
};

Physics linear_physics(double dt) {
  Physics ph;
  ph.law = ContactLaw<LinearNormal, NoTangential, NoRolling, NoTwisting>{{stiffness}, {}, {}, {}};
  ph.time_step = dt;
  return ph;
}

// The stretch u = |d| − 2R obeys u'' = −ω² u with ω² = 2k/m. Velocity Verlet turns this into
// the recurrence u_{n+1} − 2u_n + u_{n−1} = −(ωΔt)² u_n, whose solution from u_0 = 0,
// u_1 = Δt v0 is u_n = Δt v0 sin(nθ)/sin θ with cos θ = 1 − (ωΔt)²/2: exact, so the simulated
// stretch must follow it to round-off, through tension (u > 0) and compression alike.
TEST(BondedContacts, PairOscillatesThroughTensionAsTheVerletRecurrence) {
  const PairMotion pm;
  const double omega = pm.omega, dt = pm.dt, v0 = pm.v0;
  State s = bonded_pair(v0);
  const Physics physics = linear_physics(dt);
  prepare(s, physics);
  const double theta = std::acos(1.0 - 0.5 * (omega * dt) * (omega * dt));
  const double amplitude = dt * v0 / std::sin(theta);
  double worst = 0.0;
  double most_tension = 0.0;
  const int steps = 1000; // about 8 periods
  for (int n = 1; n <= steps; ++n) {
    advance(s, physics);
    const double stretch =
        (s.particles.position[1] - s.particles.position[0]).norm() - 2.0 * radius;
    worst = std::max(worst, std::abs(stretch - amplitude * std::sin(n * theta)));
    most_tension = std::min(most_tension, s.contacts.normal_force[0]);
  }
  // Round-off: positions ~20R carry ε·20R ≈ 4e-18 m per operation against an amplitude of
  // 1e-5 m, and the phase error grows linearly over 1000 steps: ~1e-9 of the amplitude.
  EXPECT_LT(worst, 1e-8 * amplitude);
  // The spring carried tension k·amplitude at the largest stretch.
  EXPECT_NEAR(most_tension, -stiffness * amplitude, 1e-3 * stiffness * amplitude);
}

// The same pair without the fixed list: the gap opens and no force acts (the check above
// would fail if the bond were not what holds the pair).
TEST(BondedContacts, UnbondedPairSeparatesFreely) {
  const PairMotion pm;
  const double dt = pm.dt, v0 = pm.v0;
  State s = bonded_pair(v0);
  s.neighbors.fixed = false;
  s.neighbors.skin = 0.5 * radius;
  const Physics physics = linear_physics(dt);
  prepare(s, physics);
  for (int n = 0; n < 100; ++n)
    advance(s, physics);
  const double stretch = (s.particles.position[1] - s.particles.position[0]).norm() - 2.0 * radius;
  EXPECT_NEAR(stretch, 100 * dt * v0, 1e-9 * 100 * dt * v0);
}

TEST(BondedContacts, HertzOnAFixedListIsRejected) {
  State s = bonded_pair(0.0);
  Physics physics;
  physics.law = ContactLaw<HertzNormal, NoTangential, NoRolling, NoTwisting>{{1e10}, {}, {}, {}};
  physics.time_step = 1e-9;
  EXPECT_THROW(prepare(s, physics), std::invalid_argument);
}

} // namespace
} // namespace granwave
