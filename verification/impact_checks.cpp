// Chung & Ooi (2011) test 3, normal impact with restitution: two identical spheres (R = 2.5 mm,
// approach speed 3.9 m/s, alumina and cast iron as in the test's ports, verification_formulas
// §3 table) under Hertz + the core's viscous `restitution` damping, e measured from the
// velocities after separation against the e the law was given.
#include "verification/impact_checks.hpp"

#include "src/forces.hpp"
#include "src/integrator.hpp"
#include "src/physics.hpp"
#include "verification/references.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace granwave::verification {

double damped_hertz_restitution(double alpha, double step) {
  // y'' = −α y^{1/4} y' − y^{3/2}; y^{1/4} of the rounding-level negative y near the crossing
  // read as 0 (the crossing is interpolated from the last two samples).
  const auto acceleration = [alpha](double y, double v) {
    const double p = y > 0.0 ? y : 0.0;
    return -alpha * std::sqrt(std::sqrt(p)) * v - p * std::sqrt(p);
  };
  double y = 0.0, v = 1.0;
  for (long k = 0; k < 100000000L; ++k) {
    const double k1y = v, k1v = acceleration(y, v);
    const double k2y = v + 0.5 * step * k1v, k2v = acceleration(y + 0.5 * step * k1y, k2y);
    const double k3y = v + 0.5 * step * k2v, k3v = acceleration(y + 0.5 * step * k2y, k3y);
    const double k4y = v + step * k3v, k4v = acceleration(y + step * k3y, k4y);
    const double y_next = y + step / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
    const double v_next = v + step / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (k > 0 && y_next <= 0.0) {
      const double s = y / (y - y_next); // fraction of the step at the crossing
      return -(v + s * (v_next - v));
    }
    y = y_next;
    v = v_next;
  }
  throw std::runtime_error("damped_hertz_restitution: the contact did not end");
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

struct ImpactMaterial {
  const char* label;
  double young_modulus, poisson_ratio, density; // [Pa], [-], [kg/m³]
};
// Chung & Ooi test 3 as ported by YADE and Kratos (verification_formulas §3 table; its cast iron,
// 100 GPa, 0.25, 7000 kg/m³, gives the same e: the law is scale-free).
constexpr ImpactMaterial alumina{"alumina", 380.0e9, 0.23, 4000.0};
constexpr double impact_radius = 2.5e-3; // R [m]
constexpr double impact_speed = 3.9;     // relative normal approach speed v₀ [m/s]

struct RestitutionRun {
  double restitution = 0.0; // measured −v'_n / v_n [-]
  double wall_s = 0.0;
};

// Head-on impact along x of two identical spheres; Δt = t_c/steps_per_contact with t_c the
// undamped Hertz contact time (formulas §3); the contact starts 0.37 Δt after t = 0.
RestitutionRun run_restitution(const ImpactMaterial& m, double restitution,
                               double steps_per_contact) {
  const auto start = Clock::now();
  const double e_star =
      effective_young_modulus(m.young_modulus, m.poisson_ratio, m.young_modulus, m.poisson_ratio);
  const double mass = sphere_mass(impact_radius, m.density);
  const double t_c =
      hertz_contact_time(effective_mass(mass, mass), effective_radius(impact_radius, impact_radius),
                         e_star, impact_speed);
  const double dt = t_c / steps_per_contact;
  State s;
  const double box = 20.0 * impact_radius;
  s.cell.h = box * Mat3::Identity();
  const Vec3 centre = Vec3::Constant(0.5 * box);
  const double gap = 0.37 * impact_speed * dt;
  s.particles.add_sphere(centre - (impact_radius + 0.5 * gap) * Vec3::UnitX(), impact_radius,
                         m.density);
  s.particles.add_sphere(centre + (impact_radius + 0.5 * gap) * Vec3::UnitX(), impact_radius,
                         m.density);
  s.particles.velocity[0] = 0.5 * impact_speed * Vec3::UnitX();
  s.particles.velocity[1] = -0.5 * impact_speed * Vec3::UnitX();
  s.neighbors.skin = 0.1 * impact_radius;
  Physics ph;
  ph.law = compose_contact_law(HertzNormal{e_star}, NoTangential{}, NoRolling{}, NoTwisting{},
                               RestitutionDamping::of(restitution));
  ph.time_step = dt;
  prepare(s, ph);
  bool touched = false;
  const auto limit = static_cast<long>(10.0 * steps_per_contact) + 10;
  for (long k = 0; k < limit; ++k) {
    advance(s, ph);
    if (s.contacts.size() != 1)
      throw std::runtime_error("restitution check: expected one Verlet pair");
    const double overlap = s.contacts.overlap[0];
    if (overlap > 0.0) touched = true;
    if (touched && overlap <= 0.0) {
      // Apart: the last force evaluation saw δ ≤ 0 (zero force), so these are the velocities
      // after the impact.
      const double separation = (s.particles.velocity[1] - s.particles.velocity[0]).x();
      return {separation / impact_speed, seconds_since(start)};
    }
  }
  throw std::runtime_error("restitution check: the spheres did not separate");
}

} // namespace

