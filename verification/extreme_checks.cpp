// Extreme and unstable cases (verification_formulas §1c, §3, §5; see extreme_checks.hpp).
#include "verification/extreme_checks.hpp"

#include "src/integrator.hpp"
#include "src/stability_screen.hpp"
#include "verification/collision_checks.hpp"
#include "verification/lattice_checks.hpp"
#include "verification/references.hpp"

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <tuple>

namespace granwave::verification {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string format(const char* fmt, double a, double b) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, fmt, a, b);
  return buffer;
}

// Relative approach speed v₀ of two identical spheres that gives δ_max = overlap_ratio·R under
// Hertz: δ_max = (15 m* v₀²/(16 E* √R*))^{2/5} inverted (formulas §3).
double approach_speed_for_overlap(const Material& m, double radius, double overlap_ratio) {
  const double e_star =
      effective_young_modulus(m.young_modulus, m.poisson_ratio, m.young_modulus, m.poisson_ratio);
  const double mass = sphere_mass(radius, m.density);
  const double m_star = effective_mass(mass, mass);
  const double r_star = effective_radius(radius, radius);
  const double overlap = overlap_ratio * radius;
  return std::sqrt(16.0 * e_star * std::sqrt(r_star) * std::pow(overlap, 2.5) / (15.0 * m_star));
}

} // namespace

// ---- scale invariance ----------------------------------------------------------------------

std::vector<CheckRow> scale_invariance_check(const CheckOptions&) {
  const std::string name = "scale_invariance";
  std::vector<CheckRow> rows;
  // An oblique Hertz–Mindlin impact of two spinning spheres in partial slip (relative slip
  // 0.6 v₀ + 0.2 v₀ of spin, below the gross-sliding threshold 7μ(1+e)V_n = 3.8 v₀, so the
  // Coulomb cap switches on and off during the impact), δ_max = 1e-3 R, Δt = t_c/100. Lengths
  // scale with R, times with t_c, velocities with v₀: the equations of motion, the contact law
  // and velocity Verlet are homogeneous in these units, so every dimensionless result must be
  // the same at every E and R. In floating point the trajectories differ by rounding only
  // (≈1e-16 per operation, growing at most linearly over ~300 steps of a non-chaotic
  // two-body problem: ≲1e-12, more where the Coulomb cap switches: a rounding difference moves
  // a switch by a step). Measured worst over the scales: 2e-12 (δ_max, t_c) to 9.3e-11 (R₀Δω₀);
  // 1e-9 (margin 11 on the worst quantity; one tolerance for the invariance) rejects any
  // scale-dependent term (an absolute tolerance, an ε in a comparison, a length-dimensioned
  // constant), which shows up at ≥1e-6.
  const double friction_angle = 0.5; // μ [rad]
  struct Scale {
    double young_modulus, radius;
  };
  const Scale reference{1.0e9, 1.0e-3};
  const std::vector<Scale> scales = {
      {1.0e6, 1.0e-6}, {1.0e6, 1.0e-2}, {1.0e12, 1.0e-6}, {1.0e12, 1.0e-2}};
  struct Dimensionless {
    double values[8];
    double wall_s;
  };
  const char* quantities[8] = {"delta_max_over_hertz",    "force_max_over_hertz",
                               "contact_time_over_hertz", "vn0_after_over_v0",
                               "vt0_after_over_v0",       "R_w0_after_over_v0",
                               "vt1_after_over_v0",       "R_w1_after_over_v0"};
  const auto run = [&](const Scale& sc) {
    ImpactSetup setup;
    setup.radius_0 = setup.radius_1 = sc.radius;
    setup.material = Material{sc.young_modulus, 0.3, 2500.0};
    setup.friction_angle = friction_angle;
    const double v0 = approach_speed_for_overlap(setup.material, sc.radius, 1e-3);
    setup.velocity_0 = Vec3(0.5 * v0, 0.3 * v0, 0.0);
    setup.velocity_1 = Vec3(-0.5 * v0, -0.3 * v0, 0.0);
    setup.spin_0 = Vec3(0.0, 0.0, 0.2 * v0 / sc.radius);
    setup.steps_per_contact = 100.0;
    const ImpactOutcome o = run_two_sphere_impact(setup);
    return Dimensionless{
        {o.max_overlap / o.reference.max_overlap, o.max_force / o.reference.max_force,
         o.contact_time / o.reference.contact_time, o.velocity_0.x() / v0, o.velocity_0.y() / v0,
         sc.radius * o.spin_0.z() / v0, o.velocity_1.y() / v0, sc.radius * o.spin_1.z() / v0},
        o.wall_s};
  };
  // Hertz theory for the reference scale is hertz_collision's business: this oblique impact
  // tilts the normal by O(v_t t_c/R), so only the invariance is exact here.
  const Dimensionless base = run(reference);
  // One row per dimensionless quantity: the worst of the four scales (its note names it).
  std::vector<std::vector<CheckRow>> per_quantity(8);
  for (const Scale& sc : scales) {
    const Dimensionless d = run(sc);
    const std::string label = format("E%.0e_R%.0e", sc.young_modulus, sc.radius);
    for (int k = 0; k < 8; ++k)
      per_quantity[k].push_back(
          compare_row(name, label, "-", d.values[k], base.values[k], 1e-9, d.wall_s));
  }
  for (int k = 0; k < 8; ++k)
    rows.push_back(worst_row(name, std::string(quantities[k]) + "_worst_scale", per_quantity[k]));
  return rows;
}

