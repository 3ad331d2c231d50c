// `granwave bench`: times the DEM step on a dense periodic packing (2,000 glass-like spheres at
// about 5 MPa, and its 2×2×2 copy of 16,000), cell fixed and deforming, on 1 and 2 threads.
// The packing is made once by servo compression and cached in out/bench/.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/bench_packing.hpp"
#include "app/commands.hpp"
#include "granwave_version.hpp"
#include "src/integrator.hpp"
#include "src/results_writer.hpp"

namespace granwave::app {
namespace {

namespace fs = std::filesystem;

struct BenchRun {
  std::size_t n_particles;
  int threads;
  std::string cell;
  std::int64_t steps;
  double wall_s;
  double particle_steps_per_s;
  double ns_per_particle_step;
  double bytes_per_particle;
};

double state_bytes_per_particle(const State& s) {
  const double n = static_cast<double>(s.particles.size());
  const double particle = 5 * sizeof(Vec3) + 3 * sizeof(double) + 1;
  const double contact = 2 * 4 + sizeof(IVec3) + 7 * sizeof(Vec3) + 6 * sizeof(double) + 2 * 4;
  return particle + contact * static_cast<double>(s.contacts.size()) / n + sizeof(Vec3);
}

BenchRun time_run(const Simulation& base, int threads, bool deforming, std::int64_t steps) {
  Simulation sim = base;
  omp_set_num_threads(threads);
  if (deforming) {
    // A slow oedometric compression, the deformation of the stress-path stages.
    sim.state.cell.velocity_gradient.setZero();
    sim.state.cell.velocity_gradient(2, 2) = -1e-6 / sim.physics.time_step;
  }
  advance(sim.state, sim.physics);  // warm caches
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < steps; ++k) advance(sim.state, sim.physics);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double n = static_cast<double>(sim.state.particles.size());
  return {sim.state.particles.size(), threads, deforming ? "deforming" : "fixed", steps, wall,
          n * static_cast<double>(steps) / wall, 1e9 * wall / (n * static_cast<double>(steps)),
          state_bytes_per_particle(sim.state)};
}

}  // namespace

int bench_command(const std::vector<std::string>& args) {
  const Options o = parse_options("bench", args, {"--json", "--steps"}, {"--help", "--quick"});
  if (o.has("--help")) {
    std::cout << "usage: granwave bench [--json FILE] [--steps N] [--quick]\n\n"
                 "Times DEM steps (full model: Hertz, Mindlin, Coulomb, rolling, twisting, Cundall\n"
                 "damping 0.2) on a dense packing of 2,000 spheres at ~5 MPa and its 2x2x2 copy,\n"
                 "cell fixed and deforming, on 1 and 2 threads. The packing is cached in out/bench.\n"
                 "--quick: fewer steps.\n";
    return 0;
  }
  const std::int64_t steps = std::stoll(o.value("--steps", o.has("--quick") ? "200" : "2000"));
  const fs::path cache = "out/bench";
  const Simulation small = bench_simulation(cache, 1, std::cout);
  const Simulation large = bench_simulation(cache, 2, std::cout);
  std::vector<BenchRun> runs;
  std::printf("%10s %8s %10s %8s %10s %16s %12s %12s\n", "particles", "threads", "cell", "steps",
              "wall_s", "particle_steps/s", "ns/p-step", "bytes/p");
  for (const Simulation* sim : {&small, &large}) {
    for (bool deforming : {false, true}) {
      for (int threads : {1, 2}) {
        const std::int64_t n_steps = sim == &small ? steps : std::max<std::int64_t>(steps / 8, 20);
        const BenchRun r = time_run(*sim, threads, deforming, n_steps);
        std::printf("%10zu %8d %10s %8lld %10.3f %16.4g %12.1f %12.0f\n", r.n_particles, r.threads,
                    r.cell.c_str(), static_cast<long long>(r.steps), r.wall_s, r.particle_steps_per_s,
                    r.ns_per_particle_step, r.bytes_per_particle);
        std::fflush(stdout);
        runs.push_back(r);
      }
    }
  }
  const std::string json_file = o.value("--json");
  if (!json_file.empty()) {
    std::ostringstream js;
    js.precision(17);
    js << "{\"git\": \"" << git_hash << "\", \"runs\": [";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const BenchRun& r = runs[k];
      js << (k ? ", " : "") << "{\"n_particles\": " << r.n_particles << ", \"threads\": " << r.threads
         << ", \"cell\": \"" << r.cell << "\", \"steps\": " << r.steps << ", \"wall_s\": " << r.wall_s
         << ", \"particle_steps_per_s\": " << r.particle_steps_per_s
         << ", \"ns_per_particle_step\": " << r.ns_per_particle_step
         << ", \"bytes_per_particle\": " << r.bytes_per_particle << "}";
    }
    js << "]}\n";
    write_text_atomic(json_file, js.str());
    std::cout << "wrote " << json_file << "\n";
  }
  return 0;
}

}  // namespace granwave::app
