// Static probes (SCIENCE §5): strain increment, relaxation, moduli, degradation, plateau.
#include "probes/static_probe.hpp"

#include "src/integrator.hpp"
#include "src/stress.hpp"
#include "src/timestep.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granwave::probes {

std::string to_string(StrainMode mode) {
  switch (mode) {
  case StrainMode::axial_zz:
    return "axial_zz";
  case StrainMode::shear_xz:
    return "shear_xz";
  case StrainMode::shear_yz:
    return "shear_yz";
  }
  return "?";
}

Mat3 probe_displacement_gradient(StrainMode mode, double magnitude) {
  Mat3 g = Mat3::Zero();
  switch (mode) {
  case StrainMode::axial_zz:
    g(2, 2) = -magnitude;
    break;
  case StrainMode::shear_xz:
    g(0, 2) = -2.0 * magnitude;
    break;
  case StrainMode::shear_yz:
    g(1, 2) = -2.0 * magnitude;
    break;
  }
  return g;
}

namespace {

// The stress component a probe reads and the modulus factor: M = Δσ/Δε, G = Δσ/(2Δε).
struct Component {
  int a, b;
  double factor;
};
Component component(StrainMode mode) {
  switch (mode) {
  case StrainMode::axial_zz:
    return {2, 2, 1.0};
  case StrainMode::shear_xz:
    return {0, 2, 0.5};
  case StrainMode::shear_yz:
    return {1, 2, 0.5};
  }
  return {2, 2, 1.0};
}

// Symmetric and skew parts of the probe's component: ½(σ_ab ± σ_ba).
double symmetric(const Mat3& s, const Component& c) {
  return 0.5 * (s(c.a, c.b) + s(c.b, c.a));
}
double skew(const Mat3& s, const Component& c) {
  return 0.5 * (s(c.a, c.b) - s(c.b, c.a));
}

// Δε of the probe's component from the applied gradient (compression positive).
double strain_of(StrainMode mode, const Mat3& applied) {
  switch (mode) {
  case StrainMode::axial_zz:
    return -applied(2, 2);
  case StrainMode::shear_xz:
    return -0.5 * applied(0, 2);
  case StrainMode::shear_yz:
    return -0.5 * applied(1, 2);
  }
  return 0.0;
}

struct Run {
  Mat3 base_stress, affine_stress, relaxed_stress;
  Mat3 applied; // h' h⁻¹ − I actually applied
  RelaxOutcome relaxation;
};

// Copy, hold every particle (spinning with the increment's rotation), map cell and positions
// by ∇u over n steps, release at rest, relax.
Run probe_run(const State& base, const Physics& physics, const Mat3& gradient,
              const RelaxSettings& settings) {
  if (!(physics.time_step > 0.0)) throw std::invalid_argument("static probe: Δt must be > 0");
  State s = base;
  s.neighbors.spatial_order = false; // `motion` below is restored by index
  Particles& p = s.particles;
  const std::vector<Motion> motion = p.motion;
  std::fill(p.motion.begin(), p.motion.end(), Motion::kinematic);
  std::fill(p.velocity.begin(), p.velocity.end(), Vec3::Zero());
  std::fill(p.angular_velocity.begin(), p.angular_velocity.end(), Vec3::Zero());
  s.cell.velocity_gradient.setZero();
  Physics held = physics;
  held.damping = 0.0;
  prepare(s, held);
  Run run;
  run.base_stress = love_weber_stress(s);
  const Mat3 h0 = s.cell.h;
  const std::int64_t n = std::max<std::int64_t>(1, settings.strain_steps);
  const double dt = physics.time_step;
  // (I + Δt L)^n = I + ∇u: exact for the diagonal and for the nilpotent shear gradients.
  Mat3 step_gradient = gradient / static_cast<double>(n);
  for (int a = 0; a < 3; ++a)
    step_gradient(a, a) = std::pow(1.0 + gradient(a, a), 1.0 / static_cast<double>(n)) - 1.0;
  if (!gradient.isZero(0.0)) {
    s.cell.velocity_gradient = step_gradient / dt;
    // Particles spin with the rigid rotation of the increment, Ω = axial vector of
    // W = ½(L − Lᵀ): the contacts see the strain ε = ½(L + Lᵀ) and the rotation only turns the
    // pre-stress (σ → σ + Wσ − σW), so the affine moduli are those of verification/
    // affine_moduli.md (symmetric ε, spins zero) plus that turn. Held spins would instead
    // load the tangential springs with the rotation (SC springs: C44 = k_t/a − f0/a², not
    // k_t/2a − f0/a²).
    const Mat3 w = 0.5 * (s.cell.velocity_gradient - s.cell.velocity_gradient.transpose());
    const Vec3 spin(w(2, 1), w(0, 2), w(1, 0));
    std::fill(p.angular_velocity.begin(), p.angular_velocity.end(), spin);
    for (std::int64_t k = 0; k < n; ++k)
      advance(s, held);
    s.cell.velocity_gradient.setZero();
    std::fill(p.angular_velocity.begin(), p.angular_velocity.end(), Vec3::Zero());
  }
  run.applied = matrix_times(s.cell.h, h0.inverse()) - Mat3::Identity();
  run.affine_stress = love_weber_stress(s);
  p.motion = motion;
  run.relaxation = relax(s, physics, settings);
  run.relaxed_stress = love_weber_stress(s);
  return run;
}

// ⟨|τ_net|⟩ over free particles / (⟨|f_c|⟩ over closed contacts × ⟨R⟩ over free particles): the
// contacts counted as in measure()'s force ratio.
} // namespace

