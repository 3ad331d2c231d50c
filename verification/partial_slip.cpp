// Partial-slip oblique impacts (Chung & Ooi 2011 tests 4, 6, 8; verification_formulas §3, §6
// item 4): the core's Hertz–Mindlin impacts (incremental no-slip k_t = 8G*a with a Coulomb cap)
// against the Mindlin–Deresiewicz solution by the method of dimensionality reduction
// (partial_slip.hpp). Both run elastic (e = 1): the reference theory (Maw, Barber & Fawcett
// 1976) is elastic, so tests 6 and 8, which Chung & Ooi run at e = 0.5, are run undamped here.
#include "verification/partial_slip.hpp"

#include "src/forces.hpp"
#include "src/integrator.hpp"
#include "src/physics.hpp"
#include "verification/references.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace granwave::verification {

PartialSlipResult mdr_oblique_impact(const PartialSlipImpact& c, int springs,
                                     double steps_per_contact) {
  const double k_hertz = (4.0 / 3.0) * c.effective_modulus * std::sqrt(c.effective_radius);
  const HertzImpact hertz =
      hertz_impact(c.effective_mass, c.effective_radius, c.effective_modulus, c.normal_speed);
  const double a_max = std::sqrt(c.effective_radius * hertz.max_overlap);
  const double h = 1.05 * a_max / springs; // spring width [m]
  const double dt = hertz.contact_time / steps_per_contact;
  const double tangential_per_length = 4.0 * c.effective_shear_modulus; // 2·(4G*)a = 8G*a
  std::vector<double> shift(springs, 0.0); // tangential displacement of each spring [m]
  std::vector<char> touching(springs, 0);
  double overlap = 0.0, rate = c.normal_speed, slip = c.slip_speed;
  double normal_force = 0.0, tangential_force = 0.0;
  PartialSlipResult r;
  bool touched = false;
  for (long step = 0; step < static_cast<long>(10.0 * steps_per_contact); ++step) {
    rate -= 0.5 * dt * normal_force / c.effective_mass;
    slip -= 0.5 * dt * c.tangential_inverse_mass * tangential_force;
    overlap += dt * rate;
    const double increment = dt * slip;
    tangential_force = 0.0;
    for (int i = 0; i < springs; ++i) {
      const double x = (i + 0.5) * h;
      const double normal_shift = overlap - x * x / c.effective_radius; // u_z of the spring
      if (normal_shift > 0.0) {
        shift[i] = touching[i] ? shift[i] + increment : 0.0; // enters unstressed
        touching[i] = 1;
        const double limit =
            c.friction_coefficient * c.effective_modulus * normal_shift / tangential_per_length;
        shift[i] = std::clamp(shift[i], -limit, limit); // slides at μ × its normal force
        tangential_force += 2.0 * tangential_per_length * shift[i] * h; // both sides of x = 0
      } else {
        shift[i] = 0.0;
        touching[i] = 0;
      }
    }
    normal_force = overlap > 0.0 ? k_hertz * overlap * std::sqrt(overlap) : 0.0;
    if (overlap > 0.0) touched = true;
    rate -= 0.5 * dt * normal_force / c.effective_mass;
    slip -= 0.5 * dt * c.tangential_inverse_mass * tangential_force;
    r.tangential_impulse += dt * tangential_force;
    r.normal_impulse += dt * normal_force;
    if (touched && overlap <= 0.0) {
      r.slip_after = slip;
      return r;
    }
  }
  throw std::runtime_error("mdr_oblique_impact: the contact did not end");
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double inf = std::numeric_limits<double>::infinity();

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct SlipMaterial {
  double young_modulus, poisson_ratio, density; // [Pa], [-], [kg/m³]
};
// Chung & Ooi tests 4 (alumina) and 6, 8 (aluminium alloy), as in the ports (formulas §3).
constexpr SlipMaterial alumina{380.0e9, 0.23, 4000.0};
constexpr SlipMaterial aluminium_alloy{70.0e9, 0.30, 2699.0};

// One oblique impact: sphere 0 (radius_0) moving at +V_n x̂ onto sphere 1 (radius_1, at rest;
// a rigid wall when radius_1 is infinite), with tangential velocity v_t ŷ and spin ω_z ẑ.
struct ObliqueCase {
  const char* label;
  SlipMaterial material;
  double radius_0, radius_1; // [m]; radius_1 = ∞: the rigid wall
  double friction_coefficient;
  double normal_speed, tangential_speed, spin; // [m/s], [m/s], [rad/s]
};

// u_c: sphere 0's contact point (+R₀ x̂) relative to sphere 1's (or the wall).
double contact_slip(const ObliqueCase& c, const Vec3& v0, const Vec3& w0, const Vec3& v1,
                    const Vec3& w1) {
  const double own = v0.y() + c.radius_0 * w0.z();
  const double partner = std::isfinite(c.radius_1) ? v1.y() - c.radius_1 * w1.z() : 0.0;
  return own - partner;
}

PartialSlipImpact reference_setup(const ObliqueCase& c) {
  const SlipMaterial& m = c.material;
  const bool wall = !std::isfinite(c.radius_1);
  const double g = shear_modulus(m.young_modulus, m.poisson_ratio);
  const double m0 = sphere_mass(c.radius_0, m.density);
  const double m1 = wall ? inf : sphere_mass(c.radius_1, m.density);
  PartialSlipImpact p;
  p.effective_modulus = effective_young_modulus(m.young_modulus, m.poisson_ratio,
                                                wall ? inf : m.young_modulus, m.poisson_ratio);
  p.effective_shear_modulus =
      effective_shear_modulus(g, m.poisson_ratio, wall ? inf : g, m.poisson_ratio);
  p.effective_radius = wall ? c.radius_0 : effective_radius(c.radius_0, c.radius_1);
  p.effective_mass = wall ? m0 : effective_mass(m0, m1);
  // 1/m + R²/I = 7/(2m) per solid sphere (I = (2/5) m R²).
  p.tangential_inverse_mass = 3.5 / m0 + (wall ? 0.0 : 3.5 / m1);
  p.friction_coefficient = c.friction_coefficient;
  p.normal_speed = c.normal_speed;
  p.slip_speed = c.tangential_speed + c.radius_0 * c.spin;
  return p;
}

struct DemOblique {
  double beta = 0.0; // −u_c'/u_c
  double wall_s = 0.0;
};

// The core: Hertz + incremental Mindlin with the Coulomb cap, no damping, Δt = t_c/steps.
DemOblique run_dem(const ObliqueCase& c, double steps_per_contact) {
  const auto start = Clock::now();
  const PartialSlipImpact p = reference_setup(c);
  const double t_c =
      hertz_impact(p.effective_mass, p.effective_radius, p.effective_modulus, c.normal_speed)
          .contact_time;
  const double dt = t_c / steps_per_contact;
  const bool wall = !std::isfinite(c.radius_1);
  State s;
  const double box = 20.0 * (wall ? c.radius_0 : std::max(c.radius_0, c.radius_1));
  s.cell.h = box * Mat3::Identity();
  const Vec3 centre = Vec3::Constant(0.5 * box);
  const double gap = 0.37 * c.normal_speed * dt;
  s.particles.add_sphere(centre, c.radius_0, c.material.density);
  s.particles.velocity[0] = Vec3(c.normal_speed, c.tangential_speed, 0.0);
  s.particles.angular_velocity[0] = Vec3(0.0, 0.0, c.spin);
  if (wall)
    s.walls.push_back(
        Wall{centre + (c.radius_0 + gap) * Vec3::UnitX(), -Vec3::UnitX(), Vec3::Zero()});
  else
    s.particles.add_sphere(centre + (c.radius_0 + c.radius_1 + gap) * Vec3::UnitX(), c.radius_1,
                           c.material.density);
  s.neighbors.skin = 0.1 * c.radius_0;
  Physics ph;
  ph.law =
      compose_contact_law(HertzNormal{p.effective_modulus},
                          MindlinTangential{.effective_shear_modulus = p.effective_shear_modulus,
                                            .friction_coefficient = c.friction_coefficient,
                                            .friction_angle = std::atan(c.friction_coefficient)},
                          NoRolling{}, NoTwisting{});
  ph.wall_law = ph.law;
  ph.time_step = dt;
  prepare(s, ph);
  const auto overlap = [&] { return wall ? s.wall_contacts.overlap[0] : s.contacts.overlap[0]; };
  bool touched = false;
  for (long k = 0; k < static_cast<long>(10.0 * steps_per_contact); ++k) {
    advance(s, ph);
    if (!wall && s.contacts.size() != 1)
      throw std::runtime_error("partial_slip check: expected one Verlet pair");
    if (overlap() > 0.0) touched = true;
    if (touched && overlap() <= 0.0) break;
  }
  if (!touched || overlap() > 0.0) throw std::runtime_error("partial_slip check: no rebound");
  const Particles& q = s.particles;
  const Vec3 zero = Vec3::Zero();
  const double after =
      contact_slip(c, q.velocity[0], q.angular_velocity[0], wall ? zero : q.velocity[1],
                   wall ? zero : q.angular_velocity[1]);
  return {-after / reference_setup(c).slip_speed, seconds_since(start)};
}

double reference_beta(const ObliqueCase& c, int springs, double steps) {
  const PartialSlipImpact p = reference_setup(c);
  return -mdr_oblique_impact(p, springs, steps).slip_after / p.slip_speed;
}

// χ = μ(1 + e) m* V_n λ / |u_c| (e = 1): gross sliding throughout iff χ ≤ 1 (formulas §3).
double chi(const ObliqueCase& c) {
  const PartialSlipImpact p = reference_setup(c);
  return c.friction_coefficient * 2.0 * p.effective_mass * c.normal_speed *
         p.tangential_inverse_mass / std::abs(p.slip_speed);
}

// The rows: near the gross-sliding transition (χ ≤ 1.5), where the core's law and the
// Mindlin–Deresiewicz reference agree within the 10 % of formulas §6 item 4. Deeper in partial
// slip they part (README "What the checks found"): measured β DEM / MD at χ = 1.77 (test 4,
// 20°) 0.370 / 0.422, χ = 3 (test 6) 0.214 / 0.405, χ = 3.65 (test 4, 10°) −0.001 / 0.260,
// χ = 6 (test 6) −0.434 / 0.048, χ = 7.36 (test 4, 5°) −0.647 / −0.095: the core's incremental
// k_t = 8G*a keeps the stored force as the contact shrinks and has no microslip, so it returns
// more of the tangential energy; that is the model, not its integration (the study below).
std::vector<ObliqueCase> partial_slip_cases() {
  const double deg = std::numbers::pi / 180.0;
  std::vector<ObliqueCase> cases;
  // Test 4: |v| = 3.9 m/s at θ = 25° from the normal, R = 2.5 mm, μ = 0.092, no spin;
  // χ = 7μ/tan θ = 1.38 (gross sliding above θ = 32.8°).
  cases.push_back({"", alumina, 2.5e-3, inf, 0.092, 3.9 * std::cos(25.0 * deg),
                   3.9 * std::sin(25.0 * deg), 0.0});
  // Test 6: V_n = 0.2 m/s, R = 0.1 m, μ = 0.4, slip from spin only (u_c = R ω), χ = 1.5.
  cases.push_back({"", aluminium_alloy, 0.1, inf, 0.4, 0.2, 0.0, 7.0 * 0.4 * 0.2 / (1.5 * 0.1)});
  // Test 8: R₁ = 0.1 m onto R₂ = 0.5 m (the PySPH port's ratio), both aluminium alloy, slip from
  // sphere 1's spin, χ = 1.5. Dimensionless it is test 6 (same G*/E* and λ m* = 7/2), so the
  // reference is the same; the row exercises the core's sphere-pair path instead of the wall.
  ObliqueCase pair{"", aluminium_alloy, 0.1, 0.5, 0.4, 0.2, 0.0, 1.0};
  pair.spin = chi(pair) / 1.5; // χ ∝ 1/|u_c| = 1/(R ω)
  cases.push_back(pair);
  return cases;
}

} // namespace

