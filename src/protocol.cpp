// Stage runner: servo compression (with friction tuning to a target porosity), relaxation,
// fixed-rate runs, oedometric strain paths, checkpoints (SCIENCE §2, §4).
#include "protocol.hpp"

#include "integrator.hpp"
#include "timestep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <tuple>
#include <vector>

namespace granwave {
namespace {

using Clock = std::chrono::steady_clock;

class Progress {
public:
  Progress(std::ostream& log, std::string stage) : log_(log), stage_(std::move(stage)) {}
  // `detail` (e.g. the strain on a path) is printed after the stage name.
  void maybe_print(const State& s, std::int64_t stage_steps, const Measures& m, bool force = false,
                   const std::string& detail = "") {
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!force && since < 2.0) return;
    const double rate = static_cast<double>(stage_steps - last_steps_) / std::max(since, 1e-9);
    char line[320];
    std::snprintf(
        line, sizeof line,
        "[%s]%s step %lld  p %.4g Pa  q %.4g Pa  n %.4f  Z %.2f  unbalanced %.2e  %.3g steps/s\n",
        stage_.c_str(), detail.c_str(), static_cast<long long>(s.step), m.mean_stress,
        m.deviatoric_stress, m.porosity, m.coordination, m.unbalanced_force_ratio, rate);
    log_ << line << std::flush;
    last_ = now;
    last_steps_ = stage_steps;
  }

private:
  std::ostream& log_;
  std::string stage_;
  Clock::time_point last_ = Clock::now();
  std::int64_t last_steps_ = 0;
};

// CPU time of the process (all threads) since `start` [s].
double cpu_seconds_since(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

std::string fmt(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// The accumulating scalars of a State (step, time, boundary work).
State counters(const State& s) {
  State c;
  c.step = s.step;
  c.time = s.time;
  c.boundary_work = s.boundary_work;
  return c;
}
void restore_counters(State& s, const State& c) {
  s.step = c.step;
  s.time = c.time;
  s.boundary_work = std::max(s.boundary_work, c.boundary_work);
}

// A particle with neither force nor torque: a rattler (no contact), which damping proportional
// to |F| leaves coasting.
bool force_free(const Particles& p, std::size_t k) {
  return p.force[k].squaredNorm() == 0.0 && p.torque[k].squaredNorm() == 0.0;
}

// How a relaxation damps (scene.hpp, RelaxMethod).
struct RelaxSettings {
  double ratio = 1.0e-5; // stop when both unbalanced ratios are below [-]
  std::int64_t max_steps = 0;
  std::int64_t check_every = 100; // steps between checks [-]
  RelaxMethod method = RelaxMethod::cundall;
  double adaptive_below = 3.0e-4; // adaptive: viscous damping once both ratios are below [-]
  double step_fraction = 0.0;     // Δt as a fraction of 2/ω_max at each block (0: the scene's)
};

// A relaxation's time step (key relax_step_fraction; timestep.hpp, relaxation_time_step). The
// scene's time step and the guard's own check of it come back when the relaxation ends, by
// whichever way.
class RelaxTimeStep {
public:
  RelaxTimeStep(Physics& physics, StabilityGuard& guard)
      : physics_(physics), guard_(guard), scene_step_(physics.time_step),
        checked_(guard.check_time_step) {}
  RelaxTimeStep(const RelaxTimeStep&) = delete;
  RelaxTimeStep& operator=(const RelaxTimeStep&) = delete;
  ~RelaxTimeStep() { restore(); }
  // Where the relaxation's Δt exceeds the scene's, the guard skips its time step check, which
  // that estimate has just made with a margin of 1/fraction. Else the scene's Δt and the
  // guard's check, as without the key.
  void scale(const State& state, double fraction) {
    const double larger = relaxation_time_step(state, physics_.law, scene_step_, fraction);
    if (larger == scene_step_) return restore();
    physics_.time_step = larger;
    guard_.check_time_step = false;
  }

private:
  void restore() {
    physics_.time_step = scene_step_;
    guard_.check_time_step = checked_;
  }
  Physics& physics_;
  StabilityGuard& guard_;
  double scene_step_;
  bool checked_;
};

struct StageRunner {
  const Scene& scene;
  Simulation& sim;
  const ProtocolObserver& observer;
  std::ostream& log;
  StabilityGuard guard;
  std::size_t stage_index = 0;
  bool periodic_rows = true; // rows every output.every steps (off inside a strain path)
  // Where the current stage continues from after an interruption (only the first stage run).
  std::optional<StageProgress> resume_from;

  // Between blocks: stops the run when asked. A resumable stage passes where it stands.
  void stop_point(const std::optional<StageProgress>& here) const {
    if (observer.stop_requested && observer.stop_requested())
      throw Interrupted(stage_index, here.has_value(), here.value_or(StageProgress{}));
  }

  void emit_row(const std::string& name, const PathPoint& at = {}) {
    if (observer.on_row) observer.on_row(name, sim.state, measure(sim.state), at);
  }

  void step_block(std::int64_t n, const std::string& name, std::int64_t& stage_steps) {
    const std::int64_t every = periodic_rows ? scene.output.every : 0;
    for (std::int64_t k = 0; k < n;) {
      if (guard.check_every > 0 && sim.state.step % guard.check_every == 0)
        guard.check(sim.state, sim.physics);
      // Up to the next guard check or row: nothing looks at the state in between.
      const std::int64_t block =
          std::min({n - k, steps_to_multiple(sim.state.step, guard.check_every),
                    steps_to_multiple(sim.state.step, every)});
      advance_steps(sim.state, sim.physics, block);
      k += block;
      stage_steps += block;
      if (every > 0 && sim.state.step % every == 0) emit_row(name);
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(scene.file.string() + ": key 'stages[" + std::to_string(stage_index) + "]." +
                     key + "': " + what);
  }

  // Stress servo on the cell to `target` (one pass); true when the stop criterion was met.
  // `pass` (≥ 0) makes the servo resumable: its position in servo_all and the flag of the
  // earlier passes go into an interruption; -1 (friction tuning) restarts the stage instead.
  bool servo(const CompressStage& st, const Vec3& target, StageResult& r, Progress& progress,
             std::int64_t pass = -1, std::int64_t pass_start = -1, bool converged_before = true) {
    // Default servo speed: a strain of 1e-5 per step at full error.
    const double rate_max = st.strain_rate > 0.0 ? st.strain_rate : 1e-5 / sim.physics.time_step;
    const int block = 20;
    bool converged = false;
    const std::int64_t start = pass_start >= 0 ? pass_start : r.steps;
    while (r.steps - start < st.max_steps) {
      stop_point(pass >= 0 ? std::optional<StageProgress>(
                                 StageProgress{r.steps, pass, start, converged_before})
                           : std::nullopt);
      const Measures m = measure(sim.state);
      bool done = m.unbalanced_force_ratio < st.unbalanced_force;
      Mat3 L = Mat3::Zero();
      for (int a = 0; a < 3; ++a) {
        const double error = (target[a] - m.stress(a, a)) / target[a];
        done = done && std::abs(error) < st.tolerance;
        // Proportional servo: full rate far from the target, slower as the stress approaches.
        L(a, a) = -rate_max * std::clamp(error, -1.0, 1.0);
      }
      if (st.target_shear_stress) {
        // The same gain on the shear components, relative to the mean target (a shear target is
        // usually 0). A symmetric rate, so the cell deforms without rotating: σ_ab falls as
        // L_ab + L_ba grows (compression positive), hence the sign as on the diagonal. σ_ab is
        // the symmetric part; the skew part is the torque density, which no strain controls.
        const double scale = target.mean();
        const std::tuple<int, int, int> components[] = {{1, 2, 0}, {0, 2, 1}, {0, 1, 2}};
        for (const auto& [a, b, k] : components) {
          const double shear = 0.5 * (m.stress(a, b) + m.stress(b, a));
          const double error = ((*st.target_shear_stress)[k] - shear) / scale;
          done = done && std::abs(error) < st.tolerance;
          L(a, b) = L(b, a) = -0.5 * rate_max * std::clamp(error, -1.0, 1.0);
        }
      }
      progress.maybe_print(sim.state, r.steps, m);
      if (done) {
        converged = true;
        break;
      }
      sim.state.cell.velocity_gradient = L;
      step_block(block, "compress", r.steps);
    }
    sim.state.cell.velocity_gradient.setZero();
    return converged;
  }

  // pre_stress targets, then target_stress.
  bool servo_all(const CompressStage& st, StageResult& r, Progress& progress) {
    bool ok = true;
    std::int64_t first_pass = 0, pass_start = -1;
    if (resume_from) {
      r.steps = resume_from->steps;
      first_pass = resume_from->pass;
      pass_start = resume_from->pass_start;
      ok = resume_from->converged;
      resume_from.reset();
    }
    const auto passes = static_cast<std::int64_t>(st.pre_stress.size());
    for (std::int64_t k = first_pass; k <= passes; ++k) {
      const Vec3& t = k < passes ? st.pre_stress[static_cast<std::size_t>(k)] : st.target_stress;
      ok = servo(st, t, r, progress, k, k == first_pass ? pass_start : -1, ok) && ok;
    }
    return ok;
  }

  StageResult operator()(const CompressStage& st) {
    StageResult r;
    r.stage = "compress";
    sim.physics.damping = st.damping.value_or(scene.damping);
    Progress progress(log, "compress");
    if (!st.target_porosity) {
      r.converged = servo_all(st, r, progress);
      return r;
    }
    tune_friction(st, r, progress);
    return r;
  }

  // Published workflow: the compression is repeated from the state at the stage start with a
  // lowered friction μ_c, then the scene's friction is restored and the servo brings the packing
  // to target_stress, so the porosity found is the one the stage ends with. With pre_stress
  // targets, μ_c only acts up to them: the way from the last one to target_stress is taken with
  // the real friction, so the contacts carry the shear forces of that (deviatoric) loading as
  // the specimen's did. Reached at μ_c instead, they stay at |F_s| ≈ tan μ_c F_n, far from
  // sliding, and the first loading after it is too stiff (1,000-sphere glass-bead RV: K0 0.379
  // against the record's 0.418 at e_a = 1.69 %, q 24 % RMS above the record; with the real
  // friction from 5 MPa on, K0 0.420 and 1.6 % at n 0.398). The porosity increases with μ_c.
  // The target is bracketed first, then regula falsi (Illinois) on μ_c until
  // |n − target| < porosity_tolerance.
  // Bracketing from below avoids μ_c = 0 as long as it can: a frictionless packing under the
  // servo stays isostatic (Z ≈ 6) and keeps rearranging and compacting, its unbalanced force
  // ratio stays near 0.1 and its servo passes run to max_steps (on the 1,000-sphere glass-bead
  // RV: over 265,000 steps, against 81,000 for μ_c = 0.1). Lower trials step down along the
  // secant instead; μ_c = 0 is only tried when that would fall below a tenth of the first trial,
  // to tell an unreachable target.
  void tune_friction(const CompressStage& st, StageResult& r, Progress& progress) {
    const double real = friction_coefficient(sim.physics.law);
    if (!std::isfinite(real))
      fail("target_porosity", "needs a contact law with friction (tangential part)");
    const double target = *st.target_porosity;
    const double mu_real = std::atan(real);
    const State start = sim.state;
    State best;
    double best_error = std::numeric_limits<double>::infinity();
    bool best_converged = false;
    int trials = 0;
    const auto trial = [&](double mu) {
      ++trials;
      const State previous_counters = counters(sim.state);
      sim.state = start;
      // Step counter, time and the energy put in by the cell accumulate across trials (the
      // stability guard compares the kinetic energy with the latter).
      restore_counters(sim.state, previous_counters);
      set_friction_coefficient(sim.physics.law, std::tan(mu));
      const std::int64_t steps_before = r.steps;
      const std::clock_t cpu_before = std::clock();
      bool ok = true;
      for (const Vec3& t : st.pre_stress)
        ok = servo(st, t, r, progress) && ok;
      if (st.pre_stress.empty()) ok = servo(st, st.target_stress, r, progress) && ok;
      set_friction_coefficient(sim.physics.law, real);
      ok = servo(st, st.target_stress, r, progress) && ok;
      const double n = measure(sim.state).porosity;
      log << "[compress] friction trial " << trials << ": mu_c " << fmt(mu) << " rad, n " << fmt(n)
          << " (target " << fmt(target) << "), " << (r.steps - steps_before) << " steps ("
          << fmt(cpu_seconds_since(cpu_before), "%.1f") << " s CPU)"
          << (ok ? "" : ", servo stopped at max_steps") << "\n";
      if (std::abs(n - target) < best_error) {
        best_error = std::abs(n - target);
        best = sim.state;
        best_converged = ok;
      }
      return n;
    };
    const auto finish = [&](bool hit) {
      const State previous_counters = counters(sim.state);
      sim.state = best;
      restore_counters(sim.state, previous_counters);
      r.converged = hit && best_converged;
    };
    const auto give_up = [&] {
      log << "[compress] friction tuning: no trial within porosity_tolerance after " << trials
          << " trials; keeping the closest (|n - target| = " << fmt(best_error) << ")\n";
      finish(false);
    };
    const auto hit = [&](double n) { return std::abs(n - target) < st.porosity_tolerance; };
    const double mu0 = std::clamp(st.friction_angle.value_or(0.5 * mu_real), 0.0, mu_real);
    const double n0 = trial(mu0);
    if (hit(n0)) return finish(true);
    double lo = mu0, hi = mu0, n_lo = n0, n_hi = n0;
    const auto unreachable_below = [&](double n) {
      fail("target_porosity", fmt(target) +
                                  " is not reachable: the densest packing of this "
                                  "size distribution and stress (friction 0) has n = " +
                                  fmt(n));
    };
    if (n0 > target) {
      if (mu0 == 0.0) unreachable_below(n0);
      double mu = 0.5 * mu0;
      while (true) {
        if (mu < 0.1 * mu0) mu = 0.0;
        if (trials >= st.max_trials) return give_up();
        const double n = trial(mu);
        if (hit(n)) return finish(true);
        if (n < target) {
          lo = mu;
          n_lo = n;
          break;
        }
        if (mu == 0.0) unreachable_below(n);
        // Still too loose: along the secant through the two lowest trials, 1.5 times as far and
        // at least 20 % lower, which brackets the target in one more trial when n(μ_c) is
        // near linear.
        const double slope = (n_hi - n) / (hi - mu);
        hi = mu;
        n_hi = n;
        mu = slope > 0.0 ? std::clamp(mu - 1.5 * (n - target) / slope, 0.0, 0.8 * mu) : 0.0;
      }
    } else {
      hi = mu_real;
      if (mu0 != mu_real && trials >= st.max_trials) return give_up();
      n_hi = mu0 == mu_real ? n0 : trial(mu_real);
      if (hit(n_hi)) return finish(true);
      if (n_hi < target)
        fail("target_porosity", fmt(target) +
                                    " is not reachable: the loosest packing of this "
                                    "workflow (the scene's friction " +
                                    fmt(mu_real) + " rad) has n = " + fmt(n_hi));
    }
    int side = 0; // Illinois: halve the weight of an end kept twice
    double w_lo = 1.0, w_hi = 1.0;
    while (trials < st.max_trials) {
      double mu = lo + (target - n_lo) * w_lo * (hi - lo) /
                           ((n_hi - target) * w_hi + (target - n_lo) * w_lo);
      if (!std::isfinite(mu) || n_hi <= n_lo) mu = 0.5 * (lo + hi); // non-monotone noise
      mu = std::clamp(mu, lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo));
      const double n = trial(mu);
      if (hit(n)) return finish(true);
      if (n > target) {
        hi = mu;
        n_hi = n;
        w_hi = 1.0;
        if (side == -1) w_lo *= 0.5;
        side = -1;
      } else {
        lo = mu;
        n_lo = n;
        w_lo = 1.0;
        if (side == 1) w_hi *= 0.5;
        side = 1;
      }
    }
    give_up();
  }

  StageResult operator()(const RelaxStage& st) {
    StageResult r;
    r.stage = "relax";
    sim.physics.damping = st.damping.value_or(scene.damping);
    sim.state.cell.velocity_gradient.setZero();
    Progress progress(log, "relax");
    if (resume_from) {
      r.steps = resume_from->steps;
      resume_from.reset();
    }
    const RelaxSettings settings{st.unbalanced_force, st.max_steps,      st.check_every,
                                 st.method,           st.adaptive_below, st.step_fraction};
    r.converged = relax(settings, "relax", r, progress, "", true);
    return r;
  }

  // `resumable`: a relax stage (its start is step 0 of the stage); inside a strain path the
  // stage restarts instead.
  // Each block's damping is chosen from the measures at its start alone, and the viscous blocks
  // keep nothing from one block to the next: a relax stage stopped between blocks and resumed
  // continues bit-identically.
  // With a step fraction, each block's Δt is taken from the state at its start alone, as its
  // damping is: the block's time step check is that estimate itself, so the guard skips its own.
  bool relax(const RelaxSettings& st, const std::string& name, StageResult& r, Progress& progress,
             const std::string& detail = "", bool resumable = false) {
    const std::int64_t start = resumable ? 0 : r.steps;
    RelaxTimeStep time_step(sim.physics, guard);
    while (true) {
      stop_point(resumable ? std::optional<StageProgress>(StageProgress{r.steps, 0, 0, true})
                           : std::nullopt);
      const Measures m = measure(sim.state);
      progress.maybe_print(sim.state, r.steps, m, false, detail);
      if (m.contacts > 0 && is_balanced(m, st.ratio)) return true;
      if (r.steps - start >= st.max_steps) return false;
      if (st.step_fraction > 0.0) time_step.scale(sim.state, st.step_fraction);
      if (st.method == RelaxMethod::adaptive && m.contacts > 0 && is_balanced(m, st.adaptive_below))
        viscous_block(st.check_every, name, r.steps);
      else
        step_block(st.check_every, name, r.steps);
    }
  }

  // n steps of adaptive dynamic relaxation: no local damping; after each step the velocities and
  // spins of the loaded free particles are scaled by exp(−2ω Δt), mass- and inertia-proportional
  // damping at the critical rate of the motion's frequency ω. The Rayleigh quotient of the step,
  // ω² = −Σ (ΔF·v + ΔT·w) / (Δt Σ (m v² + I w²)) (the force change over the step is −K v Δt),
  // picks the slowest mode once the faster ones have died out: that mode is critically damped,
  // and every faster one, under-damped, decays at the same rate ω. Force-free particles
  // (rattlers) are left out of both sums and left coasting: local damping, proportional to |F|,
  // does not stop them either, and damping them too biases a strain path's recorded stresses
  // along each loading branch (q +1e-3 after 50 glass-bead increments; cases/README.md). A step
  // whose quotient is not positive (the motion climbs no stiffness) is left undamped.
  void viscous_block(std::int64_t n, const std::string& name, std::int64_t& stage_steps) {
    Particles& p = sim.state.particles;
    const double dt = sim.physics.time_step;
    const double lambda = sim.physics.damping;
    sim.physics.damping = 0.0;
    // at the start of the step
    std::vector<Vec3> force = p.force.to_vector(), torque = p.torque.to_vector();
    for (std::int64_t k = 0; k < n; ++k) {
      const std::int64_t builds = sim.state.neighbors.builds;
      step_block(1, name, stage_steps);
      if (sim.state.neighbors.builds != builds) { // a build may have renewed the particle order:
        force = p.force.to_vector();              // the copies above are by index, so start anew
        torque = p.torque.to_vector();
        continue;
      }
      double stiffness = 0.0, inertia = 0.0; // v·K·v Δt, v·M·v [serial sums: any thread count]
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.motion[i] != Motion::free || force_free(p, i)) continue;
        stiffness -= (p.force[i] - force[i]).dot(p.velocity[i]) +
                     (p.torque[i] - torque[i]).dot(p.angular_velocity[i]);
        inertia += p.mass[i] * p.velocity[i].squaredNorm() +
                   p.inertia[i] * p.angular_velocity[i].squaredNorm();
        force[i] = p.force[i];
        torque[i] = p.torque[i];
      }
      if (!(stiffness > 0.0 && inertia > 0.0)) continue;
      const double scale = std::exp(-2.0 * std::sqrt(stiffness / (dt * inertia)) * dt);
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.motion[i] != Motion::free || force_free(p, i)) continue;
        p.velocity[i] *= scale;
        p.angular_velocity[i] *= scale;
      }
    }
    sim.physics.damping = lambda;
  }

  StageResult operator()(const RunStage& st) {
    StageResult r;
    r.stage = "run";
    sim.physics.damping = st.damping.value_or(scene.damping);
    sim.state.cell.velocity_gradient = st.velocity_gradient;
    Progress progress(log, "run");
    if (resume_from) {
      r.steps = resume_from->steps;
      resume_from.reset();
    }
    while (r.steps < st.steps) {
      stop_point(StageProgress{r.steps, 0, 0, true});
      // Blocks of 100 steps: a stop request waits at most that long.
      step_block(std::min<std::int64_t>(100, st.steps - r.steps), "run", r.steps);
      progress.maybe_print(sim.state, r.steps, measure(sim.state));
    }
    sim.state.cell.velocity_gradient.setZero();
    r.converged = true;
    return r;
  }

  StageResult operator()(const CheckpointStage& st) {
    if (observer.on_checkpoint) observer.on_checkpoint(st.name, sim.state);
    StageResult r;
    r.stage = "checkpoint";
    r.converged = true;
    return r;
  }

  // Oedometric path: L = diag(0, 0, L_zz) while straining (lateral strains exactly zero), the
  // last step of each increment sized so that h_zz = h0 (1 − e_a) to round-off; then L = 0 and
  // relaxation with the relaxing damping. One row per increment, after relaxation.
  StageResult operator()(const StrainPathStage& st) {
    StageResult r;
    r.stage = "strain_path";
    r.converged = true;
    periodic_rows = false;
    Progress progress(log, "strain_path");
    const double dt = sim.physics.time_step;
    const double rate = st.strain_rate > 0.0 ? st.strain_rate : 1e-6 / dt;
    const double h0 = sim.state.cell.h(2, 2);
    const std::vector<int> branch = strain_path_branches(st.points);
    std::vector<bool> written(st.checkpoints.size(), false);
    const double base = st.points.front(); // e_a of the state at the stage start
    const auto detail = [&](std::size_t q) {
      return " e_a " + fmt(st.points[q], "%.5f") + " (" + std::to_string(q) + "/" +
             std::to_string(st.points.size() - 1) + ", branch " + std::to_string(branch[q]) + ")";
    };
    const auto record = [&](std::size_t q) {
      sim.physics.damping = st.relaxing_damping;
      sim.state.cell.velocity_gradient.setZero();
      const RelaxSettings settings{st.unbalanced_force, st.max_relax_steps, st.check_every,
                                   st.relax_method,     st.adaptive_below,  st.relax_step_fraction};
      if (!relax(settings, "strain_path", r, progress, detail(q))) {
        r.converged = false;
        log << "[strain_path] warning: increment " << q << " not relaxed below "
            << st.unbalanced_force << " after " << st.max_relax_steps << " steps\n";
      }
      const PathPoint at{base + 1.0 - sim.state.cell.h(2, 2) / h0, branch[q]};
      emit_row("strain_path", at);
      if (st.checkpoint_every > 0 && q > 0 &&
          q % static_cast<std::size_t>(st.checkpoint_every) == 0 && observer.on_checkpoint) {
        char name[64];
        std::snprintf(name, sizeof name, "path_%04zu_b%d_e%.5f", q, branch[q], st.points[q]);
        observer.on_checkpoint(name, sim.state);
      }
      for (std::size_t c = 0; c < st.checkpoints.size(); ++c) {
        const StrainCheckpoint& cp = st.checkpoints[c];
        // A turning point ends one branch and starts the next: it belongs to both.
        const bool on_branch =
            cp.branch == branch[q] || (q + 1 < branch.size() && cp.branch == branch[q + 1]);
        if (written[c] || !on_branch || std::abs(cp.axial_strain - st.points[q]) > 1e-12) continue;
        written[c] = true;
        if (observer.on_checkpoint) observer.on_checkpoint(cp.name, sim.state);
      }
    };
    const auto height = [&](double e) { return h0 * (1.0 - (e - base)); };
    std::int64_t straining_steps = 0;
    double straining_cpu = 0.0;
    const std::clock_t cpu_start = std::clock();
    record(0);
    for (std::size_t q = 1; q < st.points.size(); ++q) {
      const std::clock_t straining_start = std::clock();
      sim.physics.damping = st.straining_damping;
      const double target = height(st.points[q]);
      const double total = std::log(target / sim.state.cell.h(2, 2)); // logarithmic strain
      const auto steps = std::max<std::int64_t>(
          1, static_cast<std::int64_t>(std::ceil(std::abs(total) / (rate * dt))));
      const double per_step = (std::exp(total / static_cast<double>(steps)) - 1.0) / dt;
      straining_steps += steps;
      for (std::int64_t k = 0; k < steps; ++k) {
        if (k % 100 == 0) stop_point(std::nullopt);
        // h_zz ← h_zz (1 + Δt L_zz); the last step closes the remaining gap exactly.
        const double l = k + 1 == steps ? (target / sim.state.cell.h(2, 2) - 1.0) / dt : per_step;
        sim.state.cell.velocity_gradient.setZero();
        sim.state.cell.velocity_gradient(2, 2) = l;
        step_block(1, "strain_path", r.steps);
      }
      sim.state.cell.velocity_gradient.setZero();
      straining_cpu += cpu_seconds_since(straining_start);
      record(q);
    }
    for (std::size_t c = 0; c < st.checkpoints.size(); ++c)
      if (!written[c])
        log << "[strain_path] warning: checkpoint " << st.checkpoints[c].name << " not reached\n";
    log << "[strain_path] " << st.points.size() - 1 << " increments: " << straining_steps
        << " steps straining (" << fmt(straining_cpu, "%.1f") << " s CPU), "
        << r.steps - straining_steps << " relaxing ("
        << fmt(cpu_seconds_since(cpu_start) - straining_cpu, "%.1f") << " s CPU)\n";
    periodic_rows = true;
    return r;
  }
};

} // namespace

