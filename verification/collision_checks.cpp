// Verification checks that run the DEM core: binary Hertz impacts with a Δt² convergence study,
// oblique impacts in gross sliding, energy conservation of an undamped packing, and the
// stability guard (verification_formulas §3, §5, §6).
#include "verification/collision_checks.hpp"

#include "src/integrator.hpp"
#include "src/physics.hpp"
#include "src/timestep.hpp"
#include "verification/references.hpp"
#include "verification/time_step_checks.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace granwave::verification {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Uniform in [0, 1) from the top 53 bits: the same sequence with every standard library.
double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}
double symmetric(std::mt19937_64& rng) {
  return 2.0 * uniform(rng) - 1.0;
}

// Vertex value of the parabola through three equally spaced samples y₋, y₀, y₊.
double parabola_peak(double ym, double y0, double yp) {
  const double a = 0.5 * (ym - 2.0 * y0 + yp);
  const double b = 0.5 * (yp - ym);
  return a != 0.0 ? y0 - b * b / (4.0 * a) : y0;
}

// Samples of a two-body impact, one per step: the pair must be the only Verlet pair.
struct ImpactRecord {
  std::vector<double> time, overlap, normal_force;
  std::int64_t sliding_steps = 0; // touching steps with |F_s| at the Coulomb limit
  std::int64_t touching_steps = 0;
  bool separated = false;
};

// Advances until the pair has touched and separated again (plus one step), at most max_steps.
ImpactRecord run_impact(State& s, const Physics& ph, double friction_coefficient,
                        std::int64_t max_steps) {
  ImpactRecord r;
  bool touched = false;
  auto record = [&] {
    if (s.contacts.size() != 1)
      throw std::runtime_error("impact check: expected exactly one Verlet pair, found " +
                               std::to_string(s.contacts.size()));
    const double overlap = s.contacts.overlap[0];
    r.time.push_back(s.time);
    r.overlap.push_back(overlap);
    r.normal_force.push_back(s.contacts.normal_force[0]);
    if (overlap > 0.0) {
      ++r.touching_steps;
      const double limit = friction_coefficient * s.contacts.normal_force[0];
      // At the cap the stored force was rescaled to the limit: equal to rounding.
      if (s.contacts.shear_force[0].norm() >= limit * (1.0 - 1e-12)) ++r.sliding_steps;
    }
    return overlap;
  };
  record();
  for (std::int64_t k = 0; k < max_steps; ++k) {
    advance(s, ph);
    const double overlap = record();
    if (overlap > 0.0) touched = true;
    if (touched && overlap <= 0.0) {
      r.separated = true;
      break;
    }
  }
  return r;
}

struct ImpactTimes {
  double start = 0.0, end = 0.0;
  std::size_t peak = 0; // sample index of the largest overlap
};

// Contact start and end from the linear interpolation of the overlap sign change.
ImpactTimes impact_times(const ImpactRecord& r) {
  ImpactTimes t;
  const auto& d = r.overlap;
  std::size_t first = 0;
  while (first < d.size() && d[first] <= 0.0)
    ++first;
  if (first == 0 || first >= d.size() || !r.separated)
    throw std::runtime_error("impact check: the collision did not start apart and separate");
  std::size_t last = first;
  while (last < d.size() && d[last] > 0.0)
    ++last; // first sample apart again
  t.start = r.time[first - 1] +
            (r.time[first] - r.time[first - 1]) * (-d[first - 1]) / (d[first] - d[first - 1]);
  t.end =
      r.time[last - 1] + (r.time[last] - r.time[last - 1]) * d[last - 1] / (d[last - 1] - d[last]);
  t.peak = first;
  for (std::size_t k = first; k < last; ++k)
    if (d[k] > d[t.peak]) t.peak = k;
  if (t.peak == 0 || t.peak + 1 >= d.size())
    throw std::runtime_error("impact check: peak at the edge of the record");
  return t;
}

Physics hertz_physics(double effective_modulus, double time_step) {
  Physics ph;
  ph.law = compose_contact_law(HertzNormal{effective_modulus}, NoTangential{}, NoRolling{},
                               NoTwisting{});
  ph.time_step = time_step;
  return ph;
}

// ---- hertz_collision ---------------------------------------------------------------------

struct HertzCase {
  const char* label;
  Material material;
  double max_overlap, max_force, contact_time; // formulas §3 regression table [m, N, s]
};

constexpr HertzCase glass_case{"glass", chung_ooi_glass, 2.741127e-4, 10.69689e3, 40.33946e-6};
constexpr HertzCase limestone_case{"limestone", chung_ooi_limestone, 3.683040e-4, 7.108241e3,
                                   54.20100e-6};
constexpr double chung_ooi_radius = 0.010;        // R [m]
constexpr double chung_ooi_approach_speed = 20.0; // v₀ = 2 × 10 m/s [m/s]

} // namespace

