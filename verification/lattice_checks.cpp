// Mode projection and stability on periodic crystals with linear springs (verification_formulas
// §1c, §4 item 2, §5): the DEM core against the Bloch matrix of lattice.hpp.
#include "verification/lattice_checks.hpp"

#include "src/integrator.hpp"
#include "src/timestep.hpp"
#include "verification/time_step_checks.hpp"

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>

namespace granwave::verification {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double pi = std::numbers::pi;
// Mode projection on linear springs: the run is the linear dynamics of the Bloch matrix, and
// the error left is rounding of positions (displacements of 1e-2 δ₀ = 1e-11 m on coordinates
// of 1e-3 m), averaged by the recurrence fit. Worst achieved here: 8e-9 in ω, 1e-8 in the
// recurrence residual (quick and full); 1e-7 leaves a margin of 10.
constexpr double mode_projection_tolerance = 1e-7;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Real standing-wave pattern Re(e^{iα} X e^{iq·x_p}) per particle (U_p, Θ_p), α ∈ {0, π/2}
// whichever has the larger kinetic norm (one of them vanishes at special q).
struct Pattern {
  std::vector<Vec3> velocity, spin;
};

Pattern standing_wave(const Particles& p, const BlochVector& x, const Vec3& q) {
  Pattern best;
  double best_norm = -1.0;
  for (const std::complex<double> phase :
       {std::complex<double>(1, 0), std::complex<double>(0, 1)}) {
    Pattern w;
    double norm = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const std::complex<double> e = phase * std::polar(1.0, q.dot(p.position[k]));
      const Vec3 u = (e * x.head<3>()).real();
      const Vec3 t = (e * x.tail<3>()).real();
      w.velocity.push_back(u);
      w.spin.push_back(t);
      norm += p.mass[k] * u.squaredNorm() + p.inertia[k] * t.squaredNorm();
    }
    if (norm > best_norm) {
      best_norm = norm;
      best = w;
    }
  }
  return best;
}

double projection(const Particles& p, const Pattern& w) {
  double a = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k)
    a += p.mass[k] * p.velocity[k].dot(w.velocity[k]) +
         p.inertia[k] * p.angular_velocity[k].dot(w.spin[k]);
  return a;
}

// Seeds the pattern as velocities with max_p(|U_p| + R|Θ_p|)/ω = displacement.
void seed(State& s, const Pattern& w, double omega, double displacement) {
  Particles& p = s.particles;
  double largest = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k)
    largest = std::max(largest, w.velocity[k].norm() + p.radius[k] * w.spin[k].norm());
  const double scale = displacement * omega / largest;
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.velocity[k] = scale * w.velocity[k];
    p.angular_velocity[k] = scale * w.spin[k];
  }
}

double crystal_max_frequency(const Crystal& c) {
  return max_frequency(c.lattice, supercell_wavevectors(c.cells, c.cube_edge, c.period)).frequency;
}

std::string format_q(const Vec3& q_fraction) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "q(%.3g,%.3g,%.3g)", q_fraction.x(), q_fraction.y(),
                q_fraction.z());
  return buffer;
}

} // namespace

Crystal make_crystal(const CrystalSpec& spec) {
  Crystal c;
  const double r = spec.radius;
  const double bond = (2.0 - spec.overlap) * r; // nearest-neighbour distance [m]
  const bool fcc = spec.kind == CrystalKind::fcc;
  c.cube_edge = fcc ? std::sqrt(2.0) * bond : bond;
  c.period = fcc ? 2 : 1;
  c.cells = spec.cells;
  std::vector<Vec3> basis = {Vec3(0, 0, 0)};
  if (fcc) basis = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  const int n = spec.cells;
  State& s = c.state;
  s.cell.h = (n * c.cube_edge) * Mat3::Identity();
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z)
        for (const Vec3& b : basis)
          s.particles.add_sphere(c.cube_edge * (Vec3(x, y, z) + b + Vec3::Constant(0.25)), r,
                                 spec.density);
  s.neighbors.skin = 0.1 * r;

  const double kn = spec.normal_stiffness;
  const double kt = spec.tangential_ratio * kn;
  const double kr = spec.rolling_ratio * kn * r * r;
  const double ktw = spec.twisting_ratio * kn * r * r;
  const TangentialPart tangential =
      kt > 0.0 ? TangentialPart{LinearTangential{kt, inf}} : TangentialPart{NoTangential{}};
  const RollingPart rolling =
      kr > 0.0 ? RollingPart{ElasticPlasticRolling{kr, inf}} : RollingPart{NoRolling{}};
  const TwistingPart twisting =
      ktw > 0.0 ? TwistingPart{ElasticTwisting{ktw}} : TwistingPart{NoTwisting{}};
  c.physics.law = compose_contact_law(LinearNormal{kn}, tangential, rolling, twisting);

  LatticeSprings springs;
  springs.normal_stiffness = kn;
  springs.tangential_stiffness = kt;
  springs.rolling_stiffness = kr;
  springs.twisting_stiffness = ktw;
  springs.lever_arm = r - 0.5 * spec.overlap * r;
  springs.normal_force = kn * spec.overlap * r;
  const double mass = s.particles.mass[0], inertia = s.particles.inertia[0];
  c.lattice = fcc ? fcc_lattice(c.cube_edge, mass, inertia, springs)
                  : simple_cubic_lattice(c.cube_edge, mass, inertia, springs);
  LatticeSprings textbook = springs;
  textbook.lever_arm = r;
  textbook.normal_force = 0.0;
  c.ideal = fcc ? fcc_lattice(c.cube_edge, mass, inertia, textbook)
                : simple_cubic_lattice(c.cube_edge, mass, inertia, textbook);
  prepare(s, c.physics);
  // The list just built holds exactly the nearest pairs (next neighbours lie beyond 2R + skin).
  if (spec.bonded) s.neighbors.fixed = true;
  return c;
}

