// `granwave bench`: times the DEM step on a dense periodic packing (2,000 glass-like spheres at
// about 5 MPa, and its 2×2×2 copy of 16,000), cell fixed and deforming, on 1 and 2 threads; its
// 4³ and 8³ copies (128,000 and 1,024,000) for a few steps. The packing is made once by servo
// compression and cached in out/bench/.
#include "app/bench_packing.hpp"
#include "app/commands.hpp"
#include "granwave_version.hpp"
#include "src/integrator.hpp"
#include "src/results_writer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <omp.h>
#include <sstream>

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

template <class T> double bytes_of(const std::vector<T>& v) {
  return static_cast<double>(v.size() * sizeof(T));
}

double bytes_of(const Vec3Array& v) {
  return bytes_of(v.x) + bytes_of(v.y) + bytes_of(v.z);
}

// Memory the step touches: particle, contact and neighbour-list arrays, per particle [bytes].
double state_bytes_per_particle(const State& s) {
  const Particles& p = s.particles;
  const ContactList& c = s.contacts;
  const NeighborList& nl = s.neighbors;
  const double bytes =
      bytes_of(p.position) + bytes_of(p.velocity) + bytes_of(p.angular_velocity) +
      bytes_of(p.force) + bytes_of(p.torque) + bytes_of(p.radius) + bytes_of(p.mass) +
      bytes_of(p.inertia) + bytes_of(p.motion) + bytes_of(c.i) + bytes_of(c.j) + bytes_of(c.shift) +
      bytes_of(c.shear_force) + bytes_of(c.rolling_moment) + bytes_of(c.twisting_moment) +
      bytes_of(c.normal) + bytes_of(c.overlap) + bytes_of(c.branch) + bytes_of(c.force) +
      bytes_of(c.torque_i) + bytes_of(c.torque_j) + bytes_of(c.normal_force) +
      bytes_of(c.normal_stiffness) + bytes_of(c.tangential_stiffness) +
      bytes_of(c.potential_energy) + bytes_of(nl.reference_position) + bytes_of(nl.offset) +
      bytes_of(nl.contact_of);
  return bytes / static_cast<double>(p.size());
}

BenchRun time_run(const Simulation& base, int threads, bool deforming, std::int64_t steps) {
  Simulation sim = base;
  omp_set_num_threads(threads);
  if (deforming) {
    // A slow oedometric compression, the deformation of the stress-path stages.
    sim.state.cell.velocity_gradient.setZero();
    sim.state.cell.velocity_gradient(2, 2) = -1e-6 / sim.physics.time_step;
  }
  advance(sim.state, sim.physics); // warm caches
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < steps; ++k)
    advance(sim.state, sim.physics);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double n = static_cast<double>(sim.state.particles.size());
  return {sim.state.particles.size(),
          threads,
          deforming ? "deforming" : "fixed",
          steps,
          wall,
          n * static_cast<double>(steps) / wall,
          1e9 * wall / (n * static_cast<double>(steps)),
          state_bytes_per_particle(sim.state)};
}

} // namespace

int bench_command(const std::vector<std::string>& args) {
  const Options o = parse_options("bench", args, {"--json", "--steps"}, {"--help", "--quick"});
  if (o.has("--help")) {
    std::cout
        << "usage: granwave bench [--json FILE] [--steps N] [--quick]\n\n"
           "Times DEM steps (full model: Hertz, Mindlin, Coulomb, rolling, twisting, Cundall\n"
           "damping 0.2) on a dense packing of 2,000 spheres at ~5 MPa and its 2x2x2 copy,\n"
           "cell fixed and deforming, on 1 and 2 threads; then its 4x4x4 and 8x8x8 copies\n"
           "(128,000 and 1,024,000 spheres, about 1 GB) for a few steps, to show the cost\n"
           "per particle-step stays flat. The packing is cached in out/bench.\n"
           "--quick: fewer steps, no 128k/1M runs.\n";
    return 0;
  }
  const bool quick = o.has("--quick");
  const std::int64_t steps = o.integer("--steps", quick ? 200 : 2000, 1);
  const fs::path cache = "out/bench";
  std::vector<BenchRun> runs;
  std::printf("%10s %8s %10s %8s %10s %16s %12s %12s\n", "particles", "threads", "cell", "steps",
              "wall_s", "particle_steps/s", "ns/p-step", "bytes/p");
  const auto report = [&](const BenchRun& r) {
    std::printf("%10zu %8d %10s %8lld %10.3f %16.4g %12.1f %12.0f\n", r.n_particles, r.threads,
                r.cell.c_str(), static_cast<long long>(r.steps), r.wall_s, r.particle_steps_per_s,
                r.ns_per_particle_step, r.bytes_per_particle);
    std::fflush(stdout);
    runs.push_back(r);
  };
  // 2,000 and 16,000 spheres: fixed and deforming cell, 1 and 2 threads.
  for (int copies : {1, 2}) {
    const Simulation sim = bench_simulation(cache, copies, std::cout);
    const std::int64_t n_steps = copies == 1 ? steps : std::max<std::int64_t>(steps / 8, 20);
    for (bool deforming : {false, true})
      for (int threads : {1, 2})
        report(time_run(sim, threads, deforming, n_steps));
  }
  // Linearity in N: 128,000 and 1,024,000 spheres (4³ and 8³ copies), a few steps each.
  if (!quick) {
    for (int copies : {4, 8}) {
      const Simulation sim = bench_simulation(cache, copies, std::cout);
      for (int threads : {1, 2})
        report(time_run(sim, threads, false, copies == 4 ? 40 : 10));
    }
  }
  const std::string json_file = o.value("--json");
  if (!json_file.empty()) {
    std::ostringstream js;
    js.precision(17);
    js << "{\"git\": \"" << git_hash << "\", \"runs\": [";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const BenchRun& r = runs[k];
      js << (k ? ", " : "") << "{\"n_particles\": " << r.n_particles
         << ", \"threads\": " << r.threads << ", \"cell\": \"" << r.cell
         << "\", \"steps\": " << r.steps << ", \"wall_s\": " << r.wall_s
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

} // namespace granwave::app