CollisionMeasurement measure_hertz_collision(const Material& material, double radius,
                                             double approach_speed, double steps_per_contact) {
  const auto start = Clock::now();
  const double e_star = effective_young_modulus(material.young_modulus, material.poisson_ratio,
                                                material.young_modulus, material.poisson_ratio);
  const double mass = sphere_mass(radius, material.density);
  const HertzImpact ref = hertz_impact(effective_mass(mass, mass), effective_radius(radius, radius),
                                       e_star, approach_speed);
  const double dt = ref.contact_time / steps_per_contact;

  State s;
  const double box = 20.0 * radius; // no periodic image within reach of the pair
  s.cell.h = box * Mat3::Identity();
  const Vec3 centre = Vec3::Constant(0.5 * box);
  // The contact starts 0.37 Δt after t = 0: the same phase at every Δt, away from a sample.
  const double gap = 0.37 * approach_speed * dt;
  s.particles.add_sphere(centre - (radius + 0.5 * gap) * Vec3::UnitX(), radius, material.density);
  s.particles.add_sphere(centre + (radius + 0.5 * gap) * Vec3::UnitX(), radius, material.density);
  s.particles.velocity[0] = 0.5 * approach_speed * Vec3::UnitX();
  s.particles.velocity[1] = -0.5 * approach_speed * Vec3::UnitX();
  s.neighbors.skin = 0.1 * radius;
  const Physics ph = hertz_physics(e_star, dt);
  prepare(s, ph);

  const ImpactRecord r =
      run_impact(s, ph, 0.0, static_cast<std::int64_t>(4.0 * steps_per_contact) + 10);
  const ImpactTimes t = impact_times(r);
  CollisionMeasurement m;
  const std::size_t k = t.peak;
  m.max_overlap = parabola_peak(r.overlap[k - 1], r.overlap[k], r.overlap[k + 1]);
  m.max_force = parabola_peak(r.normal_force[k - 1], r.normal_force[k], r.normal_force[k + 1]);
  m.contact_time = t.end - t.start;
  const Vec3 relative = s.particles.velocity[1] - s.particles.velocity[0];
  m.restitution = relative.norm() / approach_speed;
  m.time_step = dt;
  m.steps = s.step;
  m.wall_s = seconds_since(start);
  return m;
}

CheckResult hertz_collision_check(const CheckOptions& options) {
  const std::string name = "hertz_collision";
  CheckResult result;
  std::vector<CheckRow>& rows = result.rows;

  for (const HertzCase& hc : {glass_case, limestone_case}) {
    const std::string prefix = hc.label;
    const Material& mat = hc.material;
    const double e_star = effective_young_modulus(mat.young_modulus, mat.poisson_ratio,
                                                  mat.young_modulus, mat.poisson_ratio);
    const double mass = sphere_mass(chung_ooi_radius, mat.density);
    const HertzImpact ref = hertz_impact(effective_mass(mass, mass),
                                         effective_radius(chung_ooi_radius, chung_ooi_radius),
                                         e_star, chung_ooi_approach_speed);

    // Δt = t_c/100: velocity Verlet errors are a few 1e-5 there (formulas §3 table: |δ_max|
    // 3.2e-5, t_c −5.0e-5, e − 1 = −4.3e-6), hence 1e-4 and 1e-5 (formulas §6 item 2), which
    // an O(Δt) scheme or a wrong constant would miss. Measured: δ_max +4.2e-5, F_max +6.2e-5,
    // t_c −5.0e-5, e − 1 = −4.3e-6. The sign of the δ_max error is the shadow energy's: VV
    // conserves H̃ ≈ H − Δt²|F|²/(24m*), so at the peak U exceeds ½m*v₀² by Δt²F_max²/(24m*),
    // i.e. δ_max/δ_max,exact − 1 ≈ +4.5e-5 (the table lists a magnitude without this sign).
    const CollisionMeasurement m =
        measure_hertz_collision(mat, chung_ooi_radius, chung_ooi_approach_speed, 100.0);
    rows.push_back(compare_row(name, prefix + ".delta_max", "m", m.max_overlap, ref.max_overlap,
                               1e-4, m.wall_s));
    rows.push_back(
        compare_row(name, prefix + ".force_max", "N", m.max_force, ref.max_force, 1e-4, m.wall_s));
    rows.push_back(compare_row(name, prefix + ".contact_time", "s", m.contact_time,
                               ref.contact_time, 1e-4, m.wall_s));
    rows.push_back(
        compare_row(name, prefix + ".restitution", "-", m.restitution, 1.0, 1e-5, m.wall_s));
    // The regression table (formulas §3, 7 digits: rounding ≤ 2e-7) adds nothing to the
    // tolerance above.
    rows.push_back(compare_row(name, prefix + ".delta_max_vs_table", "m", m.max_overlap,
                               hc.max_overlap, 1e-4, m.wall_s));
    rows.push_back(compare_row(name, prefix + ".force_max_vs_table", "N", m.max_force, hc.max_force,
                               1e-4, m.wall_s));
    rows.push_back(compare_row(name, prefix + ".contact_time_vs_table", "s", m.contact_time,
                               hc.contact_time, 1e-4, m.wall_s));

    // Δt convergence: quick mode keeps glass.
    if (options.quick && std::string(hc.label) != glass_case.label) continue;
    // Four levels at least in both modes (a work–precision line needs them; each costs ms).
    const std::vector<double> divisions = options.quick
                                              ? std::vector<double>{50, 100, 200, 400}
                                              : std::vector<double>{20, 50, 100, 200, 400};
    // Velocity Verlet is second order; the parabolic peak fit (error O(Δt⁴) at a symmetric
    // maximum) and the interpolated start/end (exact on the free-flight side) do not lower it.
    ConvergenceStudy overlap{name + "." + prefix + ".delta_max", "dt_s", 2.0, {}};
    ConvergenceStudy force{name + "." + prefix + ".force_max", "dt_s", 2.0, {}};
    ConvergenceStudy time{name + "." + prefix + ".contact_time", "dt_s", 2.0, {}};
    double wall = 0.0;
    for (const double division : divisions) {
      CollisionMeasurement c;
      const LevelCost cost = time_level([&] {
        c = measure_hertz_collision(mat, chung_ooi_radius, chung_ooi_approach_speed, division);
      });
      overlap.points.push_back({c.time_step, c.max_overlap / ref.max_overlap - 1.0, cost.wall_s,
                                cost.cpu_s, cost.repetitions});
      force.points.push_back({c.time_step, c.max_force / ref.max_force - 1.0, cost.wall_s,
                              cost.cpu_s, cost.repetitions});
      time.points.push_back({c.time_step, c.contact_time / ref.contact_time - 1.0, cost.wall_s,
                             cost.cpu_s, cost.repetitions});
      wall += cost.wall_s * cost.repetitions;
    }
    // ±0.3 leaves room for the higher-order terms at t_c/20 (formulas §3 table: local orders
    // 1.98 and 2.02) while rejecting first order. Measured 1.95 (δ_max), 1.94 (F_max), 1.99 (t_c).
    for (const ConvergenceStudy* study : {&overlap, &force, &time}) {
      const std::string quantity = study->name.substr(name.size() + 1);
      const std::string what = quantity.substr(quantity.find('.') + 1);
      rows.push_back(
          band_row(name, prefix + ".order_" + what, "-", study->observed_order(), 1.7, 2.3, wall));
      result.studies.push_back(*study);
    }
  }
  return result;
}

