// Time stepping, energy bookkeeping and the stability guard.
#include "integrator.hpp"

#include "simd_dispatch.hpp"
#include "sphere_update.hpp"
#include "timestep.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <omp.h>
#include <sstream>
#include <type_traits>

namespace granwave {
namespace {

constexpr std::int64_t cell_work_interval = 16;

inline double sign(double v) {
  return static_cast<double>((v > 0.0) - (v < 0.0));
}

// The force component F_a after Cundall damping on velocity component v_a.
template <bool Damped> inline double damped(double force, double velocity, double lambda) {
  if constexpr (Damped)
    return force - lambda * sign(velocity) * std::abs(force);
  else
    return force;
}

// One sphere's kick on its record's doubles s: v += dv·F, ω += dw·τ, each component damped.
// The three components written out (no inner loop), so the loop over spheres is the one the
// compiler vectorises.
template <bool Damped> inline void kick_sphere(double* s, double dv, double dw, double lambda) {
  double* const v = s + velocity_at;
  double* const w = s + angular_velocity_at;
  const double* const f = s + force_at;
  const double* const t = s + torque_at;
  v[0] += dv * damped<Damped>(f[0], v[0], lambda);
  v[1] += dv * damped<Damped>(f[1], v[1], lambda);
  v[2] += dv * damped<Damped>(f[2], v[2], lambda);
  w[0] += dw * damped<Damped>(t[0], w[0], lambda);
  w[1] += dw * damped<Damped>(t[1], w[1], lambda);
  w[2] += dw * damped<Damped>(t[2], w[2], lambda);
}

// v += dt·a for free particles k in [begin, end), with Cundall local damping
// F_a ← F_a − λ sign(v_a)|F_a| on the fluctuation velocity when Damped (SCIENCE §2). Plain
// doubles (sphere k's record at record_doubles·k, particles.hpp), restrict-qualified parameters
// and selects instead of branches. Not inlined: inlined into the OpenMP region, the parameters
// lose their restrict qualification.
template <bool Damped>
GRANWAVE_HOT_LOOP [[gnu::noinline]] void
kick_range(std::ptrdiff_t begin, std::ptrdiff_t end, double dt, double lambda,
           double* __restrict spheres, const double* __restrict mass,
           const double* __restrict inertia, const Motion* __restrict motion) {
  for (std::ptrdiff_t k = begin; k < end; ++k) {
    // Kinematic particles get a zero increment (their velocities stay as prescribed).
    const bool free = motion[k] == Motion::free;
    const double dv = free ? dt / mass[k] : 0.0;
    const double dw = free ? dt / inertia[k] : 0.0;
    kick_sphere<Damped>(spheres + record_doubles * k, dv, dw, lambda);
  }
}

template <bool Damped> void kick(Particles& p, double dt, double lambda) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  double* spheres = p.sphere_doubles();
  // Each thread a contiguous range (each particle's update is independent of the others).
#pragma omp parallel if (n >= parallel_threshold)
  {
    const std::ptrdiff_t threads = omp_get_num_threads();
    const std::ptrdiff_t rank = omp_get_thread_num();
    kick_range<Damped>(n * rank / threads, n * (rank + 1) / threads, dt, lambda, spheres,
                       p.mass.data(), p.inertia.data(), p.motion.data());
  }
}

void kick(Particles& p, double dt, double lambda) {
  if (lambda > 0.0)
    kick<true>(p, dt, lambda);
  else
    kick<false>(p, dt, lambda);
}

// The fused update of spheres (sphere_update.hpp): kick_range's operations for the kick that
// ends the step, then for the next step's kick, then drift's, per sphere in that order.
template <bool EndKick, bool Next, bool Damped, bool Deforming>
GRANWAVE_HOT_LOOP [[gnu::noinline]] double
update_range(std::ptrdiff_t begin, std::ptrdiff_t end, const SphereUpdate& u,
             double* __restrict spheres, const double* __restrict mass,
             const double* __restrict inertia, const Motion* __restrict motion) {
  // max |v|² as the largest bit pattern: non-negative doubles order as their bits do, and an
  // integer maximum vectorises where a floating-point one does not (without -ffast-math the
  // update ran scalar, 1.5× slower). Unsigned, every NaN's bits (either sign) exceed +∞'s: a
  // diverged sphere gives a NaN bound, which forces the check.
  std::uint64_t max_v2_bits = 0;
  const double lambda = u.damping;
  const double end_kick = u.end_kick;
  const double next_kick = u.next_kick;
  const double dt = u.drift;
  const Mat3 L = u.velocity_gradient;
  for (std::ptrdiff_t k = begin; k < end; ++k) {
    const bool free = motion[k] == Motion::free;
    const double m = mass[k]; // loaded for every sphere: a load under the select stays scalar
    const double i = inertia[k];
    double* const s = spheres + record_doubles * k;
    double* const x = s + position_at;
    double* const v = s + velocity_at;
    double* const f = s + force_at;
    double* const t = s + torque_at;
    if constexpr (EndKick) {
      const double dv = free ? end_kick / m : 0.0;
      const double dw = free ? end_kick / i : 0.0;
      kick_sphere<Damped>(s, dv, dw, lambda);
    }
    if constexpr (Next) {
      const double dv = free ? next_kick / m : 0.0;
      const double dw = free ? next_kick / i : 0.0;
      kick_sphere<Damped>(s, dv, dw, lambda);
      if constexpr (Deforming) { // drift's operations
        const double lx = row_times(L, 0, x[0], x[1], x[2]);
        const double ly = row_times(L, 1, x[0], x[1], x[2]);
        const double lz = row_times(L, 2, x[0], x[1], x[2]);
        x[0] += dt * (v[0] + lx);
        x[1] += dt * (v[1] + ly);
        x[2] += dt * (v[2] + lz);
      } else {
        x[0] += dt * v[0];
        x[1] += dt * v[1];
        x[2] += dt * v[2];
      }
      // The next evaluation adds to zero sums, as compute_forces does after its fill.
      f[0] = f[1] = f[2] = 0.0;
      t[0] = t[1] = t[2] = 0.0;
      max_v2_bits = std::max(max_v2_bits,
                             std::bit_cast<std::uint64_t>(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    }
  }
  return std::bit_cast<double>(max_v2_bits);
}

} // namespace

double update_spheres(Particles& p, const SphereUpdate& u, std::ptrdiff_t begin,
                      std::ptrdiff_t end) {
  const auto run = [&](auto end_kick, auto next, auto damped, auto deforming) {
    return update_range<decltype(end_kick)::value, decltype(next)::value, decltype(damped)::value,
                        decltype(deforming)::value>(
        begin, end, u, p.sphere_doubles(), p.mass.data(), p.inertia.data(), p.motion.data());
  };
  using Yes = std::true_type;
  using No = std::false_type;
  const auto on_deforming = [&](auto e, auto n, auto d) {
    return decltype(n)::value && u.deforming ? run(e, n, d, Yes{}) : run(e, n, d, No{});
  };
  const auto on_damped = [&](auto e, auto n) {
    return u.damping > 0.0 ? on_deforming(e, n, Yes{}) : on_deforming(e, n, No{});
  };
  const auto on_next = [&](auto e) {
    return u.next_kick != 0.0 ? on_damped(e, Yes{}) : on_damped(e, No{});
  };
  return u.end_kick != 0.0 ? on_next(Yes{}) : on_next(No{});
}

namespace {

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
  if (!s.walls.empty()) {
    kinematic_work -= wall_power(s) * dt; // F on the wall · v_wall: work the wall does is −that
    for (Wall& w : s.walls)
      w.point += dt * w.velocity;
  }
  // The cell's work −V σ:L Δt enters only the guard's energy budget, so it is sampled every
  // cell_work_interval steps (rectangle rule) instead of paying a serial contact sum per step.
  // Taken before the particles move: the branch vectors are those of the current positions.
  const bool deforming = !L.isZero(0.0);
  double cell_work = 0.0;
  if (deforming && s.step % cell_work_interval == 0) {
    Mat3 moment = Mat3::Zero(); // Σ_c f_c ⊗ d_c = V σ
    for (std::size_t c = 0; c < s.contacts.size(); ++c)
      if (s.contacts.overlap[c] > 0.0) moment += outer(s.contacts.force(c), contact_branch(s, c));
    cell_work = -(moment.cwiseProduct(L)).sum() * dt * static_cast<double>(cell_work_interval);
  }
  if (deforming) {
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
    for (std::ptrdiff_t k = 0; k < n; ++k)
      p.position[k] += dt * (p.velocity[k] + times(L, p.position[k]));
  } else {
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
    for (std::ptrdiff_t k = 0; k < n; ++k)
      p.position[k] += dt * p.velocity[k];
  }
  if (deforming) s.cell.advance(dt);
  return kinematic_work + cell_work;
}

} // namespace

namespace {

void step(State& state, const Physics& physics) {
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

} // namespace

void advance(State& state, const Physics& physics) {
  // The team size of this step: set for its parallel regions, the caller's maximum restored.
  const int max_threads = omp_get_max_threads();
  const int team = state.thread_tuner.begin_step(max_threads, state.particles.size());
  if (team != max_threads) omp_set_num_threads(team);
  const std::int64_t builds = state.neighbors.builds;
  step(state, physics);
  if (team != max_threads) omp_set_num_threads(max_threads);
  state.thread_tuner.end_step(state.neighbors.builds != builds);
}

// The fused step needs a drift with no work to add up (kinematic particles and walls).
bool fused_step_applies(const State& state) {
  const Particles& p = state.particles;
  return state.walls.empty() && std::none_of(p.motion.begin(), p.motion.end(),
                                             [](Motion m) { return m == Motion::kinematic; });
}

namespace {

// An upper bound B on the particles' displacement |u| = |x − F x_ref| since the list's last build
// (neighbor_list.hpp), carried across the fused steps so that the check's pass over the spheres
// runs only where the bound cannot rule a build out. The drift x' = x + Δt (v + L x) with
// F' = (I + Δt L) F gives u' = (I + Δt L) u + Δt v, so |u'| ≤ (1 + Δt ‖L‖) |u| + Δt max|v|.
// The pass is skipped while the check's reach from B stays below 0.9 of the skin: the build
// decisions, hence the bits, are those of a check at every step (tests/test_fused_step.cpp), the
// 10 % margin covering the round-off of the positions and of h many times over.
class DisplacementBound {
public:
  void unknown() { bound_ = std::numeric_limits<double>::infinity(); }
  void drifted(double dt, double max_speed, double gradient_norm) {
    bound_ = (1.0 + dt * gradient_norm) * bound_ + dt * max_speed;
  }
  void built() { bound_ = 0.0; } // u = 0 at the new reference
  bool needs_rebuild(const NeighborList& list, const Particles& p, const PeriodicCell& cell) {
    if (list.fixed) return false;
    if (list.reference_position.size() == p.size() &&
        skin_reach(list, cell, bound_) < 0.9 * list.skin)
      return false;
    double max_u2 = 0.0;
    const bool rebuild = granwave::needs_rebuild(list, p, cell, &max_u2);
    bound_ = std::sqrt(max_u2);
    return rebuild;
  }

private:
  double bound_ = std::numeric_limits<double>::infinity();
};

// The next step's kick and drift of every sphere, with its sums zeroed (update_spheres with
// no kick to end the last step), threads taking contiguous ranges as kick() does. One thread
// runs it outside a parallel region: inside one of a single thread, the 10-step segments of
// BM_Step ran 7-9 % slower at 2,000 and 16,000 spheres (docs/results.md).
void start_segment(Particles& p, const SphereUpdate& step, double first_kick) {
  SphereUpdate start = step;
  start.end_kick = 0.0;
  start.next_kick = first_kick;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  if (n < parallel_threshold || omp_get_max_threads() == 1) {
    update_spheres(p, start, 0, n);
    return;
  }
#pragma omp parallel
  {
    const std::ptrdiff_t threads = omp_get_num_threads();
    const std::ptrdiff_t rank = omp_get_thread_num();
    update_spheres(p, start, n * rank / threads, n * (rank + 1) / threads);
  }
}

} // namespace

void advance_steps(State& state, const Physics& physics, std::int64_t n) {
  if (n <= 1 || !fused_step_applies(state)) {
    for (std::int64_t s = 0; s < n; ++s)
      advance(state, physics);
    return;
  }
  const double dt = physics.time_step;
  const bool verlet = physics.scheme == IntegratorScheme::velocity_verlet;
  const double first_kick = verlet ? 0.5 * dt : dt;
  SphereUpdate update;
  update.end_kick = verlet ? 0.5 * dt : 0.0;
  update.drift = dt;
  update.damping = physics.damping;
  update.velocity_gradient = state.cell.velocity_gradient;
  update.deforming = !update.velocity_gradient.isZero(0.0);
  Particles& p = state.particles;
  const int max_threads = omp_get_max_threads();
  bool begun = false; // the step's kick and drift are done (fused into the last evaluation)
  DisplacementBound moved;
  for (std::int64_t s = 0; s < n; ++s) {
    const int team = state.thread_tuner.begin_step(max_threads, p.size());
    if (team != max_threads) omp_set_num_threads(team);
    const std::int64_t builds = state.neighbors.builds;
    bool sums_zeroed = begun;
    if (!begun && update.deforming && state.step % cell_work_interval == 0) {
      kick(p, first_kick, physics.damping);
      state.boundary_work += drift(state, dt); // samples the cell's work
    } else if (!begun) {
      // The segment's first kick and drift in one pass over the spheres, the fused update's
      // (the same operations per sphere as kick() then drift()): at 1,024,000 spheres the
      // segment's first step cost about twice a fused one with a pass for each.
      // No boundary work to add: no kinematic particles or walls (fused_step_applies), and the
      // cell's work is not sampled at this step.
      start_segment(p, update, first_kick);
      if (update.deforming) state.cell.advance(dt);
      sums_zeroed = true;
    }
    if (!begun) {
      moved.unknown();
      if (moved.needs_rebuild(state.neighbors, p, state.cell)) {
        rebuild(state.neighbors, p, state.cell, state.contacts);
        moved.built();
      }
    }
    // The next step is fused unless it is past the end or samples the cell's work (drift).
    const bool fuse_next =
        s + 1 < n && !(update.deforming && (state.step + 1) % cell_work_interval == 0);
    update.next_kick = fuse_next ? first_kick : 0.0;
    const double max_v2 = compute_forces(state, physics, update, sums_zeroed);
    state.time += dt;
    ++state.step;
    if (fuse_next) {
      // No boundary work to add, as at the segment's start.
      if (update.deforming) state.cell.advance(dt);
      moved.drifted(dt, std::sqrt(max_v2), update.velocity_gradient.norm());
      if (moved.needs_rebuild(state.neighbors, p, state.cell)) {
        rebuild(state.neighbors, p, state.cell, state.contacts);
        moved.built();
      }
    }
    begun = fuse_next;
    if (team != max_threads) omp_set_num_threads(max_threads);
    state.thread_tuner.end_step(state.neighbors.builds != builds);
  }
}

EnergyBudget energy(const State& state, const Physics& physics) {
  const Particles& p = state.particles;
  EnergyBudget e;
  for (std::size_t k = 0; k < p.size(); ++k)
    e.kinetic += 0.5 * p.mass[k] * p.velocity[k].squaredNorm() +
                 0.5 * p.inertia[k] * p.angular_velocity[k].squaredNorm();
  const std::vector<double> u = contact_elastic(state, physics.law).potential_energy;
  for (std::size_t c = 0; c < state.contacts.size(); ++c)
    if (state.contacts.overlap[c] > 0.0) e.potential += u[c];
  for (const double u : state.wall_contacts.potential_energy)
    e.potential += u;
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
  const EnergyBudget e = energy(state, physics);
  // Finite velocities can still square to an infinite kinetic energy (|v| ~ 1e200 m/s): the
  // growth test below cannot see that (inf > k · inf is false), so it is caught here.
  if (!std::isfinite(e.kinetic) || !std::isfinite(e.potential)) {
    std::ostringstream msg;
    msg << "stability guard: non-finite energy (kinetic " << e.kinetic << " J, potential "
        << e.potential << " J) at step " << state.step << " (t = " << state.time
        << " s): the run diverged or started from "
        << "a state with unbounded velocities";
    throw StabilityError(msg.str());
  }
  if (reference_energy < 0.0) reference_energy = e.total();
  const double budget = reference_energy + std::max(state.boundary_work, 0.0);
  if (e.kinetic > energy_growth * budget && e.kinetic > 0.0) {
    std::ostringstream msg;
    msg << "stability guard: kinetic energy " << e.kinetic << " J exceeds " << energy_growth
        << " x the energy put in (" << budget << " J) at step " << state.step
        << ": numerical instability (time step " << physics.time_step << " s too large?)";
    throw StabilityError(msg.str());
  }
  if (!check_time_step) return;
  const double critical = critical_time_step(state, physics.law, physics.time_step);
  if (critical > 0.0 && physics.time_step > critical) {
    std::ostringstream msg;
    msg << "stability guard: time step " << physics.time_step
        << " s exceeds the stiffness-based critical value 2/omega_max = " << critical
        << " s at step " << state.step << " (unstable): lower timestep.fraction";
    throw StabilityError(msg.str());
  }
}

std::int64_t steps_to_multiple(std::int64_t step, std::int64_t every) {
  return every > 0 ? every - step % every : std::numeric_limits<std::int64_t>::max();
}

void run_steps(State& state, const Physics& physics, std::int64_t n, StabilityGuard& guard) {
  for (std::int64_t s = 0; s < n;) {
    if (guard.check_every > 0 && state.step % guard.check_every == 0) guard.check(state, physics);
    const std::int64_t block = std::min(n - s, steps_to_multiple(state.step, guard.check_every));
    advance_steps(state, physics, block);
    s += block;
  }
}

} // namespace granwave