CheckResult restitution_check(const CheckOptions&) {
  const std::string name = "restitution";
  CheckResult result;
  // Δt = t_c/2000 (t_c the undamped contact time): the damping force uses the half-step
  // velocity v(t − Δt/2), which makes the measured e first order in Δt (study below: observed
  // order 1.01; at t_c/400, e = 0.2 was off by 2.9e-3). Measured at t_c/2000: 5.1e-4 (e = 0.2),
  // 1.8e-4 (0.4), 6.7e-5 (0.6), 4.2e-6 (0.8), 2.2e-6 (0.95). Tolerances ≤ 10× those (margins
  // 2.0, 5.5, 7.5, 9.6, 9.3), the largest the 1e-3 of verification_formulas §6 item 3; a wrong
  // α(e) (Tsuji's polynomial fit, or the secant k_H in place of the tangent k_n without the
  // √(5/6)) moves e by ≥ 1e-2. One material: e depends on α and Δt/t_c only (the Tsuji law is
  // scale-free); cast iron gave alumina's e to all printed digits, a second material would be
  // padding.
  const double steps_per_contact = 2000.0;
  const std::pair<double, double> requested[] = {
      {0.2, 1e-3}, {0.4, 1e-3}, {0.6, 5e-4}, {0.8, 4e-5}, {0.95, 2e-5}}; // e, tolerance
  for (const auto& [e, tolerance] : requested) {
    const RestitutionRun r = run_restitution(alumina, e, steps_per_contact);
    char quantity[64];
    std::snprintf(quantity, sizeof quantity, "alumina.e_%.2f", e);
    CheckRow row = compare_row(name, quantity, "-", r.restitution, e, tolerance, r.wall_s);
    row.note = "binary Hertz impact, R = 2.5 mm, v0 = 3.9 m/s, dt = t_c/2000";
    result.rows.push_back(row);
  }
  // The e error against Δt at e = 0.5 (alumina), t_c/25 … t_c/400, each level timed by
  // time_level: expected order 1 (half-step velocity in the dashpot). The
  // levels scatter about the line with the phase of the last contact step (the dashpot force
  // ∝ δ^{1/4} is not small there): measured −9.97e-3, −1.94e-3, −2.29e-3, −6.1e-4, −5.4e-4,
  // fitted order 1.01.
  ConvergenceStudy study{name + ".alumina.e_0.50", "dt_s", 1.0, {}};
  const double e_star = effective_young_modulus(alumina.young_modulus, alumina.poisson_ratio,
                                                alumina.young_modulus, alumina.poisson_ratio);
  const double mass = sphere_mass(impact_radius, alumina.density);
  const double t_c =
      hertz_contact_time(effective_mass(mass, mass), effective_radius(impact_radius, impact_radius),
                         e_star, impact_speed);
  for (const double steps : {25.0, 50.0, 100.0, 200.0, 400.0}) {
    RestitutionRun r;
    const LevelCost cost = time_level([&] { r = run_restitution(alumina, 0.5, steps); });
    study.points.push_back(
        {t_c / steps, r.restitution / 0.5 - 1.0, cost.wall_s, cost.cpu_s, cost.repetitions});
  }
  result.studies.push_back(study);
  return result;
}

} // namespace granwave::verification