// ---- oblique_gross_sliding ---------------------------------------------------------------

namespace {

struct ObliqueResult {
  Vec3 velocity_change, spin_change; // of the free sphere (sphere i for a pair)
  Vec3 partner_velocity_change, partner_spin_change;
  Vec3 final_velocity, final_spin;
  double sliding_fraction = 0.0;
  double max_overlap = 0.0;
  double wall_s = 0.0;
};

// Runs one oblique impact of s (sphere 0 and 1) to separation with Hertz + Mindlin.
ObliqueResult run_oblique(State& s, double e_star, double g_star, double friction_coefficient,
                          double steps_per_contact, double contact_time) {
  const auto start = Clock::now();
  Physics ph;
  ph.law = compose_contact_law(HertzNormal{e_star}, MindlinTangential{g_star, friction_coefficient},
                               NoRolling{}, NoTwisting{});
  ph.time_step = contact_time / steps_per_contact;
  prepare(s, ph);
  const std::vector<Vec3> v0 = s.particles.velocity.to_vector();
  const std::vector<Vec3> w0 = s.particles.angular_velocity.to_vector();
  const ImpactRecord r = run_impact(s, ph, friction_coefficient,
                                    static_cast<std::int64_t>(4.0 * steps_per_contact) + 10);
  impact_times(r); // throws unless the impact started apart and separated
  ObliqueResult o;
  o.velocity_change = s.particles.velocity[1] - v0[1];
  o.spin_change = s.particles.angular_velocity[1] - w0[1];
  o.partner_velocity_change = s.particles.velocity[0] - v0[0];
  o.partner_spin_change = s.particles.angular_velocity[0] - w0[0];
  o.final_velocity = s.particles.velocity[1];
  o.final_spin = s.particles.angular_velocity[1];
  o.sliding_fraction = static_cast<double>(r.sliding_steps) /
                       static_cast<double>(std::max<std::int64_t>(r.touching_steps, 1));
  for (const double d : r.overlap)
    o.max_overlap = std::max(o.max_overlap, d);
  o.wall_s = seconds_since(start);
  return o;
}

} // namespace

