// Time stepping, energy bookkeeping and the stability guard.
#include "integrator.hpp"

#include <cmath>
#include <cstddef>
#include <sstream>

#include "timestep.hpp"

namespace granwave {
namespace {

constexpr std::int64_t cell_work_interval = 16;

inline double sign(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

// v += dt·a for free particles, with Cundall local damping F_a ← F_a − λ sign(v_a)|F_a|
// on the fluctuation velocity when Damped (SCIENCE §2).
template <bool Damped>
void kick(Particles& p, double dt, double lambda) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  // Plain doubles (x, y, z of particle k at 3k..3k+2) and selects instead of branches: the
  // compiler vectorises the loop across particles.
  double* v = p.velocity.data()->data();
  double* w = p.angular_velocity.data()->data();
  const double* f = p.force.data()->data();
  const double* t = p.torque.data()->data();
  const double* mass = p.mass.data();
  const double* inertia = p.inertia.data();
  const Motion* motion = p.motion.data();
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    // Kinematic particles get a zero increment (their velocities stay as prescribed).
    const bool free = motion[k] == Motion::free;
    const double dv = free ? dt / mass[k] : 0.0;
    const double dw = free ? dt / inertia[k] : 0.0;
    // The three components written out (no inner loop), so the loop over k is the one the
    // compiler vectorises.
    const auto update = [&](std::ptrdiff_t a) {
      double fa = f[a];
      double ta = t[a];
      if constexpr (Damped) {
        fa -= lambda * sign(v[a]) * std::abs(fa);
        ta -= lambda * sign(w[a]) * std::abs(ta);
      }
      v[a] += dv * fa;
      w[a] += dw * ta;
    };
    update(3 * k);
    update(3 * k + 1);
    update(3 * k + 2);
  }
}

void kick(Particles& p, double dt, double lambda) {
  if (lambda > 0.0) kick<true>(p, dt, lambda);
  else kick<false>(p, dt, lambda);
}

// x += dt (v + L x), h += dt L h; returns the work done on the particles by the cell
// (−V σ:L dt, σ compression positive) and by kinematic particles over the step.
double drift(State& s, double dt) {
  Particles& p = s.particles;
  const Mat3 L = s.cell.velocity_gradient;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  // Serial sum in particle order: the same bits for any thread count.
  double kinematic_work = 0.0;
  for (std::ptrdiff_t k = 0; k < n; ++k)
    if (p.motion[k] == Motion::kinematic) kinematic_work -= p.force[k].dot(p.velocity[k]) * dt;
  const bool deforming = !L.isZero(0.0);
  if (deforming) {
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
    for (std::ptrdiff_t k = 0; k < n; ++k) p.position[k] += dt * (p.velocity[k] + L * p.position[k]);
  } else {
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
    for (std::ptrdiff_t k = 0; k < n; ++k) p.position[k] += dt * p.velocity[k];
  }
  double cell_work = 0.0;
  if (deforming) {
    // The cell's work −V σ:L Δt enters only the guard's energy budget, so it is sampled every
    // cell_work_interval steps (rectangle rule) instead of paying a serial contact sum per step.
    if (s.step % cell_work_interval == 0) {
      Mat3 moment = Mat3::Zero();  // Σ_c f_c ⊗ d_c = V σ
      for (std::size_t c = 0; c < s.contacts.size(); ++c)
        if (s.contacts.overlap[c] > 0.0) moment += outer(s.contacts.force[c], s.contacts.branch[c]);
      cell_work = -(moment.cwiseProduct(L)).sum() * dt * static_cast<double>(cell_work_interval);
    }
    s.cell.advance(dt);
  }
  return kinematic_work + cell_work;
}

}  // namespace

void advance(State& state, const Physics& physics) {
  const double dt = physics.time_step;
  Particles& p = state.particles;
  if (physics.scheme == IntegratorScheme::velocity_verlet) {
    kick(p, 0.5 * dt, physics.damping);
    state.boundary_work += drift(state, dt);
    if (needs_rebuild(state.neighbors, p, state.cell))
      rebuild(state.neighbors, p, state.cell, state.contacts);
    compute_forces(state, physics);
    kick(p, 0.5 * dt, physics.damping);
  } else {
    kick(p, dt, physics.damping);
    state.boundary_work += drift(state, dt);
    if (needs_rebuild(state.neighbors, p, state.cell))
      rebuild(state.neighbors, p, state.cell, state.contacts);
    compute_forces(state, physics);
  }
  state.time += dt;
  ++state.step;
}

EnergyBudget energy(const State& state) {
  const Particles& p = state.particles;
  EnergyBudget e;
  for (std::size_t k = 0; k < p.size(); ++k)
    e.kinetic += 0.5 * p.mass[k] * p.velocity[k].squaredNorm() +
                 0.5 * p.inertia[k] * p.angular_velocity[k].squaredNorm();
  for (std::size_t c = 0; c < state.contacts.size(); ++c)
    if (state.contacts.overlap[c] > 0.0) e.potential += state.contacts.potential_energy[c];
  return e;
}

void StabilityGuard::check(const State& state, const Physics& physics) {
  const Particles& p = state.particles;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!p.position[k].allFinite() || !p.velocity[k].allFinite() ||
        !p.angular_velocity[k].allFinite() || !p.force[k].allFinite()) {
      std::ostringstream msg;
      msg << "stability guard: non-finite state of particle " << k << " at step " << state.step
          << " (t = " << state.time << " s): the run diverged; reduce timestep.fraction";
      throw StabilityError(msg.str());
    }
  }
  const EnergyBudget e = energy(state);
  if (reference_energy < 0.0) reference_energy = e.total();
  const double budget = reference_energy + std::max(state.boundary_work, 0.0);
  if (e.kinetic > energy_growth * budget && e.kinetic > 0.0) {
    std::ostringstream msg;
    msg << "stability guard: kinetic energy " << e.kinetic << " J exceeds " << energy_growth
        << " x the energy put in (" << budget << " J) at step " << state.step
        << ": numerical instability (time step " << physics.time_step << " s too large?)";
    throw StabilityError(msg.str());
  }
  const double critical = critical_time_step(state, physics.law, physics.time_step);
  if (critical > 0.0 && physics.time_step > critical) {
    std::ostringstream msg;
    msg << "stability guard: time step " << physics.time_step
        << " s exceeds the stiffness-based critical value 2/omega_max = " << critical
        << " s at step " << state.step << " (unstable): lower timestep.fraction";
    throw StabilityError(msg.str());
  }
}

void run_steps(State& state, const Physics& physics, std::int64_t n, StabilityGuard& guard) {
  for (std::int64_t s = 0; s < n; ++s) {
    if (guard.check_every > 0 && state.step % guard.check_every == 0) guard.check(state, physics);
    advance(state, physics);
  }
}

}  // namespace granwave
