// `granwave bench`: times the DEM step on the glass-bead packing at 5 MPa (2,000 spheres,
// porosity ≈ 0.37–0.39, Z ≈ 6; bench_packing.cpp) and its 2×2×2 copy of 16,000, cell fixed and
// deforming, on 1 thread, on 2 and with the default team (the ThreadTuner's choice); its 4³ and
// 8³ copies (128,000 and 1,024,000) for 40 steps, on the same three; and each stage kind of the
// protocol (compress servo, relax, strain path, run) on the 2,000-sphere state. The JSON says what
// was measured: packing (contacts per particle, porosity), load average, build flavour and the
// instruction set dispatched, thread counts, and the round trip of a cache line between the
// team's two threads at the start and the end.
#include "app/bench_packing.hpp"
#include "app/bench_targets.hpp"
#include "app/bench_timing.hpp"
#include "app/commands.hpp"
#include "granwave_version.hpp"
#include "src/integrator.hpp"
#include "src/protocol.hpp"
#include "src/results_writer.hpp"
#include "src/simd_dispatch.hpp"
#include "src/stress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <omp.h>
#include <sstream>

namespace granwave::app {
namespace {

namespace fs = std::filesystem;

std::string json_string(const std::string& s) {
  return "\"" + s + "\"";
}

// JSON has no NaN: null.
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

} // namespace

int bench_command(const std::vector<std::string>& args) {
  const Options o =
      parse_options("bench", args, {"--json", "--steps", "--rounds"}, {"--help", "--quick"});
  if (o.has("--help")) {
    std::cout
        << "usage: granwave bench [--json FILE] [--steps N] [--rounds N] [--quick]\n\n"
           "Times DEM steps (full model: Hertz, Mindlin, Coulomb, rolling, twisting, Cundall\n"
           "damping 0.2) on the glass-bead packing at 5 MPa (2,000 spheres, Z about 6) and its\n"
           "2x2x2 copy, cell fixed and deforming, on 1 and 2 threads and with the default\n"
           "team (chosen per step by timing); then its 4x4x4 and 8x8x8 copies (128,000 and\n"
           "1,024,000 spheres, about 1 GB) for 40 steps in up to 3 rounds, on the same\n"
           "three, to show the cost per particle-step stays flat; then the compress, relax, "
           "strain_path and run stages on "
           "2,000 spheres,\n"
           "and a relaxation after a strain increment at the scene's time step and at\n"
           "relax_step_fraction 0.5 (CPU, steps, how far apart p and q end).\n"
           "The packing is made once (about a minute) and cached in out/bench.\n"
           "The JSON ends with `targets`: each speed target's value, target and whether it\n"
           "is met. It also gives the round trip of a cache line between the team's two\n"
           "threads, at the start and the end (core_to_core_round_trip_ns): the 2-thread\n"
           "speedups depend on it.\n"
           "The default is timed once the tuner has made its first choice (a trial of a few\n"
           "steps at the start of a run).\n"
           "--rounds N: rounds of the fixed-cell 1-thread, default and 2-thread timings, in\n"
           "turn (default 5; the targets take each setting's median); 128k and 1M take\n"
           "at most 3.\n"
           "--quick: fewer steps, one round, no 128k/1M runs.\n";
    return 0;
  }
  const bool quick = o.has("--quick");
  const std::int64_t steps = o.integer("--steps", quick ? 200 : 2000, 1);
  const int rounds = static_cast<int>(o.integer("--rounds", quick ? 1 : 5, 1));
  const fs::path cache = "out/bench";
  double load[3] = {0.0, 0.0, 0.0};
  if (getloadavg(load, 3) < 0) load[0] = load[1] = load[2] = -1.0;
  // Taken at the start and the end: the host's placement of the two cores changed the
  // 2-thread speedups between sittings, and this says which placement a bench ran on.
  const auto round_trip = [] {
    return omp_get_max_threads() > 1 ? core_to_core_round_trip_ns() : std::nan("");
  };
  const double round_trip_start_ns = round_trip();
  std::printf("granwave bench: build %s, hot loops %s, OpenMP maximum %d threads, load average "
              "%.2f %.2f %.2f, core-to-core round trip %.0f ns\n",
              build_flavour(), dispatched_isa(), omp_get_max_threads(), load[0], load[1], load[2],
              round_trip_start_ns);
  std::vector<BenchRun> runs;
  std::vector<PackingFacts> packings;
  std::printf("%12s %10s %8s %10s %5s %8s %10s %16s %12s %12s %6s\n", "what", "particles",
              "threads", "cell", "round", "steps", "wall_s", "particle_steps/s", "ns/p-step",
              "bytes/p", "team");
  const auto report = [&](const BenchRun& r) {
    std::printf("%12s %10zu %8s %10s %5d %8lld %10.3f %16.4g %12.1f %12.0f %6.2f\n", r.what.c_str(),
                r.n_particles, r.threads.c_str(), r.cell.c_str(), r.round,
                static_cast<long long>(r.steps), r.wall_s, r.particle_steps_per_s,
                r.ns_per_particle_step, r.bytes_per_particle, r.team_share);
    std::fflush(stdout);
    runs.push_back(r);
  };
  const auto describe = [&](const Simulation& sim) {
    const PackingFacts f = facts_of(sim.state);
    std::printf("packing: %zu spheres, %ld contacts (%.2f per particle), porosity %.4f, p %.4g "
                "Pa\n",
                f.n_particles, f.contacts, f.contacts_per_particle, f.porosity, f.mean_stress);
    packings.push_back(f);
  };
  // 2,000 and 16,000 spheres: fixed and deforming cell; 1, 2 and the default threads.
  for (int copies : {1, 2}) {
    const Simulation sim = bench_simulation(cache, copies, std::cout);
    describe(sim);
    const std::int64_t n_steps = copies == 1 ? steps : std::max<std::int64_t>(steps / 8, 20);
    // The default right after one thread, before the forced team: on a busy machine the row
    // after a 2-thread run came out 1.2–1.5× slower on one thread (median of 5, `stress -c 2`),
    // an after-effect of that run, not of the default's own choice (its team share was 0).
    // The fixed cell runs `rounds` rounds of the three, and the targets take each one's median:
    // on a loaded machine one timing of each, a second apart, gave default over one thread
    // anywhere from 0.76 to 1.39 at the same team share (0), the load's spread, not the step's.
    for (bool deforming : {false, true})
      for (int round = 0; round < (deforming ? 1 : rounds); ++round)
        for (int threads : {1, 0, 2})
          report(time_run(sim, threads, deforming, n_steps, round));
  }
  // Linearity in N: 128,000 and 1,024,000 spheres (4³ and 8³ copies), 40 steps each, in up to
  // three rounds (the target takes the medians): single 10-step timings of 1,024,000 a minute
  // apart gave 1.38 and 1.47 times the cost per particle-step of 16,000. A timing is one
  // advance_steps segment, whose first step has passes of its own (kick and drift, list check):
  // 16,000's 250-step segments hide them, 10 steps of 1,024,000 did not (one thread, three
  // rounds of 10, 30 and 60 steps: medians 1.25, 1.28 and 1.33e7 particle-steps/s).
  if (!quick) {
    for (int copies : {4, 8}) {
      const Simulation sim = bench_simulation(cache, copies, std::cout);
      describe(sim);
      for (int round = 0; round < std::min(rounds, 3); ++round)
        for (int threads : {1, 0, 2})
          report(time_run(sim, threads, false, 40, round));
    }
  }
  // The protocol's stages on 2,000 spheres, one thread: their throughput against `run`'s; and
  // the relaxation at the two time steps.
  RelaxationTiming relaxation;
  {
    const Simulation sim = bench_simulation(cache, 1, std::cout);
    for (const char* kind : {"run", "compress", "relax", "strain_path"})
      report(time_stage(sim, kind, steps));
    relaxation = time_relaxation(sim);
    std::cout << "relaxation after an axial increment of 1e-4 to 1e-5, 1 thread: "
              << relaxation.steps_scene << " steps, " << relaxation.cpu_scene_s
              << " s CPU at the scene's step; " << relaxation.steps_larger << " steps, "
              << relaxation.cpu_larger_s << " s CPU at relax_step_fraction 0.5 (p "
              << relaxation.p_change << ", q " << relaxation.q_change << " relative apart)"
              << (relaxation.converged ? "" : "; NOT converged") << "\n";
  }
  const double round_trip_end_ns = round_trip();
  std::printf("core-to-core round trip at the end: %.0f ns\n", round_trip_end_ns);
  const std::string json_file = o.value("--json");
  if (!json_file.empty()) {
    std::ostringstream js;
    js.precision(17);
    js << "{\"git\": " << json_string(git_hash) << ", \"build\": " << json_string(build_flavour())
       << ", \"isa\": " << json_string(dispatched_isa())
       << ", \"omp_max_threads\": " << omp_get_max_threads() << ", \"load_average_start\": ["
       << load[0] << ", " << load[1] << ", " << load[2]
       << "], \"core_to_core_round_trip_ns\": {\"start\": " << json_number(round_trip_start_ns)
       << ", \"end\": " << json_number(round_trip_end_ns) << "}"
       << ", \"packing\": " << json_string(bench_packing_file(cache).string())
       << ", \"packings\": [";
    for (std::size_t k = 0; k < packings.size(); ++k) {
      const PackingFacts& f = packings[k];
      js << (k ? ", " : "") << "{\"n_particles\": " << f.n_particles
         << ", \"contacts\": " << f.contacts
         << ", \"contacts_per_particle\": " << f.contacts_per_particle
         << ", \"porosity\": " << f.porosity << ", \"mean_stress_pa\": " << f.mean_stress << "}";
    }
    js << "], \"runs\": [";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const BenchRun& r = runs[k];
      js << (k ? ", " : "") << "{\"what\": " << json_string(r.what)
         << ", \"n_particles\": " << r.n_particles << ", \"threads\": " << json_string(r.threads)
         << ", \"max_threads\": " << r.max_threads << ", \"team_share\": " << r.team_share
         << ", \"cell\": " << json_string(r.cell) << ", \"round\": " << r.round
         << ", \"steps\": " << r.steps << ", \"wall_s\": " << r.wall_s
         << ", \"particle_steps_per_s\": " << r.particle_steps_per_s
         << ", \"ns_per_particle_step\": " << r.ns_per_particle_step
         << ", \"bytes_per_particle\": " << r.bytes_per_particle << "}";
    }
    js << "], \"relaxation\": {\"cpu_scene_step_s\": " << relaxation.cpu_scene_s
       << ", \"cpu_relax_step_fraction_0.5_s\": " << relaxation.cpu_larger_s
       << ", \"steps_scene_step\": " << relaxation.steps_scene
       << ", \"steps_relax_step_fraction_0.5\": " << relaxation.steps_larger
       << ", \"p_change\": " << relaxation.p_change << ", \"q_change\": " << relaxation.q_change
       << ", \"converged\": " << (relaxation.converged ? "true" : "false") << "}";
    js << ", \"targets\": " << targets_json(runs, relaxation) << "}\n";
    write_text_atomic(json_file, js.str());
    std::cout << "wrote " << json_file << "\n";
  }
  return 0;
}

} // namespace granwave::app