std::vector<CheckRow> oblique_gross_sliding_check(const CheckOptions& options) {
  const std::string name = "oblique_gross_sliding";
  std::vector<CheckRow> rows;
  // Chung–Ooi tests 5 and 7 (aluminium alloy, R = 0.1 m, μ = 0.4) at a tenth of the published
  // normal speed 0.2 m/s, so that δ_max/R ≈ 2e-4: the rigid-body results assume a fixed
  // normal and lever arm R, the DEM has lever arm R − δ/2 and (for the pair) a normal that
  // turns by O(δ_max/R) during the impact. Both corrections are O(δ_max/R) ≲ 3e-4, velocity
  // Verlet adds O((Δt/t_c)²) ≈ 3e-5 at t_c/200; formulas §6 item 4 asks for 1e-3. Measured
  // quick (t_c/100) / full (t_c/200): pair Δv_t 4.1e-5 / 4.3e-5, RΔω 7.5e-5 / 7.3e-5, Δv_n
  // 1.9e-5 / 1.7e-5; wall Δv_t 4.7e-6 / 3.1e-6, RΔω 3.6e-5 / 3.4e-5, Δv_n 3.4e-6 / 1.8e-6,
  // e_t 1.2e-6 / 7.7e-7, β 6.3e-5 / 5.9e-5. Each row's tolerance is below 10× the larger of
  // the two (margins 8–10, stated at each): the O(δ/R) bound above is an upper bound that the
  // symmetric cases do not reach, so it is not used as the tolerance. A rigid-body result with
  // a wrong factor (7/2, 5/2, 1 + e) misses by ≥ 1e-2.
  const Material mat = chung_ooi_aluminium;
  const double radius = 0.1;
  const double normal_speed = 0.02;                             // V_n of each body [m/s]
  const double friction_coefficient = std::tan(std::atan(0.4)); // friction angle atan(0.4)
  const double restitution = 1.0; // undamped Hertz (hertz_collision: 1 ± 1e-5)
  const double steps_per_contact = options.quick ? 100.0 : 200.0;
  const double mass = sphere_mass(radius, mat.density);
  const double shear = shear_modulus(mat.young_modulus, mat.poisson_ratio);

  // (a) Two identical spheres, head-on along x at ±V_n, equal spins ω = Ω ẑ: the contact points
  // slip at u_rel = −2RΩ ŷ (j relative to i), RΩ = 4V_n gives |u_rel| = 8V_n ≥ 7μ(1+e)V_n = 5.6V_n.
  {
    const double e_star = effective_young_modulus(mat.young_modulus, mat.poisson_ratio,
                                                  mat.young_modulus, mat.poisson_ratio);
    const double t_c = hertz_impact(effective_mass(mass, mass), effective_radius(radius, radius),
                                    e_star, 2.0 * normal_speed)
                           .contact_time;
    State s;
    const double box = 20.0 * radius;
    s.cell.h = box * Mat3::Identity();
    const Vec3 centre = Vec3::Constant(0.5 * box);
    const double gap = 0.37 * 2.0 * normal_speed * t_c / steps_per_contact;
    s.particles.add_sphere(centre - (radius + 0.5 * gap) * Vec3::UnitX(), radius, mat.density);
    s.particles.add_sphere(centre + (radius + 0.5 * gap) * Vec3::UnitX(), radius, mat.density);
    const double spin = 4.0 * normal_speed / radius;
    s.particles.velocity[0] = normal_speed * Vec3::UnitX();
    s.particles.velocity[1] = -normal_speed * Vec3::UnitX();
    s.particles.angular_velocity[0] = spin * Vec3::UnitZ();
    s.particles.angular_velocity[1] = spin * Vec3::UnitZ();
    s.neighbors.skin = 0.1 * radius;
    const double slip = 2.0 * radius * spin;
    const GrossSlidingImpact ref =
        two_sphere_gross_sliding(normal_speed, slip, friction_coefficient, restitution);
    if (!ref.gross_sliding) throw std::logic_error("oblique pair case is not in gross sliding");
    const ObliqueResult o = run_oblique(
        s, e_star, effective_shear_modulus(shear, mat.poisson_ratio, shear, mat.poisson_ratio),
        friction_coefficient, steps_per_contact, t_c);
    // Friction on j acts along +ŷ (against its slip −ŷ), on i along −ŷ; both torques are −ẑ.
    rows.push_back(compare_row(name, "pair.dv_t_j", "m/s", o.velocity_change.y(),
                               ref.tangential_velocity_change, 4e-4 /* margin 9.3 */, o.wall_s));
    rows.push_back(compare_row(name, "pair.dv_t_i", "m/s", o.partner_velocity_change.y(),
                               -ref.tangential_velocity_change, 4e-4 /* margin 9.3 */, o.wall_s));
    rows.push_back(compare_row(name, "pair.R_dw_j", "m/s", radius * o.spin_change.z(),
                               -ref.spin_change_times_radius, 7e-4 /* margin 9.3 */, o.wall_s));
    rows.push_back(compare_row(name, "pair.R_dw_i", "m/s", radius * o.partner_spin_change.z(),
                               -ref.spin_change_times_radius, 7e-4 /* margin 9.3 */, o.wall_s));
    // Normal impulse J_n = m(1+e)V_n: Δv_n of j is −(1+e)V_n·(−x̂) = +2V_n x̂.
    rows.push_back(compare_row(name, "pair.dv_n_j", "m/s", o.velocity_change.x(),
                               (1.0 + restitution) * normal_speed, 1.5e-4 /* margin 7.9 */,
                               o.wall_s));
    // Every touching step must be at the Coulomb cap (gross sliding throughout).
    rows.push_back(
        band_row(name, "pair.sliding_fraction", "-", o.sliding_fraction, 1.0, 1.0, o.wall_s));
  }

  // (b) Sphere on a rigid wall: the wall is a kinematic sphere of radius 1000 R (R* = R to 1e-3,
  // which does not enter the gross-sliding results, and a sphere sliding 12 δ_max along it turns
  // the normal by ~1e-6). Sphere approaches along −x at V_n with v_t = 4V_n ŷ and no spin:
  // |u_c| = 4V_n ≥ (7/2)μ(1+e)V_n = 2.8V_n.
  {
    const double wall_radius = 1000.0 * radius;
    const double inf = std::numeric_limits<double>::infinity();
    const double e_star =
        effective_young_modulus(mat.young_modulus, mat.poisson_ratio, inf, mat.poisson_ratio);
    const double t_c =
        hertz_impact(mass, effective_radius(radius, inf), e_star, normal_speed).contact_time;
    State s;
    const double box = 3.0 * wall_radius;
    s.cell.h = box * Mat3::Identity();
    const Vec3 centre = Vec3::Constant(0.5 * box);
    const double gap = 0.37 * normal_speed * t_c / steps_per_contact;
    s.particles.add_sphere(centre, wall_radius, mat.density);
    s.particles.motion[0] = Motion::kinematic; // held: zero velocity and spin
    s.particles.add_sphere(centre + (wall_radius + radius + gap) * Vec3::UnitX(), radius,
                           mat.density);
    const double tangential_speed = 4.0 * normal_speed;
    s.particles.velocity[1] = Vec3(-normal_speed, tangential_speed, 0.0);
    s.neighbors.skin = 0.1 * radius;
    const GrossSlidingImpact ref = sphere_wall_gross_sliding(normal_speed, tangential_speed,
                                                             friction_coefficient, restitution);
    if (!ref.gross_sliding) throw std::logic_error("oblique wall case is not in gross sliding");
    const ObliqueResult o = run_oblique(
        s, e_star, effective_shear_modulus(shear, mat.poisson_ratio, inf, mat.poisson_ratio),
        friction_coefficient, steps_per_contact, t_c);
    // Friction on the sphere is −ŷ; its torque (−R x̂) × (−F ŷ) = +RF ẑ. The contact point
    // moves at u_c = v_y − Rω_z.
    rows.push_back(compare_row(name, "wall.dv_t", "m/s", o.velocity_change.y(),
                               -ref.tangential_velocity_change, 4e-5 /* margin 8.5 */, o.wall_s));
    rows.push_back(compare_row(name, "wall.R_dw", "m/s", radius * o.spin_change.z(),
                               ref.spin_change_times_radius, 3e-4 /* margin 8.3 */, o.wall_s));
    rows.push_back(compare_row(name, "wall.dv_n", "m/s", o.velocity_change.x(),
                               (1.0 + restitution) * normal_speed, 3e-5 /* margin 8.8 */,
                               o.wall_s));
    rows.push_back(compare_row(
        name, "wall.tangential_restitution", "-", o.final_velocity.y() / tangential_speed,
        sphere_wall_tangential_restitution(normal_speed, tangential_speed, friction_coefficient,
                                           restitution),
        1e-5 /* margin 8.5 */, o.wall_s));
    const double slip_after = o.final_velocity.y() - radius * o.final_spin.z();
    rows.push_back(compare_row(name, "wall.slip_reversal_beta", "-", -slip_after / tangential_speed,
                               sphere_wall_slip_reversal(normal_speed, tangential_speed,
                                                         friction_coefficient, restitution),
                               6e-4 /* margin 9.5 */, o.wall_s));
    rows.push_back(
        band_row(name, "wall.sliding_fraction", "-", o.sliding_fraction, 1.0, 1.0, o.wall_s));
  }
  return rows;
}

