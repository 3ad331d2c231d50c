// Google Benchmark: the contact kernel alone (force evaluation + gather), no integration,
// on the cached bench packing (run `granwave bench` once to make it, else it is made here).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <iostream>

#include "app/bench_packing.hpp"
#include "src/integrator.hpp"

namespace {

void BM_ContactKernel(benchmark::State& bench) {
  static const granwave::Simulation base = granwave::app::bench_simulation("out/bench", 1, std::cerr);
  granwave::Simulation sim = base;
  omp_set_num_threads(static_cast<int>(bench.range(0)));
  for (auto _ : bench) {
    granwave::compute_forces(sim.state, sim.physics);
    benchmark::DoNotOptimize(sim.state.particles.force.data());
  }
  bench.counters["contacts"] = static_cast<double>(sim.state.contacts.size());
  bench.counters["particles_per_s"] = benchmark::Counter(
      static_cast<double>(sim.state.particles.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ContactKernel)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
