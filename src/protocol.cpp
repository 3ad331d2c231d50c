// Stage runner: servo compression, relaxation, fixed-rate runs, checkpoints.
#include "protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "integrator.hpp"

namespace granwave {
namespace {

using Clock = std::chrono::steady_clock;

class Progress {
 public:
  Progress(std::ostream& log, std::string stage) : log_(log), stage_(std::move(stage)) {}
  void maybe_print(const State& s, std::int64_t stage_steps, const Measures& m, bool force = false) {
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!force && since < 2.0) return;
    const double rate = static_cast<double>(stage_steps - last_steps_) / std::max(since, 1e-9);
    char line[256];
    std::snprintf(line, sizeof line,
                  "[%s] step %lld  p %.4g Pa  q %.4g Pa  n %.4f  Z %.2f  unbalanced %.2e  %.3g steps/s\n",
                  stage_.c_str(), static_cast<long long>(s.step), m.mean_stress, m.deviatoric_stress,
                  m.porosity, m.coordination, m.unbalanced_force_ratio, rate);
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

struct StageRunner {
  const Scene& scene;
  Simulation& sim;
  const ProtocolObserver& observer;
  std::ostream& log;
  StabilityGuard guard;

  void emit_row(const std::string& name) {
    if (observer.on_row) observer.on_row(name, sim.state, measure(sim.state));
  }

  void step_block(std::int64_t n, const std::string& name, std::int64_t& stage_steps) {
    for (std::int64_t k = 0; k < n; ++k) {
      if (guard.check_every > 0 && sim.state.step % guard.check_every == 0) guard.check(sim.state, sim.physics);
      advance(sim.state, sim.physics);
      ++stage_steps;
      if (scene.output.every > 0 && sim.state.step % scene.output.every == 0) emit_row(name);
    }
  }

  StageResult operator()(const CompressStage& st) {
    StageResult r;
    r.stage = "compress";
    sim.physics.damping = st.damping.value_or(scene.damping);
    // Default servo speed: a strain of 1e-5 per step at full error.
    const double rate_max = st.strain_rate > 0.0 ? st.strain_rate : 1e-5 / sim.physics.time_step;
    Progress progress(log, "compress");
    const int block = 20;
    while (r.steps < st.max_steps) {
      const Measures m = measure(sim.state);
      bool done = m.unbalanced_force_ratio < st.unbalanced_force;
      Mat3 L = Mat3::Zero();
      for (int a = 0; a < 3; ++a) {
        const double target = st.target_stress[a];
        const double error = (target - m.stress(a, a)) / target;
        done = done && std::abs(error) < st.tolerance;
        // Proportional servo: full rate far from the target, slower as the stress approaches.
        L(a, a) = -rate_max * std::clamp(error, -1.0, 1.0);
      }
      progress.maybe_print(sim.state, r.steps, m);
      if (done) {
        r.converged = true;
        break;
      }
      sim.state.cell.velocity_gradient = L;
      step_block(block, "compress", r.steps);
    }
    sim.state.cell.velocity_gradient.setZero();
    return r;
  }

  StageResult operator()(const RelaxStage& st) {
    StageResult r;
    r.stage = "relax";
    sim.physics.damping = st.damping.value_or(scene.damping);
    sim.state.cell.velocity_gradient.setZero();
    Progress progress(log, "relax");
    while (r.steps < st.max_steps) {
      const Measures m = measure(sim.state);
      progress.maybe_print(sim.state, r.steps, m);
      if (m.contacts > 0 && m.unbalanced_force_ratio < st.unbalanced_force) {
        r.converged = true;
        break;
      }
      step_block(100, "relax", r.steps);
    }
    return r;
  }

  StageResult operator()(const RunStage& st) {
    StageResult r;
    r.stage = "run";
    sim.physics.damping = st.damping.value_or(scene.damping);
    sim.state.cell.velocity_gradient = st.velocity_gradient;
    Progress progress(log, "run");
    while (r.steps < st.steps) {
      step_block(std::min<std::int64_t>(1000, st.steps - r.steps), "run", r.steps);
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
};

}  // namespace

std::string stage_name(const Stage& stage) {
  return std::visit(
      [](const auto& s) -> std::string {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, CompressStage>) return "compress";
        else if constexpr (std::is_same_v<T, RelaxStage>) return "relax";
        else if constexpr (std::is_same_v<T, RunStage>) return "run";
        else return "checkpoint";
      },
      stage);
}

std::vector<StageResult> run_protocol(const Scene& scene, Simulation& sim, std::size_t first_stage,
                                      const ProtocolObserver& observer, std::ostream& log) {
  StageRunner runner{scene, sim, observer, log, StabilityGuard{}};
  runner.guard.check_every = scene.guard.check_every;
  runner.guard.energy_growth = scene.guard.energy_growth;
  std::vector<StageResult> results;
  for (std::size_t k = first_stage; k < scene.stages.size(); ++k) {
    StageResult r = std::visit(runner, scene.stages[k]);
    r.final = measure(sim.state);
    if (r.stage != "checkpoint") runner.emit_row(r.stage);
    log << "[" << r.stage << "] " << (r.converged ? "done" : "stopped at max_steps") << " after "
        << r.steps << " steps: p " << r.final.mean_stress << " Pa, n " << r.final.porosity
        << ", unbalanced " << r.final.unbalanced_force_ratio << "\n";
    results.push_back(r);
    if (observer.on_stage_done) observer.on_stage_done(k, sim.state);
  }
  return results;
}

}  // namespace granwave
