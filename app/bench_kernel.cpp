// Google Benchmark on the cached bench packing (run `granwave bench` once to make it, else it
// is made here): the contact kernel alone (force evaluation and sums), and the whole step.
#include "app/bench_packing.hpp"
#include "src/integrator.hpp"

#include <benchmark/benchmark.h>
#include <iostream>
#include <omp.h>

namespace {

void BM_ContactKernel(benchmark::State& bench) {
  static const granwave::Simulation base =
      granwave::app::bench_simulation("out/bench", 1, std::cerr);
  granwave::Simulation sim = base;
  omp_set_num_threads(static_cast<int>(bench.range(0)));
  for (auto _ : bench) {
    granwave::compute_forces(sim.state, sim.physics);
    benchmark::DoNotOptimize(sim.state.particles.spheres.data());
  }
  bench.counters["contacts"] = static_cast<double>(sim.state.contacts.size());
  bench.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(sim.state.particles.size()),
                         benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ContactKernel)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// Velocity-Verlet steps with Cundall damping, fixed cell, ten per iteration (advance_steps, as
// a stage runs them between two looks at the state): what `granwave bench` times, here for
// profiling one configuration. Arguments: threads, copies of the packing per axis (1: 2,000
// spheres, 2: 16,000, 8: 1,024,000).
void time_steps(benchmark::State& bench, bool deforming) {
  granwave::Simulation sim =
      granwave::app::bench_simulation("out/bench", static_cast<int>(bench.range(1)), std::cerr);
  omp_set_num_threads(static_cast<int>(bench.range(0)));
  sim.state.thread_tuner.adaptive = false; // the count asked for, not the tuner's choice
  if (deforming) { // the bench's "deforming" rows: a slow oedometric compression, 1e-6 a step
    sim.state.cell.velocity_gradient.setZero();
    sim.state.cell.velocity_gradient(2, 2) = -1e-6 / sim.physics.time_step;
  }
  constexpr std::int64_t steps = 10;
  for (auto _ : bench) {
    granwave::advance_steps(sim.state, sim.physics, steps);
    benchmark::DoNotOptimize(sim.state.particles.spheres.data());
  }
  bench.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps * sim.state.particles.size()),
                         benchmark::Counter::kIsIterationInvariantRate);
}
void BM_Step(benchmark::State& bench) {
  time_steps(bench, false);
}
BENCHMARK(BM_Step)
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 2})
    ->Args({2, 2})
    ->Args({1, 8})
    ->Args({2, 8})
    ->Unit(benchmark::kMicrosecond);

// The same on the deforming cell of the bench's "deforming" rows.
void BM_StepDeforming(benchmark::State& bench) {
  time_steps(bench, true);
}
BENCHMARK(BM_StepDeforming)->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