RelaxOutcome relax(State& state, const Physics& physics, const RelaxSettings& settings) {
  Physics damped = physics;
  damped.damping = settings.damping;
  state.cell.velocity_gradient.setZero();
  RelaxOutcome out;
  const std::int64_t every = std::max<std::int64_t>(1, settings.check_every);
  while (true) {
    const Measures m = measure(state);
    out.unbalanced_force_ratio = m.unbalanced_force_ratio;
    out.unbalanced_torque_ratio = m.unbalanced_torque_ratio;
    if (is_balanced(m, settings.unbalanced_force)) {
      out.converged = true;
      break;
    }
    if (out.steps >= settings.max_steps) break;
    if (settings.step_fraction > 0.0)
      damped.time_step =
          relaxation_time_step(state, physics.law, physics.time_step, settings.step_fraction);
    for (std::int64_t k = 0; k < every; ++k)
      advance(state, damped);
    out.steps += every;
  }
  return out;
}

StaticProbeResult static_probe(const State& base, const Physics& physics, StrainMode mode,
                               double magnitude, const RelaxSettings& settings,
                               const Mat3& control_stress) {
  const Run run = probe_run(base, physics, probe_displacement_gradient(mode, magnitude), settings);
  const Component c = component(mode);
  StaticProbeResult r;
  r.mode = mode;
  r.magnitude = magnitude;
  r.strain = strain_of(mode, run.applied);
  r.affine_stress_change = run.affine_stress - run.base_stress;
  r.relaxed_stress_change = run.relaxed_stress - control_stress;
  r.relaxation = run.relaxation;
  if (r.strain != 0.0) {
    r.affine_modulus = c.factor * symmetric(r.affine_stress_change, c) / r.strain;
    r.relaxed_modulus = c.factor * symmetric(r.relaxed_stress_change, c) / r.strain;
  }
  return r;
}

std::vector<double> log_spaced(double from, double to, int per_decade) {
  if (!(from > 0.0) || !(to >= from) || per_decade < 1)
    throw std::invalid_argument("log_spaced: need 0 < from ≤ to and ≥ 1 point per decade");
  const double decades = std::log10(to / from);
  const int steps = static_cast<int>(std::lround(decades * per_decade));
  std::vector<double> xi;
  for (int i = 0; i <= steps; ++i)
    xi.push_back(from * std::pow(10.0, steps == 0 ? 0.0 : decades * i / steps));
  return xi;
}

Plateau detect_plateau(const std::vector<double>& magnitude, const std::vector<double>& modulus,
                       const PlateauSettings& settings) {
  Plateau p;
  const std::size_t n = std::min(magnitude.size(), modulus.size());
  const auto need = static_cast<std::size_t>(std::max(settings.min_points, 2));
  auto flat = [&](std::size_t i, std::size_t j) {
    const auto [lo, hi] = std::minmax_element(modulus.begin() + static_cast<std::ptrdiff_t>(i),
                                              modulus.begin() + static_cast<std::ptrdiff_t>(j) + 1);
    double mean = 0.0;
    for (std::size_t k = i; k <= j; ++k)
      mean += modulus[k];
    mean /= static_cast<double>(j - i + 1);
    return mean > 0.0 && (*hi - *lo) <= settings.tolerance * mean;
  };
  for (std::size_t i = 0; i + need <= n; ++i) {
    if (!flat(i, i + need - 1)) continue;
    std::size_t j = i + need - 1;
    while (j + 1 < n && flat(i, j + 1))
      ++j;
    p.found = true;
    p.first = i;
    p.last = j;
    for (std::size_t k = i; k <= j; ++k)
      p.modulus += modulus[k];
    p.modulus /= static_cast<double>(j - i + 1);
    p.from = magnitude[i];
    p.to = magnitude[j];
    return p;
  }
  return p;
}

double bulk_density(const State& state) {
  double m = 0.0;
  for (double v : state.particles.mass)
    m += v;
  return m / state.cell.volume();
}

DegradationCurve degradation_curve(const State& base, const Physics& physics, StrainMode mode,
                                   const std::vector<double>& magnitudes,
                                   const RelaxSettings& settings, const PlateauSettings& plateau) {
  const Component c = component(mode);
  const Run control = probe_run(base, physics, Mat3::Zero(), settings);
  DegradationCurve d;
  d.mode = mode;
  d.noise_floor = std::abs(symmetric(control.relaxed_stress - control.base_stress, c));
  for (double xi : magnitudes) {
    const StaticProbeResult plus =
        static_probe(base, physics, mode, xi, settings, control.relaxed_stress);
    const StaticProbeResult minus =
        static_probe(base, physics, mode, -xi, settings, control.relaxed_stress);
    const double de = plus.strain - minus.strain;
    d.magnitude.push_back(xi);
    d.modulus_plus.push_back(plus.relaxed_modulus);
    d.modulus_minus.push_back(minus.relaxed_modulus);
    const Mat3 relaxed = plus.relaxed_stress_change - minus.relaxed_stress_change;
    const Mat3 affine = plus.affine_stress_change - minus.affine_stress_change;
    d.modulus.push_back(c.factor * symmetric(relaxed, c) / de);
    d.affine_modulus.push_back(c.factor * symmetric(affine, c) / de);
    d.skew_modulus.push_back(c.factor * skew(relaxed, c) / de);
    d.affine_skew_modulus.push_back(c.factor * skew(affine, c) / de);
  }
  d.plateau = detect_plateau(d.magnitude, d.modulus, plateau);
  d.bulk_density = bulk_density(base);
  if (d.plateau.found) {
    for (double m : d.modulus)
      d.degradation.push_back(m / d.plateau.modulus - 1.0);
    d.velocity = std::sqrt(d.plateau.modulus / d.bulk_density);
  }
  return d;
}

} // namespace granwave::probes