// ---- extreme contacts ----------------------------------------------------------------------

std::vector<CheckRow> extreme_contacts_check(const CheckOptions&) {
  const std::string name = "extreme_contacts";
  std::vector<CheckRow> rows;

  // (a) Size ratio 1:10, head-on, frictionless: Hertz theory with R* = R₀R₁/(R₀+R₁) and
  // m* = m₀m₁/(m₀+m₁) (formulas §3). At Δt = t_c/100 velocity Verlet is within a few 1e-5 of
  // the analytic δ_max, F_max, t_c for any Hertz pair (the dimensionless problem is the same
  // as hertz_collision's), hence 1e-4; e = 1 within 1e-5; momentum is conserved to rounding.
  {
    ImpactSetup setup;
    setup.radius_0 = 1.0e-3;
    setup.radius_1 = 1.0e-2;
    setup.material = chung_ooi_glass;
    setup.velocity_0 = Vec3(1.0, 0.0, 0.0);
    const ImpactOutcome o = run_two_sphere_impact(setup);
    rows.push_back(compare_row(name, "ratio10.delta_max", "m", o.max_overlap,
                               o.reference.max_overlap, 1e-4, o.wall_s));
    rows.push_back(compare_row(name, "ratio10.force_max", "N", o.max_force, o.reference.max_force,
                               1e-4, o.wall_s));
    rows.push_back(compare_row(name, "ratio10.contact_time", "s", o.contact_time,
                               o.reference.contact_time, 1e-4, o.wall_s));
    rows.push_back(compare_row(name, "ratio10.restitution", "-",
                               (o.velocity_1 - o.velocity_0).x() / 1.0, 1.0, 1e-5, o.wall_s));
    const double m0 = sphere_mass(setup.radius_0, setup.material.density);
    const double m1 = sphere_mass(setup.radius_1, setup.material.density);
    // Σ m v of two bodies with equal and opposite forces: rounding of ~400 updates (≤ 1e-13).
    rows.push_back(compare_row(name, "ratio10.momentum", "kg·m/s",
                               m0 * o.velocity_0.x() + m1 * o.velocity_1.x(), m0 * 1.0, 1e-12,
                               o.wall_s));
  }

  // (b) Size ratio 1:10 in gross sliding: sphere 0 (R₀) spins at Ω about z and hits sphere 1
  // (R₁ = 10 R₀) at rest. Contact-point slip u = ΩR₀ ŷ; J_n = m*(1+e)V and the slip falls by
  // 3.5 μ J_n/m* (both spheres translate and spin), so gross sliding holds while
  // ΩR₀ ≥ 3.5μ(1+e)V; take ΩR₀ = 4.5 μ(1+e)V. Rigid-body results: Δv₀ = −μJ_n/m₀ ŷ,
  // Δv₁ = +μJ_n/m₁ ŷ, Δω₀ = −(5/2)μJ_n/(m₀R₀) ẑ, Δω₁ = −(5/2)μJ_n/(m₁R₁) ẑ. Aluminium (Chung–Ooi
  // tests 7–8), V = 0.02 m/s: δ_max/R₀ ≈ 1e-4, so the lever arm R − δ/2 and the turn of the
  // normal (the spheres slide ≈ 2.3 δ_max past each other) change the results by O(δ/R) ≲
  // 3e-4 (an upper bound, not reached). Measured (deterministic, quick = full): Δv₀,t and
  // Δv₁,t 4.9e-6, R₀Δω₀ 4.5e-5, R₁Δω₁ 5.7e-6 at Δt = t_c/200; tolerances 4e-5, 4e-5, 4e-4,
  // 5e-5 (margins 8.1, 8.1, 8.9, 8.8). A wrong rigid-body factor misses by ≥ 1e-2.
  {
    ImpactSetup setup;
    setup.radius_0 = 0.01;
    setup.radius_1 = 0.1;
    setup.material = chung_ooi_aluminium;
    setup.friction_angle = std::atan(0.4);
    setup.steps_per_contact = 200.0;
    const double v = 0.02, mu = 0.4;
    const double m0 = sphere_mass(setup.radius_0, setup.material.density);
    const double m1 = sphere_mass(setup.radius_1, setup.material.density);
    const double impulse = effective_mass(m0, m1) * 2.0 * v; // J_n, e = 1 [N·s]
    setup.velocity_0 = Vec3(v, 0.0, 0.0);
    setup.spin_0 = Vec3(0.0, 0.0, 4.5 * mu * 2.0 * v / setup.radius_0);
    const ImpactOutcome o = run_two_sphere_impact(setup);
    rows.push_back(compare_row(name, "ratio10_sliding.dv0_t", "m/s", o.velocity_0.y(),
                               -mu * impulse / m0, 4e-5, o.wall_s));
    rows.push_back(compare_row(name, "ratio10_sliding.dv1_t", "m/s", o.velocity_1.y(),
                               mu * impulse / m1, 4e-5, o.wall_s));
    rows.push_back(compare_row(name, "ratio10_sliding.R0_dw0", "m/s",
                               setup.radius_0 * (o.spin_0.z() - setup.spin_0.z()),
                               -2.5 * mu * impulse / m0, 4e-4, o.wall_s));
    rows.push_back(compare_row(name, "ratio10_sliding.R1_dw1", "m/s", setup.radius_1 * o.spin_1.z(),
                               -2.5 * mu * impulse / m1, 5e-5, o.wall_s));
    rows.push_back(band_row(name, "ratio10_sliding.sliding_fraction", "-", o.sliding_fraction, 1.0,
                            1.0, o.wall_s));
  }

  // (c) Friction angle μ = 0 with a slip of 0.8 v₀: the capped shear force is exactly zero, so
  // no torque acts and the spins cannot change (absolute tolerance 1e-15 on the dimensionless
  // change: rounding of an exact zero). The spheres still deflect each other (the normal
  // turns as they slide past), so Δv_t ≠ 0; what the frictionless elastic impact keeps is
  // the momentum (rounding, 1e-14 of v₀) and the kinetic energy: velocity Verlet at t_c/100
  // returns it to 2(e − 1) ≈ 1e-5 (hertz_collision: e − 1 = −4.3e-6), tolerance 2e-5.
  {
    ImpactSetup setup;
    setup.material = chung_ooi_glass;
    setup.friction_angle = 0.0;
    setup.velocity_0 = Vec3(0.5, 0.3, 0.0);
    setup.velocity_1 = Vec3(-0.5, -0.3, 0.0);
    setup.spin_0 = Vec3(0.0, 0.0, 0.2 / setup.radius_0);
    const ImpactOutcome o = run_two_sphere_impact(setup);
    rows.push_back(compare_row(name, "mu0.R_dw0_over_v0", "-",
                               setup.radius_0 * (o.spin_0.z() - setup.spin_0.z()), 0.0, 1e-15,
                               o.wall_s));
    rows.push_back(compare_row(name, "mu0.R_dw1_over_v0", "-", setup.radius_1 * o.spin_1.norm(),
                               0.0, 1e-15, o.wall_s));
    rows.push_back(compare_row(name, "mu0.momentum_over_m_v0", "-",
                               (o.velocity_0 + o.velocity_1).norm(), 0.0, 1e-14, o.wall_s));
    const double kinetic_before = setup.velocity_0.squaredNorm() + setup.velocity_1.squaredNorm();
    const double kinetic_after = o.velocity_0.squaredNorm() + o.velocity_1.squaredNorm();
    rows.push_back(compare_row(name, "mu0.translational_energy_ratio", "-",
                               kinetic_after / kinetic_before, 1.0, 2e-5, o.wall_s));
  }

  // (d) Friction angle μ = 1.5 rad (tan μ = 14.1) on a rigid wall (held sphere of radius
  // 1e5 R: R* = R to 1e-5, which the gross-sliding results do not depend on): v_t = 120 V_n is
  // above the gross-sliding threshold (7/2)μ(1+e)V_n = 98.7 V_n, so the exact rigid-body
  // results hold: Δv_t = −μ(1+e)V_n, RΔω = −(5/2)μ(1+e)V_n. The sphere slides v_t t_c ≈ 2.8 mm
  // along the wall, whose normal turns by θ = 2.8e-7 and feeds v_t θ = 3.4e-5 V_n into the
  // normal velocity (with a wall of 1000 R this was 3.4e-3, measured 1.3e-3 in Δv_n: the wall
  // must be flat on the scale v_t² t_c/V_n). Lever arm R − δ/2 (δ/R ≈ 2e-4, a bound). Measured
  // (deterministic): Δv_t 1.4e-5, RΔω 4.7e-5, Δv_n 1.2e-5; tolerances 1.2e-4, 4e-4, 1e-4
  // (margins 8.4, 8.6, 8.1).
  {
    ImpactSetup setup;
    setup.radius_0 = 0.1;
    setup.radius_1 = 1.0e4;
    setup.held = true;
    setup.material = chung_ooi_aluminium;
    setup.friction_angle = 1.5;
    setup.steps_per_contact = 200.0;
    const double vn = 0.02, vt = 120.0 * vn, mu = std::tan(1.5);
    setup.velocity_0 = Vec3(vn, vt, 0.0);
    const GrossSlidingImpact ref = sphere_wall_gross_sliding(vn, vt, mu, 1.0);
    if (!ref.gross_sliding) throw std::logic_error("mu = 1.5 rad case is not in gross sliding");
    const ImpactOutcome o = run_two_sphere_impact(setup);
    rows.push_back(compare_row(name, "mu1.5rad_wall.dv_t", "m/s", o.velocity_0.y() - vt,
                               -ref.tangential_velocity_change, 1.2e-4, o.wall_s));
    rows.push_back(compare_row(name, "mu1.5rad_wall.R_dw", "m/s", setup.radius_0 * o.spin_0.z(),
                               -ref.spin_change_times_radius, 4e-4, o.wall_s));
    rows.push_back(compare_row(name, "mu1.5rad_wall.dv_n", "m/s", o.velocity_0.x() - vn, -2.0 * vn,
                               1e-4, o.wall_s));
    rows.push_back(band_row(name, "mu1.5rad_wall.sliding_fraction", "-", o.sliding_fraction, 1.0,
                            1.0, o.wall_s));
  }

  // (e) Overlap of 10 % of the radius: δ_max = 0.1 R. The Hertz law is the model at any
  // overlap, and the dimensionless impact is the same as at small overlap, so the Verlet error
  // at t_c/100 is the same few 1e-5: 1e-4; e = 1 within 1e-5.
  {
    ImpactSetup setup;
    setup.material = chung_ooi_glass;
    const double v0 = approach_speed_for_overlap(setup.material, setup.radius_0, 0.1);
    setup.velocity_0 = Vec3(0.5 * v0, 0.0, 0.0);
    setup.velocity_1 = Vec3(-0.5 * v0, 0.0, 0.0);
    const ImpactOutcome o = run_two_sphere_impact(setup);
    rows.push_back(compare_row(name, "overlap10pct.delta_max_over_R", "-",
                               o.max_overlap / setup.radius_0, 0.1, 1e-4, o.wall_s));
    rows.push_back(compare_row(name, "overlap10pct.force_max", "N", o.max_force,
                               o.reference.max_force, 1e-4, o.wall_s));
    rows.push_back(compare_row(name, "overlap10pct.contact_time", "s", o.contact_time,
                               o.reference.contact_time, 1e-4, o.wall_s));
    rows.push_back(compare_row(name, "overlap10pct.restitution", "-",
                               (o.velocity_1 - o.velocity_0).x() / v0, 1.0, 1e-5, o.wall_s));
  }
  return rows;
}