ModeMeasurement measure_bloch_mode(const Crystal& crystal, const Vec3& wavevector, int branch,
                                   double fraction, double periods, double amplitude) {
  return measure_bloch_mode(crystal.state, crystal.physics, crystal.lattice, crystal.ideal,
                            wavevector, branch, fraction * 2.0 / crystal_max_frequency(crystal),
                            periods, amplitude);
}

ModeMeasurement measure_bloch_mode(const State& state, const Physics& physics,
                                   const SphereLattice& lattice, const SphereLattice& ideal,
                                   const Vec3& wavevector, int branch, double time_step,
                                   double periods, double amplitude) {
  const auto start = Clock::now();
  struct {
    State state;
    Physics physics;
  } c{state, physics};
  const BlochModes modes = bloch_modes(lattice, wavevector);
  ModeMeasurement m;
  m.bloch = modes.frequency[branch];
  m.ideal = bloch_modes(ideal, wavevector).frequency[branch];
  const Pattern w = standing_wave(c.state.particles, modes.amplitude.col(branch), wavevector);
  const double overlap = lattice.springs.normal_force / lattice.springs.normal_stiffness;
  const double scale = c.state.neighbors.fixed ? 1e-6 * c.state.particles.radius[0] : overlap;
  seed(c.state, w, m.bloch, amplitude * scale);
  m.time_step = time_step;
  c.physics.time_step = m.time_step;
  c.physics.damping = 0.0;
  prepare(c.state, c.physics);
  m.steps = static_cast<std::int64_t>(std::ceil(periods * 2.0 * pi / (m.bloch * m.time_step)));
  std::vector<double> a{projection(c.state.particles, w)};
  for (std::int64_t k = 0; k < m.steps; ++k) {
    advance(c.state, c.physics);
    a.push_back(projection(c.state.particles, w));
  }
  double num = 0.0, den = 0.0, sum2 = 0.0;
  for (std::size_t k = 1; k + 1 < a.size(); ++k) {
    num += a[k] * (a[k + 1] + a[k - 1]);
    den += 2.0 * a[k] * a[k];
  }
  const double cosine = num / den;
  double res = 0.0;
  for (std::size_t k = 1; k + 1 < a.size(); ++k) {
    const double e = a[k + 1] + a[k - 1] - 2.0 * cosine * a[k];
    res += e * e;
    sum2 += a[k] * a[k];
  }
  m.residual = std::sqrt(res / sum2);
  m.frequency = std::sqrt(2.0 * (1.0 - cosine)) / m.time_step;
  m.wall_s = seconds_since(start);
  return m;
}

