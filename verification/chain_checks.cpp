// Mode projection on a periodic 1D sphere chain (verification_formulas §1a, §1b, §4 item 2): a
// ring of N spheres along x, bonded linear normal, tangential, rolling and twisting springs at
// zero overlap (lever arm = R, no pre-force), each closed-form mode seeded as a standing wave of
// velocities and spins, run through the core's velocity Verlet, its frequency read from the
// projection's three-term recurrence and Verlet-corrected, against the closed forms.
#include "verification/chain_checks.hpp"

#include "src/forces.hpp"
#include "src/integrator.hpp"
#include "src/physics.hpp"
#include "verification/lattice.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace granwave::verification {
namespace {

using Clock = std::chrono::steady_clock;
using Complex = std::complex<double>;
constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The chain: glass-like millimetre spheres and springs in the ratios of the formulas' §1b
// regression table (k_t/k_n = 0.8, k_r/(k_n R²) = 0.2, k_tw/(k_n R²) = 0.12), so the rolling
// branch is neither degenerate (k_r = 0 makes ω_− ≡ 0) nor decoupled.
constexpr int count = 16;                // N spheres in the ring
constexpr double radius = 1.0e-3;        // R [m]
constexpr double density = 2500.0;       // ρ [kg/m³]
constexpr double k_normal = 1.0e6;       // k_n [N/m]
constexpr double spacing = 2.0 * radius; // a [m]: touching, δ = 0

struct Chain {
  State state;
  Physics physics;
  double mass = 0.0, inertia = 0.0;     // m [kg], I [kg·m²]
  double kt = 0.0, kr = 0.0, ktw = 0.0; // [N/m], [N·m/rad], [N·m/rad]
};

Chain make_chain() {
  Chain c;
  State& s = c.state;
  s.cell.h = Vec3(count * spacing, 20.0 * radius, 20.0 * radius).asDiagonal();
  for (int k = 0; k < count; ++k)
    s.particles.add_sphere(Vec3((k + 0.5) * spacing, 10.0 * radius, 10.0 * radius), radius,
                           density);
  s.neighbors.skin = 0.1 * radius;
  c.mass = s.particles.mass[0];
  c.inertia = s.particles.inertia[0];
  c.kt = 0.8 * k_normal;
  c.kr = 0.2 * k_normal * radius * radius;
  c.ktw = 0.12 * k_normal * radius * radius;
  c.physics.law = compose_contact_law(LinearNormal{k_normal}, LinearTangential{c.kt, inf},
                                      ElasticPlasticRolling{c.kr, inf}, ElasticTwisting{c.ktw});
  prepare(s, c.physics);
  // The list holds the N nearest pairs (next neighbours are 2a apart); bonded, so the springs
  // act at δ = 0 (they would otherwise be discarded as not touching).
  s.neighbors.fixed = true;
  return c;
}

enum class Branch { longitudinal, rotational_lower, rotational_upper, twisting };
const char* branch_name(Branch b) {
  switch (b) {
  case Branch::longitudinal:
    return "longitudinal";
  case Branch::rotational_lower:
    return "transverse_rotational_lower";
  case Branch::rotational_upper:
    return "transverse_rotational_upper";
  case Branch::twisting:
    return "twisting";
  }
  return "?";
}

// A closed-form mode: ω and the complex amplitude of (v_x, v_y, v_z, ω_x, ω_y, ω_z) per sphere
// at phase e^{iqx}.
struct ChainMode {
  double frequency = 0.0;
  Complex amplitude[6] = {};
};

// §1a, §1b and the twisting chain I φ̈ = k_tw (φ_{n+1} − 2φ_n + φ_{n−1}), written here from the
// equations of motion: the frequencies by the lattice.hpp closed forms, the (v, φ_z)
// eigenvector from the 2×2 Hermitian matrix of §1b in (√m V, √I Φ).
ChainMode chain_mode(const Chain& c, Branch b, double q) {
  ChainMode mode;
  const double sine = std::sin(0.5 * q * spacing);
  switch (b) {
  case Branch::longitudinal:
    mode.frequency = monatomic_chain_frequency(k_normal, c.mass, spacing, q);
    mode.amplitude[0] = 1.0;
    return mode;
  case Branch::twisting:
    mode.frequency = 2.0 * std::sqrt(c.ktw / c.inertia) * std::abs(sine);
    mode.amplitude[3] = 1.0;
    return mode;
  default:
    break;
  }
  const BranchPair pair =
      chain_transverse_rotational(c.kt, c.kr, c.mass, c.inertia, radius, spacing, q);
  mode.frequency = b == Branch::rotational_lower ? pair.lower : pair.upper;
  const double lambda = mode.frequency * mode.frequency;
  const double d11 = 4.0 * c.kt * sine * sine / c.mass;
  const double coupling =
      2.0 * c.kt * radius * std::sin(q * spacing) / std::sqrt(c.mass * c.inertia);
  // (D − λ)x = 0 with D₁₂ = i·coupling: x = (i·coupling, λ − D₁₁); at the zone boundary the
  // coupling vanishes and x is the unit vector of the matching diagonal entry.
  Complex x0{0.0, coupling}, x1{lambda - d11, 0.0};
  if (std::abs(coupling) < 1e-12 * lambda) {
    const bool translational = std::abs(lambda - d11) < 1e-9 * lambda;
    x0 = translational ? 1.0 : 0.0;
    x1 = translational ? 0.0 : 1.0;
  }
  mode.amplitude[1] = x0 / std::sqrt(c.mass);
  mode.amplitude[5] = x1 / std::sqrt(c.inertia);
  return mode;
}

// The real standing wave Re(e^{iα} X e^{iqx}) with α ∈ {0, π/2} of larger kinetic norm (one
// vanishes where qx hits the nodes), as velocity and spin patterns.
struct Pattern {
  std::vector<Vec3> velocity, spin;
};
Pattern standing_wave(const Particles& p, const ChainMode& mode, double q) {
  Pattern best;
  double best_norm = -1.0;
  for (const Complex phase : {Complex(1.0, 0.0), Complex(0.0, 1.0)}) {
    Pattern w;
    double norm = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Complex e = phase * std::polar(1.0, q * p.position[k].x());
      const auto re = [&](int a) { return (e * mode.amplitude[a]).real(); };
      w.velocity.emplace_back(re(0), re(1), re(2));
      w.spin.emplace_back(re(3), re(4), re(5));
      norm +=
          p.mass[k] * w.velocity.back().squaredNorm() + p.inertia[k] * w.spin.back().squaredNorm();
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

struct ModeRun {
  double corrected = 0.0; // (2/Δt) sin(ω̃Δt/2) = √(2(1 − cos ω̃Δt))/Δt [rad/s]
  double observed = 0.0;  // ω̃ = arccos(cos ω̃Δt)/Δt, what Verlet shows [rad/s]
  double residual = 0.0;  // rms misfit of the recurrence / rms projection [-]
  double wall_s = 0.0;
};

// Seeds the mode at a displacement amplitude of 1e-6 R (the springs are linear; the geometric
// nonlinearity of rotating bonds enters at (1e-6)²) and runs `periods` periods. Velocity
// Verlet on a linear system gives every synchronised velocity the recurrence
// a_{k+1} + a_{k−1} = 2 cos(ω̃Δt) a_k with cos(ω̃Δt) = 1 − (ωΔt)²/2 exactly, so the corrected
// frequency equals the true one up to rounding.
ModeRun run_mode(const Chain& chain, const ChainMode& mode, double q, double time_step,
                 double periods) {
  const auto start = Clock::now();
  State s = chain.state;
  Physics ph = chain.physics;
  const Pattern w = standing_wave(s.particles, mode, q);
  double largest = 0.0;
  for (std::size_t k = 0; k < w.velocity.size(); ++k)
    largest = std::max(largest, w.velocity[k].norm() + radius * w.spin[k].norm());
  const double scale = 1e-6 * radius * mode.frequency / largest;
  for (std::size_t k = 0; k < w.velocity.size(); ++k) {
    s.particles.velocity[k] = scale * w.velocity[k];
    s.particles.angular_velocity[k] = scale * w.spin[k];
  }
  ph.time_step = time_step;
  prepare(s, ph);
  const auto steps =
      static_cast<std::int64_t>(std::ceil(periods * 2.0 * pi / (mode.frequency * time_step)));
  std::vector<double> a{projection(s.particles, w)};
  for (std::int64_t k = 0; k < steps; ++k) {
    advance(s, ph);
    a.push_back(projection(s.particles, w));
  }
  double num = 0.0, den = 0.0;
  for (std::size_t k = 1; k + 1 < a.size(); ++k) {
    num += a[k] * (a[k + 1] + a[k - 1]);
    den += 2.0 * a[k] * a[k];
  }
  const double cosine = num / den;
  double misfit = 0.0, sum2 = 0.0;
  for (std::size_t k = 1; k + 1 < a.size(); ++k) {
    const double e = a[k + 1] + a[k - 1] - 2.0 * cosine * a[k];
    misfit += e * e;
    sum2 += a[k] * a[k];
  }
  ModeRun r;
  r.corrected = std::sqrt(2.0 * (1.0 - cosine)) / time_step;
  r.observed = std::acos(cosine) / time_step;
  r.residual = std::sqrt(misfit / sum2);
  r.wall_s = seconds_since(start);
  return r;
}

// Largest ω over the branches and wavenumbers of the ring: sets Δt = fraction × 2/ω_max.
double ring_max_frequency(const Chain& c) {
  double w = 0.0;
  for (int j = 0; j <= count / 2; ++j) {
    const double q = 2.0 * pi * j / (count * spacing);
    for (const Branch b : {Branch::longitudinal, Branch::rotational_upper, Branch::twisting})
      w = std::max(w, chain_mode(c, b, q).frequency);
  }
  return w;
}

} // namespace

CheckResult chain_mode_projection_check(const CheckOptions& options) {
  const std::string name = "chain_mode_projection";
  CheckResult result;
  const Chain chain = make_chain();
  const double omega_max = ring_max_frequency(chain);
  const double time_step = 0.1 * 2.0 / omega_max;
  const double periods = options.quick ? 5.0 : 20.0;

  for (const Branch b : {Branch::longitudinal, Branch::rotational_lower, Branch::rotational_upper,
                         Branch::twisting}) {
    double worst = -1.0, total_wall = 0.0, worst_residual = 0.0;
    double simulated = 0.0, reference = 0.0;
    int worst_j = 0;
    for (int j = 1; j <= count / 2; ++j) {
      const double q = 2.0 * pi * j / (count * spacing);
      const ChainMode mode = chain_mode(chain, b, q);
      const ModeRun r = run_mode(chain, mode, q, time_step, periods);
      total_wall += r.wall_s;
      worst_residual = std::max(worst_residual, r.residual);
      const double error = std::abs(r.corrected / mode.frequency - 1.0);
      if (error > worst) {
        worst = error;
        worst_j = j;
        simulated = r.corrected;
        reference = mode.frequency;
      }
    }
    // The corrected ω is exact for the linear chain up to rounding: positions are box-scale
    // (N a = 32 R) and the mode's displacement 1e-6 R, so each force carries ~1e-16 × 3.2e7 ≈
    // 3e-9 relative noise, which the fit over 5 (quick) or 20 (full) periods averages down.
    // Measured worst over the N/2 wavenumbers, quick / full: longitudinal 2.0e-10 / 9.1e-11,
    // lower 4.3e-11 / 2.5e-9, upper 5.2e-14 / 1.6e-13, twisting 1.0e-11 / 9.4e-12. Tolerance
    // 10× the larger (deterministic: the build fixes the floating-point order); a wrong lever
    // arm, spring, inertia or sign shifts ω by ≥ 1e-4.
    const double tolerance = b == Branch::longitudinal       ? 2e-9
                             : b == Branch::rotational_lower ? 2.5e-8
                             : b == Branch::rotational_upper ? 1.6e-12
                                                             : 1e-10;
    CheckRow row = compare_row(name, std::string(branch_name(b)) + ".max_rel_error_omega", "rad/s",
                               simulated, reference, tolerance, total_wall);
    char note[160];
    std::snprintf(note, sizeof note,
                  "worst of q_j = 2 pi j/(N a), j = 1..%d at j = %d; dt = 0.1 x 2/omega_max; "
                  "largest recurrence residual %.2g",
                  count / 2, worst_j, worst_residual);
    row.note = note;
    result.rows.push_back(row);
  }

  // The uncorrected Verlet frequency against Δt: ω̃/ω − 1 = (ωΔt)²/24 + O(Δt⁴) (§1a), order 2.
  // One longitudinal mode at q = π/(2a) (j = N/4), Δt from 0.4 to 0.025 × 2/ω_max; each level
  // timed by time_level (minimum CPU time of 5 repetitions).
  {
    const double q = 2.0 * pi * (count / 4) / (count * spacing);
    const ChainMode mode = chain_mode(chain, Branch::longitudinal, q);
    ConvergenceStudy study{name + ".longitudinal.verlet_observed_omega", "dt_s", 2.0, {}};
    double last_error = 0.0, last_wall = 0.0, last_dt = 0.0;
    for (const double fraction : {0.4, 0.2, 0.1, 0.05, 0.025}) {
      const double dt = fraction * 2.0 / omega_max;
      ModeRun r;
      const LevelCost cost = time_level([&] { r = run_mode(chain, mode, q, dt, 5.0); });
      last_error = r.observed / mode.frequency - 1.0;
      last_wall = cost.wall_s;
      last_dt = dt;
      study.points.push_back({dt, last_error, cost.wall_s, cost.cpu_s, cost.repetitions});
    }
    // The observed error against the Verlet dispersion ω̃ = (2/Δt) arcsin(ωΔt/2) of §1a at the
    // finest level (ω̃/ω − 1 = 2.6e-5 there): measured 5.4e-7 relative (the fit's rounding,
    // ~1e-11 of ω, over an error of 2.6e-5 ω); tolerance 5e-6 (margin 9): a scheme whose
    // frequency error is not the Verlet one misses it by far more.
    const double x = mode.frequency * last_dt;
    const double predicted = 2.0 * std::asin(0.5 * x) / x - 1.0;
    CheckRow row = compare_row(name, "longitudinal.verlet_observed_omega_error", "-", last_error,
                               predicted, 5e-6, last_wall);
    row.note = "Verlet-observed omega/omega - 1 at dt = 0.025 x 2/omega_max vs (2/(omega dt)) "
               "asin(omega dt/2) - 1";
    result.rows.push_back(row);
    result.studies.push_back(study);
  }
  return result;
}

} // namespace granwave::verification