// ---- general two-sphere impact -----------------------------------------------------------

ImpactOutcome run_two_sphere_impact(const ImpactSetup& setup) {
  const auto start = Clock::now();
  const Material& mat = setup.material;
  const double inf = std::numeric_limits<double>::infinity();
  const double r0 = setup.radius_0, r1 = setup.radius_1;
  const double young_1 = setup.held ? inf : mat.young_modulus;
  const double e_star =
      effective_young_modulus(mat.young_modulus, mat.poisson_ratio, young_1, mat.poisson_ratio);
  const double m0 = sphere_mass(r0, mat.density);
  const double m1 = setup.held ? inf : sphere_mass(r1, mat.density);
  const double approach = (setup.velocity_0 - setup.velocity_1).x();
  ImpactOutcome o;
  o.reference = hertz_impact(effective_mass(m0, m1), effective_radius(r0, r1), e_star, approach);
  o.time_step = o.reference.contact_time / setup.steps_per_contact;

  State s;
  const double box = 20.0 * std::max(r0, r1);
  s.cell.h = box * Mat3::Identity();
  const Vec3 centre = Vec3::Constant(0.5 * box);
  const double gap = 0.37 * approach * o.time_step;
  s.particles.add_sphere(centre, r0, mat.density);
  s.particles.add_sphere(centre + (r0 + r1 + gap) * Vec3::UnitX(), r1, mat.density);
  s.particles.velocity[0] = setup.velocity_0;
  s.particles.angular_velocity[0] = setup.spin_0;
  if (setup.held) {
    s.particles.motion[1] = Motion::kinematic;
  } else {
    s.particles.velocity[1] = setup.velocity_1;
    s.particles.angular_velocity[1] = setup.spin_1;
  }
  s.neighbors.skin = 0.1 * std::min(r0, r1);
  Physics ph;
  const double friction = std::tan(setup.friction_angle);
  if (std::isfinite(setup.friction_angle)) {
    const double g = shear_modulus(mat.young_modulus, mat.poisson_ratio);
    const double g_star =
        effective_shear_modulus(g, mat.poisson_ratio, setup.held ? inf : g, mat.poisson_ratio);
    ph.law = compose_contact_law(HertzNormal{e_star}, MindlinTangential{g_star, friction},
                                 NoRolling{}, NoTwisting{});
  } else {
    ph.law = compose_contact_law(HertzNormal{e_star}, NoTangential{}, NoRolling{}, NoTwisting{});
  }
  ph.time_step = o.time_step;
  prepare(s, ph);
  const ImpactRecord r = run_impact(s, ph, std::isfinite(friction) ? friction : 0.0,
                                    static_cast<std::int64_t>(4.0 * setup.steps_per_contact) + 10);
  const ImpactTimes t = impact_times(r);
  const std::size_t k = t.peak;
  o.max_overlap = parabola_peak(r.overlap[k - 1], r.overlap[k], r.overlap[k + 1]);
  o.max_force = parabola_peak(r.normal_force[k - 1], r.normal_force[k], r.normal_force[k + 1]);
  o.contact_time = t.end - t.start;
  o.velocity_0 = s.particles.velocity[0];
  o.velocity_1 = s.particles.velocity[1];
  o.spin_0 = s.particles.angular_velocity[0];
  o.spin_1 = s.particles.angular_velocity[1];
  o.sliding_fraction = static_cast<double>(r.sliding_steps) /
                       static_cast<double>(std::max<std::int64_t>(r.touching_steps, 1));
  o.wall_s = seconds_since(start);
  return o;
}

// ---- packings ----------------------------------------------------------------------------

State make_fcc_packing(const PackingSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  State s;
  const double r = spec.radius;
  const double a = 2.0 * std::sqrt(2.0) * r; // conventional cube edge, nearest distance 2R̄
  const int n = spec.cells;
  s.cell.h = (a * n) * Mat3::Identity();
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z)
        for (const Vec3& b : basis) {
          const Vec3 site = a * (Vec3(x, y, z) + b + Vec3::Constant(0.25));
          const double radius =
              r * (1.0 + 0.5 * spec.overlap * (1.0 + spec.spread * symmetric(rng)));
          const Vec3 noise(symmetric(rng), symmetric(rng), symmetric(rng));
          s.particles.add_sphere(site + spec.jitter * r * noise, radius, spec.density);
        }
  Particles& p = s.particles;
  Vec3 momentum = Vec3::Zero();
  double total_mass = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.velocity[k] = spec.speed * Vec3(symmetric(rng), symmetric(rng), symmetric(rng));
    p.angular_velocity[k] = spec.spin * Vec3(symmetric(rng), symmetric(rng), symmetric(rng));
    momentum += p.mass[k] * p.velocity[k];
    total_mass += p.mass[k];
  }
  for (std::size_t k = 0; k < p.size(); ++k)
    p.velocity[k] -= momentum / total_mass;
  s.neighbors.skin = 0.1 * r;
  return s;
}