std::vector<CheckRow> lattice_mode_projection_check(const CheckOptions& options) {
  const std::string name = "lattice_mode_projection";
  std::vector<CheckRow> rows;
  struct Case {
    const char* label;
    CrystalSpec spec;
  };
  const int cells = options.quick ? 2 : 4;
  CrystalSpec fcc_normal;
  fcc_normal.cells = cells;
  CrystalSpec fcc_full = fcc_normal;
  fcc_full.tangential_ratio = 0.8; // the §1c regression ratios
  fcc_full.rolling_ratio = 0.2;
  fcc_full.twisting_ratio = 0.12;
  CrystalSpec sc_full = fcc_full;
  sc_full.kind = CrystalKind::simple_cubic;
  sc_full.cells = options.quick ? 2 : 4;
  // Zero pre-force on the bonded contact list: the textbook Bloch matrix is the reference.
  CrystalSpec fcc_bonded = fcc_full;
  fcc_bonded.overlap = 0.0;
  fcc_bonded.bonded = true;
  CrystalSpec sc_bonded = sc_full;
  sc_bonded.overlap = 0.0;
  sc_bonded.bonded = true;
  for (const Case& cs :
       {Case{"fcc_kn", fcc_normal}, Case{"fcc_full", fcc_full}, Case{"sc_full", sc_full},
        Case{"fcc_full_bonded", fcc_bonded}, Case{"sc_full_bonded", sc_bonded}}) {
    const Crystal crystal = make_crystal(cs.spec);
    const double unit = 2.0 * pi / (cs.spec.cells * crystal.cube_edge);
    // [100] at the smallest and largest allowed q, and [110] at the smallest.
    std::vector<Vec3> fractions = {Vec3(1, 0, 0)};
    if (crystal.period * cs.spec.cells / 2 > 1)
      fractions.push_back(Vec3(crystal.period * cs.spec.cells / 2, 0, 0)); // X
    fractions.push_back(Vec3(1, 1, 0));
    // One row per quantity and crystal: the worst mode (its note names it).
    std::vector<CheckRow> omega, textbook, recurrence;
    for (const Vec3& f : fractions) {
      const Vec3 q = unit * f;
      for (int branch = 0; branch < 6; ++branch) {
        if (bloch_modes(crystal.lattice, q).frequency[branch] <= 0.0) continue; // zero modes
        const ModeMeasurement m = measure_bloch_mode(crystal, q, branch, 0.1, 4.0);
        const std::string quantity =
            std::string(cs.label) + "." + format_q(f) + ".b" + std::to_string(branch);
        // Linear springs: the run is the linear dynamics of the Bloch matrix with ℓ = R − δ₀/2
        // and F₀ = k_n δ₀; the remaining error is rounding of positions (displacements of
        // 1e-2 δ₀ = 1e-11 m on coordinates of 1e-3 m: 2e-8 relative noise per step, averaged
        // by the fit), far below the 1e-5.
        omega.push_back(compare_row(name, quantity, "rad/s", m.frequency, m.bloch,
                                    mode_projection_tolerance, m.wall_s));
        // Textbook Bloch (lever R, no pre-stress) differs by O(δ₀/R). ℓ = R(1 − δ₀/2R) scales
        // the rotational terms (ℓ²) by 1 − δ₀/R: |Δω/ω| ≤ δ₀/(2R). The geometric term
        // −(F₀/r)(I − nn), F₀/(r k_n) = δ₀/(2R), acts on the transverse projections: relative
        // to a mode's stiffness it is (δ₀/2R)·Σw(1 − (n·e)²)/Σw(n·e)². That ratio is largest
        // for the FCC normal-only slow shear branch along [110] (e = [1−10]/√2): at small q
        // the (h,h,0) bonds give weight 2 with (n·e)² = 0 and the four (h,0,±h), (0,h,±h)
        // bonds weight ½ each with (n·e)² = ¼, ratio (2 + 1.5)/0.5 = 7, so Δω/ω = 1.75 δ₀/R
        // (measured 1.25 δ₀/R at the finite q of the quick crystal). Bound: 2 δ₀/R.
        if (!cs.spec.bonded) // bonded: the reference above is already the textbook matrix
          textbook.push_back(compare_row(name, quantity, "rad/s", m.frequency, m.ideal,
                                         2.0 * cs.spec.overlap, m.wall_s));
        // A single Bloch mode obeys the three-term recurrence exactly: the residual is the
        // same rounding noise as the frequency error.
        recurrence.push_back(
            band_row(name, quantity, "-", m.residual, 0.0, mode_projection_tolerance, m.wall_s));
      }
    }
    const std::string label = cs.label;
    rows.push_back(worst_row(name, label + ".omega_worst_mode", omega));
    if (!textbook.empty())
      rows.push_back(worst_row(name, label + ".omega_vs_textbook_worst_mode", textbook));
    rows.push_back(worst_row(name, label + ".recurrence_residual_worst_mode", recurrence));
  }
  return rows;
}

