// Timing of the DEM step and of the stage kinds (bench_timing.hpp).
#include "app/bench_timing.hpp"

#include "app/bench_packing.hpp"
#include "src/integrator.hpp"
#include "src/stress.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <omp.h>
#include <sstream>

namespace granwave::app {
namespace {

template <class T> double bytes_of(const std::vector<T>& v) {
  return static_cast<double>(v.size() * sizeof(T));
}

double bytes_of(const Vec3Array& v) {
  return bytes_of(v.x) + bytes_of(v.y) + bytes_of(v.z);
}

} // namespace

double state_bytes_per_particle(const State& s) {
  const Particles& p = s.particles;
  const ContactList& c = s.contacts;
  const NeighborList& nl = s.neighbors;
  const double bytes = bytes_of(p.spheres) + bytes_of(p.mass) + bytes_of(p.inertia) +
                       bytes_of(p.motion) + bytes_of(p.id) + bytes_of(c.i) + bytes_of(c.j) +
                       bytes_of(c.shift) + bytes_of(c.shear_force) + bytes_of(c.rolling_moment) +
                       bytes_of(c.twisting_moment) + bytes_of(c.normal) + bytes_of(c.overlap) +
                       bytes_of(c.normal_force) + bytes_of(nl.reference_position) +
                       bytes_of(nl.offset) + bytes_of(nl.contact_of) + bytes_of(nl.far_contacts);
  return bytes / static_cast<double>(p.size());
}

PackingFacts facts_of(const State& s) {
  const Measures m = measure(s);
  const double n = static_cast<double>(s.particles.size());
  return {s.particles.size(), m.contacts, 2.0 * static_cast<double>(m.contacts) / n, m.porosity,
          m.mean_stress};
}

BenchRun time_run(const Simulation& base, int threads, bool deforming, std::int64_t steps,
                  int round) {
  Simulation sim = base;
  const int default_threads = omp_get_max_threads();
  if (threads > 0) {
    omp_set_num_threads(threads);
    sim.state.thread_tuner.adaptive = false;
  }
  if (deforming) {
    // A slow oedometric compression, the deformation of the stress-path stages.
    sim.state.cell.velocity_gradient.setZero();
    sim.state.cell.velocity_gradient(2, 2) = -1e-6 / sim.physics.time_step;
  }
  // Warm caches. The default runs until the tuner has made its first choice: that trial (four
  // or more steps on one thread, then as many on the team) comes once at the start of a run, and
  // in the 10 steps timed at 1,024,000 spheres it took three (parallel.hpp bounds the later
  // trials' share of a run).
  advance(sim.state, sim.physics);
  for (int k = 0; threads == 0 && k < 1000 && !sim.state.thread_tuner.chosen(); ++k)
    advance(sim.state, sim.physics);
  const ThreadTuner before = sim.state.thread_tuner;
  const auto start = std::chrono::steady_clock::now();
  advance_steps(sim.state, sim.physics, steps); // as a stage between two looks at the state
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int max_threads = omp_get_max_threads();
  omp_set_num_threads(default_threads);
  const double n = static_cast<double>(sim.state.particles.size());
  const double team_steps =
      static_cast<double>(sim.state.thread_tuner.steps_team - before.steps_team);
  return {"step",
          sim.state.particles.size(),
          threads > 0 ? std::to_string(threads) : "default",
          max_threads,
          deforming ? "deforming" : "fixed",
          steps,
          wall,
          n * static_cast<double>(steps) / wall,
          1e9 * wall / (n * static_cast<double>(steps)),
          state_bytes_per_particle(sim.state),
          max_threads > 1 ? team_steps / static_cast<double>(steps) : 0.0,
          round};
}

BenchRun time_stage(const Simulation& base, const std::string& kind, std::int64_t steps) {
  Simulation sim = base;
  sim.state.thread_tuner.adaptive = false;
  const int default_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  Scene scene = bench_scene();
  if (kind == "compress") {
    CompressStage c;
    c.target_stress = Vec3::Constant(5.5e6); // 10 % above the packing's 5 MPa
    c.tolerance = 1e-12;
    c.max_steps = steps;
    scene.stages.emplace_back(std::in_place_type<CompressStage>, c);
  } else if (kind == "relax") {
    RelaxStage r;
    r.unbalanced_force = 1e-30;
    r.damping = 0.9;
    r.max_steps = steps;
    scene.stages.emplace_back(std::in_place_type<RelaxStage>, r);
  } else if (kind == "strain_path") {
    // Half the steps straining at the default 1e-6 per step, two relaxations of a quarter.
    StrainPathStage st;
    st.points = {0.0, 1e-6 * static_cast<double>(steps / 2)};
    st.unbalanced_force = 1e-30;
    st.max_relax_steps = steps / 4;
    scene.stages.emplace_back(std::in_place_type<StrainPathStage>, st);
  } else {
    RunStage r;
    r.steps = steps;
    scene.stages.emplace_back(std::in_place_type<RunStage>, r);
  }
  std::ostringstream quiet;
  const std::int64_t first = sim.state.step;
  const auto start = std::chrono::steady_clock::now();
  run_protocol(scene, sim, 0, {}, quiet);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  omp_set_num_threads(default_threads);
  const std::int64_t taken = sim.state.step - first;
  const double n = static_cast<double>(sim.state.particles.size());
  return {kind,
          sim.state.particles.size(),
          "1",
          1,
          kind == "run" || kind == "relax" ? "fixed" : "deforming",
          taken,
          wall,
          n * static_cast<double>(taken) / wall,
          1e9 * wall / (n * static_cast<double>(taken)),
          state_bytes_per_particle(sim.state),
          0.0};
}

RelaxationTiming time_relaxation(const Simulation& base) {
  const int default_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  struct End {
    double cpu;
    std::int64_t steps;
    bool converged;
    Measures measures;
  };
  const auto relax = [&](double fraction) {
    Simulation sim = base;
    sim.state.thread_tuner.adaptive = false;
    Scene scene = bench_scene();
    RunStage strain; // the increment: 200 steps at the straining damping of a path
    strain.steps = 200;
    strain.damping = 0.2;
    strain.velocity_gradient(2, 2) = -1e-4 / (200.0 * sim.physics.time_step);
    scene.stages.emplace_back(std::in_place_type<RunStage>, strain);
    RelaxStage r;
    r.unbalanced_force = 1e-5;
    r.damping = 0.9;
    r.step_fraction = fraction;
    scene.stages.emplace_back(std::in_place_type<RelaxStage>, r);
    std::ostringstream quiet;
    const std::vector<StageResult> results = run_protocol(scene, sim, 0, {}, quiet);
    return End{results.at(1).cpu_seconds, results.at(1).steps, results.at(1).converged,
               measure(sim.state)};
  };
  const End scene_step = relax(0.0);
  const End larger = relax(0.5);
  omp_set_num_threads(default_threads);
  const auto change = [](double a, double b) { return std::abs(a - b) / std::abs(a); };
  return {scene_step.cpu,
          larger.cpu,
          scene_step.steps,
          larger.steps,
          change(scene_step.measures.mean_stress, larger.measures.mean_stress),
          change(scene_step.measures.deviatoric_stress, larger.measures.deviatoric_stress),
          scene_step.converged && larger.converged};
}

double core_to_core_round_trip_ns(double budget_s) {
  // The ball: odd when the first thread has served, even when the second has returned it. Each
  // flag on a line of its own, so only the ball's line moves per trip.
  struct alignas(64) Flag {
    std::atomic<std::int64_t> value{0};
  };
  Flag ball, stop;
  std::int64_t counted = 0; // trips at the last look at the clock
  double seconds = 0.0;     // the time they took
  bool pair = false;
  using Clock = std::chrono::steady_clock;
#pragma omp parallel num_threads(2)
  {
    if (omp_get_num_threads() == 2 && omp_get_thread_num() == 0) {
      pair = true;
      const auto start = Clock::now();
      const auto deadline = start + std::chrono::duration<double>(budget_s);
      for (std::int64_t k = 0;; ++k) {
        ball.value.store(2 * k + 1, std::memory_order_release);
        bool returned = true;
        for (std::int64_t spins = 1; ball.value.load(std::memory_order_acquire) != 2 * k + 2;
             ++spins)
          if (spins % 1024 == 0 && Clock::now() > deadline) {
            returned = false;
            break;
          }
        const std::int64_t trips = returned ? k + 1 : k;
        // The clock is read every 256 trips only, so its cost stays out of the round trip.
        if (!returned || trips % 256 == 0) {
          const auto now = Clock::now();
          if (returned || counted == 0) { // a partner that never returned: the wait counts
            counted = std::max<std::int64_t>(trips, 1);
            seconds = std::chrono::duration<double>(now - start).count();
          }
          if (!returned || now > deadline) break;
        }
      }
      stop.value.store(1, std::memory_order_release);
    } else if (omp_get_num_threads() == 2) {
      for (std::int64_t k = 0;; ++k) {
        std::int64_t seen = ball.value.load(std::memory_order_acquire);
        while (seen != 2 * k + 1 && stop.value.load(std::memory_order_acquire) == 0)
          seen = ball.value.load(std::memory_order_acquire);
        if (seen != 2 * k + 1) break;
        ball.value.store(2 * k + 2, std::memory_order_release);
      }
    }
  }
  if (!pair) return std::nan("");
  return 1e9 * seconds / static_cast<double>(counted);
}

} // namespace granwave::app