double friction_coefficient(const ContactLawVariant& law) {
  return std::visit(
      [](const auto& l) {
        using L = std::decay_t<decltype(l)>;
        if constexpr (L::has_tangential)
          return l.tangential.friction_coefficient;
        else
          return std::numeric_limits<double>::quiet_NaN();
      },
      law);
}

void set_friction_coefficient(ContactLawVariant& law, double coefficient) {
  std::visit(
      [coefficient](auto& l) {
        using L = std::decay_t<decltype(l)>;
        if constexpr (L::has_tangential) l.tangential.friction_coefficient = coefficient;
      },
      law);
}

std::vector<StageResult> run_protocol(const Scene& scene, Simulation& sim, std::size_t first_stage,
                                      const ProtocolObserver& observer, std::ostream& log,
                                      const StageProgress& progress) {
  StageRunner runner{scene, sim, observer, log, StabilityGuard{}, 0, true, std::nullopt};
  if (progress.steps > 0 || progress.pass > 0) runner.resume_from = progress;
  runner.guard.check_every = scene.guard.check_every;
  runner.guard.energy_growth = scene.guard.energy_growth;
  std::vector<StageResult> results;
  for (std::size_t k = first_stage; k < scene.stages.size(); ++k) {
    runner.stage_index = k;
    const std::clock_t cpu_start = std::clock();
    StageResult r = std::visit(runner, scene.stages[k]);
    runner.resume_from.reset(); // only ever for the first stage run
    r.cpu_seconds = cpu_seconds_since(cpu_start);
    r.final = measure(sim.state);
    // A strain path has recorded its rows already; a checkpoint stage records none.
    const bool rows_recorded = std::holds_alternative<CheckpointStage>(scene.stages[k]) ||
                               std::holds_alternative<StrainPathStage>(scene.stages[k]);
    if (!rows_recorded) runner.emit_row(r.stage);
    log << "[" << r.stage << "] " << (r.converged ? "done" : "stopped at max_steps") << " after "
        << r.steps << " steps (" << fmt(r.cpu_seconds, "%.1f") << " s CPU): p "
        << r.final.mean_stress << " Pa, n " << r.final.porosity << ", unbalanced "
        << r.final.unbalanced_force_ratio << std::endl; // seen at once by a log's reader
    results.push_back(r);
    if (observer.on_stage_done) observer.on_stage_done(k, sim.state);
  }
  return results;
}

} // namespace granwave