// ---- energy_conservation -----------------------------------------------------------------

namespace {

struct PackingRun {
  double max_energy_error = 0.0; // max_t |E(t) − E(0)| / E(0)
  double final_energy_error = 0.0;
  double max_momentum = 0.0; // max_t |Σ m v| / Σ m |v|
  double wall_s = 0.0;
};

// The frictionless Hertz packing of the energy and guard checks, with E_kin = E_pot at t = 0.
struct HertzPacking {
  State state;
  Physics physics;
  double critical = 0.0; // stiffness-based 2/ω_max [s]
};

HertzPacking hertz_packing() {
  const Material glass{70.0e9, 0.2, 2500.0};
  PackingSpec spec;
  spec.speed = 1.0;
  spec.seed = 20240611;
  HertzPacking h;
  h.state = make_fcc_packing(spec);
  const double e_star = effective_young_modulus(glass.young_modulus, glass.poisson_ratio,
                                                glass.young_modulus, glass.poisson_ratio);
  h.physics = hertz_physics(e_star, 0.0);
  prepare(h.state, h.physics);
  // Scale the random velocities so that kinetic = potential energy (zero momentum is kept).
  const EnergyBudget e = energy(h.state, h.physics);
  const double scale = std::sqrt(e.potential / e.kinetic);
  for (Vec3& v : h.state.particles.velocity)
    v *= scale;
  h.critical = stiffness_time_step(h.state, h.physics.law);
  return h;
}

PackingRun run_packing(HertzPacking h, double fraction, std::int64_t steps) {
  const auto start = Clock::now();
  h.physics.time_step = fraction * h.critical;
  prepare(h.state, h.physics);
  const double e0 = energy(h.state, h.physics).total();
  PackingRun r;
  const Particles& p = h.state.particles;
  for (std::int64_t k = 0; k < steps; ++k) {
    advance(h.state, h.physics);
    const double error = energy(h.state, h.physics).total() / e0 - 1.0;
    r.max_energy_error = std::max(r.max_energy_error, std::abs(error));
    r.final_energy_error = error;
    Vec3 momentum = Vec3::Zero();
    double scale = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      momentum += p.mass[i] * p.velocity[i];
      scale += p.mass[i] * p.velocity[i].norm();
    }
    r.max_momentum = std::max(r.max_momentum, momentum.norm() / scale);
  }
  r.wall_s = seconds_since(start);
  return r;
}

} // namespace

CheckResult energy_conservation_check(const CheckOptions& options) {
  const std::string name = "energy_conservation";
  CheckResult result;
  std::vector<CheckRow>& rows = result.rows;
  const auto start = Clock::now();
  HertzPacking h = hertz_packing();

  // U from the formula, independently of the contact law's bookkeeping: equal to rounding
  // (a sum of ~200 positive terms, each from pow/sqrt with ≤ 2 ulp error).
  {
    const ContactList& c = h.state.contacts;
    const HertzNormal normal =
        std::get<ContactLaw<HertzNormal, NoTangential, NoRolling, NoTwisting>>(h.physics.law)
            .normal;
    double u = 0.0;
    long touching = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.overlap[k] <= 0.0) continue;
      const double ri = h.state.particles.radius[c.i[k]];
      const double rj = h.state.particles.radius[c.j[k]];
      u += hertz_potential_energy(normal.effective_modulus, effective_radius(ri, rj), c.overlap[k]);
      ++touching;
    }
    // The core's stored U against the closed form (2/5)F δ per contact, summed here: rounding
    // of ~N_c terms (≲ N_c · 1e-16 ≈ 1e-13; measured 1.6e-16); 1e-12, a rounding bound, not 10×
    // this machine's last digit (the SIMD path changes it).
    rows.push_back(compare_row(name, "potential_energy_formula", "J",
                               energy(h.state, h.physics).potential, u, 1e-12,
                               seconds_since(start)));
    // FCC nearest neighbours all touch: 6 contacts per particle.
    rows.push_back(compare_row(name, "touching_contacts", "-", static_cast<double>(touching),
                               6.0 * static_cast<double>(h.state.particles.size()), 0.0,
                               seconds_since(start)));
  }

  // Four levels, Δt = 0.1 … 0.0125 × 2/ω_max over the same simulated time (`steps` at 0.05);
  // the rows below use the 0.05 level.
  const std::int64_t steps = options.quick ? 2000 : 6000;
  ConvergenceStudy study{name + ".max_rel_energy_error", "dt_s", 2.0, {}};
  PackingRun coarse;
  double study_wall = 0.0;
  for (const double fraction : {0.1, 0.05, 0.025, 0.0125}) {
    PackingRun r;
    const auto level_steps = static_cast<std::int64_t>(std::llround(steps * 0.05 / fraction));
    const LevelCost cost = time_level([&] { r = run_packing(h, fraction, level_steps); });
    if (fraction == 0.05) coarse = r;
    study.points.push_back(
        {fraction * h.critical, r.max_energy_error, cost.wall_s, cost.cpu_s, cost.repetitions});
    study_wall += cost.wall_s * cost.repetitions;
  }
  // Velocity Verlet conserves a shadow energy H̃ = H + O(Δt²), so H oscillates without drift.
  // Per linear mode of frequency ω, H/H̃ − 1 ∈ [0, (ωΔt)²/4] (potential share × (ωΔt)²/4), so
  // at Δt = 0.05·2/ω_max (ω_max Δt = 0.1) the bound is 2.5e-3 with all energy in the top mode.
  // White random velocities with E_kin = E_pot spread the energy over the whole FCC spectrum,
  // ⟨ω²⟩ ≈ ω_max²/2, potential share ½: expected ≈ 0.5·2.5e-3/2 ≈ 6e-4; measured 6.0e-4 (max)
  // and 4.4e-4 (end). Tolerance 1e-3: the expected magnitude with a margin below 2, well under
  // the one-mode bound; a drift (first-order error, force inconsistent with U) grows past it
  // over the run, and the order row below pins the Δt² scaling.
  const double tolerance = 1e-3;
  rows.push_back(compare_row(name, "max_rel_energy_error", "-", coarse.max_energy_error, 0.0,
                             tolerance, coarse.wall_s));
  rows.push_back(compare_row(name, "final_rel_energy_error", "-",
                             std::abs(coarse.final_energy_error), 0.0, tolerance, coarse.wall_s));
  // Halving Δt must divide the energy error by 4: the fitted order over the four levels in
  // 2 ± 0.3 (the O(Δt⁴) term is (ωΔt)²/12 ≲ 0.3 % of the error at the coarsest level).
  rows.push_back(
      band_row(name, "energy_error_order", "-", study.observed_order(), 1.7, 2.3, study_wall));
  result.studies.push_back(study);
  // Pairwise equal and opposite forces keep Σ m v = 0 to rounding (1e-12 of Σ m|v|).
  rows.push_back(
      compare_row(name, "max_rel_momentum", "-", coarse.max_momentum, 0.0, 1e-12, coarse.wall_s));
  return result;
}