// ---- mechanically unstable crystal -----------------------------------------------------------

MechanicalStability mechanical_stability(const SphereLattice& lattice,
                                         const std::vector<Vec3>& wavevectors) {
  MechanicalStability m;
  double top = 0.0;
  m.min_squared_frequency = std::numeric_limits<double>::infinity();
  for (const Vec3& q : wavevectors) {
    const BlochModes modes = bloch_modes(lattice, q);
    for (int b = 0; b < 6; ++b) {
      const double f = modes.frequency[b];
      const double w2 = f >= 0.0 ? f * f : -f * f;
      top = std::max(top, w2);
      if (w2 < m.min_squared_frequency) {
        m.min_squared_frequency = w2;
        m.wavevector = q;
        m.branch = b;
      }
    }
  }
  // Eigenvalues of a stable Hermitian matrix come out ≥ −(rounding ≈ 1e-15 ω_max²); −1e-9
  // ω_max² cannot be rounding.
  if (m.min_squared_frequency < -1e-9 * top) {
    char buffer[320];
    std::snprintf(buffer, sizeof buffer,
                  "mechanical instability: the crystal has omega^2 = %.6g rad^2/s^2 < 0 at "
                  "q = (%.4g, %.4g, %.4g) 1/m: no stiffness holds that mode, the pre-force's "
                  "geometric stiffness -F0/r drives it (exponential growth at rate %.6g 1/s)",
                  m.min_squared_frequency, m.wavevector.x(), m.wavevector.y(), m.wavevector.z(),
                  std::sqrt(-m.min_squared_frequency));
    m.instability = buffer;
  }
  return m;
}