// ---- sphere_wall -----------------------------------------------------------------------------

namespace granwave::verification {
namespace {

// Chung & Ooi test 2 materials as ported by YADE and Kratos (verification_formulas §3 table).
constexpr ImpactMaterial aluminium_alloy{"aluminium_alloy", 70.0e9, 0.30, 2699.0};
constexpr double wall_radius_sphere = 0.10; // R [m]
constexpr double wall_impact_speed = 0.2;   // v₀ [m/s]

// Vertex value of the parabola through three equally spaced samples.
double parabola_peak(double ym, double y0, double yp) {
  const double a = 0.5 * (ym - 2.0 * y0 + yp);
  const double b = 0.5 * (yp - ym);
  return a != 0.0 ? y0 - b * b / (4.0 * a) : y0;
}

struct WallImpact {
  double max_overlap = 0.0, max_force = 0.0, contact_time = 0.0, restitution = 0.0;
  double wall_s = 0.0;
};

// One sphere moving at −v₀ x̂ onto the wall x = 0 (normal +x̂), touching 0.37 Δt after t = 0;
// peaks from a parabola through the samples around the largest overlap, start and end from the
// linear interpolation of the overlap's sign changes.
WallImpact run_wall_impact(const ImpactMaterial& m, double steps_per_contact, double restitution) {
  const auto start = Clock::now();
  const double inf = std::numeric_limits<double>::infinity();
  const double e_star = effective_young_modulus(m.young_modulus, m.poisson_ratio, inf, 0.0);
  const double mass = sphere_mass(wall_radius_sphere, m.density);
  const HertzImpact ref = hertz_impact(mass, wall_radius_sphere, e_star, wall_impact_speed);
  const double dt = ref.contact_time / steps_per_contact;
  State s;
  const double box = 20.0 * wall_radius_sphere;
  s.cell.h = box * Mat3::Identity();
  const double gap = 0.37 * wall_impact_speed * dt;
  const Vec3 centre = Vec3::Constant(0.5 * box);
  s.particles.add_sphere(centre + (wall_radius_sphere + gap) * Vec3::UnitX(), wall_radius_sphere,
                         m.density);
  s.particles.velocity[0] = -wall_impact_speed * Vec3::UnitX();
  s.walls.push_back(Wall{centre, Vec3::UnitX(), Vec3::Zero()});
  s.neighbors.skin = 0.1 * wall_radius_sphere;
  Physics ph;
  const DampingPart damping = restitution < 1.0 ? DampingPart{RestitutionDamping::of(restitution)}
                                                : DampingPart{NoDamping{}};
  ph.law =
      compose_contact_law(HertzNormal{e_star}, NoTangential{}, NoRolling{}, NoTwisting{}, damping);
  ph.wall_law = ph.law;
  ph.time_step = dt;
  prepare(s, ph);
  std::vector<double> time{s.time}, overlap{s.wall_contacts.overlap[0]},
      force{s.wall_contacts.normal_force[0]};
  bool touched = false;
  const auto limit = static_cast<long>(10.0 * steps_per_contact) + 10;
  for (long k = 0; k < limit; ++k) {
    advance(s, ph);
    time.push_back(s.time);
    overlap.push_back(s.wall_contacts.overlap[0]);
    force.push_back(s.wall_contacts.normal_force[0]);
    if (overlap.back() > 0.0) touched = true;
    if (touched && overlap.back() <= 0.0) break;
  }
  if (!touched || overlap.back() > 0.0)
    throw std::runtime_error("sphere_wall check: the sphere did not rebound");
  std::size_t first = 0;
  while (overlap[first] <= 0.0)
    ++first;
  const std::size_t last = overlap.size() - 1; // first sample apart again
  std::size_t peak = first;
  for (std::size_t k = first; k < last; ++k)
    if (overlap[k] > overlap[peak]) peak = k;
  const auto crossing = [&](std::size_t a, std::size_t b) {
    return time[a] + (time[b] - time[a]) * overlap[a] / (overlap[a] - overlap[b]);
  };
  WallImpact w;
  w.max_overlap = parabola_peak(overlap[peak - 1], overlap[peak], overlap[peak + 1]);
  w.max_force = parabola_peak(force[peak - 1], force[peak], force[peak + 1]);
  w.contact_time = crossing(last - 1, last) - crossing(first - 1, first);
  w.restitution = s.particles.velocity[0].x() / wall_impact_speed;
  w.wall_s = seconds_since(start);
  return w;
}

} // namespace

CheckResult sphere_wall_check(const CheckOptions&) {
  const std::string name = "sphere_wall";
  CheckResult result;
  const double inf = std::numeric_limits<double>::infinity();
  // Aluminium alloy only: at a fixed Δt/t_c the relative errors of velocity Verlet are the
  // same for any material (magnesium alloy, 40 GPa, 0.35, 1800 kg/m³: identical to 3 digits).
  for (const ImpactMaterial& m : {aluminium_alloy}) {
    const double e_star = effective_young_modulus(m.young_modulus, m.poisson_ratio, inf, 0.0);
    const HertzImpact ref = hertz_impact(sphere_mass(wall_radius_sphere, m.density),
                                         wall_radius_sphere, e_star, wall_impact_speed);
    // Δt = t_c/100 (formulas §6 item 2): velocity Verlet's errors there are a few 1e-5 (the
    // binary impact's measured δ_max +4.2e-5, F_max +6.2e-5, t_c −5.0e-5, e − 1 = −4.3e-6 are
    // dimensionless and the same here), hence 1e-4 and 1e-5 (margins 1.6–2.5), as for
    // hertz_collision.
    const WallImpact w = run_wall_impact(m, 100.0, 1.0);
    const std::string p = m.label;
    result.rows.push_back(
        compare_row(name, p + ".delta_max", "m", w.max_overlap, ref.max_overlap, 1e-4, w.wall_s));
    result.rows.push_back(
        compare_row(name, p + ".F_max", "N", w.max_force, ref.max_force, 1e-4, w.wall_s));
    result.rows.push_back(
        compare_row(name, p + ".t_c", "s", w.contact_time, ref.contact_time, 1e-4, w.wall_s));
    result.rows.push_back(compare_row(name, p + ".e", "-", w.restitution, 1.0, 1e-5, w.wall_s));
  }
  // Damped (e = 0.5) at t_c/2000: the wall's m* = m enters the dashpot; measured error 7.1e-5
  // (5.4e-4 at t_c/400: first order, as for the binary impact); tolerance 5e-4 (margin 7);
  // m* = m/2 in place of m would move e by ~0.1.
  {
    const WallImpact w = run_wall_impact(aluminium_alloy, 2000.0, 0.5);
    result.rows.push_back(compare_row(name, "aluminium_alloy.damped_e_0.50", "-", w.restitution,
                                      0.5, 5e-4, w.wall_s));
  }
  // t_c error against Δt, t_c/25 … t_c/400, each level timed by time_level: order 2.
  ConvergenceStudy study{name + ".aluminium_alloy.t_c", "dt_s", 2.0, {}};
  const double e_star = effective_young_modulus(aluminium_alloy.young_modulus,
                                                aluminium_alloy.poisson_ratio, inf, 0.0);
  const HertzImpact ref = hertz_impact(sphere_mass(wall_radius_sphere, aluminium_alloy.density),
                                       wall_radius_sphere, e_star, wall_impact_speed);
  for (const double steps : {25.0, 50.0, 100.0, 200.0, 400.0}) {
    WallImpact w;
    const LevelCost cost = time_level([&] { w = run_wall_impact(aluminium_alloy, steps, 1.0); });
    study.points.push_back({ref.contact_time / steps, w.contact_time / ref.contact_time - 1.0,
                            cost.wall_s, cost.cpu_s, cost.repetitions});
  }
  result.studies.push_back(study);
  return result;
}

} // namespace granwave::verification