// ---- stability_guard ---------------------------------------------------------------------

namespace {

// A periodic ring of 8 identical Hertz spheres along x, each pair precompressed by δ₀: a 1D
// chain with k = k_n(δ₀), whose largest frequency is ω_max = 2√(k/m) (formulas §1a, §5). The
// zone-boundary mode v_k = A(−1)^k x̂ is excited with a displacement amplitude 1e-3 δ₀, so the
// stiffness stays k_n(δ₀) to 5e-4 (linear regime).
struct HertzChain {
  State state;
  Physics physics;
  double stiffness = 0.0; // k_n(δ₀) [N/m]
  double mass = 0.0;      // m [kg]
  double amplitude = 0.0; // A [m/s]
};

HertzChain hertz_chain() {
  const Material glass{70.0e9, 0.2, 2500.0};
  const double radius = 1.0e-3;
  const double overlap = 1.0e-3 * radius;
  const int count = 8;
  const double spacing = 2.0 * radius - overlap;
  HertzChain c;
  c.state.cell.h = Vec3(count * spacing, 20.0 * radius, 20.0 * radius).asDiagonal();
  for (int k = 0; k < count; ++k)
    c.state.particles.add_sphere(Vec3((k + 0.5) * spacing, 10.0 * radius, 10.0 * radius), radius,
                                 glass.density);
  c.state.neighbors.skin = 0.1 * radius;
  const double e_star = effective_young_modulus(glass.young_modulus, glass.poisson_ratio,
                                                glass.young_modulus, glass.poisson_ratio);
  c.stiffness = hertz_normal_stiffness(e_star, effective_radius(radius, radius), overlap);
  c.mass = sphere_mass(radius, glass.density);
  c.amplitude = 1.0e-3 * overlap * chain_max_frequency(c.stiffness, c.mass);
  for (int k = 0; k < count; ++k)
    c.state.particles.velocity[k] = (k % 2 ? -c.amplitude : c.amplitude) * Vec3::UnitX();
  c.physics = hertz_physics(e_star, 0.0);
  prepare(c.state, c.physics);
  return c;
}

// Largest |v|/A over a run without the guard (stops early past 1e6: clearly unstable).
double chain_speed_growth(HertzChain c, double time_step, std::int64_t steps) {
  c.physics.time_step = time_step;
  prepare(c.state, c.physics);
  double growth = 0.0;
  for (std::int64_t k = 0; k < steps && growth < 1e6; ++k) {
    advance(c.state, c.physics);
    for (const Vec3& v : c.state.particles.velocity) {
      const double ratio = v.norm() / c.amplitude;
      growth =
          std::isfinite(ratio) ? std::max(growth, ratio) : std::numeric_limits<double>::infinity();
    }
  }
  return growth;
}

// Runs with the guard: true when it stopped the run with a "stability guard" message.

} // namespace