std::vector<CheckRow> unstable_lattice_check(const CheckOptions&) {
  const std::string name = "unstable_lattice";
  std::vector<CheckRow> rows;
  const auto start = Clock::now();
  // Frictionless simple cubic crystal (formulas §1c: "with k_t = 0, SC has no shear stiffness
  // and is unstable"), linear springs, precompressed by δ₀ = 1e-3 R so that every bond
  // carries F₀ = k_n δ₀. Transverse motion of a bond is resisted by nothing but the geometric
  // term −(F₀/r)(I − nn): along [100] the (U_y) branch has ω² = −4(F₀/(r m)) sin²(qa/2) < 0.
  CrystalSpec spec;
  spec.kind = CrystalKind::simple_cubic;
  spec.cells = 2;
  spec.overlap = 1e-3;
  const Crystal crystal = make_crystal(spec);
  const std::vector<Vec3> qs = supercell_wavevectors(spec.cells, crystal.cube_edge, 1);
  const MechanicalStability screen = mechanical_stability(crystal.lattice, qs);

  // The core's screen (src/stability_screen.hpp, the one behind `granwave run / probe
  // --stability-screen`) on the crystal's state: it must stop with the message naming the
  // smallest eigenvalue, and that eigenvalue is the Bloch one below.
  StabilityScreenResult core_screen;
  {
    bool caught = false;
    std::string message = "the core's screen found the crystal stable";
    try {
      core_screen = require_mechanical_stability(crystal.state, crystal.physics.law, "sc crystal");
    } catch (const StabilityError& e) {
      message = e.what();
      caught = message.find("smallest eigenvalue") != std::string::npos;
      core_screen = stability_screen(crystal.state, crystal.physics.law);
    }
    rows.push_back(caught_row(name, "sc_frictionless.core_screen_stops", caught, message,
                              seconds_since(start)));
  }
  // The most unstable mode of the 2×2×2 supercell is at q = (π, π, 0)/a polarised along z:
  // the x and y bonds each contribute −4(F₀/r) sin²(π/2), the z bond nothing (q·d = 0), so
  // ω² = −8F₀/(r m) up to rounding of the eigen-solve (~1e-15 of ω_max² ≈ 6 k_n/m, i.e. ~1e-12
  // of this ω²; measured 2e-16 and 1.8e-13 for the two rows below): 1e-11, a margin of 10 over
  // the rounding estimate (rounding differs between SIMD paths, so not 10× this machine's).
  const double bond = (2.0 - spec.overlap) * spec.radius;
  const double force = spec.normal_stiffness * spec.overlap * spec.radius;
  const double mass = crystal.state.particles.mass[0];
  rows.push_back(with_reference(
      compare_row(name, "sc_frictionless.bloch_min_omega2_vs_closed_form", "rad^2/s^2",
                  screen.min_squared_frequency, -8.0 * force / (bond * mass), 1e-11,
                  seconds_since(start)),
      CheckClass::closed_form, "omega^2 = -8 F0/(r m) of the (pi, pi, 0)/a mode, closed form"));
  // The core's dense screen of the state against the same closed form: the same matrix up to
  // rounding of the eigen-solve (as above); 1e-11.
  rows.push_back(with_reference(
      compare_row(name, "sc_frictionless.core_screen_min_omega2_vs_closed_form", "rad^2/s^2",
                  core_screen.min_eigenvalue, -8.0 * force / (bond * mass), 1e-11,
                  seconds_since(start)),
      CheckClass::closed_form, "omega^2 = -8 F0/(r m) of the (pi, pi, 0)/a mode, closed form"));

  // The DEM run on the crystal without the screen really diverges, at the predicted rate:
  // seeding that mode (real standing wave, velocities, amplitude 1e-2 δ₀ of displacement per
  // unit growth time) the projected coordinate obeys the velocity-Verlet recurrence
  // a_{n+1} + a_{n−1} = (2 − ω²Δt²) a_n exactly for a linear mode, so ω² = 2(1 − c)/Δt² with
  // c the least-squares ratio; linear springs leave only the geometric nonlinearity
  // O(u/r) ≈ 1e-5 over the run (u grows to ≈ 0.3 δ₀), hence 1e-4.
  {
    const auto run_start = Clock::now();
    Crystal c = crystal;
    const BlochModes modes = bloch_modes(c.lattice, screen.wavevector);
    const BlochVector x = modes.amplitude.col(screen.branch);
    Particles& p = c.state.particles;
    // Re(e^{iα} X e^{iq·x}) with α = 0 or π/2, whichever is not zero on the sites.
    std::vector<Vec3> pattern;
    double norm = 0.0;
    for (const std::complex<double> phase :
         {std::complex<double>(1, 0), std::complex<double>(0, 1)}) {
      std::vector<Vec3> w(p.size());
      double largest = 0.0;
      for (std::size_t k = 0; k < p.size(); ++k) {
        const std::complex<double> e =
            phase * std::polar(1.0, screen.wavevector.dot(p.position[k]));
        w[k] = (e * x.head<3>()).real();
        largest = std::max(largest, w[k].norm());
      }
      if (largest > norm) {
        norm = largest;
        pattern = w;
      }
    }
    if (norm == 0.0) throw std::logic_error("unstable_lattice: empty standing wave");
    const double rate = std::sqrt(-screen.min_squared_frequency);
    const double overlap = spec.overlap * spec.radius;
    for (std::size_t k = 0; k < p.size(); ++k)
      p.velocity[k] = (1e-2 * overlap * rate / norm) * pattern[k];
    const double omega_max = max_frequency(c.lattice, qs).frequency;
    c.physics.time_step = 0.1 * 2.0 / omega_max;
    prepare(c.state, c.physics);
    const auto project = [&] {
      double a = 0.0;
      for (std::size_t k = 0; k < p.size(); ++k)
        a += p.velocity[k].dot(pattern[k]);
      return a;
    };
    // Growth e^{γt} to ≈ 30 over 3.4/γ.
    const auto steps = static_cast<std::int64_t>(std::ceil(3.4 / (rate * c.physics.time_step)));
    std::vector<double> a{project()};
    double max_displacement = 0.0;
    const std::vector<Vec3> sites = p.position.to_vector();
    for (std::int64_t k = 0; k < steps; ++k) {
      advance(c.state, c.physics);
      a.push_back(project());
    }
    for (std::size_t k = 0; k < p.size(); ++k)
      max_displacement = std::max(max_displacement, (p.position[k] - sites[k]).norm());
    double num = 0.0, den = 0.0;
    for (std::size_t k = 1; k + 1 < a.size(); ++k) {
      num += a[k] * (a[k + 1] + a[k - 1]);
      den += 2.0 * a[k] * a[k];
    }
    const double cosine = num / den;
    const double dt = c.physics.time_step;
    const double wall = seconds_since(run_start);
    rows.push_back(compare_row(name, "sc_frictionless.dem_growth_rate", "1/s",
                               std::sqrt(2.0 * (cosine - 1.0)) / dt, rate, 1e-4, wall));
    rows.push_back(band_row(name, "sc_frictionless.dem_displacement_growth_over_seed", "-",
                            max_displacement / (1e-2 * overlap), 10.0,
                            std::numeric_limits<double>::infinity(), wall));
  }

  // The same screen passes the frictional SC crystal (k_t = 0.8 k_n: transverse stiffness
  // k_t ≫ F₀/r) and the normal-only FCC crystal (its bonds span every direction).
  for (const auto& [label, kind, kt] : {std::tuple{"sc_kt0.8", CrystalKind::simple_cubic, 0.8},
                                        std::tuple{"fcc_kn_only", CrystalKind::fcc, 0.0}}) {
    CrystalSpec stable = spec;
    stable.kind = kind;
    stable.tangential_ratio = kt;
    const Crystal s = make_crystal(stable);
    const MechanicalStability m =
        mechanical_stability(s.lattice, supercell_wavevectors(stable.cells, s.cube_edge, s.period));
    const StabilityScreenResult core = stability_screen(s.state, s.physics.law);
    const bool passes = !m.instability && !core.unstable;
    CheckRow r = compare_row(name, std::string(label) + ".bloch_and_core_screens_pass", "-",
                             passes ? 1.0 : 0.0, 1.0, 0.0, seconds_since(start));
    r.note = m.instability ? *m.instability : "core: " + core.describe();
    rows.push_back(r);
  }
  return rows;
}

} // namespace granwave::verification