std::vector<CheckRow> lattice_stability_check(const CheckOptions& options) {
  const std::string name = "lattice_stability";
  std::vector<CheckRow> rows;
  CrystalSpec spec;
  spec.tangential_ratio = 0.8;
  spec.rolling_ratio = 0.2;
  spec.twisting_ratio = 0.12;
  const Crystal linear = make_crystal(spec);

  // The same FCC crystal with Hertz–Mindlin contacts at δ₀ = 1e-4 R: E* and G* chosen so that
  // k_n = 2E*a and k_t = 8G*a (a = √(R*δ₀)) equal the linear springs, no rolling or twisting.
  // Its linear dynamics are the Bloch matrix with these tangents, ℓ = R − δ₀/2 and the Hertz
  // pre-force F₀ = (2/3) k_n δ₀ (stored F_s = 0 at equilibrium, so its rotation adds nothing).
  CrystalSpec hertz_spec = spec;
  hertz_spec.overlap = 1e-4;
  hertz_spec.rolling_ratio = 0.0;
  hertz_spec.twisting_ratio = 0.0;
  Crystal hertz = make_crystal(hertz_spec);
  {
    const double overlap = hertz_spec.overlap * hertz_spec.radius;
    const double a = std::sqrt(0.5 * hertz_spec.radius * overlap);
    const double kn = hertz_spec.normal_stiffness, kt = hertz_spec.tangential_ratio * kn;
    hertz.physics.law =
        compose_contact_law(HertzNormal{kn / (2.0 * a)}, MindlinTangential{kt / (8.0 * a), inf},
                            NoRolling{}, NoTwisting{});
    hertz.lattice.springs.normal_force = 2.0 / 3.0 * kn * overlap;
    prepare(hertz.state, hertz.physics);
  }

  for (const auto& [label, crystal, amplitude] :
       {std::tuple<std::string, const Crystal*, double>{"", &linear, 1e-2},
        std::tuple<std::string, const Crystal*, double>{"hertz_mindlin.", &hertz, 1e-3}}) {
    const auto start = Clock::now();
    const std::vector<Vec3> qs =
        supercell_wavevectors(crystal->cells, crystal->cube_edge, crystal->period);
    const MaxFrequency top = max_frequency(crystal->lattice, qs);
    const double critical = 2.0 / top.frequency;
    // The core's Lanczos estimate stops at a Ritz residual of 1e-10 θ (Δt within ~5e-11 plus the
    // residual term it adds on the safe side) and leaves out the geometric term, which does not
    // act on the top mode here (longitudinal at the zone boundary: the pre-force term is
    // transverse). Measured 2.2e-11 (linear) and 2.3e-11 (Hertz–Mindlin), quick and full;
    // tolerance 2e-10 (margin 9). The power iteration used before reached only ~1e-4.
    rows.push_back(compare_row(name, label + "core_stiffness_time_step", "s",
                               stiffness_time_step(crystal->state, crystal->physics.law), critical,
                               2e-10, seconds_since(start)));
    const double overlap =
        crystal->lattice.springs.normal_force / crystal->lattice.springs.normal_stiffness;
    for (const double factor : {0.99, 1.01}) {
      const auto run_start = Clock::now();
      Crystal c = *crystal;
      const BlochModes modes = bloch_modes(c.lattice, top.wavevector);
      const Pattern w = standing_wave(c.state.particles, modes.amplitude.col(5), top.wavevector);
      // Displacement amplitude·δ₀ (Hertz: 1e-3, so k_n stays within 5e-4 and ω_max within
      // 2.5e-4 of the linearisation, far inside the 1 % margin).
      seed(c.state, w, top.frequency, amplitude * overlap);
      c.physics.time_step = factor * critical;
      prepare(c.state, c.physics);
      const double a0 = projection(c.state.particles, w);
      const std::int64_t steps = options.quick ? 500 : 2000;
      // Unguarded: the top mode's velocity under VV. At ωΔt = 1.98 VV is stable and the
      // synchronised speed never exceeds its initial value; at 2.02 |λ| = 1.33 per step.
      double growth = 0.0;
      {
        Crystal u = c;
        for (std::int64_t k = 0; k < steps && growth < 1e6; ++k) {
          advance(u.state, u.physics);
          const double ratio = std::abs(projection(u.state.particles, w) / a0);
          growth = std::isfinite(ratio) ? std::max(growth, ratio) : inf;
        }
      }
      // The guard with its Δt pre-check off: only the energy criterion can stop the run.
      const GuardedRun run = run_guarded(c.state, c.physics, steps);
      const double wall = seconds_since(run_start);
      if (factor < 1.0) {
        rows.push_back(
            band_row(name, label + "dt_0.99x_mode_growth", "-", growth, 0.5, 1.05, wall));
        CheckRow r =
            compare_row(name, label + "dt_0.99x_guarded_steps_completed", "steps",
                        static_cast<double>(run.stop_step), static_cast<double>(steps), 0.0, wall);
        r.pass = r.pass && !run.stopped && run.finite;
        if (run.stopped) r.note = run.message;
        rows.push_back(r);
      } else {
        rows.push_back(
            band_row(name, label + "dt_1.01x_unguarded_growth", "-", growth, 1e3, inf, wall));
        rows.push_back(guarded_stop_row(name, label + "dt_1.01x_guarded_stop_step", run, steps));
      }
    }
  }
  return rows;
}

} // namespace granwave::verification