std::vector<CheckRow> stability_guard_check(const CheckOptions& options) {
  const std::string name = "stability_guard";
  std::vector<CheckRow> rows;
  const HertzPacking base = hertz_packing();
  const std::int64_t steps = options.quick ? 500 : 2000;

  // (a) Δt = 1.5 × the stiffness-based critical value, the guard's Δt pre-check off: its
  // energy criterion must stop the real run at a step s > 0 with every value finite.
  {
    HertzPacking h = base;
    h.physics.time_step = 1.5 * h.critical;
    rows.push_back(guarded_stop_row(name, "dt_1.5x_guarded_stop_step",
                                    run_guarded(h.state, h.physics, steps), steps));
  }
  // (a') Without the guard the same run really diverges: the energy grows by orders of
  // magnitude within a few hundred steps (growth factor ≈ 6.9 per step for ωΔt = 3 in the
  // top mode), so the guard is not refusing a run that would have been fine.
  {
    const auto start = Clock::now();
    HertzPacking h = base;
    h.physics.time_step = 1.5 * h.critical;
    prepare(h.state, h.physics);
    const double e0 = energy(h.state, h.physics).total();
    double growth = 0.0;
    for (int k = 0; k < 400 && growth < 1e6; ++k) {
      advance(h.state, h.physics);
      const double e = energy(h.state, h.physics).total();
      if (!std::isfinite(e)) {
        growth = std::numeric_limits<double>::infinity();
        break;
      }
      growth = std::max(growth, e / e0);
    }
    rows.push_back(band_row(name, "dt_1.5x_unguarded_energy_growth", "-", growth, 1e3,
                            std::numeric_limits<double>::infinity(), seconds_since(start)));
  }
  // (b) Δt = 0.5 × critical runs to the end with the guard on, energy bounded.
  {
    const auto start = Clock::now();
    HertzPacking h = base;
    h.physics.time_step = 0.5 * h.critical;
    prepare(h.state, h.physics);
    const double e0 = energy(h.state, h.physics).total();
    StabilityGuard guard;
    std::int64_t done = 0;
    std::string message;
    try {
      run_steps(h.state, h.physics, steps, guard);
      done = steps;
    } catch (const StabilityError& e) {
      message = e.what();
      done = h.state.step;
    }
    CheckRow r = compare_row(name, "dt_0.5x_steps_completed", "-", static_cast<double>(done),
                             static_cast<double>(steps), 0.0, seconds_since(start));
    r.note = message;
    rows.push_back(r);
    // ωΔt = 1 in the top mode: VV energy error ≲ (ωΔt)²/4 = 0.25 of that mode's share; a
    // stable run stays far below doubling its energy.
    rows.push_back(band_row(name, "dt_0.5x_energy_ratio", "-",
                            energy(h.state, h.physics).total() / e0, 0.75, 1.25,
                            seconds_since(start)));
  }
  // (c) The 1D Hertz chain, where 2/ω_max is known exactly: the estimators against it, and the
  // guard at 1.01 and 0.99 × the exact value (formulas §6 item 8).
  {
    const auto start = Clock::now();
    const HertzChain c = hertz_chain();
    const double exact = chain_critical_time_step(c.stiffness, c.mass); // √(m/k)
    // All contacts are equal to rounding (~1e-11 of δ₀ from box-scale positions, i.e. ~1e-12
    // of k_n ∝ √δ₀ and of 2/ω_max) and Lanczos stops at a Ritz residual of 1e-10 θ on a
    // spectrum whose top gap is 15 %, so 2/√λ agrees to ≲ 1e-12 (measured 1.2e-13); 1e-11
    // (rounding of the overlaps with a margin of 10; not tied to this machine's last digits).
    rows.push_back(compare_row(name, "chain.stiffness_time_step", "s",
                               stiffness_time_step(c.state, c.physics.law), exact, 1e-11,
                               seconds_since(start)));
    // Gershgorin is exact on the ring (row sum 4k/m = ω_max²): the same rounding (measured
    // 8.7e-14); 1e-11.
    rows.push_back(compare_row(name, "chain.gershgorin_time_step", "s",
                               gershgorin_time_step(c.state, c.physics.law), exact, 1e-11,
                               seconds_since(start)));
    Physics ph = c.physics;
    ph.time_step = 1.01 * exact;
    // Guarded run past the limit, Δt pre-check off: the energy criterion stops it at s > 0.
    rows.push_back(guarded_stop_row(name, "chain.dt_1.01x_guarded_stop_step",
                                    run_guarded(c.state, ph, steps), steps));
    // VV on the zone-boundary mode at ωΔt = 2.02: |λ| ≈ 1.32 per step, unbounded growth.
    const auto unstable = Clock::now();
    rows.push_back(band_row(name, "chain.dt_1.01x_unguarded_speed_growth", "-",
                            chain_speed_growth(c, 1.01 * exact, steps), 1e3,
                            std::numeric_limits<double>::infinity(), seconds_since(unstable)));
    // At ωΔt = 1.98 VV is stable: it conserves ½v² + ½ω²u²(1 − (ωΔt/2)²) on the mode, so the
    // synchronised speed never exceeds its initial value A (u = 0 at t = 0) while the
    // displacement grows to A/(ω√(1 − (ωΔt/2)²)) ≈ 7 A/ω = 7e-3 δ₀, still linear (k_n varies by
    // 4e-3, ωΔt by 2e-3 < the 1 % margin). Measured 1.0000; band [0.5, 1.05].
    const auto stable = Clock::now();
    rows.push_back(band_row(name, "chain.dt_0.99x_speed_growth", "-",
                            chain_speed_growth(c, 0.99 * exact, steps), 0.5, 1.05,
                            seconds_since(stable)));
    ph.time_step = 0.99 * exact;
    const GuardedRun below = run_guarded(c.state, ph, steps);
    CheckRow r = compare_row(name, "chain.dt_0.99x_guarded_steps_completed", "steps",
                             static_cast<double>(below.stop_step), static_cast<double>(steps), 0.0,
                             below.wall_s);
    r.pass = r.pass && !below.stopped && below.finite;
    if (below.stopped) r.note = below.message;
    rows.push_back(r);
  }
  // The Gershgorin estimate is a lower bound of 2/ω_max (safe side) on the packing too.
  rows.push_back(band_row(name, "packing.gershgorin_over_power_iteration", "-",
                          gershgorin_time_step(base.state, base.physics.law) / base.critical, 0.0,
                          1.0, 0.0));
  return rows;
}

} // namespace granwave::verification