CheckResult partial_slip_check(const CheckOptions&) {
  const std::string name = "partial_slip";
  CheckResult result;
  for (const ObliqueCase& c : partial_slip_cases()) {
    const DemOblique d = run_dem(c, 400.0);
    const double reference = reference_beta(c, 4000, 20000.0);
    char quantity[96];
    const bool wall = !std::isfinite(c.radius_1);
    const char* test = wall ? (c.radius_0 < 0.01 ? "test4" : "test6") : "test8";
    std::snprintf(quantity, sizeof quantity, "%s.beta_chi_%.3g", test, chi(c));
    // Tolerance 0.1 (formulas §6 item 4: curves within 5–10 %, the Kratos practice): the core's
    // law (no-slip Mindlin stiffness, global Coulomb cap) is not the reference's
    // (Mindlin–Deresiewicz microslip), and their β differ by that model difference, measured
    // 3.9 % (test 4), 6.1 % (tests 6 and 8): margins 1.6–2.6. The integration errors are
    // smaller: from t_c/50 to t_c/800 the core's β at χ = 3 moves by 1.1 % of the reference
    // (study below), and halving the reference's springs and steps moves its u_c' by < 1e-3
    // (test_restitution).
    CheckRow row = compare_row(name, quantity, "-", d.beta, reference, 0.1, d.wall_s);
    row.note = "beta = -u_c'/u_c, DEM (dt = t_c/400) vs Mindlin-Deresiewicz by MDR "
               "(4000 springs, t_c/20000); elastic";
    result.rows.push_back(row);
  }
  // The DEM β against Δt for test 6 at χ = 3 relative to the reference: the model difference
  // (−47 %) stays as Δt → 0 (expected order 0); each level timed by time_level.
  {
    const ObliqueCase c{"", aluminium_alloy, 0.1, inf, 0.4, 0.2, 0.0, 7.0 * 0.4 * 0.2 / 0.3};
    const double reference = reference_beta(c, 4000, 20000.0);
    ConvergenceStudy study{name + ".test6.beta_chi_3", "dt_s", 0.0, {}};
    const PartialSlipImpact p = reference_setup(c);
    const double t_c =
        hertz_impact(p.effective_mass, p.effective_radius, p.effective_modulus, c.normal_speed)
            .contact_time;
    for (const double steps : {50.0, 100.0, 200.0, 400.0, 800.0}) {
      DemOblique d;
      const LevelCost cost = time_level([&] { d = run_dem(c, steps); });
      study.points.push_back(
          {t_c / steps, d.beta / reference - 1.0, cost.wall_s, cost.cpu_s, cost.repetitions});
    }
    result.studies.push_back(study);
  }
  return result;
}

} // namespace granwave::verification
